//! What the solver shows: global sums (energies, momentum), the output frame and the memory
//! it holds.

use super::*;

impl<const D: usize, G: Geometry<D>, K: Kernel> Solver<D, G, K> {
    /// Heap bytes the solver holds now: particle arrays (ghosts included), neighbour lists,
    /// cell grid, rates, forces, the half-step copies and the Verlet reference positions.
    pub fn memory_bytes(&self) -> usize {
        self.ps.heap_bytes()
            + self.grid.heap_bytes()
            + self.nl.heap_bytes()
            + self.cross.heap_bytes()
            + heap_bytes(&self.contact)
            + heap_bytes(&self.rates)
            + self.rate_tensors.heap_bytes()
            + self.payload.heap_bytes()
            + heap_bytes(&self.forces)
            + self.force_scratch.heap_bytes()
            + heap_bytes(&self.x_build)
            + heap_bytes(&self.h_build)
            + heap_bytes(&self.counts)
            + heap_bytes(&self.live)
            + heap_bytes(&self.keys)
            + self.half.heap_bytes()
    }

    /// Integer-step velocity estimate (the leap-frog stores the half step).
    pub(super) fn v_now(&self, i: usize) -> V<D> {
        if self.step == 0 || self.ps.fixed[i] {
            self.ps.v[i]
        } else {
            self.ps.v[i] + self.ps.a[i] * (0.5 * self.dt)
        }
    }

    pub fn globals(&self) -> Globals {
        let mut g = Globals {
            wall_work: self.wall_work,
            contact_work: self.contact_work,
            ..Default::default()
        };
        // exact sums, rounded once: the same bits for any split of the particles
        let mut scratch = self.sum_scratch.lock().unwrap_or_else(|e| e.into_inner());
        let acc = exec::par_sums_exact(
            self.ps.n,
            |i| {
                let v = self.v_now(i);
                let m = self.ps.m[i];
                let v3 = v.to3();
                [
                    0.5 * m * v.norm2(),
                    m * self.ps.e[i],
                    m * v3[0],
                    m * v3[1],
                    m * v3[2],
                ]
            },
            &mut scratch,
        );
        let mut s = [0.0; 5];
        self.exec.sums_exact(acc, &mut s);
        g.kinetic = s[0];
        g.internal = s[1];
        g.momentum = [s[2], s[3], s[4]];
        g
    }

    /// Snapshot of the particles in their initial order (of every process: collective in a
    /// decomposed run).
    pub fn frame(&self) -> Frame {
        match &self.domain {
            Some(d) => self.gathered_frame(d),
            None => self.local_frame(),
        }
    }

    /// Snapshot of the owned particles in their initial order.
    pub(super) fn local_frame(&self) -> Frame {
        let n = self.ps.n;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| self.ps.id[i]);
        let ps = &self.ps;
        let col = |f: &dyn Fn(usize) -> f64| order.iter().map(|&i| f(i)).collect::<Vec<f64>>();
        let mut scalars = vec![
            ("density".to_string(), col(&|i| ps.rho[i])),
            ("pressure".to_string(), col(&|i| ps.p[i])),
            ("energy".to_string(), col(&|i| ps.e[i])),
            ("mass".to_string(), col(&|i| ps.m[i])),
            ("smoothing_length".to_string(), col(&|i| ps.h[i])),
            ("sound_speed".to_string(), col(&|i| ps.c[i])),
            ("temperature".to_string(), col(&|i| ps.temp[i])),
            ("neighbours".to_string(), col(&|i| self.nl_count(i) as f64)),
        ];
        if ps.anisotropic {
            // the kernel ellipse's axis ratio (smoothing_length is its longest semi-axis)
            let aspect = |i: usize| ps.h[i] / crate::smoothing::shortest_axis(&ps.hg[i]);
            scalars.push(("kernel_aspect".into(), col(&aspect)));
        }
        if self.mats.iter().any(|m| m.strength.has_deviatoric()) {
            let sig = |i: usize, k: usize| ps.s[i].0[k] - if k < 3 { ps.p[i] } else { 0.0 };
            let names: [&str; 6] = if G::AXISYMMETRIC {
                ["rr", "zz", "tt", "rz", "rt", "zt"]
            } else {
                ["xx", "yy", "zz", "xy", "xz", "yz"]
            };
            for (k, nm) in names.iter().enumerate() {
                if G::AXISYMMETRIC && k >= 4 {
                    continue;
                }
                scalars.push((format!("stress_{nm}"), col(&|i| sig(i, k))));
            }
            scalars.push(("effective_stress".into(), col(&|i| ps.s[i].von_mises())));
            scalars.push(("plastic_strain".into(), col(&|i| ps.eps_p[i])));
            scalars.push(("plastic_strain_rate".into(), col(&|i| ps.eps_p_rate[i])));
            scalars.push(("damage".into(), col(&|i| ps.damage[i])));
        } else if self.params.iter().any(MaterialParams::damages) {
            scalars.push(("damage".into(), col(&|i| ps.damage[i])));
        }
        Frame {
            time: self.time,
            step: self.step,
            dim: D,
            axisymmetric: G::AXISYMMETRIC,
            positions: order.iter().map(|&i| ps.x[i].to3()).collect(),
            body: order.iter().map(|&i| ps.body[i]).collect(),
            spacing: order.iter().map(|&i| ps.dp[i]).collect(),
            body_names: self.body_names.clone(),
            scalars,
            vectors: vec![
                (
                    "velocity".into(),
                    order.iter().map(|&i| self.v_now(i).to3()).collect(),
                ),
                (
                    "acceleration".into(),
                    order.iter().map(|&i| ps.a[i].to3()).collect(),
                ),
            ],
        }
    }

    /// Neighbours in range of particle i at the last evaluation.
    pub(super) fn nl_count(&self, i: usize) -> usize {
        if self.counts.len() == self.ps.n {
            self.counts[i] as usize
        } else if self.nl.len() == self.ps.n {
            self.nl.count(i)
        } else {
            0
        }
    }
}
