//! Rungs `taylor-42crmo4-rz` and `taylor-42crmo4-3d`: the 42CrMo4 Taylor bar, axisymmetric and
//! as a 3D quarter model, against finite elements (validation.md row 11).

use super::common::{energy_drift_row, load, run_rung};
use super::taylor::{self, taylor_figures};
use super::{Check, RungResult};
use std::path::Path;

/// Lf and face diameter (m) of the 42CrMo4 rz bar at the quick resolution (dx 0.4 mm), measured.
const QUICK_CRMO_RZ: (f64, f64) = (27.014e-3, 9.504e-3);

/// Lf and face diameter (m) of the 42CrMo4 rz bar at its documented resolution (dx 0.1 mm),
/// measured (docs/validation.md): the 3D rung compares its bar with them (issue 6).
const FULL_CRMO_RZ: (f64, f64) = (26.677e-3, 10.954e-3);

/// Lf and face diameter (m) of the 42CrMo4 3D quarter bar at the quick resolution (dx 0.64 mm),
/// measured.
const QUICK_CRMO_3D: (f64, f64) = (26.806e-3, 10.612e-3);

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
            RungResult::relative(id, "final length Lf (FE)", lf, lf_fe, checks.lf_tol, "m")
                .known_issue_if(checks.known.0),
            RungResult::relative(
                id,
                "impact-face diameter (FE)",
                dm,
                dm_fe,
                checks.dm_tol,
                "m",
            )
            .known_issue_if(checks.known.1),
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
        energy_drift_row(id, "relative energy drift", &res, 1e-2),
    ]);
    rows.extend(taylor::summary_rows(id, &sc, &res, 6.4e-3)?);
    Ok(rows)
}

pub(super) fn taylor_42crmo4_3d(
    quick: bool,
    out: Option<&Path>,
) -> Result<Vec<RungResult>, String> {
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

pub(super) fn taylor_42crmo4(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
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
