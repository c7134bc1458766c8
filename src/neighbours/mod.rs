//! Neighbour search: a cell (linked-list) grid, O(N) per step, and the all-pair search the seed
//! used, kept as the reference. Both produce the same gather lists: for each particle i of the
//! first `n_owned`, every particle j (owned or ghost) with |x_i - x_j| < support * (h_i + h_j)/2,
//! in ascending j. Lists are built per particle in parallel, without shared writes, and are
//! identical whatever the thread count.

pub mod pairs;

use crate::geometry::V;
use crate::particles::heap_bytes;
use rayon::prelude::*;

/// The pair test of every search and of every pair loop: squared distance `r2` inside
/// `support` (h_i + h_j)/2. The pair loops call it with the plain support to skip the skin
/// candidates of a Verlet list, with the same arithmetic as a fresh search, so that the in-range
/// neighbours are exactly those a fresh list would hold.
#[inline(always)]
pub fn within(support: f64, hi: f64, hj: f64, r2: f64) -> bool {
    let r = support * 0.5 * (hi + hj);
    r2 < r * r
}

/// Neighbour lists in compressed rows: the neighbours of i are `idx[start[i]..start[i+1]]`.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    pub start: Vec<usize>,
    pub idx: Vec<u32>,
    /// for each entry (i, j) with j owned, the offset in row j of the entry (j, i) of the same
    /// pair ([`NO_TWIN`] for ghosts); empty until [`NeighbourList::link_twins`], so that a pass
    /// can take the pair once for both particles
    pub twin: Vec<u16>,
}

/// The twin of an entry whose partner has no row (a ghost), or whose pair is not in that row.
pub const NO_TWIN: u16 = u16::MAX;

/// Call `f(i, out_i)` for every row i, with `out_i` the row's part of `out` (one value per
/// entry), in parallel over fixed chunks of rows.
fn for_row_chunks<T: Send, F: Fn(usize, &mut [T]) + Sync>(start: &[usize], out: &mut [T], f: F) {
    const CHUNK: usize = 512;
    let n = start.len().saturating_sub(1);
    let mut parts: Vec<&mut [T]> = Vec::with_capacity(n.div_ceil(CHUNK));
    let mut rest: &mut [T] = out;
    let mut at = 0;
    for c in 0..n.div_ceil(CHUNK) {
        let end = start[((c + 1) * CHUNK).min(n)];
        let (a, b) = std::mem::take(&mut rest).split_at_mut(end - at);
        parts.push(a);
        rest = b;
        at = end;
    }
    parts.into_par_iter().enumerate().for_each(|(c, part)| {
        let base = start[c * CHUNK];
        for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
            f(i, &mut part[start[i] - base..start[i + 1] - base]);
        }
    });
}

impl NeighbourList {
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.idx[self.start[i]..self.start[i + 1]]
    }
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
    /// Heap bytes of the list's allocations.
    pub fn heap_bytes(&self) -> usize {
        heap_bytes(&self.start) + heap_bytes(&self.idx) + heap_bytes(&self.twin)
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of neighbours of particle i.
    pub fn count(&self, i: usize) -> usize {
        self.start[i + 1] - self.start[i]
    }
    pub fn total(&self) -> usize {
        self.idx.len()
    }
    /// Whether every entry knows its twin (`link_twins` ran on these rows).
    pub fn linked(&self) -> bool {
        self.twin.len() == self.idx.len() && !self.idx.is_empty()
    }
    /// Link each entry (i, j) of an owned partner j to the entry (j, i) of row j, found by
    /// bisection over the row's `key` order (the order of `order_rows`; ascending j gives it
    /// for the identity key), as its offset in row j. An entry whose twin is missing gets
    /// [`NO_TWIN`], and so does that pair's other entry, if any: such pairs stay evaluated from
    /// both sides.
    pub fn link_twins(&mut self, key: &[u64]) {
        let n = self.len();
        let (start, idx) = (&self.start[..], &self.idx[..]);
        let mut first = vec![NO_TWIN; idx.len()];
        for_row_chunks(start, &mut first, |i, row_out| {
            for (k, out) in row_out.iter_mut().enumerate() {
                let j = idx[start[i] + k] as usize;
                if j >= n {
                    continue;
                }
                let row = &idx[start[j]..start[j + 1]];
                if let Ok(off) = row.binary_search_by_key(&key[i], |&m| key[m as usize]) {
                    if off < NO_TWIN as usize {
                        *out = off as u16;
                    }
                }
            }
        });
        // only mutual links count (a list whose rows are not symmetric, or not in key order,
        // keeps those pairs evaluated from both sides)
        let mut twin = std::mem::take(&mut self.twin);
        twin.clear();
        twin.resize(idx.len(), NO_TWIN);
        for_row_chunks(start, &mut twin, |i, row_out| {
            for (k, out) in row_out.iter_mut().enumerate() {
                let e = start[i] + k;
                let off = first[e];
                if off == NO_TWIN {
                    continue;
                }
                let j = idx[e] as usize;
                if first[start[j] + off as usize] as usize == k {
                    *out = off;
                }
            }
        });
        self.twin = twin;
    }
    /// Order every row by `key` (one value per pair-visible particle, all distinct), so that the
    /// sums over a row do not depend on where the particles sit in memory: with stable ids as
    /// keys, not on the locality sorting, the thread count or (later) the domain decomposition.
    pub fn order_rows(&mut self, key: &[u64]) {
        for_row_chunks(&self.start, &mut self.idx, |_, row| {
            row.sort_unstable_by_key(|&j| key[j as usize])
        });
    }
    fn from_rows(rows: Vec<Vec<u32>>) -> Self {
        let mut start = Vec::with_capacity(rows.len() + 1);
        start.push(0);
        let total: usize = rows.iter().map(|r| r.len()).sum();
        let mut idx = Vec::with_capacity(total);
        for r in rows {
            idx.extend_from_slice(&r);
            start.push(idx.len());
        }
        NeighbourList {
            start,
            idx,
            twin: Vec::new(),
        }
    }
}

/// Which search a run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchKind {
    #[default]
    CellList,
    AllPair,
}

/// A uniform grid of cells of side >= the largest interaction radius, particles binned by a
/// counting sort. Reused between steps: its buffers are kept.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    cell: f64,
    dims: [usize; D],
    /// first particle of each cell in `sorted` (length ncells + 1)
    cell_start: Vec<u32>,
    /// particle indices sorted by cell, ascending index within a cell
    sorted: Vec<u32>,
    cell_of: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    /// Heap bytes of the grid's allocations.
    pub fn heap_bytes(&self) -> usize {
        heap_bytes(&self.cell_start) + heap_bytes(&self.sorted) + heap_bytes(&self.cell_of)
    }
}

impl<const D: usize> Default for CellGrid<D> {
    fn default() -> Self {
        CellGrid {
            origin: [0.0; D],
            cell: 1.0,
            dims: [1; D],
            cell_start: Vec::new(),
            sorted: Vec::new(),
            cell_of: Vec::new(),
        }
    }
}

impl<const D: usize> CellGrid<D> {
    /// Bin the particles `x` into cells of side `cell` (at least the interaction radius).
    pub fn build(&mut self, x: &[V<D>], cell: f64) {
        let n = x.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in x {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if n == 0 {
            lo = [0.0; D];
            hi = [0.0; D];
        }
        // keep the cell count within a few times the particle count (sparse debris clouds)
        let mut c = cell.max(1e-300);
        loop {
            let mut total = 1usize;
            for k in 0..D {
                let d = ((hi[k] - lo[k]) / c).floor() as usize + 1;
                total = total.saturating_mul(d);
            }
            if total <= 16 * n.max(16) {
                break;
            }
            c *= 1.5;
        }
        self.cell = c;
        self.origin = lo;
        let mut ncell = 1usize;
        for k in 0..D {
            self.dims[k] = ((hi[k] - lo[k]) / c).floor() as usize + 1;
            ncell *= self.dims[k];
        }
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        cell_of.extend(x.iter().map(|p| self.cell_index(p) as u32));
        self.cell_of = cell_of;
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &ci in &self.cell_of {
            self.cell_start[ci as usize + 1] += 1;
        }
        for k in 0..ncell {
            self.cell_start[k + 1] += self.cell_start[k];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        let mut fill: Vec<u32> = self.cell_start[..ncell].to_vec();
        for (i, &ci) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[ci as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    #[inline(always)]
    fn coords(&self, p: &V<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let f = ((p[k] - self.origin[k]) / self.cell).floor();
            c[k] = (f.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    #[inline(always)]
    fn cell_index(&self, p: &V<D>) -> usize {
        let c = self.coords(p);
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }

    /// Cell index of every binned particle (for locality sorting).
    pub fn cell_keys(&self) -> &[u32] {
        &self.cell_of
    }

    /// Call `f(j)` for every particle in the cells around `p` (3^D block), in a fixed order.
    #[inline(always)]
    pub fn for_each_candidate(&self, p: &V<D>, mut f: impl FnMut(u32)) {
        let c = self.coords(p);
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for k in 0..D {
            lo[k] = c[k].saturating_sub(1);
            hi[k] = (c[k] + 1).min(self.dims[k] - 1);
        }
        let mut cur = lo;
        loop {
            let mut idx = 0;
            for k in (0..D).rev() {
                idx = idx * self.dims[k] + cur[k];
            }
            let (s, e) = (
                self.cell_start[idx] as usize,
                self.cell_start[idx + 1] as usize,
            );
            for &j in &self.sorted[s..e] {
                f(j);
            }
            // odometer over the block
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                if cur[k] < hi[k] {
                    cur[k] += 1;
                    break;
                }
                cur[k] = lo[k];
                k += 1;
            }
        }
    }
}

/// Build the gather lists of the first `n_owned` particles against all of `x` with the cell grid.
pub fn cell_list<const D: usize>(
    grid: &mut CellGrid<D>,
    x: &[V<D>],
    h: &[f64],
    n_owned: usize,
    support: f64,
) -> NeighbourList {
    let hmax = h.iter().cloned().fold(0.0, f64::max);
    grid.build(x, support * hmax);
    let grid = &*grid;
    // fixed chunks of particles, each gathered into one buffer: no per-particle allocation, and
    // the result does not depend on how rayon splits the work
    const CHUNK: usize = 512;
    let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n_owned.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let lo = c * CHUNK;
            let hi = (lo + CHUNK).min(n_owned);
            let mut idx = Vec::with_capacity((hi - lo) * 32);
            let mut counts = Vec::with_capacity(hi - lo);
            for i in lo..hi {
                let start = idx.len();
                let xi = x[i];
                let hi_ = h[i];
                grid.for_each_candidate(&xi, |j| {
                    let j_ = j as usize;
                    if j_ != i && within(support, hi_, h[j_], (xi - x[j_]).norm2()) {
                        idx.push(j);
                    }
                });
                idx[start..].sort_unstable();
                counts.push((idx.len() - start) as u32);
            }
            (idx, counts)
        })
        .collect();
    let total: usize = chunks.iter().map(|c| c.0.len()).sum();
    let mut nl = NeighbourList {
        start: Vec::with_capacity(n_owned + 1),
        idx: Vec::with_capacity(total),
        twin: Vec::new(),
    };
    nl.start.push(0);
    for (idx, counts) in chunks {
        nl.idx.extend_from_slice(&idx);
        for c in counts {
            let last = *nl.start.last().unwrap_or(&0);
            nl.start.push(last + c as usize);
        }
    }
    nl
}

/// The Verlet-list rebuild test (Verlet 1967; the skin criterion as in e.g. Allen & Tildesley,
/// Computer Simulation of Liquids, section 5.3): a list built with the radius support hbar
/// (1 + skin) still holds every pair within support hbar while no particle has moved more than
/// half the skin, `limit` = skin support hmin / 2, since the list was built (two particles close
/// in by at most twice that). Rebuild when some particle moved further, when a smoothing length
/// changed, or when the particle count changed. `x0`, `h0`: the state at the last build.
pub fn needs_rebuild<const D: usize>(
    x: &[V<D>],
    h: &[f64],
    x0: &[V<D>],
    h0: &[f64],
    limit: f64,
) -> bool {
    if x.len() != x0.len() || h.len() != h0.len() || x.len() != h.len() {
        return true;
    }
    let l2 = limit * limit;
    (0..x.len())
        .into_par_iter()
        .with_min_len(4096)
        .any(|i| h[i] != h0[i] || !((x[i] - x0[i]).norm2() <= l2))
}

/// The reference all-pair search (O(N^2)), as in the seed.
pub fn all_pair<const D: usize>(
    x: &[V<D>],
    h: &[f64],
    n_owned: usize,
    support: f64,
) -> NeighbourList {
    let rows: Vec<Vec<u32>> = (0..n_owned)
        .into_par_iter()
        .map(|i| {
            let mut row = Vec::new();
            for j in 0..x.len() {
                if j != i && within(support, h[i], h[j], (x[i] - x[j]).norm2()) {
                    row.push(j as u32);
                }
            }
            row
        })
        .collect();
    NeighbourList::from_rows(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Every entry with an owned partner is linked to the entry of the same pair in the
    /// partner's row, in key order; a pair found in one row only stays unlinked on both sides.
    #[test]
    fn twins_link_both_entries_of_a_pair() {
        let mut seed = 7;
        let x: Vec<V<2>> = (0..300)
            .map(|_| V([lcg(&mut seed), lcg(&mut seed)]))
            .collect();
        let h = vec![0.06; x.len()];
        let n_owned = 250; // the last 50 stand for ghosts (no rows)
        let mut nl = all_pair(&x, &h, n_owned, 2.0);
        // rows in a key order other than the index order
        let key: Vec<u64> = (0..x.len() as u64).map(|k| (k * 7919) % 1009).collect();
        nl.order_rows(&key);
        nl.link_twins(&key);
        assert!(nl.linked());
        let mut linked = 0;
        for i in 0..n_owned {
            for e in nl.start[i]..nl.start[i + 1] {
                let j = nl.idx[e] as usize;
                let off = nl.twin[e];
                if j >= n_owned {
                    assert_eq!(off, NO_TWIN);
                    continue;
                }
                assert_ne!(off, NO_TWIN, "owned pair ({i}, {j}) unlinked");
                assert_eq!(nl.idx[nl.start[j] + off as usize] as usize, i);
                linked += 1;
            }
        }
        assert!(linked > 1000, "{linked}");
        // drop one entry (i, j) from row i: (j, i) of row j loses its twin
        let (i, e) = (10, nl.start[10]);
        let j = nl.idx[e] as usize;
        assert!(j < n_owned);
        let rows: Vec<Vec<u32>> = (0..n_owned)
            .map(|r| {
                let row = nl.of(r).iter().copied();
                row.filter(|&m| !(r == i && m as usize == j)).collect()
            })
            .collect();
        let mut cut = NeighbourList::from_rows(rows);
        cut.link_twins(&key);
        let at = cut.of(j).iter().position(|&m| m as usize == i).unwrap();
        assert_eq!(cut.twin[cut.start[j] + at], NO_TWIN);
        let linked_cut = cut.twin.iter().filter(|&&t| t != NO_TWIN).count();
        assert_eq!(linked_cut, linked - 2);
    }

    fn compare<const D: usize>(x: &[V<D>], h: &[f64], n_owned: usize) {
        let mut g = CellGrid::default();
        let a = cell_list(&mut g, x, h, n_owned, 2.0);
        let b = all_pair(x, h, n_owned, 2.0);
        assert_eq!(a.start, b.start);
        assert_eq!(a.idx, b.idx);
    }

    #[test]
    fn random_clouds_match_all_pair() {
        let mut s = 7u64;
        let x1: Vec<V<1>> = (0..300).map(|_| V([lcg(&mut s)])).collect();
        let h1: Vec<f64> = (0..300).map(|_| 0.005 + 0.01 * lcg(&mut s)).collect();
        compare(&x1, &h1, 250);
        let x2: Vec<V<2>> = (0..800)
            .map(|_| V([lcg(&mut s), 3.0 * lcg(&mut s)]))
            .collect();
        let h2: Vec<f64> = (0..800).map(|_| 0.02 + 0.03 * lcg(&mut s)).collect();
        compare(&x2, &h2, 800);
        let x3: Vec<V<3>> = (0..900)
            .map(|_| V([lcg(&mut s), lcg(&mut s), 0.2 * lcg(&mut s)]))
            .collect();
        let h3 = vec![0.06; 900];
        compare(&x3, &h3, 700);
    }

    #[test]
    fn rebuild_criterion_by_hand() {
        let x0 = vec![V([0.0, 0.0]), V([1.0, 1.0])];
        let h0 = vec![0.5, 0.5];
        // limit 0.1: a move of 0.06 along x and 0.08 along y is 0.1, not beyond it
        let x = vec![V([0.06, 0.08]), V([1.0, 1.0])];
        assert!(!needs_rebuild(&x, &h0, &x0, &h0, 0.1 + 1e-12));
        assert!(needs_rebuild(&x, &h0, &x0, &h0, 0.099));
        // the second particle moving 0.11 triggers it, whatever the first did
        let x = vec![V([0.0, 0.0]), V([1.0, 1.11])];
        assert!(needs_rebuild(&x, &h0, &x0, &h0, 0.1));
        // no move at all but a changed smoothing length
        assert!(!needs_rebuild(&x0, &h0, &x0, &h0, 0.1));
        assert!(needs_rebuild(&x0, &[0.5, 0.5000001], &x0, &h0, 0.1));
        // a changed particle count, or a non-finite position
        assert!(needs_rebuild(&x0[..1], &h0[..1], &x0, &h0, 0.1));
        let x = vec![V([f64::NAN, 0.0]), V([1.0, 1.0])];
        assert!(needs_rebuild(&x, &h0, &x0, &h0, 0.1));
        // skin 0 (limit 0) rebuilds on any move
        let x = vec![V([1e-9, 0.0]), V([1.0, 1.0])];
        assert!(needs_rebuild(&x, &h0, &x0, &h0, 0.0));
    }

    #[test]
    fn lattice_has_expected_neighbour_count() {
        // square lattice dx = 1, h = 1.2: radius 2.4 holds 20 neighbours (rings at 1, sqrt2, 2, sqrt5)
        let mut x = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                x.push(V([i as f64, j as f64]));
            }
        }
        let h = vec![1.2; x.len()];
        let mut g = CellGrid::default();
        let nl = cell_list(&mut g, &x, &h, x.len(), 2.0);
        let centre = 10 * 20 + 10;
        assert_eq!(nl.count(centre), 20);
        compare(&x, &h, x.len());
    }

    #[test]
    fn sparse_cloud_caps_cells() {
        // two far-apart clumps must not allocate a dense grid of the whole box
        let mut x: Vec<V<3>> = (0..50).map(|i| V([i as f64 * 1e-3, 0.0, 0.0])).collect();
        x.extend((0..50).map(|i| V([1e3 + i as f64 * 1e-3, 0.0, 0.0])));
        let h = vec![0.9e-3; x.len()];
        let mut g = CellGrid::default();
        let nl = cell_list(&mut g, &x, &h, x.len(), 2.0);
        assert!(g.cell_start.len() <= 16 * 100 + 2);
        assert_eq!(nl.count(10), 2);
        compare(&x, &h, x.len());
    }
}
