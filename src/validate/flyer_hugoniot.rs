//! Rung `flyer-hugoniot`: a symmetric Mie-Grüneisen aluminium plate impact at 2000 m/s; shock
//! speed, shocked pressure and particle velocity against the Rankine-Hugoniot relations.

use super::common::{load, run_rung};
use super::RungResult;
use std::path::Path;

pub(super) fn flyer_hugoniot(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
