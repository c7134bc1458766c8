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
    }
}

/// The benchmark set: 2D blocks of 10^4, 10^5, 10^6 with the cell list, all-pair at 10^3 and
/// 10^4 (`quick`: only the two smaller sizes), each timed for about `seconds` (at least 3
/// steps, at most 1000).
pub fn run(quick: bool, seconds: f64, mut report: impl FnMut(&BenchResult)) -> Vec<BenchResult> {
    let mut out = Vec::new();
    let mut go = |r: BenchResult| {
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
        go(measure::<2>(n, SearchKind::CellList, DEFAULT_SKIN, seconds));
        go(measure::<2>(n, SearchKind::CellList, 0.0, seconds));
    }
    let ap: &[usize] = if quick { &[1_000] } else { &[1_000, 10_000] };
    for &n in ap {
        go(measure::<2>(n, SearchKind::AllPair, 0.0, seconds));
    }
    go(measure::<2>(
        1_000,
        SearchKind::CellList,
        DEFAULT_SKIN,
        0.5 * seconds,
    ));
    if !quick {
        go(measure::<3>(
            1_000_000,
            SearchKind::CellList,
            DEFAULT_SKIN,
            seconds,
        ));
        go(measure::<3>(1_000_000, SearchKind::CellList, 0.0, seconds));
    }
    out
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
