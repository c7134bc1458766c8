//! The processes of a run: `Comm` (rank, size, the messages of the domain decomposition) over
//! the reductions of `crate::exec::Reduce`. `Serial` is one process (identities, a message to
//! itself); the MPI one is `super::mpi::Mpi` (cargo feature `mpi`).

use crate::exec::{ExactSum, Reduce};
use std::sync::{Arc, OnceLock};

/// The messages of a run across processes. Every call is collective: every process makes it,
/// in the same order.
pub trait Comm: Reduce {
    fn rank(&self) -> usize;
    fn size(&self) -> usize;
    /// `send` holds the bytes for process r at `send_counts[r]` bytes each, in rank order;
    /// `recv` gets what each process sent here, in rank order, `recv_counts[r]` bytes each.
    fn all_to_all(
        &self,
        send: &[u8],
        send_counts: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    );
    /// Point-to-point exchange with `peers` (ascending ranks, not this one; a symmetric
    /// relation: r lists s exactly when s lists r): `send` holds the bytes for `peers[k]` at
    /// `send_counts[k]` bytes each, in peer order; `recv` gets each peer's bytes in peer order,
    /// `recv_counts[k]` bytes each. Collective over the peers only.
    fn exchange_with(
        &self,
        peers: &[usize],
        send: &[u8],
        send_counts: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    );
    /// every process's bytes, in rank order, on every process
    fn all_gather(&self, local: &[u8]) -> Vec<Vec<u8>>;
    /// element-wise sum over the processes, in place (used on integer-valued weights: exact)
    fn sum_in_place(&self, v: &mut [f64]);
    /// element-wise maximum over the processes, in place
    fn max_in_place(&self, v: &mut [f64]);
    /// stop every process with this exit code (an error that only this process met)
    fn abort(&self, code: i32) -> !;
}

/// One process.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Reduce for Serial {
    fn max(&self, local: f64) -> f64 {
        local
    }
    fn min(&self, local: f64) -> f64 {
        local
    }
    fn sum(&self, local: f64) -> f64 {
        local
    }
}

impl Comm for Serial {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn all_to_all(
        &self,
        send: &[u8],
        send_counts: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    ) {
        recv.clear();
        recv.extend_from_slice(send);
        recv_counts.clear();
        recv_counts.extend_from_slice(send_counts);
    }
    fn exchange_with(
        &self,
        peers: &[usize],
        _: &[u8],
        _: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    ) {
        // one process has no peers
        debug_assert!(peers.is_empty());
        recv.clear();
        recv_counts.clear();
    }
    fn all_gather(&self, local: &[u8]) -> Vec<Vec<u8>> {
        vec![local.to_vec()]
    }
    fn sum_in_place(&self, _: &mut [f64]) {}
    fn max_in_place(&self, _: &mut [f64]) {}
    fn abort(&self, code: i32) -> ! {
        std::process::exit(code)
    }
}

/// The exact sums of every process's accumulators from their gathered words (for an `all_gather`
/// implementation of `Reduce::sums_exact`): merged in rank order, each rounded once.
pub fn sums_from_gathered(parts: &[Vec<u8>], out: &mut [f64]) {
    let mut acc = vec![ExactSum::default(); out.len()];
    for p in parts {
        let words: Vec<f64> = p
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect();
        let mut at = 0;
        for a in acc.iter_mut() {
            let len = words.get(at).copied().unwrap_or(0.0) as usize;
            let w = &words[(at + 1).min(words.len())..(at + 1 + len).min(words.len())];
            a.merge(&ExactSum::from_words(w));
            at += 1 + len;
        }
    }
    for (o, a) in out.iter_mut().zip(&acc) {
        *o = a.value();
    }
}

/// The words of `sums_from_gathered`: per accumulator its length, then its words.
pub fn sums_to_bytes(local: &[ExactSum]) -> Vec<u8> {
    let mut out = Vec::new();
    for a in local {
        let w = a.to_words();
        out.extend_from_slice(&(w.len() as f64).to_le_bytes());
        w.iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
    }
    out
}

/// `Reduce` through a shared `Comm` (the solver's `exec`).
pub struct Shared(pub Arc<dyn Comm>);

impl Reduce for Shared {
    fn max(&self, local: f64) -> f64 {
        self.0.max(local)
    }
    fn min(&self, local: f64) -> f64 {
        self.0.min(local)
    }
    fn sum(&self, local: f64) -> f64 {
        self.0.sum(local)
    }
    fn sums_exact(&self, local: &[ExactSum], out: &mut [f64]) {
        self.0.sums_exact(local, out)
    }
    fn any(&self, local: bool) -> bool {
        self.0.any(local)
    }
}

static WORLD: OnceLock<Arc<dyn Comm>> = OnceLock::new();

/// Set the processes of this run (once, by the `strike` binary when started by an MPI
/// launcher). Solvers built afterwards by `crate::run::build` are decomposed over them.
pub fn set_world(c: Arc<dyn Comm>) {
    let _ = WORLD.set(c);
}

/// The processes of this run: None in a plain single-process run.
pub fn world() -> Option<Arc<dyn Comm>> {
    WORLD.get().cloned()
}

/// Whether this process writes the run's shared files (rank 0, or a plain run).
pub fn is_root() -> bool {
    world().map_or(true, |c| c.rank() == 0)
}

/// Whether any process says yes (a plain run: this one).
pub fn any(local: bool) -> bool {
    world().map_or(local, |c| c.any(local))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_sums_travel_as_words() {
        let mut a = ExactSum::default();
        [1e100, 1.0].iter().for_each(|&x| a.add(x));
        let mut b = ExactSum::default();
        [-1e100, 0.5].iter().for_each(|&x| b.add(x));
        let parts = vec![sums_to_bytes(&[a, b]), sums_to_bytes(&[b, a])];
        // (1e100 + 1 - 1e100 + 0.5) twice over the two "processes"
        let mut out = [0.0; 2];
        sums_from_gathered(&parts, &mut out);
        assert_eq!(out, [1.5, 1.5]);
        let mut one = [0.0];
        Serial.sums_exact(&[sum_of(&[0.1, 0.2])], &mut one);
        assert_eq!(one, [0.1 + 0.2]);
    }

    fn sum_of(xs: &[f64]) -> ExactSum {
        crate::exec::sum_exact(xs.iter().copied())
    }
}
