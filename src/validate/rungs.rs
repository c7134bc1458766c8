//! The rungs. Each scenario lives in `validation/` and is embedded here.

use super::riemann::{self, RiemannState};
use super::taylor;
use super::{Check, Rung, RungResult};
use crate::geometry::V;
use crate::kernel;
use crate::neighbours::{self, CellGrid};
use crate::output::png::{line_plot, Series, SeriesStyle};
use crate::run::{self, RunOptions, RunResult};
use crate::scenario::{self, Scenario};
use std::path::Path;

pub fn all() -> Vec<Rung> {
    vec![
        Rung {
            id: "kernels",
            description: "every kernel integrates to 1 and its gradient to 0, in 1D/2D/3D",
            run: kernels,
        },
        Rung {
            id: "neighbours",
            description: "cell-list pairs identical to all-pair search",
            run: neighbours_rung,
        },
        Rung {
            id: "sod",
            description: "Sod shock tube against the exact Riemann solution",
            run: sod,
        },
        Rung {
            id: "flyer-hugoniot",
            description: "Mie-Grüneisen symmetric plate impact against Rankine-Hugoniot",
            run: flyer_hugoniot,
        },
        Rung {
            id: "flyer-hel",
            description: "elastic precursor of an elastic-plastic plate impact at the HEL",
            run: flyer_hel,
        },
        Rung {
            id: "jaumann-rotation",
            description: "a stressed disc in rigid rotation keeps its stress invariants",
            run: jaumann_rotation,
        },
        Rung {
            id: "elastic-wave",
            description: "elastic wave speed sqrt((K + 4G/3)/rho) in uniaxial strain",
            run: elastic_wave,
        },
        Rung {
            id: "oscillating-plate",
            description: "Gray et al. (2001) clamped elastic plate: period from thin-plate theory",
            run: oscillating_plate,
        },
        Rung {
            id: "rings",
            description: "Gray et al. (2001) rubber rings bounce whole with artificial stress only",
            run: rings,
        },
        Rung {
            id: "taylor-42crmo4-rz",
            description: "Taylor bar, 42CrMo4, axisymmetric, against finite elements",
            run: taylor_42crmo4,
        },
        Rung {
            id: "taylor-42crmo4-3d",
            description: "Taylor bar, 42CrMo4, 3D quarter model, against finite elements",
            run: taylor_42crmo4_3d,
        },
        Rung {
            id: "taylor-copper-rz",
            description: "Taylor bar, OFHC copper, axisymmetric, against experiment",
            run: taylor_copper,
        },
        Rung {
            id: "armco-plane-strain",
            description:
                "seed example (b): Armco bar on a rigid wall, plane strain, converged figures",
            run: super::armco::armco,
        },
        Rung {
            id: "hvi-al-plane-strain",
            description: "aluminium cylinder on a plate at 6180 m/s, plane strain: cloud and hole",
            run: super::hvi::plane_strain,
        },
        Rung {
            id: "hvi-al-sphere-3d",
            description:
                "aluminium sphere on a plate at 6180 m/s, 3D quarter model: cloud and hole",
            run: super::hvi::sphere_3d,
        },
    ]
}

/// Load an embedded rung scenario, scaling every body's spacing by `factor`.
pub(crate) fn load(text: &str, file: &str, factor: f64) -> Result<Scenario, String> {
    let mut sc = scenario::parse(text, Path::new(file)).map_err(|e| e.to_string())?;
    for b in &mut sc.bodies {
        b.spacing *= factor;
    }
    Ok(sc)
}

/// Run a rung scenario, writing its outputs under `out/<name>` when `out` is given.
pub(crate) fn run_rung(sc: &Scenario, out: Option<&Path>) -> Result<RunResult, String> {
    let opts = RunOptions {
        out_dir: out.map(|o| o.join(&sc.name)),
        progress: false,
        write: out.is_some(),
    };
    run::run(sc, &opts).map_err(|e| e.to_string())
}

fn kernels(_quick: bool, _out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let mut rows = Vec::new();
    let mut worst_g: f64 = 0.0;
    for (label, integral, grad) in kernel::integral_checks() {
        worst_g = worst_g.max(grad.abs());
        rows.push(RungResult::new(
            "kernels",
            &format!("{label}: integral of W"),
            integral,
            1.0,
            1e-6,
            "-",
            Check::Within,
        ));
    }
    rows.push(RungResult::new(
        "kernels",
        "max |lattice sum of grad W| (all kernels, 1-3D)",
        worst_g,
        0.0,
        1e-10,
        "1/m",
        Check::AtMost,
    ));
    Ok(rows)
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

fn mismatches<const D: usize>(x: &[V<D>], h: &[f64]) -> (usize, usize) {
    let mut g = CellGrid::default();
    let a = neighbours::cell_list(&mut g, x, h, x.len(), 2.0);
    let b = neighbours::all_pair(x, h, x.len(), 2.0);
    let bad = (0..x.len()).filter(|&i| a.of(i) != b.of(i)).count();
    (bad, b.total())
}

fn neighbours_rung(quick: bool, _out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let n = if quick { 2000 } else { 8000 };
    let mut s = 12345u64;
    let mut rows = Vec::new();
    let mut push = |label: &str, (bad, pairs): (usize, usize)| {
        rows.push(RungResult::new(
            "neighbours",
            &format!("{label}: lists differing from all-pair ({pairs} pairs)"),
            bad as f64,
            0.0,
            0.0,
            "-",
            Check::Within,
        ));
    };
    let x1: Vec<V<1>> = (0..n).map(|_| V([lcg(&mut s)])).collect();
    let h1: Vec<f64> = (0..n)
        .map(|_| (0.5 + lcg(&mut s)) * 2.0 / n as f64)
        .collect();
    push("random 1D, variable h", mismatches(&x1, &h1));
    let x2: Vec<V<2>> = (0..n).map(|_| V([lcg(&mut s), lcg(&mut s)])).collect();
    let h2: Vec<f64> = (0..n)
        .map(|_| (0.5 + lcg(&mut s)) * 1.5 / (n as f64).sqrt())
        .collect();
    push("random 2D, variable h", mismatches(&x2, &h2));
    let x3: Vec<V<3>> = (0..n)
        .map(|_| V([lcg(&mut s), lcg(&mut s), lcg(&mut s)]))
        .collect();
    let h3 = vec![1.3 / (n as f64).cbrt(); n];
    push("random 3D", mismatches(&x3, &h3));
    let side = (n as f64).sqrt() as usize;
    let mut xl = Vec::new();
    for i in 0..side {
        for j in 0..side {
            xl.push(V([i as f64 * 0.01, j as f64 * 0.01]));
        }
    }
    let hl = vec![0.012; xl.len()];
    push("2D square lattice, h = 1.2 dx", mismatches(&xl, &hl));
    Ok(rows)
}

fn sod(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../validation/sod.toml"),
        "validation/sod.toml",
        if quick { 1.0 } else { 0.25 },
    )?;
    let res = run_rung(&sc, out)?;
    let exact = riemann::solve(
        RiemannState {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        },
        RiemannState {
            rho: 0.25,
            u: 0.0,
            p: 0.1795,
        },
        1.4,
    );
    let t = res.final_time;
    let f = &res.final_frame;
    let rho = f.scalar("density").ok_or("no density")?;
    let mass = f.scalar("mass").ok_or("no mass")?;
    // L1 error of density over [-0.4, 0.4], weighted by particle length m/rho
    let (mut err, mut len) = (0.0, 0.0);
    let mut pts = Vec::new();
    for k in 0..f.len() {
        let x = f.positions[k][0];
        pts.push((x, rho[k]));
        if x.abs() <= 0.4 {
            let w = mass[k] / rho[k];
            err += (rho[k] - exact.sample(x / t).rho).abs() * w;
            len += w;
        }
    }
    let l1 = err / len;
    let xs_exact = exact.shock_speed().ok_or("no right shock")? * t;
    let xs = res.measure("shock_position").unwrap_or(f64::NAN);
    if let Some(o) = out {
        let dir = o.join(&sc.name);
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let ex: Vec<(f64, f64)> = (0..=800)
            .map(|k| {
                let x = -0.6 + 1.2 * k as f64 / 800.0;
                (x, exact.sample(x / t).rho)
            })
            .collect();
        line_plot(
            &dir.join("sod_density_vs_exact.png"),
            &format!(
                "Sod shock tube, t = {t:.3}: SPH ({} particles) and exact",
                f.len()
            ),
            "x",
            "density",
            &[
                Series {
                    name: "SPH".into(),
                    points: pts,
                    style: SeriesStyle::Points,
                },
                Series {
                    name: "exact (Riemann)".into(),
                    points: ex,
                    style: SeriesStyle::Line,
                },
            ],
        )
        .map_err(|e| e.to_string())?;
    }
    let (l1_tol, xs_tol) = if quick { (0.02, 0.01) } else { (0.012, 0.005) };
    Ok(vec![
        RungResult::new(
            "sod",
            "L1 density error on [-0.4, 0.4]",
            l1,
            0.0,
            l1_tol,
            "kg/m3",
            Check::AtMost,
        ),
        RungResult::new(
            "sod",
            "shock position at t = 0.2",
            xs,
            xs_exact,
            xs_tol,
            "m",
            Check::Within,
        ),
    ])
}

fn flyer_hugoniot(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../validation/flyer-hugoniot.toml"),
        "validation/flyer-hugoniot.toml",
        if quick { 2.0 } else { 0.5 },
    )?;
    let res = run_rung(&sc, out)?;
    // Rankine-Hugoniot for a symmetric impact at 2000 m/s: up = 1000 m/s
    let (rho0, c0, s) = (2785.0, 5328.0, 1.338);
    let up = 1000.0;
    let us = c0 + s * up;
    let p_rh = rho0 * us * up;
    // shock speed from the front positions at the 2nd and 4th snapshot (1 and 2 us)
    let hist = &res.measure_history;
    if hist.len() < 4 {
        return Err(format!("expected 4 snapshots, got {}", hist.len()));
    }
    let (t1, x1) = (hist[1].0, hist[1].1[0]);
    let (t2, x2) = (hist[3].0, hist[3].1[0]);
    let us_sph = (x2 - x1) / (t2 - t1);
    // plateau pressure: target particles between 1 mm behind the contact and 1 mm behind the front
    let f = &res.final_frame;
    let p = f.scalar("pressure").ok_or("no pressure")?;
    let vel = f.scalar("velocity_x").ok_or("no velocity")?;
    let tb = f
        .body_names
        .iter()
        .position(|n| n == "target")
        .ok_or("no target")? as u32;
    let contact = f
        .positions
        .iter()
        .zip(&f.body)
        .filter(|(_, &b)| b == tb)
        .map(|(x, _)| x[0])
        .fold(f64::INFINITY, f64::min);
    let (mut ps, mut vs, mut n) = (0.0, 0.0, 0.0);
    for k in 0..f.len() {
        let x = f.positions[k][0];
        if f.body[k] == tb && x > contact + 1e-3 && x < x2 - 1e-3 {
            ps += p[k];
            vs += vel[k];
            n += 1.0;
        }
    }
    if n == 0.0 {
        return Err("no shocked plateau found".into());
    }
    Ok(vec![
        RungResult::relative("flyer-hugoniot", "shock speed Us", us_sph, us, 0.02, "m/s"),
        RungResult::relative(
            "flyer-hugoniot",
            "shocked pressure",
            ps / n,
            p_rh,
            0.02,
            "Pa",
        ),
        RungResult::relative(
            "flyer-hugoniot",
            "particle velocity up",
            vs / n,
            up,
            0.02,
            "m/s",
        ),
    ])
}

/// A plane-strain disc with a uniform deviatoric stress turns rigidly one full turn under a
/// prescribed velocity v = omega x (k x r). The SPH velocity gradient (with the linear-exact
/// correction) must give zero strain rate, and the Jaumann rate must carry S round with the body:
/// |S| unchanged, S back to its start after a full turn and rotated by +45 degrees after 1/8 turn.
fn jaumann_rotation(quick: bool, _out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    use crate::geometry::{Cartesian, Sym3};
    use crate::kernel::CubicSpline;
    use crate::solver::{ParticleInit, Settings, Solver};
    let mut al = crate::material::library::find("aluminium").ok_or("no aluminium")?;
    al.strength = crate::material::Strength::Elastic;
    let dx: f64 = 2.5e-3;
    let radius: f64 = 0.05;
    let mut init = Vec::new();
    let n = (radius / dx).ceil() as i64;
    for i in -n..n {
        for j in -n..n {
            let x = V([(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx]);
            if x.norm() < radius {
                init.push(ParticleInit {
                    x,
                    v: V::ZERO,
                    mass: 2785.0 * dx * dx,
                    rho: 2785.0,
                    e: 0.0,
                    h: 1.3 * dx,
                    spacing: dx,
                    temperature: 293.0,
                    mat: 0,
                    body: 0,
                    fixed: false,
                });
            }
        }
    }
    let mut sim: Solver<2, Cartesian, CubicSpline> = Solver::new(
        &init,
        vec![al],
        vec![],
        Settings::default(),
        vec!["disc".into()],
    );
    let s0 = Sym3([2.0e8, -1.5e8, -0.5e8, 0.7e8, 0.0, 0.0]);
    let ps = &mut sim.ps;
    for s in ps.s.iter_mut() {
        *s = s0;
    }
    let omega = 100.0;
    let steps: usize = if quick { 40_000 } else { 100_000 };
    let dt = 2.0 * std::f64::consts::PI / omega / steps as f64;
    let (c, sn) = ((omega * dt).cos(), (omega * dt).sin());
    let mut grid = CellGrid::default();
    let mut rates = Vec::new();
    let mut ds_prev: Vec<Sym3> = vec![Sym3::ZERO; ps.n];
    let mut at_eighth = Sym3::ZERO;
    let mats: Vec<_> = sim.mats.iter().map(|m| m.params()).collect();
    // the rate pass alone: no XSPH, no artificial stress, no viscosity switch
    let diss = crate::physics::Dissipation {
        viscosity: Default::default(),
        heat: None,
        art_stress: None,
        xsph: 0.0,
    };
    for step in 0..steps {
        // positions at step n, S at n - 1/2: predict S_n, evaluate, advance (the solver's leap-frog)
        for i in 0..ps.n {
            ps.v[i] = V([-omega * ps.x[i][1], omega * ps.x[i][0]]);
        }
        let s_half = ps.s.clone();
        if step > 0 {
            for i in 0..ps.n {
                ps.s[i] = s_half[i].add(&ds_prev[i].scale(0.5 * dt));
            }
        }
        let nl = neighbours::cell_list(&mut grid, &ps.x, &ps.h, ps.n, 2.0);
        crate::physics::rates::<2, Cartesian, CubicSpline>(
            ps,
            &nl,
            &mats,
            &diss,
            crate::physics::Correction::VelocityGradient,
            &mut rates,
        );
        let adv = if step == 0 { 0.5 * dt } else { dt };
        for i in 0..ps.n {
            ps.s[i] = s_half[i].add(&rates[i].ds.scale(adv));
            ds_prev[i] = rates[i].ds;
            let x = ps.x[i];
            ps.x[i] = V([c * x[0] - sn * x[1], sn * x[0] + c * x[1]]);
        }
        if step + 1 == steps / 8 {
            at_eighth = ps.s[ps.n / 2];
        }
    }
    // S is at the half step: bring it to the end of the turn with the last rate
    let norm0 = s0.ddot(&s0).sqrt();
    let mut worst_norm: f64 = 0.0;
    let mut worst_back: f64 = 0.0;
    for i in 0..ps.n {
        let s = ps.s[i].add(&ds_prev[i].scale(0.5 * dt));
        worst_norm = worst_norm.max((s.ddot(&s).sqrt() - norm0).abs() / norm0);
        let d = s.add(&s0.scale(-1.0));
        worst_back = worst_back.max(d.ddot(&d).sqrt() / norm0);
    }
    // after 1/8 turn (angle pi/4, minus half a step): S' = R S0 R^T
    let th = std::f64::consts::FRAC_PI_4 - 0.5 * omega * dt;
    let (cc, ss) = (th.cos(), th.sin());
    let want_xy = cc * ss * (s0.0[0] - s0.0[1]) + (cc * cc - ss * ss) * s0.0[3];
    let got_xy = at_eighth.0[3];
    Ok(vec![
        RungResult::new(
            "jaumann-rotation",
            "max relative change of |S| over a full turn",
            worst_norm,
            0.0,
            1e-6,
            "-",
            Check::AtMost,
        ),
        RungResult::new(
            "jaumann-rotation",
            "max |S - S0|/|S0| after a full turn",
            worst_back,
            0.0,
            1e-5,
            "-",
            Check::AtMost,
        ),
        RungResult::relative(
            "jaumann-rotation",
            "S_xy after 1/8 turn (R S0 R^T)",
            got_xy,
            want_xy,
            1e-4,
            "Pa",
        ),
    ])
}

/// Particles of body `name` of a frame: (x, value of `field`), sorted by x.
fn profile(f: &crate::output::Frame, name: &str, field: &str) -> Result<Vec<(f64, f64)>, String> {
    let b = f
        .body_names
        .iter()
        .position(|n| n == name)
        .ok_or(format!("no body {name}"))? as u32;
    let v = f.scalar(field).ok_or(format!("no field {field}"))?;
    let mut p: Vec<(f64, f64)> = (0..f.len())
        .filter(|&k| f.body[k] == b)
        .map(|k| (f.positions[k][0], v[k]))
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(p)
}

/// First x, scanning from the right end of a sorted profile, where `val` is crossed.
fn crossing_from_right(p: &[(f64, f64)], val: f64) -> Option<f64> {
    let above = |y: f64| y >= val;
    let start = above(p.last()?.1);
    for k in (1..p.len()).rev() {
        if above(p[k - 1].1) != start {
            let (x0, y0) = p[k - 1];
            let (x1, y1) = p[k];
            return Some(x0 + (val - y0) * (x1 - x0) / (y1 - y0));
        }
    }
    None
}

fn elastic_wave(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../validation/elastic-wave.toml"),
        "validation/elastic-wave.toml",
        if quick { 2.0 } else { 0.5 },
    )?;
    let m = sc
        .material("aluminium-elastic")
        .ok_or("no material")?
        .map_err(|e| e.to_string())?;
    let c2 = m.eos.sound_speed2(m.rho0, m.rho0, 0.0) + 4.0 * m.shear_modulus / (3.0 * m.rho0);
    let res = run_rung(&sc, out)?;
    let h = &res.measure_history;
    if h.len() < 4 {
        return Err("expected 4 snapshots".into());
    }
    let speed = (h[3].1[0] - h[1].1[0]) / (h[3].0 - h[1].0);
    Ok(vec![RungResult::relative(
        "elastic-wave",
        "longitudinal wave speed",
        speed,
        c2.sqrt(),
        0.02,
        "m/s",
    )])
}

fn flyer_hel(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../validation/flyer-hel.toml"),
        "validation/flyer-hel.toml",
        if quick { 2.0 } else { 0.5 },
    )?;
    let m = sc
        .material("aluminium")
        .ok_or("no material")?
        .map_err(|e| e.to_string())?;
    let y0 = match m.strength {
        crate::material::Strength::ElasticPlastic { y0 } => y0,
        _ => return Err("aluminium is not elastic-plastic".into()),
    };
    let k = m.rho0 * m.eos.sound_speed2(m.rho0, m.rho0, 0.0);
    let g = m.shear_modulus;
    let nu = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
    let hel = y0 * (1.0 - nu) / (1.0 - 2.0 * nu);
    let res = run_rung(&sc, out)?;
    // compressive stress -sigma_xx along the target
    let p: Vec<(f64, f64)> = profile(&res.final_frame, "target", "stress_xx")?
        .into_iter()
        .map(|(x, s)| (x, -s))
        .collect();
    let peak = p.iter().map(|q| q.1).fold(0.0, f64::max);
    let x_el = crossing_from_right(&p, 0.5 * hel).ok_or("no elastic front")?;
    let x_pl = crossing_from_right(&p, 0.5 * (hel + peak)).ok_or("no plastic front")?;
    // the precursor plateau: the middle third between the two fronts
    let (a, b) = (x_pl + (x_el - x_pl) / 3.0, x_el - (x_el - x_pl) / 3.0);
    let mut plateau: Vec<f64> = p
        .iter()
        .filter(|q| q.0 > a && q.0 < b)
        .map(|q| q.1)
        .collect();
    if plateau.len() < 5 {
        return Err(format!(
            "precursor plateau too short ({} particles)",
            plateau.len()
        ));
    }
    plateau.sort_by(f64::total_cmp);
    let median = plateau[plateau.len() / 2];
    Ok(vec![
        RungResult::relative(
            "flyer-hel",
            "elastic precursor stress (median of plateau)",
            median,
            hel,
            0.03,
            "Pa",
        ),
        RungResult::new(
            "flyer-hel",
            "precursor lead over the plastic wave",
            x_el - x_pl,
            0.0,
            0.0,
            "m",
            Check::Report,
        ),
    ])
}

/// Folder for the CSV files a rung generates: `out/<name>` when given, else a temporary one
/// removed on drop.
struct WorkDir {
    path: std::path::PathBuf,
    temporary: bool,
}

impl WorkDir {
    fn new(name: &str, out: Option<&Path>) -> Result<Self, String> {
        static SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let (path, temporary) = match out {
            Some(o) => (o.join(name), false),
            None => {
                let k = SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let tag = format!("strike-{name}-{}-{k}", std::process::id());
                (std::env::temp_dir().join(tag), true)
            }
        };
        std::fs::create_dir_all(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(WorkDir { path, temporary })
    }
}

impl Drop for WorkDir {
    fn drop(&mut self) {
        if self.temporary {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

/// Load an embedded rung scenario whose bodies read generated CSV files: write `files` into
/// `dir`, parse the text as if it were `dir/file` (so the CSV paths resolve there) with every
/// body's spacing set to `dx` (in the text, so that the checks of the parse, overlaps among
/// them, see the spacing of the run: at the template's spacing the plate's lattice at H/dx = 20
/// was taken for overlapping bodies).
fn load_generated(
    text: &str,
    file: &str,
    dir: &Path,
    dx: f64,
    files: &[(&str, String)],
) -> Result<Scenario, String> {
    for (name, body) in files {
        let p = dir.join(name);
        std::fs::write(&p, body).map_err(|e| format!("{}: {e}", p.display()))?;
    }
    let text: String = text
        .lines()
        .map(|l| {
            let key = l.trim_start();
            if key.starts_with("spacing") && key["spacing".len()..].trim_start().starts_with('=') {
                format!("spacing = {dx:e}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let sc = scenario::parse(&text, &dir.join(file)).map_err(|e| e.to_string())?;
    if sc.bodies.iter().any(|b| b.spacing != dx) {
        return Err(format!(
            "{file}: a body's spacing is not on a line of its own"
        ));
    }
    Ok(sc)
}

/// Bulk modulus, shear modulus and bulk sound speed sqrt(K/rho) from E and nu.
fn elastic_constants(e: f64, nu: f64, rho: f64) -> (f64, f64, f64) {
    let k = e / (3.0 * (1.0 - 2.0 * nu));
    let g = e / (2.0 * (1.0 + nu));
    (k, g, (k / rho).sqrt())
}

/// The scenario's material must be the one the rung's reference is computed for.
fn check_material(sc: &Scenario, name: &str, rho: f64, g: f64, c0: f64) -> Result<(), String> {
    let m = sc
        .material(name)
        .ok_or(format!("no material {name}"))?
        .map_err(|e| e.to_string())?;
    let c = match m.eos {
        crate::material::Eos::MieGruneisen { c0, .. } => c0,
        _ => f64::NAN,
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    if close(m.rho0, rho) && close(m.shear_modulus, g) && close(c, c0) {
        Ok(())
    } else {
        Err(format!(
            "material {name} does not match E, nu, rho of the rung"
        ))
    }
}

/// Times where a sampled signal changes sign, linearly interpolated.
fn zero_crossings(t: &[f64], v: &[f64]) -> Vec<f64> {
    let mut z = Vec::new();
    for k in 1..t.len() {
        let (a, b) = (v[k - 1], v[k]);
        if a != 0.0 && (a > 0.0) != (b > 0.0) {
            z.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    z
}

/// Particles of the oscillating plate x in [0, L], |y| < H/2, on the square lattice of `dx`
/// (H/dx even), with v_y = vtip f(x)/f(L), f the clamped-free mode with kL = 1.875 (Gray et
/// al. 2001). Returns the CSV text of the plate less the tip, and of the tip: the two
/// particles of the free end on either side of the mid-plane.
fn plate_csv(l: f64, h: f64, dx: f64, vtip: f64) -> (String, String) {
    let kl: f64 = 1.875;
    let k = kl / l;
    let ratio = (kl.cos() + kl.cosh()) / (kl.sin() + kl.sinh());
    let f = |x: f64| ((k * x).cos() - (k * x).cosh()) - ratio * ((k * x).sin() - (k * x).sinh());
    let (nx, ny) = ((l / dx).round() as usize, (h / dx).round() as usize);
    let mut plate = String::from("x,y,vy\n");
    let mut tip = plate.clone();
    for j in 0..ny {
        let y = -0.5 * h + (j as f64 + 0.5) * dx;
        for i in 0..nx {
            let x = (i as f64 + 0.5) * dx;
            let row = format!("{x:e},{y:e},{:e}\n", vtip * f(x) / f(l));
            if i + 1 == nx && (2 * j + 1 == ny || 2 * j + 1 == ny - 1 || 2 * j == ny) {
                tip.push_str(&row);
            } else {
                plate.push_str(&row);
            }
        }
    }
    (plate, tip)
}

/// Gray, Monaghan & Swift (2001): a plate clamped over L/4 vibrates in its first mode; the
/// period from the zero crossings of the tip velocity against thin-plate theory.
fn oscillating_plate(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let id = "oscillating-plate";
    let (l, h, rho, e, nu, vf) = (0.2, 0.02, 1000.0, 2.0e6, 0.3975, 0.05);
    let (_, g, c0) = elastic_constants(e, nu, rho);
    let dx = if quick { h / 10.0 } else { h / 20.0 };
    let dir = WorkDir::new(id, out)?;
    let (plate, tip) = plate_csv(l, h, dx, vf * c0);
    let sc = load_generated(
        include_str!("../../validation/oscillating-plate.toml"),
        "oscillating-plate.toml",
        &dir.path,
        dx,
        &[
            ("oscillating-plate-plate.csv", plate),
            ("oscillating-plate-tip.csv", tip),
        ],
    )?;
    check_material(&sc, "gray-plate", rho, g, c0)?;
    // the tip is sampled every output interval: compute only, no VTU per sample
    let res = run::run(&sc, &RunOptions::default()).map_err(|e| e.to_string())?;
    let iv = sc.measures.iter().position(|m| m.name == "tip_vy");
    let iy = sc.measures.iter().position(|m| m.name == "tip_y");
    let (iv, iy) = iv.zip(iy).ok_or("no tip measures")?;
    let mut t = vec![0.0];
    let mut vy = vec![vf * c0];
    let mut y = vec![0.0];
    for (tk, vals) in &res.measure_history {
        t.push(*tk);
        vy.push(vals[iv]);
        y.push(vals[iy]);
    }
    // thin-plate (Euler-Bernoulli, plane strain) first cantilever mode
    let k = 1.875 / l;
    let omega = (e * h * h * k.powi(4) / (12.0 * rho * (1.0 - nu * nu))).sqrt();
    let t_ref = 2.0 * std::f64::consts::PI / omega;
    // period from the mean spacing of the tip-velocity zero crossings (half periods apart)
    let z = zero_crossings(&t, &vy);
    let period = if z.len() >= 2 {
        2.0 * (z[z.len() - 1] - z[0]) / (z.len() - 1) as f64
    } else {
        f64::NAN
    };
    let amplitude = y.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    if out.is_some() {
        let a_lin = vf * c0 / omega;
        let theory: Vec<(f64, f64)> = (0..=400)
            .map(|k| {
                let tk = sc.solver.end_time * k as f64 / 400.0;
                (tk, a_lin * (omega * tk).sin())
            })
            .collect();
        line_plot(
            &dir.path.join("tip_deflection.png"),
            &format!(
                "Oscillating plate (Gray et al. 2001), H/dx = {:.0}: SPH period {period:.4} s, thin plate {t_ref:.4} s",
                h / dx
            ),
            "time (s)",
            "tip deflection (m)",
            &[
                Series {
                    name: format!("SPH ({} particles)", res.particles),
                    points: t.iter().cloned().zip(y.iter().cloned()).collect(),
                    style: SeriesStyle::Line,
                },
                Series {
                    name: "thin-plate theory, linear".into(),
                    points: theory,
                    style: SeriesStyle::Dashed,
                },
            ],
        )
        .map_err(|e| e.to_string())?;
        let o = crate::output::PictureOptions {
            field: "effective_stress".into(),
            ..Default::default()
        };
        crate::output::field_picture(
            &dir.path.join("effective_stress_end.png"),
            &res.final_frame,
            &o,
        )
        .map_err(|e| e.to_string())?;
    }
    let crossings = format!("period from {} tip-velocity zero crossings", z.len());
    let mut out = if quick {
        // H/dx = 10 is +3.4 % (docs/validation.md; +1.0 % at H/dx = 20): the quick form guards
        // this implementation's coarse figure and reports the gap to theory
        vec![
            RungResult::relative(
                id,
                &format!("{crossings}, H/dx = 10 (regression)"),
                period,
                QUICK_PLATE_PERIOD,
                0.01,
                "s",
            ),
            RungResult::new(
                id,
                "coarse period against thin-plate theory",
                period,
                t_ref,
                0.0,
                "s",
                Check::Report,
            ),
        ]
    } else {
        vec![RungResult::relative(
            id, &crossings, period, t_ref, 0.03, "s",
        )]
    };
    out.push(RungResult::new(
        id,
        "max tip deflection (ref: linear V_f c0/omega)",
        amplitude,
        vf * c0 / omega,
        0.0,
        "m",
        Check::Report,
    ));
    Ok(out)
}

/// Lf and face diameter (m) of the 42CrMo4 rz bar at the quick resolution (dx 0.4 mm), measured.
const QUICK_CRMO_RZ: (f64, f64) = (27.014e-3, 9.504e-3);

/// Lf and face diameter (m) of the 42CrMo4 rz bar at its documented resolution (dx 0.1 mm),
/// measured (docs/validation.md): the 3D rung compares its bar with them (issue 6).
const FULL_CRMO_RZ: (f64, f64) = (26.677e-3, 10.954e-3);

/// Lf and face diameter (m) of the 42CrMo4 3D quarter bar at the quick resolution (dx 0.64 mm),
/// measured.
const QUICK_CRMO_3D: (f64, f64) = (26.806e-3, 10.612e-3);

/// The period this implementation gives at the quick resolution (H/dx = 10), measured
/// (consistent artificial stress, n = 8, share tensor; 0.2687 s with the published weight).
const QUICK_PLATE_PERIOD: f64 = 0.26271;

/// Particles of a ring (square lattice cells of `dx` centred on the ring's centre, whose
/// centres lie in ri <= r <= ro), shifted to x = `cx`.
fn ring_csv(ri: f64, ro: f64, cx: f64, dx: f64) -> String {
    let n = (ro / dx).ceil() as i64 + 1;
    let mut s = String::from("x,y\n");
    for j in -n..n {
        for i in -n..n {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            let r2 = x * x + y * y;
            if r2 >= ri * ri && r2 <= ro * ro {
                s.push_str(&format!("{:e},{y:e}\n", cx + x));
            }
        }
    }
    s
}

/// Gray, Monaghan & Swift (2001): two rubber rings collide at 0.059 c0 each. With artificial
/// stress they bounce and stay whole; without it the tensile instability breaks them.
fn rings(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let id = "rings";
    let (ri, ro, rho, e, nu) = (0.03, 0.04, 1.0, 1.0e7, 0.3975);
    let (_, g, c0) = elastic_constants(e, nu, rho);
    let dx = if quick { 2e-3 } else { 1e-3 };
    let dir = WorkDir::new(id, out)?;
    let sc = load_generated(
        include_str!("../../validation/rings.toml"),
        "rings.toml",
        &dir.path,
        dx,
        &[
            ("rings-left.csv", ring_csv(ri, ro, -0.041, dx)),
            ("rings-right.csv", ring_csv(ri, ro, 0.041, dx)),
        ],
    )?;
    check_material(&sc, "gray-rubber", rho, g, c0)?;
    let v0 = sc.bodies[0].velocity[0];
    if (v0 - 0.059 * c0).abs() > 1e-9 * v0 {
        return Err(format!("ring speed {v0} is not 0.059 c0 = {}", 0.059 * c0));
    }
    let with = run_rung(&sc, out)?;
    let mut off = sc.clone();
    off.name = "rings-no-artificial-stress".into();
    off.solver.artificial_stress.enabled = false;
    let without = run_rung(&off, out)?;
    let col = |name: &str| sc.measures.iter().position(|m| m.name == name);
    let inb = col("min_neighbours").ok_or("no min_neighbours measure")?;
    // the intact rings: the first snapshot, before contact has deformed them
    let n_intact = with
        .measure_history
        .first()
        .map(|(_, v)| v[inb])
        .ok_or("no snapshot")?;
    let threshold = (RING_NEIGHBOUR_FRACTION * n_intact).ceil();
    let few = |r: &RunResult| -> Result<(f64, f64), String> {
        let nb = r.final_frame.scalar("neighbours").ok_or("no neighbours")?;
        let count = nb.iter().filter(|&&n| n < threshold).count() as f64;
        Ok((nb.iter().cloned().fold(f64::INFINITY, f64::min), count))
    };
    let (min_with, _) = few(&with)?;
    let (min_without, few_without) = few(&without)?;
    let vel = |r: &RunResult| -> (f64, f64) {
        (
            r.measure("left_vx").unwrap_or(f64::NAN),
            r.measure("right_vx").unwrap_or(f64::NAN),
        )
    };
    let (vl, vr) = vel(&with);
    let (wl, wr) = vel(&without);
    Ok(vec![
        RungResult::new(
            id,
            "with AS: min neighbours of the intact rings (t1)",
            n_intact,
            n_intact,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(
            id,
            &format!("with AS: min neighbours at the end (>= {threshold})"),
            min_with,
            threshold,
            0.0,
            "-",
            Check::AtLeast,
        ),
        RungResult::new(
            id,
            "with AS: separation speed v_right - v_left (> 0)",
            vr - vl,
            0.0,
            0.0,
            "m/s",
            Check::AtLeast,
        ),
        RungResult::new(
            id,
            "with AS: restitution (v_r - v_l)/(2 v0)",
            (vr - vl) / (2.0 * v0),
            0.0,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(
            id,
            "without AS: separation speed v_right - v_left",
            wr - wl,
            0.0,
            0.0,
            "m/s",
            Check::Report,
        ),
        RungResult::new(
            id,
            "without AS: min neighbours at the end",
            min_without,
            threshold,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(
            id,
            &format!("without AS: particles with < {threshold} neighbours (>= 1)"),
            few_without,
            1.0,
            0.0,
            "-",
            Check::AtLeast,
        ),
    ])
}

/// A particle with fewer neighbours than this fraction of the intact rings' minimum counts as
/// torn off (fragment edge or isolated clump).
const RING_NEIGHBOUR_FRACTION: f64 = 0.75;

/// Figures of a Taylor bar at the end of a run, from the scenario's measures (docs/scenario.md):
/// (final length, impact-face diameter, maximum effective plastic strain, maximum temperature).
/// Surfaces lie half a spacing outside the outermost particle centres.
fn taylor_figures(res: &RunResult) -> Result<(f64, f64, f64, f64), String> {
    let m = |n: &str| taylor::measured(res, n);
    Ok((
        m("final_length")?,
        m("face_diameter")?,
        m("max_plastic_strain")?,
        m("max_temperature")?,
    ))
}

/// How a 42CrMo4 rung checks Lf and the face diameter: against finite elements within
/// (`lf_tol`, `dm_tol`) relative, `known` marking the figures that miss today, or (a coarse quick
/// form) against this implementation's own figures `guard` (Lf, Dm; m) within 0.5 % and 2 %, with
/// the gap to finite elements reported (docs/validation.md).
struct BarChecks {
    lf_tol: f64,
    dm_tol: f64,
    known: (bool, bool),
    guard: Option<(f64, f64)>,
    /// another strike result of the same bar (Lf, Dm; m) to be within (`lf_tol`, `dm_tol`) of,
    /// with its name (full form only)
    against: Option<(&'static str, (f64, f64))>,
}

/// The code-to-code 42CrMo4 bar (validation.md row 11) from an embedded scenario.
fn taylor_42crmo4_rung(
    id: &str,
    text: &str,
    file: &str,
    factor: f64,
    checks: BarChecks,
    out: Option<&Path>,
) -> Result<Vec<RungResult>, String> {
    let sc = load(text, file, factor)?;
    let res = run_rung(&sc, out)?;
    let (lf, dm, eps, t) = taylor_figures(&res)?;
    let mark = |r: RungResult, k: bool| if k { r.known_issue() } else { r };
    let (lf_fe, dm_fe) = (26.54e-3, 11.15e-3);
    let mut rows = match checks.guard {
        Some((lf_own, dm_own)) => vec![
            RungResult::relative(
                id,
                "final length Lf, coarse (regression)",
                lf,
                lf_own,
                0.005,
                "m",
            ),
            RungResult::relative(
                id,
                "impact-face diameter, coarse (regression)",
                dm,
                dm_own,
                0.02,
                "m",
            ),
            RungResult::new(
                id,
                "coarse Lf against FE",
                lf,
                lf_fe,
                0.0,
                "m",
                Check::Report,
            ),
            RungResult::new(
                id,
                "coarse face diameter against FE",
                dm,
                dm_fe,
                0.0,
                "m",
                Check::Report,
            ),
        ],
        None => vec![
            mark(
                RungResult::relative(id, "final length Lf (FE)", lf, lf_fe, checks.lf_tol, "m"),
                checks.known.0,
            ),
            mark(
                RungResult::relative(
                    id,
                    "impact-face diameter (FE)",
                    dm,
                    dm_fe,
                    checks.dm_tol,
                    "m",
                ),
                checks.known.1,
            ),
        ],
    };
    if let (None, Some((name, (lf_o, dm_o)))) = (checks.guard, checks.against) {
        rows.push(RungResult::relative(
            id,
            &format!("final length Lf against {name}"),
            lf,
            lf_o,
            checks.lf_tol,
            "m",
        ));
        rows.push(RungResult::relative(
            id,
            &format!("impact-face diameter against {name}"),
            dm,
            dm_o,
            checks.dm_tol,
            "m",
        ));
    }
    rows.extend([
        RungResult::new(
            id,
            "max plastic strain (FE 1.78-1.81)",
            eps,
            1.795,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(
            id,
            "max temperature (FE 855-864 K)",
            t,
            859.0,
            0.0,
            "K",
            Check::Report,
        ),
        RungResult::new(
            id,
            "relative energy drift",
            res.energy_drift().abs(),
            0.0,
            1e-2,
            "-",
            Check::AtMost,
        ),
    ]);
    rows.extend(taylor::summary_rows(id, &sc, &res, 6.4e-3)?);
    Ok(rows)
}

fn taylor_42crmo4_3d(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    taylor_42crmo4_rung(
        "taylor-42crmo4-3d",
        include_str!("../../examples/taylor-42crmo4-3d.toml"),
        "examples/taylor-42crmo4-3d.toml",
        // documented resolution dx = 0.3 mm (9720 particles, about 5 min here); quick 0.64 mm
        if quick { 0.64 / 0.3 } else { 1.0 },
        BarChecks {
            lf_tol: 0.02,
            dm_tol: 0.02,
            known: (false, false),
            // 5 particles across the radius: the face is 4.8 % small (docs/validation.md); the
            // quick form guards the measured figures and reports the gap to FE
            guard: quick.then_some(QUICK_CRMO_3D),
            against: Some(("strike rz (dx 0.1 mm)", FULL_CRMO_RZ)),
        },
        out,
    )
}

fn taylor_42crmo4(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    taylor_42crmo4_rung(
        "taylor-42crmo4-rz",
        include_str!("../../examples/taylor-42crmo4-rz.toml"),
        "examples/taylor-42crmo4-rz.toml",
        // documented resolution dx = 0.1 mm (about 8 min here); quick 0.4 mm
        if quick { 2.0 } else { 0.5 },
        BarChecks {
            lf_tol: 0.01,
            dm_tol: 0.03,
            known: (false, false),
            // 8 particles across the radius are too few for 1 % (27.01 mm, +1.8 %; face 9.50
            // mm, -14.8 %): the quick form guards these figures, measured, and reports the gap
            guard: quick.then_some(QUICK_CRMO_RZ),
            against: None,
        },
        out,
    )
}

fn taylor_copper(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../examples/taylor-copper-rz.toml"),
        "examples/taylor-copper-rz.toml",
        // documented resolution dx = 0.127 mm (30 particles across the radius); quick 0.254 mm
        if quick { 1.0 } else { 0.5 },
    )?;
    let res = run_rung(&sc, out)?;
    let (lf, dm, eps, t) = taylor_figures(&res)?;
    let id = "taylor-copper-rz";
    let (l0, d0) = (25.4e-3, 7.62e-3);
    let mut rows = vec![
        // the band the Johnson-Cook 1983 constants allow: Lf/L0 0.63 to 0.70
        RungResult::new(
            id,
            "Lf/L0 (JC band 0.63-0.70)",
            lf / l0,
            0.665,
            0.035,
            "-",
            Check::Within,
        ),
        RungResult::new(
            id,
            "Lf/L0 against experiment",
            lf / l0,
            0.638,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(
            id,
            "Dm/D0 against experiment",
            dm / d0,
            1.78,
            0.0,
            "-",
            Check::Report,
        ),
        RungResult::new(id, "max plastic strain", eps, 0.0, 0.0, "-", Check::Report),
        RungResult::new(id, "max temperature", t, 0.0, 0.0, "K", Check::Report),
        RungResult::new(
            id,
            "relative energy drift",
            res.energy_drift().abs(),
            0.0,
            1e-2,
            "-",
            Check::AtMost,
        ),
    ];
    rows.extend(taylor::summary_rows(id, &sc, &res, d0)?);
    Ok(rows)
}
