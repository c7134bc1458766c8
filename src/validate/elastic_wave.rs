//! Rung `elastic-wave`: the speed of an elastic wave in uniaxial strain
//! (`validation/elastic-wave.toml`) against the longitudinal speed sqrt((K + 4G/3)/rho).

use super::common::{load, run_rung};
use super::RungResult;
use std::path::Path;

pub(super) fn elastic_wave(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
