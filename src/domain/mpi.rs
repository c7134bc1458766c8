//! The MPI processes of a run (rsmpi, cargo feature `mpi`). MPI is called only from the thread
//! that steps the solver (`Threading::Serialized`); the passes' worker threads never call it.

use super::comm::{sums_from_gathered, sums_to_bytes, Comm};
use crate::exec::{ExactSum, Reduce};
use mpi::collective::SystemOperation;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use mpi::Count;
use std::sync::Arc;

/// The world communicator (a duplicate of it).
pub struct Mpi {
    world: SimpleCommunicator,
    rank: usize,
    size: usize,
}

// SAFETY: the communicator is a handle that MPI lets any one thread use at a time
// (`Threading::Serialized`); strike calls it only from the thread that steps the solver.
unsafe impl Send for Mpi {}
unsafe impl Sync for Mpi {}

/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun), or
/// `STRIKE_MPI=1` asks for MPI anyway.
pub fn launched() -> bool {
    [
        "OMPI_COMM_WORLD_SIZE",
        "PMI_SIZE",
        "PMI_RANK",
        "PMIX_RANK",
        "MPI_LOCALNRANKS",
    ]
    .iter()
    .any(|v| std::env::var_os(v).is_some())
        || std::env::var("STRIKE_MPI").is_ok_and(|v| v == "1")
}

/// Start MPI when launched by an MPI launcher and make it this run's world (`super::set_world`).
/// Keep the returned universe alive to the end of the program (dropping it finalizes MPI).
pub fn init_if_launched() -> Option<Universe> {
    if !launched() {
        return None;
    }
    let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Serialized)?;
    let world = universe.world().duplicate();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    super::set_world(Arc::new(Mpi { world, rank, size }));
    Some(universe)
}

/// The tag of the halo messages (point to point).
const HALO_TAG: mpi::Tag = 20;

fn displs(counts: &[Count]) -> Vec<Count> {
    counts
        .iter()
        .scan(0, |acc, &c| {
            let d = *acc;
            *acc += c;
            Some(d)
        })
        .collect()
}

impl Reduce for Mpi {
    fn max(&self, local: f64) -> f64 {
        let mut out = 0.0;
        self.world
            .all_reduce_into(&local, &mut out, SystemOperation::max());
        out
    }
    fn min(&self, local: f64) -> f64 {
        let mut out = 0.0;
        self.world
            .all_reduce_into(&local, &mut out, SystemOperation::min());
        out
    }
    fn sum(&self, local: f64) -> f64 {
        // in rank order, not in MPI's order
        let mut all = vec![0.0; self.size];
        self.world.all_gather_into(&local, &mut all[..]);
        all.iter().sum()
    }
    fn sums_exact(&self, local: &[ExactSum], out: &mut [f64]) {
        sums_from_gathered(&self.all_gather(&sums_to_bytes(local)), out)
    }
    fn any(&self, local: bool) -> bool {
        let mut out = 0i32;
        self.world
            .all_reduce_into(&(local as i32), &mut out, SystemOperation::max());
        out != 0
    }
}

impl Comm for Mpi {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.size
    }
    fn all_to_all(
        &self,
        send: &[u8],
        send_counts: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    ) {
        let sc: Vec<Count> = send_counts.iter().map(|&c| c as Count).collect();
        let mut rc: Vec<Count> = vec![0; self.size];
        self.world.all_to_all_into(&sc[..], &mut rc[..]);
        let (sd, rd) = (displs(&sc), displs(&rc));
        let total: usize = rc.iter().map(|&c| c as usize).sum();
        recv.clear();
        // one byte more: an empty send and receive buffer would be the same dangling pointer,
        // which MPI refuses (MPI_ERR_ARG)
        recv.resize(total + 1, 0);
        recv_counts.clear();
        recv_counts.extend(rc.iter().map(|&c| c as usize));
        {
            let sp = Partition::new(send, &sc[..], &sd[..]);
            let mut rp = PartitionMut::new(&mut recv[..], &rc[..], &rd[..]);
            self.world.all_to_all_varcount_into(&sp, &mut rp);
        }
        recv.truncate(total);
    }
    fn exchange_with(
        &self,
        peers: &[usize],
        send: &[u8],
        send_counts: &[usize],
        recv: &mut Vec<u8>,
        recv_counts: &mut Vec<usize>,
    ) {
        recv.clear();
        recv_counts.clear();
        mpi::request::scope(|sc| {
            // every send posted first (non-blocking), then the receives in peer order: no
            // deadlock whatever the sizes; one message each way per peer, so one tag
            let mut at = 0;
            let mut sends = Vec::with_capacity(peers.len());
            for (&r, &c) in peers.iter().zip(send_counts) {
                let buf = &send[at..at + c];
                at += c;
                sends.push(mpi::request::WaitGuard::from(
                    self.world
                        .process_at_rank(r as i32)
                        .immediate_send_with_tag(sc, buf, HALO_TAG),
                ));
            }
            for &r in peers {
                let (msg, _) = self
                    .world
                    .process_at_rank(r as i32)
                    .receive_vec_with_tag::<u8>(HALO_TAG);
                recv_counts.push(msg.len());
                recv.extend_from_slice(&msg);
            }
            drop(sends);
        });
    }
    fn all_gather(&self, local: &[u8]) -> Vec<Vec<u8>> {
        let n = local.len() as Count;
        let mut counts: Vec<Count> = vec![0; self.size];
        self.world.all_gather_into(&n, &mut counts[..]);
        let d = displs(&counts);
        let total: usize = counts.iter().map(|&c| c as usize).sum();
        // one byte more: see `all_to_all`
        let mut buf = vec![0u8; total + 1];
        {
            let mut p = PartitionMut::new(&mut buf[..], &counts[..], &d[..]);
            self.world.all_gather_varcount_into(local, &mut p);
        }
        (0..self.size)
            .map(|r| buf[d[r] as usize..(d[r] + counts[r]) as usize].to_vec())
            .collect()
    }
    fn sum_in_place(&self, v: &mut [f64]) {
        let src = v.to_vec();
        self.world
            .all_reduce_into(&src[..], v, SystemOperation::sum());
    }
    fn max_in_place(&self, v: &mut [f64]) {
        let src = v.to_vec();
        self.world
            .all_reduce_into(&src[..], v, SystemOperation::max());
    }
    fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }
}
