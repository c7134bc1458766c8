//! Rung `axis-expansion`: the (r, z) axis in a homologous expansion
//! (`validation/axis-expansion.toml`). A gas cylinder with v_r = a r between two symmetry
//! planes: until the rarefaction from its surface arrives every particle coasts, so each column
//! of particles keeps v_r / (a r0) = 1. Checked: the interior (columns 10-19 from the axis)
//! coasts, and the energy balance. The first column runs out ahead (docs/validation.md, "The
//! axis column in a homologous expansion"): a known failure; the second is reported.

use super::common::{end_time_row, energy_drift_row, load, run_rung};
use super::taylor::initial_frame;
use super::{Check, RungResult};
use std::path::Path;

const ID: &str = "axis-expansion";

/// Mean v_r / (a r0) over each column of particles (by initial radius, column k at (k + 1/2)
/// dx), for the first `n` columns.
pub(super) fn column_ratios(r0: &[f64], vr: &[f64], dx: f64, a: f64, n: usize) -> Vec<f64> {
    let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
    for (r, v) in r0.iter().zip(vr) {
        let k = (r / dx - 0.5).round();
        if k >= 0.0 && (k as usize) < n {
            sum[k as usize] += v / (a * r);
            count[k as usize] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect()
}

pub(super) fn axis_expansion(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let sc = load(
        include_str!("../../validation/axis-expansion.toml"),
        "validation/axis-expansion.toml",
        if quick { 1.0 } else { 0.5 },
    )?;
    let dx = sc.bodies[0].spacing;
    // the expansion rate a of v_r = a r, the scenario's velocity_gradient (1/s)
    let a = sc.bodies[0]
        .velocity_gradient
        .first()
        .and_then(|row| row.first())
        .copied()
        .filter(|a| *a > 0.0)
        .ok_or("axis-expansion: no expanding velocity_gradient")?;
    let start = initial_frame(&sc)?;
    let res = run_rung(&sc, out)?;
    let end = &res.final_frame;
    let vr = end.scalar("velocity_x").ok_or("no velocity")?;
    if vr.len() != start.len() {
        return Err("the final frame does not match the initial particles".into());
    }
    let r0: Vec<f64> = start.positions.iter().map(|p| p[0]).collect();
    let ratio = column_ratios(&r0, &vr, dx, a, 20);
    if ratio.iter().any(|x| !x.is_finite()) {
        return Err("a column of the cylinder is empty".into());
    }
    let interior = ratio[10..]
        .iter()
        .map(|x| (x - 1.0).abs())
        .fold(0.0, f64::max);
    let dx_mm = dx * 1e3;
    let end_t = sc.solver.end_time;
    Ok(vec![
        end_time_row(ID, "axis-expansion", dx_mm, &res, end_t, 1e-12 * end_t),
        energy_drift_row(ID, "relative energy drift", &res, 1e-3),
        RungResult::new(
            ID,
            &format!("interior columns 10-19 coast: largest |v_r/v_r0 - 1| (dx {dx_mm:.3} mm)"),
            interior,
            0.0,
            1e-3,
            "-",
            Check::AtMost,
        ),
        RungResult::new(
            ID,
            &format!("first column from the axis: v_r/v_r0 at 10 us (dx {dx_mm:.3} mm)"),
            ratio[0],
            1.0,
            0.05,
            "-",
            Check::Within,
        )
        .known_issue(),
        RungResult::new(
            ID,
            &format!("second column: v_r/v_r0 at 10 us (dx {dx_mm:.3} mm)"),
            ratio[1],
            1.0,
            0.0,
            "-",
            Check::Report,
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: columns at (k + 1/2) dx; column 0 holds v_r = a r and 1.2 a r (mean 1.1),
    /// column 1 holds a r, column 2 nobody.
    #[test]
    fn column_ratios_by_hand() {
        let (dx, a) = (0.1, 2.0);
        let r0 = [0.05, 0.05, 0.15];
        let vr = [a * 0.05, 1.2 * a * 0.05, a * 0.15];
        let c = column_ratios(&r0, &vr, dx, a, 3);
        assert!((c[0] - 1.1).abs() < 1e-12);
        assert!((c[1] - 1.0).abs() < 1e-12);
        assert!(c[2].is_nan());
    }
}
