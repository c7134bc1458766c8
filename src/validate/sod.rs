//! Rung `sod`: the Sod shock tube (`validation/sod.toml`), density profile and shock position
//! against the exact Riemann solution (Toro 2009).

use super::common::{load, run_rung};
use super::riemann::{self, RiemannState};
use super::{Check, RungResult};
use crate::output::png::{line_plot, Series, SeriesStyle};
use std::path::Path;

pub(super) fn sod(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
