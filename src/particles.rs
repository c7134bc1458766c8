//! Particle state as a struct of arrays.
//!
//! Owned (real) particles are `0..n`. The fields the pair loops read (`x`, `v`, `m`, `rho`,
//! `e`, `p`, `c`, `h`, `s`, `dp`, `mat`, `body`) are longer: ghosts follow the owned particles,
//! each a transformed copy of a source (`ghost_src`). Walls, symmetry planes, the axis and, later,
//! halos of other domains are all ghosts of this one kind.

use crate::geometry::{Sym3, V};

#[derive(Clone, Debug, Default)]
pub struct Particles<const D: usize> {
    /// number of owned particles
    pub n: usize,
    // --- pair-visible, length n + ghosts ---
    pub x: Vec<V<D>>,
    /// velocity (between steps: at the half step of the leap-frog)
    pub v: Vec<V<D>>,
    pub m: Vec<f64>,
    pub rho: Vec<f64>,
    /// specific internal energy (J/kg)
    pub e: Vec<f64>,
    pub p: Vec<f64>,
    /// longitudinal wave speed
    pub c: Vec<f64>,
    pub h: Vec<f64>,
    /// deviatoric stress
    pub s: Vec<Sym3>,
    /// artificial stress tensor R (Monaghan 2000)
    pub r: Vec<Sym3>,
    /// initial particle spacing (for the artificial-stress W(dp))
    pub dp: Vec<f64>,
    pub mat: Vec<u16>,
    pub body: Vec<u32>,
    /// for ghosts (index - n): the owned particle they copy
    pub ghost_src: Vec<u32>,
    /// for ghosts: which transform made them
    pub ghost_tf: Vec<u16>,
    /// for ghosts: the particle (owned or an earlier ghost) they were mirrored from, so that a
    /// ghost of a ghost can be refreshed from its immediate parent
    pub ghost_parent: Vec<u32>,
    // --- owned only, length n ---
    /// stable identity (initial index), so output order survives locality sorting
    pub id: Vec<u32>,
    /// velocity held at its initial value (clamps, rigid anvils, pistons)
    pub fixed: Vec<bool>,
    pub eps_p: Vec<f64>,
    pub eps_p_rate: Vec<f64>,
    pub temp: Vec<f64>,
    pub damage: Vec<f64>,
    /// reference density and smoothing length for h = h0 (rho0/rho)^(1/d)
    pub rho0: Vec<f64>,
    pub h0: Vec<f64>,
    /// initial specific energy (for the energy-based temperature)
    pub e0: Vec<f64>,
    /// rates of the last evaluation (also used for the leap-frog prediction)
    pub a: Vec<V<D>>,
    pub drho: Vec<f64>,
    pub de: Vec<f64>,
    pub ds: Vec<Sym3>,
    /// acceleration contributed by ghost (wall) neighbours, for the wall-work balance
    pub a_wall: Vec<V<D>>,
    /// XSPH velocity correction
    pub xsph: Vec<V<D>>,
    /// von Mises flow stress of the last return (for output and plastic work)
    pub flow: Vec<f64>,
}

impl<const D: usize> Particles<D> {
    pub fn total(&self) -> usize {
        self.x.len()
    }
    pub fn n_ghosts(&self) -> usize {
        self.x.len() - self.n
    }
    /// The owned particle a pair-visible index stands for: itself, or a ghost's source.
    #[inline(always)]
    pub fn owned_of(&self, k: usize) -> usize {
        if k >= self.n {
            self.ghost_src[k - self.n] as usize
        } else {
            k
        }
    }
    /// Copy the scalar state a ghost shares with its source (rho, e, p, c, h) from `src` to `k`.
    #[inline]
    pub fn copy_scalars(&mut self, k: usize, src: usize) {
        self.rho[k] = self.rho[src];
        self.e[k] = self.e[src];
        self.p[k] = self.p[src];
        self.c[k] = self.c[src];
        self.h[k] = self.h[src];
    }

    /// Drop all ghosts.
    pub fn truncate_ghosts(&mut self) {
        let n = self.n;
        self.x.truncate(n);
        self.v.truncate(n);
        self.m.truncate(n);
        self.rho.truncate(n);
        self.e.truncate(n);
        self.p.truncate(n);
        self.c.truncate(n);
        self.h.truncate(n);
        self.s.truncate(n);
        self.r.truncate(n);
        self.dp.truncate(n);
        self.mat.truncate(n);
        self.body.truncate(n);
        self.ghost_src.clear();
        self.ghost_tf.clear();
        self.ghost_parent.clear();
    }

    /// Append a ghost copying pair-visible fields of particle `src` (owned or ghost), with the
    /// transformed position, velocity and stress given. Its artificial stress is computed later
    /// from its own stress, with every other particle's.
    pub fn push_ghost(&mut self, src: usize, tf: u16, x: V<D>, v: V<D>, s: Sym3) {
        let owned = self.owned_of(src);
        self.x.push(x);
        self.v.push(v);
        self.m.push(self.m[src]);
        self.rho.push(self.rho[src]);
        self.e.push(self.e[src]);
        self.p.push(self.p[src]);
        self.c.push(self.c[src]);
        self.h.push(self.h[src]);
        self.s.push(s);
        self.r.push(Sym3::ZERO);
        self.dp.push(self.dp[src]);
        self.mat.push(self.mat[src]);
        self.body.push(self.body[src]);
        self.ghost_src.push(owned as u32);
        self.ghost_tf.push(tf);
        self.ghost_parent.push(src as u32);
    }

    /// Reorder the owned particles by `order` (a permutation of 0..n). Ghosts must be absent.
    pub fn permute(&mut self, order: &[u32]) {
        assert_eq!(self.x.len(), self.n, "permute with ghosts present");
        fn ap<T: Copy>(v: &mut Vec<T>, o: &[u32]) {
            if v.len() == o.len() {
                let new: Vec<T> = o.iter().map(|&i| v[i as usize]).collect();
                *v = new;
            }
        }
        ap(&mut self.x, order);
        ap(&mut self.v, order);
        ap(&mut self.m, order);
        ap(&mut self.rho, order);
        ap(&mut self.e, order);
        ap(&mut self.p, order);
        ap(&mut self.c, order);
        ap(&mut self.h, order);
        ap(&mut self.s, order);
        ap(&mut self.r, order);
        ap(&mut self.dp, order);
        ap(&mut self.mat, order);
        ap(&mut self.body, order);
        ap(&mut self.id, order);
        ap(&mut self.fixed, order);
        ap(&mut self.eps_p, order);
        ap(&mut self.eps_p_rate, order);
        ap(&mut self.temp, order);
        ap(&mut self.damage, order);
        ap(&mut self.rho0, order);
        ap(&mut self.h0, order);
        ap(&mut self.e0, order);
        ap(&mut self.a, order);
        ap(&mut self.drho, order);
        ap(&mut self.de, order);
        ap(&mut self.ds, order);
        ap(&mut self.a_wall, order);
        ap(&mut self.xsph, order);
        ap(&mut self.flow, order);
    }

    /// Heap bytes the particle arrays hold now (capacity, ghosts included).
    pub fn heap_bytes(&self) -> usize {
        heap_bytes(&self.x)
            + heap_bytes(&self.v)
            + heap_bytes(&self.m)
            + heap_bytes(&self.rho)
            + heap_bytes(&self.e)
            + heap_bytes(&self.p)
            + heap_bytes(&self.c)
            + heap_bytes(&self.h)
            + heap_bytes(&self.s)
            + heap_bytes(&self.r)
            + heap_bytes(&self.dp)
            + heap_bytes(&self.mat)
            + heap_bytes(&self.body)
            + heap_bytes(&self.ghost_src)
            + heap_bytes(&self.ghost_tf)
            + heap_bytes(&self.ghost_parent)
            + heap_bytes(&self.id)
            + heap_bytes(&self.fixed)
            + heap_bytes(&self.eps_p)
            + heap_bytes(&self.eps_p_rate)
            + heap_bytes(&self.temp)
            + heap_bytes(&self.damage)
            + heap_bytes(&self.rho0)
            + heap_bytes(&self.h0)
            + heap_bytes(&self.e0)
            + heap_bytes(&self.a)
            + heap_bytes(&self.drho)
            + heap_bytes(&self.de)
            + heap_bytes(&self.ds)
            + heap_bytes(&self.a_wall)
            + heap_bytes(&self.xsph)
            + heap_bytes(&self.flow)
    }

    /// Approximate bytes held per owned particle (all arrays, ghosts excluded).
    pub fn bytes_per_particle() -> usize {
        let v = std::mem::size_of::<V<D>>();
        let s = std::mem::size_of::<Sym3>();
        // x v a a_wall xsph; m rho e p c h dp + eps_p rate temp damage rho0 h0 e0 drho de flow; s r ds;
        // mat body id
        5 * v + 17 * 8 + 3 * s + 2 + 4 + 4 + 1
    }
}

/// Heap bytes of a vector's allocation.
pub fn heap_bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}
