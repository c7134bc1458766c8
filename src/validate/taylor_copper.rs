//! Rung `taylor-copper-rz`: the OFHC copper Taylor bar, axisymmetric, against the Johnson-Cook
//! band and the experiment (final length and face diameter reported).

use super::common::{load, run_rung};
use super::taylor::{self, taylor_figures};
use super::{Check, RungResult};
use std::path::Path;

pub(super) fn taylor_copper(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
