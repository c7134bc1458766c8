//! The force pass takes a pair of two particles of one tile once, for both: its bits are those
//! of evaluating every pair from both sides (a tile of one particle).

use super::*;

/// A jittered lattice of nx x ny particles of spacing dx from (x0, 0), two materials in
/// stripes, tension and compression, a shearing and converging velocity.
fn jittered(nx: usize, ny: usize, dx: f64, x0: f64) -> (Particles<2>, Vec<Material>) {
    let mut pos = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            let k = (i * ny + j) as f64;
            let (a, b) = ((k * 12.9898).sin() * 0.2, (k * 78.233).sin() * 0.2);
            pos.push([x0 + (i as f64 + 0.5 + a) * dx, (j as f64 + 0.5 + b) * dx]);
        }
    }
    let (mut ps, mut mats) = cloud::<2>(&pos);
    mats.push(library::find("steel").unwrap());
    for k in 0..ps.n {
        let (x, y) = (ps.x[k][0], ps.x[k][1]);
        ps.v[k] = V([-3e5 * y + 1e5 * x, 2e5 * x - 4e5 * y]);
        ps.p[k] = 1e8 * (37.0 * k as f64).sin();
        ps.mat[k] = ((k / 7) % 2) as u16;
        ps.h[k] = 1.3e-3 * (1.0 + 0.05 * (5.0 * k as f64).cos());
        ps.r[k] = artificial_stress_tensor(0.3, ps.p[k], &ps.s[k], ps.rho[k]);
    }
    (ps, mats)
}

/// The force pass of `ps` at each tile size, with rows linked as the solver links them.
fn forces_at<G: Geometry<2>>(
    ps: &Particles<2>,
    mats: &[Material],
    d: &Dissipation,
    tiles: &[usize],
) -> Vec<Vec<Forces<2>>> {
    let mut nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
    let ids: Vec<u64> = (0..ps.x.len() as u64).collect();
    nl.link_twins(&ids);
    assert!(nl.linked());
    let linked = nl
        .twin
        .iter()
        .filter(|&&t| t != crate::neighbours::NO_TWIN)
        .count();
    assert!(linked > ps.n, "{linked} linked entries");
    let params: Vec<_> = mats.iter().map(Material::params).collect();
    let mut rr = Vec::new();
    let mut t = RateTensors::default();
    rate_pass::rates::<2, G, CubicSpline>(ps, &nl, &params, d, Correction::Off, &mut rr, &mut t);
    let mut payload = Payload::default();
    payload.sync::<2, crate::boundary::Plane<2>>(ps, &rr, &t, d, &[], &mut crate::ghosts::NoHalo);
    tiles
        .iter()
        .map(|&tile| {
            let mut f = Vec::new();
            let mut scratch = ForceScratch::default();
            force_pass::forces_tiled::<2, G, CubicSpline>(
                ps,
                &nl,
                &rr,
                d,
                &payload,
                &mut scratch,
                tile,
                &mut f,
            );
            f
        })
        .collect()
}

fn assert_same_bits(f: &[Vec<Forces<2>>], tiles: &[usize]) {
    let bits = |f: &Forces<2>| {
        [
            f.a[0].to_bits(),
            f.a[1].to_bits(),
            f.de.to_bits(),
            f.mu_max.to_bits(),
        ]
    };
    for (k, other) in f.iter().enumerate().skip(1) {
        for i in 0..f[0].len() {
            assert_eq!(
                bits(&f[0][i]),
                bits(&other[i]),
                "tile {} particle {i}",
                tiles[k]
            );
        }
    }
    // the case is not trivial: forces, work and viscosity everywhere
    assert!(f[0].iter().all(|x| x.a.norm() > 0.0 && x.de != 0.0));
    assert!(f[0].iter().any(|x| x.mu_max > 0.0));
}

/// Cartesian, with the viscosity and its Balsara switch, the artificial heat (two materials)
/// and the artificial stress.
#[test]
fn pairs_taken_once_keep_the_bits_cartesian() {
    let (ps, mats) = jittered(9, 8, 1e-3, 0.0);
    let mut d = diss();
    d.viscosity.switch = ViscositySwitch::Balsara;
    d.art_stress = Some(ArtificialStress {
        eps: 0.3,
        n: 4.0,
        form: ArtificialStressForm::Monaghan,
    });
    let tiles = [1, 5, 32, 1000];
    assert_same_bits(&forces_at::<Cartesian>(&ps, &mats, &d, &tiles), &tiles);
}

/// Axisymmetric (the adjoint ring weights) with mirror ghosts of the axis and the consistent
/// axial force, whose pairs with the images stay evaluated from each side.
#[test]
fn pairs_taken_once_keep_the_bits_axisymmetric() {
    let (mut ps, mats) = jittered(6, 10, 1e-3, 0.0);
    let hmax = crate::exec::max_of(&ps.h[..ps.n]);
    crate::ghosts::make(&mut ps, &Axisymmetric::own_planes(), 2.0, hmax, 0.0);
    assert!(ps.x.len() > ps.n);
    for axis in [AxisForce::Adjoint, AxisForce::Consistent] {
        let d = Dissipation { axis, ..diss() };
        let tiles = [1, 7, 1000];
        assert_same_bits(&forces_at::<Axisymmetric>(&ps, &mats, &d, &tiles), &tiles);
    }
}
