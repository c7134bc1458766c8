//! The one pair iterator of every pair loop (summation density, the rate and force passes,
//! contact): the in-range test that skips a Verlet list's skin candidates, and the pair's
//! geometry r, h_bar and grad W, written once.

use super::{within, NeighbourList};
use crate::geometry::V;
use crate::kernel::Kernel;
use crate::particles::Particles;

/// One in-range pair (i, j) of a neighbour row.
#[derive(Clone, Copy, Debug)]
pub struct Pair<const D: usize> {
    pub j: usize,
    /// x_i - x_j
    pub xij: V<D>,
    /// |x_ij|^2
    pub r2: f64,
}

impl<const D: usize> Pair<D> {
    /// |x_ij|
    #[inline(always)]
    pub fn r(&self) -> f64 {
        self.r2.sqrt()
    }
}

/// The pair's kernel geometry (r > 0): r, h_bar = (h_i + h_j)/2, dW/dr and grad W = x_ij dW/dr / r.
#[derive(Clone, Copy, Debug)]
pub struct PairGeom<const D: usize> {
    pub r: f64,
    pub hbar: f64,
    pub dw: f64,
    pub g: V<D>,
}

impl<const D: usize> PairGeom<D> {
    #[inline(always)]
    pub fn new<K: Kernel>(pair: &Pair<D>, hi: f64, hj: f64) -> Self {
        let r = pair.r();
        let hbar = 0.5 * (hi + hj);
        let dw = K::dw::<D>(r, hbar);
        PairGeom {
            r,
            hbar,
            dw,
            g: pair.xij * (dw / r),
        }
    }
}

/// The neighbours of particle i in `nl` within the kernel support (h_i + h_j)/2, in row order.
#[inline(always)]
pub fn in_range<'a, const D: usize, K: Kernel>(
    ps: &'a Particles<D>,
    nl: &'a NeighbourList,
    i: usize,
) -> InRange<'a, D, K> {
    // x and h cut to one length, the form measured in BENCHMARKS.md (2026-12-23)
    let x = &ps.x[..];
    InRange {
        row: nl.of(i).iter(),
        x,
        h: &ps.h[..x.len()],
        ghost_chain: &ps.ghost_chain,
        xi: ps.x[i],
        hi: ps.h[i],
        n: ps.n,
        free: ps.free_of(i),
        kernel: std::marker::PhantomData,
    }
}

/// The iterator of [`in_range`].
pub struct InRange<'a, const D: usize, K> {
    row: std::slice::Iter<'a, u32>,
    x: &'a [V<D>],
    h: &'a [f64],
    ghost_chain: &'a [u32],
    xi: V<D>,
    hi: f64,
    n: usize,
    free: u32,
    kernel: std::marker::PhantomData<K>,
}

impl<const D: usize, K: Kernel> Iterator for InRange<'_, D, K> {
    type Item = Pair<D>;
    #[inline(always)]
    fn next(&mut self) -> Option<Pair<D>> {
        for &j in self.row.by_ref() {
            let j = j as usize;
            // no pair with an image across a wall that has let particle i go
            if self.free != 0 && j >= self.n && self.ghost_chain[j - self.n] & self.free != 0 {
                continue;
            }
            let xij = self.xi - self.x[j];
            let r2 = xij.norm2();
            // a Verlet list holds skin candidates: only the pairs in range count
            if within(K::SUPPORT, self.hi, self.h[j], r2) {
                return Some(Pair { j, xij, r2 });
            }
        }
        None
    }
}
