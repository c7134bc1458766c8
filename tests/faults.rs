//! Numerical faults diagnosed: each scenario makes one fault happen; the run exits with code 3,
//! names the particle, its body, its position and the failing quantity, and writes a final
//! snapshot listed in the PVD.

mod common;

use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("faults", name)
}

/// One 2D body `name` of `material` filling [0, side]^2, with extra body and solver lines.
fn scenario(solver: &str, name: &str, spacing: f64, side: f64, body: &str) -> String {
    format!(
        "geometry = \"plane-strain\"\n[solver]\n{solver}\n[[body]]\nname = \"{name}\"\nmaterial = \"aluminium\"\nspacing = {spacing:e}\n{body}\nshape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{side:e}, {side:e}] }}\n"
    )
}

/// Run `text`; expect exit 3 with a message naming `body`, a particle, a position and
/// `quantity`; expect the final snapshot in the PVD. Returns the message.
fn fails(tag: &str, text: &str, body: &str, quantity: &str) -> String {
    let d = tmp(tag);
    let f = d.join(format!("{tag}.toml"));
    std::fs::write(&f, text).unwrap();
    let out = d.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_strike"))
        .arg("run")
        .arg(&f)
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(3), "{tag}: {err}");
    assert!(!err.contains("panicked"), "{tag}: {err}");
    let msg = err
        .lines()
        .find(|l| l.starts_with("error: numerical failure"))
        .unwrap_or_else(|| panic!("{tag}: no failure line in {err}"))
        .to_string();
    for part in [
        quantity,
        &format!("of body '{body}'"),
        "at particle ",
        "position (",
    ] {
        assert!(msg.contains(part), "{tag}: '{part}' missing from {msg}");
    }
    // the final snapshot: the last PVD entry, a whole VTU at the failure time
    let pvd = std::fs::read_to_string(out.join(format!("{tag}.pvd"))).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|p| &p[..p.find('"').unwrap()])
        .collect();
    assert!(files.len() >= 2, "{tag}: no final snapshot in {pvd}");
    let last = std::fs::read_to_string(out.join(files[files.len() - 1])).unwrap();
    assert!(last.starts_with("<?xml") && last.trim_end().ends_with("</VTKFile>"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("numerical failure"), "{summary}");
    msg
}

#[test]
fn particle_leaving_given_bounds() {
    let text = format!(
        "{}[[body]]\nname = \"bullet\"\nmaterial = \"steel\"\nspacing = 5e-4\nvelocity = [0.0, 5000.0]\nshape = {{ type = \"circle\", center = [3e-3, 5e-3], radius = 1e-3 }}\n",
        scenario(
            "end_time = 2e-6\nbounds = { min = [-1e-3, -1e-3], max = [7e-3, 8e-3] }",
            "plate",
            5e-4,
            3e-3,
            ""
        )
    );
    let msg = fails(
        "bounds",
        &text,
        "bullet",
        "position y (outside the domain bounds",
    );
    assert!(msg.contains("8e-3]"), "{msg}");
}

#[test]
fn particle_leaving_default_bounds() {
    // particle centres span 1.5e-3: the default bounds reach 0.15 m beyond, passed at 1.5 us
    let text = scenario(
        "end_time = 1e-5",
        "bullet",
        5e-4,
        2e-3,
        "velocity = [1e5, 0.0]",
    );
    let msg = fails("default-bounds", &text, "bullet", "position x (outside");
    assert!(msg.contains("[-1.4975e-1, 1.5175e-1]"), "{msg}");
}

#[test]
fn density_blown_to_zero_by_huge_tension() {
    // e = -1e11 J/kg: a Mie-Grueneisen tension Gamma0 rho0 e of 557 TPa tears the block apart
    // (-1e9 was enough while the thermal term was Gamma0 rho e; with Gamma rho = Gamma0 rho0,
    // issue 23, the block at -1e9 and -1e10 flies apart with positive densities). The energy
    // check, which would stop this run first, is off here
    let text = scenario(
        "end_time = 2e-6\n[solver.runaway]\nenergy_tolerance = inf",
        "blob",
        2.5e-4,
        3e-3,
        "energy = -1e11",
    );
    fails("density", &text, "blob", "density = -");
}

/// The energy check: a plate impact at 2 km/s whose balance moves by more than a tolerance
/// forced down to 1e-6 (the default 5 % catches the runaways of issue 23, which the formulation
/// fix of that issue removed) stops with the cause and the particle whose energy moved most.
#[test]
fn energy_runaway_stops_the_run() {
    let text = format!(
        "{}[[body]]\nname = \"flyer\"\nmaterial = \"aluminium\"\nspacing = 2.5e-4\nvelocity = [0.0, -2000.0]\nshape = {{ type = \"rectangle\", min = [0.0, 3.25e-3], max = [3e-3, 4.25e-3] }}\n",
        scenario(
            "end_time = 2e-6\n[solver.runaway]\nenergy_tolerance = 1e-6",
            "plate",
            2.5e-4,
            3e-3,
            ""
        )
    );
    fails(
        "energy",
        &text,
        "plate",
        "energy balance (relative drift beyond the tolerance 1e-6",
    );
}

/// A collapsing time step: a plate impact at 2 km/s raises the sound speed in the shocked
/// material, so its step falls below 0.95 of the first (the default fraction is 1e-3; a
/// setting forces it here) and the run stops, naming the criterion and the particle.
#[test]
fn collapsing_time_step_stops_the_run() {
    let text = format!(
        "{}[[body]]\nname = \"flyer\"\nmaterial = \"aluminium\"\nspacing = 2.5e-4\nvelocity = [0.0, -2000.0]\nshape = {{ type = \"rectangle\", min = [0.0, 3.25e-3], max = [3e-3, 4.25e-3] }}\n",
        scenario(
            "end_time = 2e-6\n[solver.runaway]\ndt_fraction = 0.95",
            "plate",
            2.5e-4,
            3e-3,
            ""
        )
    );
    fails(
        "dt-collapse",
        &text,
        "flyer",
        "below 9.5e-1 of the first step's",
    );
}

#[test]
fn time_step_below_the_floor() {
    let text = scenario(
        "end_time = 1.0",
        "bullet",
        5e-4,
        2e-3,
        "velocity = [1e13, 0.0]",
    );
    fails(
        "dt",
        &text,
        "bullet",
        "time step (set by the Courant limit) = ",
    );
}

#[test]
fn neighbour_count_exploding() {
    // h = 25 dx: every particle of the 70 x 70 block sees thousands of neighbours
    let text = scenario("end_time = 1e-6\nh_over_dx = 25.0", "blob", 1e-4, 7e-3, "");
    fails("neighbours", &text, "blob", "neighbour count = ");
}

#[test]
fn non_finite_state() {
    // a density of 1e300 overflows pressure and sound speed: positions become NaN
    let text = scenario("end_time = 2e-6", "blob", 5e-4, 3e-3, "density = 1e300");
    fails("nan", &text, "blob", "position = NaN");
}
