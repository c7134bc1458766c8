//! Rung `armco-plane-strain`: the seed's example (b), an Armco iron bar 7.6 mm x 25.4 mm at
//! 200 m/s onto a rigid frictionless wall, plane strain, elastic-perfectly plastic (Y0 0.6 GPa),
//! `examples/armco-wall-plane-strain.toml`. There is no published reference figure for the
//! plane-strain bar, so its figures are checked against what this implementation gives in the
//! three-resolution convergence table of docs/validation.md: the quick form (dx = 0.4 mm)
//! against its own row, with tolerances well inside the change from one resolution to the next,
//! so that a regression is caught; the full form (dx = 0.2 mm) against the finest row
//! (dx = 0.1 mm, the converged estimate), within 1.5 times the 0.2 -> 0.1 mm change. The gap to
//! the finest row is reported in both. The max temperature does not converge (it is the peak at
//! the corner of the impact face): it is only a regression check in the quick form.

use super::common::{energy_drift_row, load, run_rung};
use super::{Check, RungResult};
use std::path::Path;

/// One row of the convergence table (docs/validation.md): bar length (m), impact-face width (m),
/// max plastic strain, max temperature (K), all at t = 60 us.
struct Row {
    length: f64,
    face: f64,
    eps: f64,
    temp: f64,
}

/// dx = 0.4 mm (1197 particles)
/// (re-measured after the Mie-Grüneisen change of issue 23; before: 21.169e-3, 16.587e-3,
/// 1.3707, 398.57. The 0.2 and 0.1 mm rows are from before it, not re-measured)
const DX04: Row = Row {
    length: 21.151e-3,
    face: 16.658e-3,
    eps: 1.5577,
    temp: 398.43,
};
/// dx = 0.2 mm (4826 particles)
const DX02: Row = Row {
    length: 20.884e-3,
    face: 17.962e-3,
    eps: 1.9828,
    temp: 425.05,
};
/// dx = 0.1 mm (19 304 particles), the converged estimate (the max temperature is not
/// converged: it grows 7 % and 9 % per halving of dx)
const DX01: Row = Row {
    length: 20.678e-3,
    face: 18.505e-3,
    eps: 2.2232,
    temp: 465.02,
};

pub(crate) fn armco(quick: bool, out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let id = "armco-plane-strain";
    let sc = load(
        include_str!("../../examples/armco-wall-plane-strain.toml"),
        "examples/armco-wall-plane-strain.toml",
        if quick { 2.0 } else { 1.0 },
    )?;
    let dx = sc.bodies[0].spacing;
    let res = run_rung(&sc, out)?;
    let m = |n: &str| res.measure(n).ok_or(format!("no measure {n}"));
    // particle centres to the body's extent: half a spacing at the free end, one across the face
    let got = Row {
        length: m("top")? + 0.5 * dx,
        face: m("face_width_centres")? + dx,
        eps: m("max_plastic_strain")?,
        temp: m("max_temperature")?,
    };
    // quick: its own row, tolerances (relative) well inside the 0.4 -> 0.2 mm change (length
    // 1.4 %, face 8 %, eps 45 %, T 7 %); full: the finest row within 1.5 x the 0.2 -> 0.1 change
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let (reference, tol) = if quick {
        (&DX04, [0.005, 0.02, 0.05, 0.02])
    } else {
        (
            &DX01,
            [
                (1.5 * rel(DX02.length, DX01.length)).max(0.005),
                (1.5 * rel(DX02.face, DX01.face)).max(0.01),
                (1.5 * rel(DX02.eps, DX01.eps)).max(0.02),
                0.0,
            ],
        )
    };
    let mut rows = vec![
        RungResult::relative(
            id,
            "bar length at 60 us",
            got.length * 1e3,
            reference.length * 1e3,
            tol[0],
            "mm",
        ),
        RungResult::relative(
            id,
            "impact-face width at 60 us",
            got.face * 1e3,
            reference.face * 1e3,
            tol[1],
            "mm",
        ),
        RungResult::relative(
            id,
            "max effective plastic strain",
            got.eps,
            reference.eps,
            tol[2],
            "-",
        ),
    ];
    // the max temperature does not converge with dx (docs/validation.md): the quick form keeps
    // its own value as a regression check, the full form reports the gap to the finest row
    rows.push(if quick {
        RungResult::relative(id, "max temperature", got.temp, reference.temp, tol[3], "K")
    } else {
        RungResult::new(
            id,
            "max temperature (not converged)",
            got.temp,
            reference.temp,
            0.0,
            "K",
            Check::Report,
        )
    });
    if quick {
        // how far the coarse figures are from the converged estimate
        for (f, v, r, u) in [
            (
                "length against dx = 0.1 mm",
                got.length * 1e3,
                DX01.length * 1e3,
                "mm",
            ),
            (
                "face width against dx = 0.1 mm",
                got.face * 1e3,
                DX01.face * 1e3,
                "mm",
            ),
            (
                "max plastic strain against dx = 0.1 mm",
                got.eps,
                DX01.eps,
                "-",
            ),
        ] {
            rows.push(RungResult::new(id, f, v, r, 0.0, u, Check::Report));
        }
    }
    rows.push(energy_drift_row(
        id,
        "relative energy drift (with wall work)",
        &res,
        1e-3,
    ));
    Ok(rows)
}
