//! The solver over several processes (`crate::domain`): the initial split, migration at a
//! neighbour rebuild, the agreement on faults and the gathered snapshot.

use super::{Fault, Solver};
use crate::checkpoint;
use crate::codec::{Dec, Enc};
use crate::domain::{self, Comm, Domain, Shared};
use crate::geometry::Geometry;
use crate::kernel::Kernel;
use crate::output::Frame;
use std::sync::Arc;

/// The halo width: the lists' reach support hmax (1 + skin), and once more the skin, for the
/// images of particles up to skin support hmax behind a plane (`ghosts::make`), with a hair
/// for round-off.
pub(super) fn halo_width(support: f64, hmax: f64, skin: f64) -> f64 {
    support * hmax * (1.0 + 2.0 * skin) * (1.0 + 1e-6)
}

fn encode_fault(f: &Fault) -> Vec<u8> {
    let mut e = Enc::default();
    e.u64(f.particle as u64);
    e.str(&f.body);
    e.f64s(&f.position);
    e.str(&f.quantity);
    e.f64(f.value);
    e.f64(f.time);
    e.u64(f.step);
    e.0
}

fn decode_fault(b: &[u8]) -> Result<Fault, String> {
    let mut d = Dec::new(b);
    Ok(Fault {
        particle: d.u64()? as usize,
        body: d.str()?,
        position: [d.f64()?, d.f64()?, d.f64()?],
        quantity: d.str()?,
        value: d.f64()?,
        time: d.f64()?,
        step: d.u64()?,
    })
}

impl<const D: usize, G: Geometry<D>, K: Kernel> Solver<D, G, K> {
    /// Split the particles (all present on every process, as made by `new`) over the processes
    /// of `comm`: each keeps the owned particles of its region; the reductions go across them.
    pub fn distribute(&mut self, comm: Arc<dyn Comm>) {
        let d = Domain::new(comm.clone(), &self.ps.x[..self.ps.n]);
        self.ps.truncate_ghosts();
        let keep = d.mine(&self.ps.x[..self.ps.n]);
        self.ps.select(&keep);
        self.exec = Box::new(Shared(comm));
        self.domain = Some(Box::new(d));
        self.lists_valid = false;
        self.sort_for_locality();
    }

    /// The decomposition's figures: (processes, this process's traffic and balance).
    pub fn domain_stats(&self) -> Option<(usize, domain::Stats)> {
        self.domain.as_ref().map(|d| (d.comm.size(), d.stats))
    }

    /// The decomposition's figures over every process (collective): traffic per step and per
    /// process, halo and owned particles, migrations, rebalances, imbalance.
    pub fn decomposition_summary(&self) -> Option<serde_json::Value> {
        let d = self.domain.as_ref()?;
        let c = &d.comm;
        let (p, st) = (c.size() as f64, &d.stats);
        let steps = (self.step.max(1)) as f64;
        let mean = |x: f64| c.sum(x) / p;
        let owned = self.ps.n as f64;
        let halo = st.halo_particles as f64;
        Some(serde_json::json!({
            "processes": c.size(),
            "method": "rcb",
            "splits": d.splits,
            "peers_mean": mean(d.peers.len() as f64),
            "peers_max": c.max(d.peers.len() as f64),
            "halo_bytes_per_step": mean(st.halo_bytes as f64) / steps,
            "halo_bytes_per_step_max": c.max(st.halo_bytes as f64) / steps,
            "halo_messages_per_step": mean(st.halo_messages as f64) / steps,
            "halo_exchanges_per_step": mean(st.halo_exchanges as f64) / steps,
            "owned_mean": mean(owned),
            "owned_max": c.max(owned),
            "halo_particles_mean": mean(halo),
            "halo_particles_max": c.max(halo),
            "halo_to_owned": mean(halo) / mean(owned).max(1.0),
            "migrated": c.sum(st.migrated as f64) as u64,
            "migrated_bytes": c.sum(st.migrated_bytes as f64) as u64,
            "rebalances": st.rebalances,
            "imbalance": st.imbalance,
            "imbalance_max": st.imbalance_max,
        }))
    }

    /// Send the owned particles that left this process's region to their owners (at a
    /// rebuild).
    pub(super) fn migrate(&mut self) {
        if self.domain.is_none() {
            return;
        }
        // the work of each owned particle: 1 + its neighbours at the last rate pass
        let work: Vec<f64> = (0..self.ps.n)
            .map(|i| 1.0 + self.nl_count(i) as f64)
            .collect();
        let Some(d) = self.domain.as_deref_mut() else {
            return;
        };
        self.ps.truncate_ghosts();
        d.migrate(&mut self.ps, &work);
        self.lists_valid = false;
    }

    /// The same outcome on every process: the fault of the lowest process that has one.
    pub(super) fn agree(&self, r: Result<(), Fault>) -> Result<(), Fault> {
        let Some(d) = &self.domain else {
            return r;
        };
        let local = match &r {
            Err(f) => encode_fault(f),
            Ok(()) => Vec::new(),
        };
        match d.comm.all_gather(&local).iter().find(|b| !b.is_empty()) {
            None => Ok(()),
            Some(b) => Err(decode_fault(b).unwrap_or_else(|e| {
                d.comm.abort(internal(&format!("fault message: {e}")));
            })),
        }
    }

    /// One checkpoint for this process made of the checkpoints of a run on another number of
    /// processes (`files`: every process's file of one checkpoint, or a single-process run's
    /// file): the particles of every file that this process owns now, the clock of the first.
    /// Read by `load_checkpoint` as a checkpoint of this process.
    pub(super) fn redistribute_checkpoints(&self, files: &[Vec<u8>]) -> Result<Vec<u8>, String> {
        let want = checkpoint::Expect {
            geometry: G::NAME,
            kernel: K::NAME,
            particles: self.domain.as_ref().map_or(self.ps.n, |d| d.n_global),
            materials: self.mats.len(),
            bodies: self.body_names.len(),
            part: true,
        };
        let me = self.domain.as_ref().map_or(0, |d| d.comm.rank());
        let mine =
            |x: &crate::geometry::V<D>| self.domain.as_ref().map_or(true, |d| d.owner(x) == me);
        let mut merged: Option<(crate::particles::Particles<D>, _, Vec<u32>)> = None;
        for f in files {
            let (solver, _) = checkpoint::sections(f)?;
            let (mut ps, clock, counts) = checkpoint::decode_state::<D>(solver, &want)?;
            let keep: Vec<u32> = (0..ps.n as u32)
                .filter(|&i| mine(&ps.x[i as usize]))
                .collect();
            let kept: Vec<u32> = keep.iter().map(|&i| counts[i as usize]).collect();
            match &mut merged {
                None => {
                    ps.select(&keep);
                    merged = Some((ps, clock, kept));
                }
                Some((m, c0, mc)) => {
                    if (clock.step, clock.time) != (c0.step, c0.time) {
                        return Err(format!(
                            "the processes' checkpoints are of different steps ({} and {})",
                            c0.step, clock.step
                        ));
                    }
                    let mut e = Enc::default();
                    keep.iter()
                        .for_each(|&i| ps.encode_particle(i as usize, &mut e));
                    let mut d = Dec::new(&e.0);
                    while d.done().is_err() {
                        m.decode_particle(&mut d)?;
                    }
                    mc.extend(kept);
                }
            }
        }
        let (ps, clock, counts) = merged.ok_or("no checkpoint file")?;
        let state = checkpoint::encode_state(G::NAME, K::NAME, &ps, &clock, &counts);
        Ok(checkpoint::wrap(&state, &[]))
    }

    /// This process's owned particles in id order and their ids (a decomposed run).
    pub(super) fn local_piece(&self) -> Option<(Frame, Vec<u32>)> {
        self.domain.as_ref()?;
        let mut ids = self.ps.id[..self.ps.n].to_vec();
        ids.sort_unstable();
        Some((self.local_frame(), ids))
    }

    /// Every process's owned particles in id order (on every process).
    pub(super) fn gathered_frame(&self, d: &Domain<D>) -> Frame {
        let local = self.local_frame();
        let mut ids = self.ps.id[..self.ps.n].to_vec();
        ids.sort_unstable();
        domain::gather_frame(&*d.comm, local, &ids)
            .unwrap_or_else(|e| d.comm.abort(internal(&format!("frame message: {e}"))))
    }
}

fn internal(msg: &str) -> i32 {
    eprintln!("strike: internal error of the domain decomposition: {msg}");
    70
}
