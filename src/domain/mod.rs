//! Domain decomposition over processes (MPI): recursive coordinate bisection weighted by work,
//! halo ghosts, migration.
//!
//! - **Recursive coordinate bisection** (RCB; Berger & Bokhari 1987, IEEE Trans. Comput.
//!   C-36(5) 570): the processes 0..P are split into the first floor(P/2) and the rest, the
//!   particles at the plane normal to the longest side of their bounding box that puts the
//!   same share of the weight on each side, and each half again, to one process each. Each
//!   cut is found by bisection with global sums (`rcb`), all the cuts of one level at once.
//!   The weight of a particle is its work, 1 + its neighbours in range at the last rate pass
//!   (the pair sums dominate a step); at the start (no lists yet) it is 1. Cut again
//!   (rebalance) when the largest process holds more than `rebalance` times the mean weight.
//! - **Halos** are ghosts of the one ghost mechanism (`crate::ghosts::HALO`): at a neighbour
//!   rebuild each process sends the pair fields of its owned particles within `width` of
//!   another's owned particles' bounding box, point to point to those peers; between
//!   rebuilds the same lists are sent again (`refresh`), and the pass results that ghosts
//!   need travel the same way (`Forward`). The wall and symmetry images of halo particles
//!   are then made locally, as of owned ones.
//! - **Migration**: at a rebuild, before the halos, the owned particles outside the process's
//!   region go to their owner with every field (`Particles::encode_particle`).
//!
//! Neighbour rows are ordered by stable ids and a halo ghost has its particle's id, so each
//! owned particle sums the same terms in the same order as in one process: the particle fields
//! are the same bits on any number of processes. Global sums are exact (`exec::ExactSum`).

pub mod comm;
mod frame;
#[cfg(feature = "mpi")]
pub mod mpi;

pub use comm::{any, is_root, set_world, world, Comm, Serial, Shared};
pub use frame::gather_frame;

use crate::codec::{Dec, Enc};
use crate::geometry::{T3, V};
use crate::ghosts::{Forward, HALO};
use crate::particles::Particles;
use std::sync::Arc;

/// Traffic and balance figures of a decomposed run (this process's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// bytes this process sent in halo builds, refreshes and forwarded pass results
    pub halo_bytes: u64,
    /// messages (non-empty sends to another process) of the halo traffic
    pub halo_messages: u64,
    /// halo exchanges (builds, refreshes, forwards)
    pub halo_exchanges: u64,
    /// halo ghosts at the last build
    pub halo_particles: usize,
    /// bytes and particles sent in migrations
    pub migrated_bytes: u64,
    pub migrated: u64,
    pub rebalances: u64,
    /// the largest process's particles over the mean, at the last migration and the worst
    pub imbalance: f64,
    pub imbalance_max: f64,
}

/// The decomposition of one run's particles over the processes of `comm`.
pub struct Domain<const D: usize> {
    pub comm: Arc<dyn Comm>,
    /// the bisection's cuts: `splits[m - 1]` = (axis, position) of the node whose right half
    /// starts at process m (`owner`)
    pub splits: Vec<(usize, f64)>,
    /// particles of the whole run
    pub n_global: usize,
    /// rebalance when the largest process holds more than this times the mean
    pub rebalance: f64,
    /// ids of the halo ghosts, in halo order
    pub halo_ids: Vec<u32>,
    pub stats: Stats,
    /// migrations since the last rebalance attempt
    since_rebalance: u32,
    /// the processes that exchange halos with this one (ascending ranks), from the last build
    pub peers: Vec<usize>,
    /// per process, the owned indices sent to it as halo (empty for a non-peer)
    send: Vec<Vec<u32>>,
    sbuf: Vec<u8>,
    scounts: Vec<usize>,
    rbuf: Vec<u8>,
    rcounts: Vec<usize>,
    /// the send counts of the peers, in peer order
    pcounts: Vec<usize>,
}

/// The default rebalance threshold (largest over mean).
pub const REBALANCE: f64 = 1.1;

impl<const D: usize> Domain<D> {
    /// The decomposition of particles all present on every process (at the start of a run),
    /// every particle weighing 1.
    pub fn new(comm: Arc<dyn Comm>, x: &[V<D>]) -> Self {
        let size = comm.size();
        let w = vec![1.0; x.len()];
        let (splits, _) = rcb(x, &w, size, &|_| {}, &|_| {});
        Domain {
            comm,
            splits,
            n_global: x.len(),
            rebalance: REBALANCE,
            halo_ids: Vec::new(),
            stats: Stats::default(),
            since_rebalance: 0,
            peers: Vec::new(),
            send: vec![Vec::new(); size],
            sbuf: Vec::new(),
            scounts: vec![0; size],
            rbuf: Vec::new(),
            rcounts: vec![0; size],
            pcounts: Vec::new(),
        }
    }

    /// The process that owns position `x`.
    pub fn owner(&self, x: &V<D>) -> usize {
        owner_of(&self.splits, self.comm.size(), x)
    }

    /// The owned particles of this process among all (`keep`, ascending indices).
    pub fn mine(&self, x: &[V<D>]) -> Vec<u32> {
        let me = self.comm.rank();
        (0..x.len() as u32)
            .filter(|&i| self.owner(&x[i as usize]) == me)
            .collect()
    }

    /// Cuts again by the particles' current positions and `work` (one weight per owned
    /// particle), if the largest process holds more than `rebalance` times the mean weight;
    /// the imbalance is recorded.
    fn maybe_rebalance(&mut self, ps: &Particles<D>, work: &[f64]) {
        let local: f64 = work.iter().sum();
        let total = self.comm.sum(local);
        let mean = total / self.comm.size() as f64;
        let imb = self.comm.max(local) / mean.max(1e-300);
        self.stats.imbalance = imb;
        self.stats.imbalance_max = self.stats.imbalance_max.max(imb);
        self.since_rebalance += 1;
        // not at every rebuild: cutting costs about 60 reductions a level
        if imb <= self.rebalance || self.comm.size() == 1 || self.since_rebalance < 10 {
            return;
        }
        self.since_rebalance = 0;
        let comm = self.comm.clone();
        let (splits, loads) = rcb(
            &ps.x[..ps.n],
            work,
            comm.size(),
            &|v| comm.sum_in_place(v),
            &|v| comm.max_in_place(v),
        );
        // only a real improvement (lattice planes may not split better)
        let new = loads.iter().cloned().fold(0.0, f64::max) / mean.max(1e-300);
        if new < imb - 0.02 {
            self.splits = splits;
            self.stats.rebalances += 1;
        }
    }

    /// Send the owned particles outside this process's region to their owners, with every
    /// field, after a rebalance if one is due (`work`: the weight of each owned particle).
    /// Ghosts must be absent.
    pub fn migrate(&mut self, ps: &mut Particles<D>, work: &[f64]) {
        self.maybe_rebalance(ps, work);
        let me = self.comm.rank();
        let size = self.comm.size();
        let mut keep = Vec::with_capacity(ps.n);
        for l in self.send.iter_mut() {
            l.clear();
        }
        for i in 0..ps.n {
            let o = self.owner(&ps.x[i]);
            if o == me {
                keep.push(i as u32);
            } else {
                self.send[o].push(i as u32);
            }
        }
        let mut e = Enc(std::mem::take(&mut self.sbuf));
        e.0.clear();
        for r in 0..size {
            let start = e.0.len();
            for &i in &self.send[r] {
                ps.encode_particle(i as usize, &mut e);
            }
            self.scounts[r] = e.0.len() - start;
        }
        let sent: usize = self.send.iter().map(Vec::len).sum();
        self.stats.migrated += sent as u64;
        self.stats.migrated_bytes += e.0.len() as u64;
        self.sbuf = e.0;
        self.comm
            .all_to_all(&self.sbuf, &self.scounts, &mut self.rbuf, &mut self.rcounts);
        if sent > 0 {
            ps.select(&keep);
        }
        let mut d = Dec::new(&self.rbuf);
        while d.done().is_err() {
            if let Err(err) = ps.decode_particle(&mut d) {
                // a message that does not decode is a defect of this code, not of the run
                self.comm.abort(fatal(&format!("migration message: {err}")));
            }
        }
    }

    /// Make the halo ghosts (ghosts must be absent): the pair fields of the owned particles
    /// within `width` (in each coordinate) of another process's owned particles' bounding box,
    /// sent to it. The boxes travel once (`all_gather`, 2 D words a process); the halos go
    /// point to point to the peers, the processes whose boxes lie within `width` of this
    /// one's. The boxes are the particles' own, not the regions of the decomposition, so the
    /// halos are complete even when a rebuild without migration (a wall letting go) finds a
    /// particle a little outside its region.
    pub fn build_halos(&mut self, ps: &mut Particles<D>, width: f64) {
        let me = self.comm.rank();
        let size = self.comm.size();
        let boxes = self.owned_boxes(ps);
        self.peers.clear();
        for r in 0..size {
            self.send[r].clear();
            // the same test on both sides of a pair: the relation is symmetric, and a hair
            // wider than the particles' test below
            if r != me && near(&boxes[me.min(r)], &boxes[me.max(r)], width * (1.0 + 1e-9)) {
                self.peers.push(r);
            }
        }
        for &r in &self.peers {
            let (lo, hi) = &boxes[r];
            self.send[r].extend((0..ps.n as u32).filter(|&i| {
                let x = &ps.x[i as usize];
                (0..D).all(|k| x[k] >= lo[k] - width && x[k] <= hi[k] + width)
            }));
        }
        let mut e = Enc(std::mem::take(&mut self.sbuf));
        e.0.clear();
        for r in 0..size {
            let start = e.0.len();
            for &i in &self.send[r] {
                e.u32(ps.id[i as usize]);
                ps.encode_pair(i as usize, &mut e);
            }
            self.scounts[r] = e.0.len() - start;
        }
        self.sbuf = e.0;
        self.exchange();
        self.halo_ids.clear();
        let mut d = Dec::new(&self.rbuf);
        while d.done().is_err() {
            let r = d.u32().and_then(|id| {
                self.halo_ids.push(id);
                ps.push_copy(&mut d, HALO)
            });
            if let Err(err) = r {
                self.comm.abort(fatal(&format!("halo message: {err}")));
            }
        }
        self.stats.halo_particles = self.halo_ids.len();
    }

    /// Every process's owned particles' bounding box (lower and upper corner; an empty one
    /// is +inf..-inf), in rank order.
    fn owned_boxes(&self, ps: &Particles<D>) -> Vec<([f64; D], [f64; D])> {
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for x in &ps.x[..ps.n] {
            for k in 0..D {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let mut e = Enc::default();
        lo.iter().chain(&hi).for_each(|&v| e.f64(v));
        let all = self.comm.all_gather(&e.0);
        all.iter()
            .map(|b| {
                let mut d = Dec::new(b);
                let mut word = || {
                    d.f64()
                        .unwrap_or_else(|err| self.comm.abort(fatal(&format!("box: {err}"))))
                };
                let mut l = [0.0; D];
                let mut h = [0.0; D];
                l.iter_mut().for_each(|v| *v = word());
                h.iter_mut().for_each(|v| *v = word());
                (l, h)
            })
            .collect()
    }

    /// Send the halo lists' current pair fields again (between rebuilds, and after the owned
    /// density changed); the halo ghosts are the leading ghosts.
    pub fn refresh(&mut self, ps: &mut Particles<D>) {
        let mut e = Enc(std::mem::take(&mut self.sbuf));
        e.0.clear();
        for r in 0..self.send.len() {
            let start = e.0.len();
            for &i in &self.send[r] {
                ps.encode_pair(i as usize, &mut e);
            }
            self.scounts[r] = e.0.len() - start;
        }
        self.sbuf = e.0;
        self.exchange();
        let mut d = Dec::new(&self.rbuf);
        for g in 0..self.halo_ids.len() {
            if let Err(err) = ps.set_pair(ps.n + g, &mut d) {
                self.comm.abort(fatal(&format!("halo refresh: {err}")));
            }
        }
    }

    /// The halo exchange of `sbuf` (packed in rank order; a non-peer's count is 0) with the
    /// peers, point to point, into `rbuf` (in peer order, which is rank order), counted in
    /// the stats: one message to each peer, empty or not.
    fn exchange(&mut self) {
        self.stats.halo_exchanges += 1;
        self.stats.halo_bytes += self.sbuf.len() as u64;
        self.stats.halo_messages += self.peers.len() as u64;
        self.pcounts.clear();
        self.pcounts
            .extend(self.peers.iter().map(|&r| self.scounts[r]));
        self.comm.exchange_with(
            &self.peers,
            &self.sbuf,
            &self.pcounts,
            &mut self.rbuf,
            &mut self.rcounts,
        );
    }

    /// Forward `W` words per owned particle: the halo lists' values, received in halo order.
    fn forward_words<const W: usize>(&mut self, word: impl Fn(usize) -> [f64; W]) {
        let mut e = Enc(std::mem::take(&mut self.sbuf));
        e.0.clear();
        for r in 0..self.send.len() {
            let start = e.0.len();
            for &i in &self.send[r] {
                word(i as usize).iter().for_each(|&x| e.f64(x));
            }
            self.scounts[r] = e.0.len() - start;
        }
        self.sbuf = e.0;
        self.exchange();
    }

    fn received_words(&self) -> impl Iterator<Item = f64> + '_ {
        self.rbuf
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
    }
}

/// The owner of `x` under `splits` (see `Domain::splits`) over `size` processes.
fn owner_of<const D: usize>(splits: &[(usize, f64)], size: usize, x: &V<D>) -> usize {
    let (mut r0, mut n) = (0, size);
    while n > 1 {
        let h = n / 2;
        let (axis, at) = splits[r0 + h - 1];
        if x[axis] < at {
            n = h;
        } else {
            r0 += h;
            n -= h;
        }
    }
    r0
}

/// Recursive coordinate bisection of the particles at `x` with weights `w` over `size`
/// processes: the splits (see `Domain::splits`) and the weight each process then owns. A node
/// of processes r0..r0+n (n > 1) is cut normal to the longest side of its particles' bounding
/// box at the plane with n/2 of n shares of its weight below (bisection of the position on
/// that side, 60 halvings); particles on one lattice plane are not split, so the shares are
/// met to within a plane. `sum` and `max` reduce a vector element-wise over the processes
/// (identities when every particle is on this one); the weights are integers, so the sums
/// are exact and every process finds the same cuts.
fn rcb<const D: usize>(
    x: &[V<D>],
    w: &[f64],
    size: usize,
    sum: &dyn Fn(&mut [f64]),
    max: &dyn Fn(&mut [f64]),
) -> (Vec<(usize, f64)>, Vec<f64>) {
    let mut splits = vec![(0, 0.0); size.saturating_sub(1)];
    // each particle's node: its first process and the node's process count
    let mut node: Vec<(usize, usize)> = vec![(0, size); x.len()];
    let mut level: Vec<(usize, usize)> = if size > 1 { vec![(0, size)] } else { vec![] };
    while !level.is_empty() {
        let m = level.len();
        let slot = |nd: (usize, usize)| level.binary_search(&nd).ok();
        // the nodes' bounding boxes (maxima of -lo and hi) and weights
        let mut bb = vec![f64::NEG_INFINITY; 2 * D * m];
        let mut total = vec![0.0; m];
        for (i, p) in x.iter().enumerate() {
            if let Some(k) = slot(node[i]) {
                for d in 0..D {
                    bb[2 * D * k + d] = bb[2 * D * k + d].max(-p[d]);
                    bb[2 * D * k + D + d] = bb[2 * D * k + D + d].max(p[d]);
                }
                total[k] += w[i];
            }
        }
        max(&mut bb);
        sum(&mut total);
        let mut axis = vec![0; m];
        let (mut a, mut b) = (vec![0.0; m], vec![0.0; m]);
        for k in 0..m {
            let side = |d: usize| bb[2 * D * k + D + d] + bb[2 * D * k + d];
            let best = (0..D).fold(0, |best, d| if side(d) > side(best) { d } else { best });
            axis[k] = best;
            // an empty node: any cut
            let (lo, hi) = (-bb[2 * D * k + best], bb[2 * D * k + D + best]);
            (a[k], b[k]) = if lo <= hi { (lo, hi) } else { (0.0, 0.0) };
        }
        let target: Vec<f64> = level
            .iter()
            .zip(&total)
            .map(|(&(_, n), &t)| t * (n / 2) as f64 / n as f64)
            .collect();
        let mut below = vec![0.0; m];
        for _ in 0..60 {
            below.iter_mut().for_each(|v| *v = 0.0);
            for (i, p) in x.iter().enumerate() {
                if let Some(k) = slot(node[i]) {
                    if p[axis[k]] < 0.5 * (a[k] + b[k]) {
                        below[k] += w[i];
                    }
                }
            }
            sum(&mut below);
            for k in 0..m {
                let c = 0.5 * (a[k] + b[k]);
                if below[k] < target[k] {
                    a[k] = c;
                } else {
                    b[k] = c;
                }
            }
        }
        let mut next = Vec::new();
        for (k, &(r0, n)) in level.iter().enumerate() {
            let h = n / 2;
            splits[r0 + h - 1] = (axis[k], b[k]);
            next.extend([(r0, h), (r0 + h, n - h)].into_iter().filter(|c| c.1 > 1));
        }
        for (i, p) in x.iter().enumerate() {
            let (r0, n) = node[i];
            if n > 1 {
                let h = n / 2;
                let (ax, at) = splits[r0 + h - 1];
                node[i] = if p[ax] < at { (r0, h) } else { (r0 + h, n - h) };
            }
        }
        next.sort_unstable();
        level = next;
    }
    let mut loads = vec![0.0; size];
    for (i, p) in x.iter().enumerate() {
        loads[owner_of(&splits, size, p)] += w[i];
    }
    sum(&mut loads);
    (splits, loads)
}

/// Whether box `a` and box `b` (lower, upper corners) come within `w` of each other in every
/// coordinate (an empty box is near none).
fn near<const D: usize>(a: &([f64; D], [f64; D]), b: &([f64; D], [f64; D]), w: f64) -> bool {
    (0..D).all(|k| a.0[k] <= b.1[k] + w && b.0[k] <= a.1[k] + w)
}

/// Report a defect that stops every process; the exit code of an internal error.
fn fatal(msg: &str) -> i32 {
    eprintln!("strike: internal error of the domain decomposition: {msg}");
    70
}

impl<const D: usize> Forward for Domain<D> {
    fn scalar(&mut self, out: &mut Vec<f64>) {
        let src = std::mem::take(out);
        self.forward_words(|i| [src[i]]);
        *out = src;
        out.extend(self.received_words());
    }
    fn t3(&mut self, out: &mut Vec<T3>) {
        let src = std::mem::take(out);
        self.forward_words(|i| {
            let t = src[i].0;
            [
                t[0][0], t[0][1], t[0][2], t[1][0], t[1][1], t[1][2], t[2][0], t[2][1], t[2][2],
            ]
        });
        *out = src;
        let w: Vec<f64> = self.received_words().collect();
        out.extend(
            w.chunks_exact(9)
                .map(|c| T3([[c[0], c[1], c[2]], [c[3], c[4], c[5]], [c[6], c[7], c[8]]])),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rcb_splits_by_weight_into_boxes() {
        // a 40 x 10 lattice over 4 processes: the long side is cut first, then each half's
        // long side again
        let x: Vec<V<2>> = (0..400)
            .map(|i| V([(i % 40) as f64, (i / 40) as f64]))
            .collect();
        let w = vec![1.0; 400];
        let (splits, loads) = rcb(&x, &w, 4, &|_| {}, &|_| {});
        assert_eq!(loads, vec![100.0; 4]);
        assert_eq!(splits[1].0, 0, "{splits:?}");
        assert!((splits[1].1 - 19.5).abs() < 0.5, "{splits:?}");
        // the halves are 20 x 10: cut along x again
        assert_eq!((splits[0].0, splits[2].0), (0, 0), "{splits:?}");
        let mut count = [0; 4];
        for p in &x {
            count[owner_of(&splits, 4, p)] += 1;
        }
        assert_eq!(count, [100; 4]);
        // a 20 x 20 lattice over 4: x then y (the halves are 10 x 20)
        let x: Vec<V<2>> = (0..400)
            .map(|i| V([(i % 20) as f64, (i / 20) as f64]))
            .collect();
        let (splits, loads) = rcb(&x, &w, 4, &|_| {}, &|_| {});
        assert_eq!(loads, vec![100.0; 4]);
        assert_eq!(
            (splits[1].0, splits[0].0, splits[2].0),
            (0, 1, 1),
            "{splits:?}"
        );
        // 3 processes: one third, then the other two thirds in half
        let (splits, loads) = rcb(&x, &w, 3, &|_| {}, &|_| {});
        assert_eq!(splits.len(), 2);
        let sum: f64 = loads.iter().sum();
        assert_eq!(sum, 400.0);
        assert!(
            loads.iter().all(|&l| (l - 400.0 / 3.0).abs() <= 20.0),
            "{loads:?}"
        );
        // weights: the left half weighs three times as much, so 2 processes cut at a third
        let x: Vec<V<1>> = (0..1000).map(|i| V([i as f64])).collect();
        let w: Vec<f64> = (0..1000).map(|i| if i < 500 { 3.0 } else { 1.0 }).collect();
        let (splits, loads) = rcb(&x, &w, 2, &|_| {}, &|_| {});
        assert!((splits[0].1 - 333.5).abs() < 1.0, "{splits:?}");
        // the share met to within a plane: 334 particles of weight 3 below
        assert_eq!(loads, vec![1002.0, 998.0]);
        // one process: no cut, everything its own
        let (splits, loads) = rcb(&x, &w, 1, &|_| {}, &|_| {});
        assert!(splits.is_empty());
        assert_eq!(loads, vec![2000.0]);
        assert_eq!(owner_of(&splits, 1, &x[7]), 0);
    }

    #[test]
    fn boxes_near_within_the_width_only() {
        let a = ([0.0, 0.0], [1.0, 1.0]);
        // a corner 0.3 away in x and 0.2 in y
        let b = ([1.3, 1.2], [2.0, 2.0]);
        assert!(near(&a, &b, 0.3) && near(&b, &a, 0.3));
        assert!(!near(&a, &b, 0.29) && !near(&b, &a, 0.29));
        // overlapping in x, far in y
        let c = ([0.5, 3.0], [0.7, 4.0]);
        assert!(!near(&a, &c, 1.0) && near(&a, &c, 2.0));
        let empty = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        assert!(!near(&a, &empty, 1e300) && !near(&empty, &a, 1e300));
    }
}
