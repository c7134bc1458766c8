//! Tests of the axisymmetric (r, z) formulation against hand-derived elastic solutions:
//! a uniformly compressed cylinder (hoop stress from Hooke's law, v_r = -a r kept next to the
//! axis) and the wave speed of a free thin bar (the bar speed sqrt(E/rho), not the
//! uniaxial-strain or plane-strain speed).

mod common;

use std::path::Path;
use strike::output::Frame;
use strike::run;
use strike::scenario;

// elastic aluminium of the library: rho0, bulk sound speed c0 (K = rho0 c0^2), shear modulus
const RHO: f64 = 2785.0;
const C0: f64 = 5328.0;
const G: f64 = 27.6e9;

fn check_library() {
    let m = strike::material::library::find("aluminium").unwrap();
    assert_eq!(m.rho0, RHO);
    assert_eq!(m.shear_modulus, G);
    match m.eos {
        strike::material::Eos::MieGruneisen { c0, .. } => assert_eq!(c0, C0),
        _ => panic!("aluminium is not Mie-Grüneisen"),
    }
}

/// Step a scenario to `t`, returning the frame there.
fn run_to(sim: &mut dyn strike::solver::Simulation, t: f64) -> Frame {
    while sim.time() < t * (1.0 - 1e-12) {
        sim.advance(t).unwrap();
    }
    sim.frame()
}

fn field(f: &Frame, name: &str) -> Vec<f64> {
    f.scalar(name).unwrap_or_else(|| panic!("no field {name}"))
}

const HEAD: &str = r#"
geometry = "axisymmetric"
[solver]
end_time = 1.0
cfl = 0.3
h_over_dx = 1.3
[[material]]
name = "al-elastic"
base = "aluminium"
strength = { type = "elastic" }
"#;

/// A cylinder of radius 10 mm between two symmetry planes (an infinitely long cylinder in
/// plane strain along z) given the radial velocity v_r = -a r, v_z = 0: a uniform strain rate
/// edot_rr = edot_thetatheta = -a (the hoop part v_r/r), edot_zz = 0. Until the release wave
/// from the free surface arrives the interior stays uniform and unaccelerated (the radial
/// equation rho a_r = d sigma_rr/dr + (sigma_rr - sigma_thetatheta)/r has both terms zero), and
/// after a strain eps = a t Hooke's law gives, with trace -2 eps:
///   S_thetatheta = S_rr = 2G (-eps + 2 eps/3) = -2G eps/3,  S_zz = 4G eps/3,
///   p = -K tr = 2 K eps,  sigma_thetatheta = -2 eps (K + G/3) = -2 eps (lambda + G).
/// Worst relative errors in the interior (S_tt, sigma_tt, sigma_rr - sigma_tt, S_zz + 2 S_tt,
/// v_r, v_z/(a dx)) and, for each of the three columns next to the axis, (S_tt, v_r).
fn compressed_cylinder(name: &str) -> ([f64; 6], [(f64, f64); 3]) {
    check_library();
    let dir = common::tmp_dir("axisymmetric", name);
    let (r_out, height, dx, a, t) = (10e-3, 4e-3, 0.25e-3, 500.0, 0.4e-6);
    let mut csv = String::from("x,y,vx,vy\n");
    let (nr, nz) = ((r_out / dx) as usize, (height / dx) as usize);
    for j in 0..nz {
        for i in 0..nr {
            let (r, z) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            csv.push_str(&format!("{r:e},{z:e},{:e},0\n", -a * r));
        }
    }
    let file = dir.join("cylinder.csv");
    std::fs::write(&file, csv).unwrap();
    // no artificial viscosity: a uniform compression would give it a uniform viscous pressure
    let head = HEAD.replace(
        "h_over_dx = 1.3\n",
        "h_over_dx = 1.3\n[solver.viscosity]\nalpha = 0.0\nbeta = 0.0\n",
    );
    let text = format!(
        "{head}[[body]]\nname = \"cyl\"\nmaterial = \"al-elastic\"\nspacing = {dx:e}\nshape = {{ type = \"csv\", file = \"{}\" }}\n\
         [[symmetry]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
         [[symmetry]]\npoint = [0.0, {height:e}]\nnormal = [0.0, -1.0]\n",
        file.display()
    );
    let sc = scenario::parse(&text, Path::new("cylinder.toml")).unwrap();
    let mut sim = run::build(&sc).unwrap();
    // the change between t1 and t2, free of the leap-frog start (whose first half step lags)
    let (t1, t2) = (0.1e-6, t);
    let f1 = run_to(&mut *sim, t1);
    let f = run_to(&mut *sim, t2);
    let eps = a * (t2 - t1);
    let k = RHO * C0 * C0;
    let s_tt = -2.0 * G * eps / 3.0;
    let sig_tt = -2.0 * eps * (k + G / 3.0);
    let d = |name: &str| -> Vec<f64> {
        let (x, y) = (field(&f, name), field(&f1, name));
        x.iter().zip(&y).map(|(a, b)| a - b).collect()
    };
    let (str_tt, str_rr, str_zz, p) = (
        d("stress_tt"),
        d("stress_rr"),
        d("stress_zz"),
        d("pressure"),
    );
    let v = &f.vectors.iter().find(|(n, _)| n == "velocity").unwrap().1;
    // (hoop stress, v_r) against Hooke's law and the field, relative, per column next to the axis
    let mut axis_cols = [(0.0f64, 0.0f64); 3];
    // the release from r = 10 mm runs at c_L = 6450 m/s: 2.6 mm by 0.4 us, plus the kernel
    // support 2h = 0.65 mm; particles inside r = 5 mm are untouched
    let mut checked = 0;
    let mut worst = [0.0f64; 6];
    for i in 0..f.len() {
        let r = f.positions[i][0];
        let vr = -a * r / (1.0 - a * t2);
        let col = (r / dx).floor() as usize;
        if col < 3 {
            let e = &mut axis_cols[col];
            e.0 = e.0.max(((str_tt[i] + p[i]) / s_tt - 1.0).abs());
            e.1 = e.1.max((v[i][0] / vr - 1.0).abs());
        }
        if std::env::var("RZ_DEBUG").is_ok() && (f.positions[i][1] - 2.125e-3).abs() < 0.2 * dx {
            eprintln!(
                "r/dx {:.3} dS_tt/ref {:.4} dsig_tt/ref {:.4} dsig_rr/ref {:.4} v_r/ref {:.4}",
                r / dx,
                (str_tt[i] + p[i]) / s_tt,
                str_tt[i] / sig_tt,
                str_rr[i] / sig_tt,
                v[i][0] / vr
            );
        }
        // nothing crosses the axis
        assert!(r > 0.0);
        if !(2.5e-3..5e-3).contains(&r) {
            continue;
        }
        checked += 1;
        // interior errors, relative: S_tt, sigma_tt, sigma_rr - sigma_tt, S_zz + 2 S_tt, v_r, v_z
        let dev_tt = str_tt[i] + p[i];
        let e = [
            (dev_tt / s_tt - 1.0).abs(),
            (str_tt[i] / sig_tt - 1.0).abs(),
            ((str_rr[i] - str_tt[i]) / sig_tt).abs(),
            ((str_zz[i] + p[i] + 2.0 * s_tt) / s_tt).abs(),
            (v[i][0] / vr - 1.0).abs(),
            (v[i][1] / (a * dx)).abs(),
        ];
        for (w, x) in worst.iter_mut().zip(e) {
            *w = w.max(x);
        }
    }
    assert_eq!(checked, 10 * 16);
    (worst, axis_cols)
}

/// The interior of the compressed cylinder (2.5 mm <= r < 5 mm: ten columns from the axis,
/// outside the disturbance that the axis sends out by then, see the next test) follows
/// Hooke's law: S_tt within 2 %, sigma_tt within 1 %, sigma_rr = sigma_tt within 1 %,
/// S_zz = -2 S_tt within 4 %, v_r = -a r0 within 2 %, v_z = 0.
#[test]
fn compressed_cylinder_interior_matches_hooke() {
    let (worst, axis) = compressed_cylinder("interior");
    eprintln!("interior, worst relative errors (S_tt, sigma_tt, sigma_rr - sigma_tt, S_zz + 2 S_tt, v_r, v_z/(a dx)): {worst:?}");
    eprintln!("columns next to the axis (S_tt, v_r): {axis:?}");
    let tol = [0.02, 0.01, 0.01, 0.04, 0.02, 0.01];
    for (k, (w, t)) in worst.iter().zip(tol).enumerate() {
        assert!(*w < t, "interior error {k}: {w} (tolerance {t})");
    }
}

/// The same next to the axis: the three columns nearest it keep S_tt and v_r = -a r within 5 %
/// (measured: S_tt 1.1 %, 0.2 %, 1.8 %, v_r 3.3 %, 2.4 %, 2.7 %; with the earlier continuity sum
/// over the ring masses S_tt was 66 % off in the first column, v_r 37 %).
#[test]
fn compressed_cylinder_next_to_axis_matches_hooke() {
    let (_, axis) = compressed_cylinder("axis");
    eprintln!("columns next to the axis, worst relative errors (S_tt, v_r): {axis:?}");
    for (c, (es, ev)) in axis.iter().enumerate() {
        assert!(
            *es < 0.05 && *ev < 0.05,
            "column {c}: S_tt error {es}, v_r error {ev}"
        );
    }
}

/// Front speed (m/s) of the elastic wave of a bar of radius `radius` and length 40 mm at
/// 1 m/s onto a rigid frictionless wall at z = 0, between 2 and 6 us; `confined` adds a rigid
/// frictionless tube at r = radius. The front is where the cross-section's mass-weighted mean
/// axial velocity reaches half of the impact speed, interpolated between rows.
fn bar_front_speed(radius: f64, confined: bool) -> f64 {
    check_library();
    let (length, dx, v0): (f64, f64, f64) = (40e-3, 0.1e-3, 1.0);
    let mut text = format!(
        "{HEAD}[[body]]\nname = \"bar\"\nmaterial = \"al-elastic\"\nspacing = {dx:e}\nvelocity = [0.0, -{v0:e}]\n\
         shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{radius:e}, {length:e}] }}\n\
         [[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n"
    );
    if confined {
        text.push_str(&format!(
            "[[wall]]\npoint = [{radius:e}, 0.0]\nnormal = [-1.0, 0.0]\n"
        ));
        // a known defect: the mirror wall of the tube (a plane r = R off the axis) does not
        // balance energy in (r, z); the balance drifts by -1.0 % at 1.6 us and -3.7 % at 6 us
        // (the free bar: -1.3e-4), printed below. Recorded in docs/validation.md; the wave
        // speed is what this test checks
    }
    let sc = scenario::parse(&text, Path::new("bar.toml")).unwrap();
    let mut sim = run::build(&sc).unwrap();
    let b0 = sim.globals().balance();
    // front: scanning rows from the top, the first where the row's mass-weighted mean v_z
    // rises through -v0/2, interpolated between rows
    let z0: Vec<f64> = sim.frame().positions.iter().map(|p| p[1]).collect();
    let front = |f: &Frame| -> f64 {
        let m = field(f, "mass");
        let v = &f.vectors.iter().find(|(n, _)| n == "velocity").unwrap().1;
        let rows = (length / dx).round() as usize;
        let (mut mv, mut mm, mut z) = (vec![0.0; rows], vec![0.0; rows], vec![0.0; rows]);
        for i in 0..f.len() {
            // rows by initial position (frames keep the particles in their initial order)
            let row = ((z0[i] / dx).floor() as usize).min(rows - 1);
            mv[row] += m[i] * v[i][1];
            mm[row] += m[i];
            z[row] += m[i] * f.positions[i][1];
        }
        let mean: Vec<(f64, f64)> = (0..rows).map(|j| (z[j] / mm[j], mv[j] / mm[j])).collect();
        for j in (1..rows).rev() {
            let (za, va) = mean[j];
            let (zb, vb) = mean[j - 1];
            if va < -0.5 * v0 && vb >= -0.5 * v0 {
                return za + (-0.5 * v0 - va) / (vb - va) * (zb - za);
            }
        }
        panic!("no front");
    };
    let (t1, t2) = (2e-6, 6e-6);
    let z1 = front(&run_to(&mut *sim, t1));
    let z2 = front(&run_to(&mut *sim, t2));
    let c = (z2 - z1) / (t2 - t1);
    let g = sim.globals();
    eprintln!(
        "energy balance drift {:e} at {t2:e} s",
        (g.balance() - b0) / b0
    );
    eprintln!("bar R = {radius:e} m, confined {confined}: front {z1:e} m at {t1:e} s, {z2:e} m at {t2:e} s: {c:.1} m/s");
    c
}

/// A bar in a rigid frictionless tube is in uniaxial strain (v_r = 0, so edot_thetatheta = 0
/// and the hoop stress S_tt = S_rr = -S_zz/2 comes from the deviatoric part alone): its front
/// runs at the longitudinal speed c_L = sqrt((K + 4G/3)/rho) = 6449.9 m/s; within 2 %.
#[test]
fn confined_bar_carries_the_longitudinal_speed() {
    let k = RHO * C0 * C0;
    let c_l = ((k + 4.0 * G / 3.0) / RHO).sqrt();
    assert!((c_l - 6449.9).abs() < 0.1, "{c_l}");
    let c = bar_front_speed(0.5e-3, true);
    assert!(
        (c - c_l).abs() < 0.02 * c_l,
        "front speed {c} m/s against c_L {c_l} m/s"
    );
}

/// A free bar: for waves long against the radius the front runs at the bar speed
/// c_bar = sqrt(E/rho), E = 9KG/(3K + G) = 74.2 GPa: 5160.6 m/s (without the hoop strain
/// v_r/r it would be the plane-strain plate speed sqrt(E/(rho (1 - nu^2))) = 5495 m/s, confined
/// the 6449.9 m/s above). Measured 4801, 4978, 5034 m/s at R = 0.5, 1, 2 mm (dx = 0.1 mm): the
/// deficit halves with R/dx doubled at first (the free-surface kernel deficiency), then
/// dispersion adds. Checked here within 4 % at R = 1 mm (docs/validation.md).
#[test]
fn free_bar_approaches_the_bar_speed() {
    let k = RHO * C0 * C0;
    let e = 9.0 * k * G / (3.0 * k + G);
    let c_bar = (e / RHO).sqrt();
    assert!((c_bar - 5160.6).abs() < 0.1, "{c_bar}");
    let c = bar_front_speed(1e-3, false);
    assert!(
        (c - c_bar).abs() < 0.04 * c_bar,
        "front speed {c} m/s against c_bar {c_bar} m/s"
    );
    // and clearly below the plate speed
    assert!(c < 5495.0 * 0.95);
}

/// An elastic steel bar (42CrMo4 elastic constants, R 3.2 mm, L 32.4 mm, dx 0.2 mm) hitting a
/// rigid frictionless wall at 50 m/s stays smooth next to the axis: at every 2 us to 20 us the
/// axis particle of each row moves axially with its row (mean |v_z - row mean| over the rows
/// below 0.1 v0; measured at most 3.1 m/s) and the energy is conserved to 1e-3. The earlier
/// pair form sigma_i/(rho_i eta_i) + sigma_j/(rho_j eta_j), whose force was not the adjoint of
/// the velocity gradient, jetted along the axis here (9.5 m/s at 6 us, 2500 m/s at 12 us,
/// then a negative density at 10.9 us).
#[test]
fn elastic_bar_stays_smooth_next_to_the_axis() {
    let (radius, length, dx, v0): (f64, f64, f64, f64) = (3.2e-3, 32.4e-3, 0.2e-3, 50.0);
    let text = format!(
        "geometry = \"axisymmetric\"\n[solver]\nend_time = 1.0\ncfl = 0.3\nh_over_dx = 1.3\n\
         [solver.artificial_stress]\nenabled = true\n\
         [[material]]\nname = \"steel-elastic\"\nbase = \"42crmo4\"\nstrength = {{ type = \"elastic\" }}\n\
         [[body]]\nname = \"bar\"\nmaterial = \"steel-elastic\"\nspacing = {dx:e}\nvelocity = [0.0, -{v0:e}]\n\
         shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{radius:e}, {length:e}] }}\n\
         [[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n"
    );
    let sc = scenario::parse(&text, Path::new("elastic-bar.toml")).unwrap();
    let mut sim = run::build(&sc).unwrap();
    let f0 = sim.frame();
    let e0 = sim.globals().balance();
    // rows and the axis particle of each row, by initial position
    let rows = (length / dx).round() as usize;
    let row_of: Vec<usize> = f0
        .positions
        .iter()
        .map(|p| ((p[1] / dx).floor() as usize).min(rows - 1))
        .collect();
    let mut axis = vec![usize::MAX; rows];
    for (k, p) in f0.positions.iter().enumerate() {
        if p[0] < dx {
            axis[row_of[k]] = k;
        }
    }
    assert!(axis.iter().all(|&k| k != usize::MAX));
    let mut worst: f64 = 0.0;
    for step in 1..=10 {
        let f = run_to(&mut *sim, step as f64 * 2e-6);
        let v = &f.vectors.iter().find(|(n, _)| n == "velocity").unwrap().1;
        let (mut sum, mut count) = (vec![0.0; rows], vec![0.0; rows]);
        for (k, &r) in row_of.iter().enumerate() {
            sum[r] += v[k][1];
            count[r] += 1.0;
        }
        let mean = (0..rows)
            .map(|r| (v[axis[r]][1] - sum[r] / count[r]).abs())
            .sum::<f64>()
            / rows as f64;
        worst = worst.max(mean);
    }
    let drift = (sim.globals().balance() - e0) / e0;
    eprintln!(
        "elastic bar: worst mean |v_z(axis) - row mean| {worst:.3} m/s, energy drift {drift:e}"
    );
    assert!(
        worst < 0.1 * v0,
        "axis column moves {worst} m/s against its rows"
    );
    assert!(drift.abs() < 1e-3, "energy drift {drift}");
}
