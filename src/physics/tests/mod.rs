//! Unit tests of the SPH passes: conservation, exactness on lattices, hand-derived values.

use super::*;
use crate::boundary::Plane;
use crate::geometry::{Axisymmetric, Cartesian, Geometry, Sym3, T3, V};
use crate::kernel::CubicSpline;
use crate::kernel::Kernel;
use crate::material::library;
use crate::material::Material;
use crate::neighbours::NeighbourList;
use crate::particles::Particles;

mod by_hand;
mod conservation;
mod pair_once;

/// The force pass with its payload made from `rates`: heat and switch factors synchronised to
/// the ghosts, the correction and share tensors as given (covering the ghosts).
#[allow(clippy::too_many_arguments)]
fn forces<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    nl: &NeighbourList,
    rates: &[Rates<D>],
    diss: &Dissipation,
    corr: Option<&[T3]>,
    share: Option<&[T3]>,
    pre: &mut Vec<ForcePre>,
    out: &mut Vec<Forces<D>>,
) {
    let mut payload = Payload::default();
    let mut d = *diss;
    // the share tensors come from the caller
    d.art_stress = d.art_stress.map(|mut a| {
        a.form = ArtificialStressForm::Monaghan;
        a
    });
    let none = RateTensors::default();
    payload.sync::<D, Plane<D>>(ps, rates, &none, &d, &[], &mut crate::ghosts::NoHalo);
    if let Some(c) = corr {
        payload.corr = Some(c.to_vec());
    }
    if let Some(sh) = share {
        payload.share = Some(sh.to_vec());
    }
    // rows linked as the solver links them, so that the pairs are taken once
    let mut nl = nl.clone();
    let ids: Vec<u64> = (0..ps.x.len() as u64).collect();
    nl.link_twins(&ids);
    let mut scratch = ForceScratch::default();
    scratch.pre = std::mem::take(pre);
    force_pass::forces::<D, G, K>(ps, &nl, rates, diss, &payload, &mut scratch, out);
    *pre = scratch.pre;
}

/// The rate pass with the materials' plain parameters; its tensors (correction, share) returned.
fn rates<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    nl: &NeighbourList,
    mats: &[Material],
    diss: &Dissipation,
    correct: Correction,
    out: &mut Vec<Rates<D>>,
) -> RateTensors {
    let params: Vec<_> = mats.iter().map(Material::params).collect();
    let mut t = RateTensors::default();
    rate_pass::rates::<D, G, K>(ps, nl, &params, diss, correct, out, &mut t);
    t
}

/// Four particles within each other's reach, not on a lattice.
const CLOUD4: [[f64; 2]; 4] = [
    [0.0, 0.0],
    [1e-3, 0.2e-3],
    [0.4e-3, 1.1e-3],
    [1.3e-3, 1.2e-3],
];

/// A few particles of elastic aluminium with unequal stresses, velocities and energies.
fn cloud<const D: usize>(pos: &[[f64; 2]]) -> (Particles<D>, Vec<Material>) {
    let mut al = library::find("aluminium").unwrap();
    al.strength = crate::material::Strength::Elastic;
    let n = pos.len();
    let mut ps = Particles::<D> {
        n,
        ..Default::default()
    };
    for (k, p) in pos.iter().enumerate() {
        let f = k as f64;
        ps.x.push(V::from_slice(p));
        ps.v.push(V::from_slice(&[10.0 * (f - 1.0), -5.0 * f * f]));
        ps.m.push(1e-3 * (1.0 + 0.1 * f));
        ps.rho.push(2785.0 * (1.0 + 0.01 * f));
        ps.e.push(1e3 * f);
        ps.p.push(1e8 * (1.0 - 0.7 * f));
        ps.c.push(5000.0);
        ps.h.push(1.3e-3);
        ps.s.push(Sym3([1e7 * f, -2e7, 1e7 * (2.0 - f), 3e6 * f, 0.0, 0.0]));
        ps.r.push(Sym3::ZERO);
        ps.dp.push(1e-3);
        ps.mat.push(0);
        ps.body.push(0);
        ps.damage.push(0.0);
        ps.free.push(0);
    }
    (ps, vec![al])
}

/// The rate pass of a 2D Cartesian cloud without XSPH.
fn rates_for(
    ps: &Particles<2>,
    nl: &NeighbourList,
    mats: &[Material],
    c: Correction,
    sw: ViscositySwitch,
) -> Vec<Rates<2>> {
    rates_with(ps, nl, mats, c, sw).0
}

/// `rates_for` with the pass's tensors.
fn rates_with(
    ps: &Particles<2>,
    nl: &NeighbourList,
    mats: &[Material],
    c: Correction,
    sw: ViscositySwitch,
) -> (Vec<Rates<2>>, RateTensors) {
    let mut rr = Vec::new();
    let mut d = diss();
    d.viscosity.switch = sw;
    let t = rates::<2, Cartesian, CubicSpline>(ps, nl, mats, &d, c, &mut rr);
    (rr, t)
}

fn diss() -> Dissipation {
    Dissipation {
        viscosity: Viscosity::default(),
        heat: Some(Heat { g1: 0.1, g2: 1.0 }),
        art_stress: None,
        xsph: 0.0,
        axis: Default::default(),
    }
}

/// sum m a = 0 (2D) and sum m (v.a + de) = 0, to round-off of the terms' size.
fn assert_conserved(ps: &Particles<2>, f: &[Forces<2>]) {
    let (mut px, mut py, mut pe, mut scale) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..ps.n {
        px += ps.m[i] * f[i].a[0];
        py += ps.m[i] * f[i].a[1];
        pe += ps.m[i] * (ps.v[i].dot(f[i].a) + f[i].de);
        scale += ps.m[i] * (ps.v[i].norm() * f[i].a.norm() + f[i].de.abs());
    }
    assert!(
        px.abs() < 1e-12 * scale && py.abs() < 1e-12 * scale,
        "{px} {py}"
    );
    assert!(pe.abs() < 1e-12 * scale, "energy rate {pe} of {scale}");
}
