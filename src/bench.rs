//! `strike bench`: particle-steps per second of the full solid step (rates, constitutive update,
//! forces, neighbour search) on 2D and 3D blocks, with the cell list and the all-pair reference.

use crate::geometry::{Cartesian, Geometry, V};
use crate::kernel::CubicSpline;
use crate::material::library;
use crate::neighbours::SearchKind;
use crate::physics::{ArtificialStress, Heat};
use crate::solver::{ParticleInit, Settings, Simulation, Solver, DEFAULT_SKIN};
use serde::Serialize;
use std::time::Instant;

/// The machine a benchmark ran on, printed above its table and kept in its JSON, so that a
/// figure never travels without it.
#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    /// the CPU model as the kernel names it (`/proc/cpuinfo`), or "unknown"
    pub cpu: String,
    /// logical CPUs the process may use
    pub logical_cpus: usize,
    pub os: String,
    /// strike's version
    pub strike: String,
}

/// The CPU model of a `/proc/cpuinfo` text: x86's "model name", else ARM's "Model" or
/// "Hardware".
pub fn cpu_model(cpuinfo: &str) -> Option<String> {
    ["model name", "Model", "Hardware"].iter().find_map(|key| {
        cpuinfo.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            let v = v.trim();
            (k.trim() == *key && !v.is_empty()).then(|| v.to_string())
        })
    })
}

/// This machine.
pub fn machine() -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| cpu_model(&t))
        .unwrap_or_else(|| "unknown".into());
    Machine {
        cpu,
        logical_cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
        os: std::env::consts::OS.into(),
        strike: env!("CARGO_PKG_VERSION").into(),
    }
}

impl std::fmt::Display for Machine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}, {} logical CPUs, {}; strike {}",
            self.cpu, self.logical_cpus, self.os, self.strike
        )
    }
}

/// One benchmark measurement.
#[derive(Clone, Debug, Serialize)]
pub struct BenchResult {
    pub case: String,
    pub dim: usize,
    pub particles: usize,
    pub search: String,
    /// Verlet skin (fraction of the support radius; 0 = lists every step)
    pub skin: f64,
    /// neighbour-list builds in the timed steps
    pub rebuilds: u64,
    pub steps: u64,
    pub seconds: f64,
    pub particle_steps_per_second: f64,
    pub neighbours_per_particle: f64,
    pub bytes_per_particle: usize,
    /// every heap array the solver holds after the timed steps (lists, ghosts, scratch) per
    /// particle
    pub memory_bytes_per_particle: f64,
    pub threads: usize,
    /// with `--speedup`: the same case on one thread, timed just before, and the ratio of the
    /// two rates (the parallel speed-up of this case)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub one_thread_particle_steps_per_second: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speedup: Option<f64>,
}

/// An aluminium block of about `n` particles at spacing 1 mm, with a shear-and-compression
/// velocity field so that every term of the solid step is active.
pub fn block<const D: usize>(n: usize) -> Vec<ParticleInit<D>> {
    let side = (n as f64).powf(1.0 / D as f64).round() as usize;
    let dx = 1e-3;
    let len = side as f64 * dx;
    let mut v = Vec::with_capacity(side.pow(D as u32));
    let total = side.pow(D as u32);
    for k in 0..total {
        let mut idx = k;
        let mut x = V::<D>::ZERO;
        for d in 0..D {
            x[d] = ((idx % side) as f64 + 0.5) * dx;
            idx /= side;
        }
        let mut vel = V::<D>::ZERO;
        vel[0] = 50.0 * x[D - 1] / len;
        vel[D - 1] = -100.0 * x[D - 1] / len;
        v.push(ParticleInit {
            x,
            v: vel,
            mass: 2785.0 * dx.powi(D as i32),
            rho: 2785.0,
            e: 0.0,
            h: 1.2 * dx,
            spacing: dx,
            temperature: 293.0,
            mat: 0,
            body: 0,
            fixed: false,
        });
    }
    v
}

fn settings(search: SearchKind, skin: f64) -> Settings {
    let mut s = Settings {
        search,
        neighbour_skin: skin,
        ..Default::default()
    };
    s.dissipation.heat = Some(Heat { g1: 0.1, g2: 1.0 });
    s.dissipation.art_stress = Some(ArtificialStress {
        eps: 0.3,
        n: 4.0,
        form: Default::default(),
    });
    s
}

fn measure<const D: usize>(n: usize, search: SearchKind, skin: f64, min_seconds: f64) -> BenchResult
where
    Cartesian: Geometry<D>,
{
    let init = block::<D>(n);
    let al = library::find("aluminium").expect("aluminium in the library");
    let mut sim: Solver<D, Cartesian, CubicSpline> = Solver::new(
        &init,
        vec![al],
        vec![],
        settings(search, skin),
        vec!["block".into()],
    );
    // warm-up step (allocations, first neighbour lists)
    sim.advance(f64::INFINITY).expect("bench step");
    let builds0 = sim.rebuilds;
    let t0 = Instant::now();
    let mut steps = 0u64;
    while steps < 3 || (t0.elapsed().as_secs_f64() < min_seconds && steps < 1000) {
        sim.advance(f64::INFINITY).expect("bench step");
        steps += 1;
    }
    let secs = t0.elapsed().as_secs_f64();
    let f = sim.frame();
    let nb = f.scalar("neighbours").unwrap_or_default();
    let np = sim.particles();
    BenchResult {
        case: format!("{D}d block, aluminium elastic-plastic"),
        dim: D,
        particles: np,
        search: match search {
            SearchKind::CellList => "cell-list".into(),
            SearchKind::AllPair => "all-pair".into(),
        },
        skin,
        rebuilds: sim.rebuilds - builds0,
        steps,
        seconds: secs,
        particle_steps_per_second: np as f64 * steps as f64 / secs,
        neighbours_per_particle: nb.iter().sum::<f64>() / nb.len().max(1) as f64,
        bytes_per_particle: sim.bytes_per_particle(),
        memory_bytes_per_particle: sim.memory_bytes() as f64 / np as f64,
        threads: rayon::current_num_threads(),
        one_thread_particle_steps_per_second: None,
        speedup: None,
    }
}

/// The benchmark set: 2D blocks of 10^4, 10^5, 10^6 with the cell list, all-pair at 10^3 and
/// 10^4 (`quick`: only the two smaller sizes), each timed for about `seconds` (at least 3
/// steps, at most 1000). With `one_thread`, a pool of one thread: each case is timed on it
/// first and then on the current pool, and the result carries the speed-up.
pub fn run(
    quick: bool,
    seconds: f64,
    one_thread: Option<&rayon::ThreadPool>,
    mut report: impl FnMut(&BenchResult),
) -> Vec<BenchResult> {
    let mut out = Vec::new();
    let mut go = |case: &(dyn Fn() -> BenchResult + Sync)| {
        let serial = one_thread.map(|pool| pool.install(case).particle_steps_per_second);
        let mut r = case();
        if let Some(s) = serial {
            r.one_thread_particle_steps_per_second = Some(s);
            r.speedup = Some(r.particle_steps_per_second / s);
        }
        report(&r);
        out.push(r);
    };
    let sizes: &[usize] = if quick {
        &[10_000, 100_000]
    } else {
        &[10_000, 100_000, 1_000_000]
    };
    // the cell list with the Verlet skin of the runs' default and without one, back to back
    for &n in sizes {
        go(&|| measure::<2>(n, SearchKind::CellList, DEFAULT_SKIN, seconds));
        go(&|| measure::<2>(n, SearchKind::CellList, 0.0, seconds));
    }
    let ap: &[usize] = if quick { &[1_000] } else { &[1_000, 10_000] };
    for &n in ap {
        go(&|| measure::<2>(n, SearchKind::AllPair, 0.0, seconds));
    }
    go(&|| measure::<2>(1_000, SearchKind::CellList, DEFAULT_SKIN, 0.5 * seconds));
    if !quick {
        go(&|| measure::<3>(1_000_000, SearchKind::CellList, DEFAULT_SKIN, seconds));
        go(&|| measure::<3>(1_000_000, SearchKind::CellList, 0.0, seconds));
    }
    out
}

/// The rows of `rows` found in an earlier run's JSON (`strike bench --json`, of this build or
/// another; matched by dimension, particle count, search and skin), with this run's rate over
/// the earlier one. Rows without a match are left out.
pub fn against(rows: &[BenchResult], earlier: &serde_json::Value) -> Vec<(usize, f64)> {
    let Some(old) = earlier.get("results").and_then(|r| r.as_array()) else {
        return Vec::new();
    };
    let same = |o: &serde_json::Value, r: &BenchResult| {
        o.get("dim").and_then(|v| v.as_u64()) == Some(r.dim as u64)
            && o.get("particles").and_then(|v| v.as_u64()) == Some(r.particles as u64)
            && o.get("search").and_then(|v| v.as_str()) == Some(r.search.as_str())
            && o.get("skin").and_then(|v| v.as_f64()) == Some(r.skin)
    };
    rows.iter()
        .enumerate()
        .filter_map(|(k, r)| {
            let o = old.iter().find(|o| same(o, r))?;
            let rate = o.get("particle_steps_per_second")?.as_f64()?;
            (rate > 0.0).then(|| (k, r.particle_steps_per_second / rate))
        })
        .collect()
}

/// The scaling curve: wall time per particle-step (ns) of the 2D cell-list cases against the
/// particle count (log10), with the flat line a linear cost would give through the smallest case.
pub fn plot_scaling(
    path: &std::path::Path,
    rows: &[BenchResult],
) -> Result<(), crate::output::OutputError> {
    use crate::output::png::{line_plot_yrange, Series, SeriesStyle};
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| {
            r.dim == 2 && r.search == "cell-list" && r.skin == DEFAULT_SKIN && r.particles >= 5_000
        })
        .map(|r| {
            (
                (r.particles as f64).log10(),
                1e9 / r.particle_steps_per_second,
            )
        })
        .collect();
    let mut series = vec![Series {
        name: format!("strike, 2D block, {} threads", rayon::current_num_threads()),
        points: pts.clone(),
        style: SeriesStyle::Points,
    }];
    if let (Some(first), Some(last)) = (pts.first(), pts.last()) {
        series.push(Series {
            name: "linear cost (constant per particle-step)".into(),
            points: vec![(first.0, first.1), (last.0, first.1)],
            style: SeriesStyle::Dashed,
        });
    }
    // from zero, and twice the largest value so that the legend clears the points
    let top = pts.iter().map(|p| p.1).fold(0.0, f64::max);
    line_plot_yrange(
        path,
        "cost per particle-step against particle count",
        "log10(particles)",
        "wall time per particle-step (ns)",
        &series,
        (0.0, 2.0 * top.max(1.0)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_model_reads_the_kernels_name() {
        let x86 = "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 9B45\nflags\t: fpu\n";
        assert_eq!(cpu_model(x86).as_deref(), Some("AMD EPYC 9B45"));
        let arm =
            "processor\t: 0\nBogoMIPS\t: 48.00\n\nHardware\t: BCM2835\nModel\t: Raspberry Pi 4\n";
        assert_eq!(cpu_model(arm).as_deref(), Some("Raspberry Pi 4"));
        assert_eq!(cpu_model("model name\t:\n"), None);
        assert_eq!(cpu_model(""), None);
    }

    fn row(dim: usize, particles: usize, search: &str, skin: f64, rate: f64) -> BenchResult {
        BenchResult {
            case: String::new(),
            dim,
            particles,
            search: search.into(),
            skin,
            rebuilds: 0,
            steps: 3,
            seconds: 1.0,
            particle_steps_per_second: rate,
            neighbours_per_particle: 0.0,
            bytes_per_particle: 0,
            memory_bytes_per_particle: 0.0,
            threads: 2,
            one_thread_particle_steps_per_second: None,
            speedup: None,
        }
    }

    #[test]
    fn against_matches_rows_by_case_and_divides_the_rates() {
        let earlier = serde_json::json!({ "threads": 2, "results": [
            row(2, 10_000, "cell-list", 0.0, 4.0e5),
            row(3, 1_000_000, "cell-list", DEFAULT_SKIN, 2.0e5),
            row(2, 10_000, "cell-list", DEFAULT_SKIN, 5.0e5),
        ]});
        let now = [
            row(2, 10_000, "cell-list", DEFAULT_SKIN, 6.0e5),
            row(2, 99_856, "cell-list", DEFAULT_SKIN, 6.0e5),
            row(3, 1_000_000, "cell-list", DEFAULT_SKIN, 7.0e5),
            row(2, 10_000, "all-pair", 0.0, 1.0e5),
        ];
        assert_eq!(against(&now, &earlier), vec![(0, 1.2), (2, 3.5)]);
        assert!(against(&now, &serde_json::json!({})).is_empty());
    }
}
