//! Rung `rings`: the colliding rubber rings of Gray, Monaghan & Swift (2001); with artificial
//! stress they bounce and stay whole, without it the tensile instability tears them.

use super::common::{check_material, elastic_constants, load_generated, run_rung, WorkDir};
use super::{Check, RungResult};
use crate::run::RunResult;
use std::path::Path;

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
pub(super) fn rings(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
