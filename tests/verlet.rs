//! Verlet lists with a skin give the same answer, bit for bit, as lists made every step: the
//! pair loops skip the skin candidates before computing anything, the in-range neighbours keep
//! the ascending order of a fresh list, and the ghosts kept between rebuilds are refreshed from
//! their parents as `make_ghosts` would make them. Checked on a plane-strain bar onto a wall,
//! two bodies in contact, an axisymmetric bar (axis and wall: ghosts of ghosts at the corner)
//! and a 3D quarter bar (two symmetry planes and a wall).

use strike::run::{run, RunOptions, RunResult};
use strike::scenario;

fn go(text: &str, skin: f64) -> RunResult {
    let text = text.replace("[solver]", &format!("[solver]\nneighbour_skin = {skin}"));
    let sc = scenario::parse(&text, std::path::Path::new("verlet.toml")).unwrap();
    run(&sc, &RunOptions::default()).expect("run")
}

/// Every field of the final frame, and the globals, equal bit for bit; with the skin the lists
/// were built on fewer steps.
fn same_with_and_without_skin(text: &str) {
    let a = go(text, 0.0);
    let b = go(text, 0.1);
    assert!(a.steps > 40, "too few steps to mean anything: {}", a.steps);
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.list_builds, a.steps, "skin 0 builds the lists every step");
    assert!(
        b.list_builds * 2 < b.steps,
        "the skin saved few builds: {} of {} steps",
        b.list_builds,
        b.steps
    );
    let (fa, fb) = (&a.final_frame, &b.final_frame);
    assert_eq!(fa.positions, fb.positions, "positions differ");
    assert_eq!(fa.scalars.len(), fb.scalars.len());
    for ((na, va), (nb, vb)) in fa.scalars.iter().zip(&fb.scalars) {
        assert_eq!(na, nb);
        let bad = va
            .iter()
            .zip(vb)
            .filter(|(x, y)| x.to_bits() != y.to_bits())
            .count();
        assert_eq!(bad, 0, "field {na}: {bad} particles differ");
    }
    for ((na, va), (nb, vb)) in fa.vectors.iter().zip(&fb.vectors) {
        assert_eq!(na, nb);
        assert!(va == vb, "field {na} differs");
    }
    assert_eq!(a.last, b.last, "globals differ");
    assert_eq!(a.final_time.to_bits(), b.final_time.to_bits());
}

#[test]
fn plane_strain_bar_onto_wall() {
    same_with_and_without_skin(
        r#"
name = "bar-2d"
geometry = "plane-strain"
[solver]
end_time = 6e-6
h_over_dx = 1.3
[solver.heat]
enabled = true
[solver.artificial_stress]
enabled = true
[output]
snapshots = 1
[[body]]
name = "bar"
material = "42crmo4"
spacing = 2.5e-4
velocity = [0.0, -287.0]
shape = { type = "rectangle", min = [-2e-3, 0.0], max = [2e-3, 8e-3] }
[[wall]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
kind = "ghost"
slip = "free"
"#,
    );
}

#[test]
fn plane_strain_contact_and_summation_density() {
    same_with_and_without_skin(
        r#"
name = "two-blocks"
geometry = "plane-strain"
[solver]
end_time = 4e-6
h_over_dx = 1.3
density = "summation"
[solver.contact]
enabled = true
# summation density tears at the free surfaces of a solid (its kernel deficiency is a
# tension): the energy balance gains 71 % in the first step, so the energy check is off here
[solver.runaway]
energy_tolerance = inf
[output]
snapshots = 1
[[body]]
name = "a"
material = "aluminium"
spacing = 2.5e-4
velocity = [300.0, -150.0]
shape = { type = "rectangle", min = [0.0, 0.0], max = [5e-3, 4e-3] }
[[body]]
name = "b"
material = "steel"
spacing = 2.5e-4
velocity = [-100.0, 0.0]
shape = { type = "circle", center = [7.6e-3, 2e-3], radius = 2.4e-3 }
"#,
    );
}

#[test]
fn axisymmetric_bar_with_axis_and_wall() {
    same_with_and_without_skin(
        r#"
name = "bar-rz"
geometry = "axisymmetric"
[solver]
end_time = 6e-6
h_over_dx = 1.3
gradient_correction = "full"
[solver.heat]
enabled = true
[output]
snapshots = 1
[[body]]
name = "bar"
material = "ofhc-copper"
spacing = 2e-4
velocity = [0.0, -190.0]
shape = { type = "rectangle", min = [0.0, 0.0], max = [3.2e-3, 8e-3] }
[[wall]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
kind = "ghost"
slip = "free"
"#,
    );
}

#[test]
fn three_d_quarter_bar_with_two_symmetry_planes() {
    same_with_and_without_skin(
        r#"
name = "bar-3d"
geometry = "3d"
[solver]
end_time = 4e-6
h_over_dx = 1.3
[output]
snapshots = 1
[[body]]
name = "bar"
material = "42crmo4"
spacing = 4e-4
velocity = [0.0, 0.0, -287.0]
shape = { type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 2.4e-3, length = 4.8e-3 }
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[symmetry]]
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
clip = true
[[symmetry]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
clip = true
"#,
    );
}
