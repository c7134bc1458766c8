//! Rung `oscillating-plate`: the clamped elastic plate of Gray, Monaghan & Swift (2001); its
//! period against thin-plate (Euler-Bernoulli) theory, and a guard of the coarse quick figure.

use super::common::{check_material, elastic_constants, load_generated, WorkDir};
use super::{Check, RungResult};
use crate::output::png::{line_plot, Series, SeriesStyle};
use crate::run::{self, RunOptions};
use std::path::Path;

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
pub(super) fn oscillating_plate(
    quick: bool,
    out: Option<&Path>,
) -> Result<Vec<RungResult>, String> {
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

/// The period this implementation gives at the quick resolution (H/dx = 10), measured
/// (consistent artificial stress, n = 8, share tensor; 0.2687 s with the published weight).
const QUICK_PLATE_PERIOD: f64 = 0.26271;
