//! Contact between bodies (physics.md, "Contact between bodies"). With contact on, the SPH sums
//! (density, velocity gradient, stress, heat, XSPH) run over the particles of a particle's own
//! body only, and particles of different bodies interact by
//!
//! - the Monaghan (1994) repulsive force, here between particle pairs of different bodies
//!   (the form of Liu & Liu 2003 eq. 4.93 for type I boundary particles):
//!   a_i = sum_j (mu_ij/m_i) D [(r0/r)^p1 - (r0/r)^p2] x_ij/r^2 for r < r0, else 0, with
//!   mu_ij = 2 m_i m_j/(m_i + m_j) so that the pair forces are equal and opposite, and
//!   r0 = r0_over_dx (dx_i + dx_j)/2. It only pushes apart, so the interface carries no tension;
//!   it grows without bound as r -> 0, so the bodies do not pass through each other.
//! - the Monaghan (1992) artificial viscosity Pi_ij of `physics::viscosity::pi_ij` between approaching pairs
//!   (zero for receding ones), with its heating, as in the plain sums: it damps the impact at
//!   the interface and turns the lost kinetic energy into internal energy.
//!
//! The work the repulsion does on the relative motion of a pair, F_ij . v_ij, is taken from (or
//! given to) the internal energy of the two particles, half each, as the SPH sums do with the
//! pressure work: the repulsion acts as the pressure of a thin interface layer, whose compression
//! energy sits in the touching particles and comes back as motion when they part. Kinetic plus
//! internal energy is then conserved pair by pair at every evaluation, as in the plain sums.
//! history.csv shows the integrated work of the repulsion (`contact_work`) for its size; it is
//! part of the internal energy, not a term of the balance. Every pass gathers per particle over
//! its cross-body neighbours (no shared writes).

use crate::geometry::{Geometry, V};
use crate::kernel::Kernel;
use crate::neighbours::{pairs, NeighbourList};
use crate::particles::Particles;
use crate::physics::{pi_ij, Viscosity};
use rayon::prelude::*;

/// Contact parameters of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// repulsion strength D (m^2/s^2)
    pub d: f64,
    /// r0 = r0_over_dx (dx_i + dx_j)/2
    pub r0_over_dx: f64,
    pub p1: f64,
    pub p2: f64,
    /// Monaghan viscosity between approaching particles of different bodies
    pub viscosity: bool,
}

/// What the contact pass gives one particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactRates<const D: usize> {
    /// acceleration by the repulsion
    pub a_rep: V<D>,
    /// internal energy rate from the repulsion (the counterpart of its work)
    pub de_rep: f64,
    /// acceleration by the cross-body viscosity (its work is in `de`)
    pub a_visc: V<D>,
    /// heating by the cross-body viscosity
    pub de: f64,
    /// sum_j (mu_ij/m_i) |d a/d r| of the repulsion (1/s^2), for the time step
    pub stiffness: f64,
    /// largest |mu_ij| of the cross-body viscosity (time step)
    pub mu_max: f64,
}

/// Split a neighbour list into the pairs within a body and the pairs across bodies (each row
/// keeps its ascending order, so the result is deterministic).
pub fn split(nl: &NeighbourList, body: &[u32]) -> (NeighbourList, NeighbourList) {
    let rows = nl.len();
    let mut same = NeighbourList {
        start: Vec::with_capacity(rows + 1),
        idx: Vec::with_capacity(nl.total()),
        twin: Vec::new(),
    };
    let mut cross = NeighbourList {
        start: Vec::with_capacity(rows + 1),
        idx: Vec::new(),
        twin: Vec::new(),
    };
    same.start.push(0);
    cross.start.push(0);
    for i in 0..rows {
        let bi = body[i];
        for &j in nl.of(i) {
            if body[j as usize] == bi {
                same.idx.push(j);
            } else {
                cross.idx.push(j);
            }
        }
        same.start.push(same.idx.len());
        cross.start.push(cross.idx.len());
    }
    (same, cross)
}

/// The repulsion of one pair: (acceleration magnitude per unit mu_ij/m_i along x_ij/r, its
/// derivative magnitude); zero for r >= r0.
#[inline]
pub fn repulsion(c: &ContactParams, r: f64, r0: f64) -> (f64, f64) {
    if r <= 0.0 || r >= r0 {
        return (0.0, 0.0);
    }
    let q = r0 / r;
    let (q1, q2) = (q.powf(c.p1), q.powf(c.p2));
    // D [(r0/r)^p1 - (r0/r)^p2] x/r^2 has magnitude D (q^p1 - q^p2)/r (Liu & Liu eq. 4.93)
    let f = c.d * (q1 - q2) / r;
    // -d/dr of it: D ((p1 + 1) q^p1 - (p2 + 1) q^p2)/r^2
    let k = c.d * ((c.p1 + 1.0) * q1 - (c.p2 + 1.0) * q2) / (r * r);
    (f, k.abs())
}

/// The contact pass over the cross-body pairs `cross` (rows for the owned particles).
pub fn rates<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    cross: &NeighbourList,
    c: &ContactParams,
    visc: &Viscosity,
    out: &mut Vec<ContactRates<D>>,
) {
    out.resize(ps.n, ContactRates::default());
    out.par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, o)| {
            let xi = ps.x[i];
            let vi = ps.v[i];
            let mi = ps.m[i];
            let etai = ps.rho[i] * G::volume_weight(&xi);
            let mut r = ContactRates::<D>::default();
            for p in pairs::in_range::<D, K>(ps, cross, i) {
                if p.r2 <= 0.0 {
                    continue;
                }
                let (j, xij, r2) = (p.j, p.xij, p.r2);
                let rr = p.r();
                let r0 = c.r0_over_dx * 0.5 * (ps.dp[i] + ps.dp[j]);
                let (f, k) = repulsion(c, rr, r0);
                if f != 0.0 {
                    let w = 2.0 * ps.m[j] / (mi + ps.m[j]);
                    r.a_rep += xij * (w * f / rr);
                    // the work of the pair force on the relative motion, -F_ij.v_ij, goes half
                    // to each particle's internal energy, as the pressure work of the SPH sums
                    r.de_rep -= 0.5 * w * f * xij.dot(vi - ps.v[j]) / rr;
                    r.stiffness += w * k;
                }
                if c.viscosity && rr < r0 {
                    // the viscous part of the plain momentum and energy sums (physics::force_pass)
                    let hbar = 0.5 * (ps.h[i] + ps.h[j]);
                    let etaj = ps.rho[j] * G::volume_weight(&ps.x[j]);
                    let vij = vi - ps.v[j];
                    let cbar = 0.5 * (ps.c[i] + ps.c[j]);
                    let pij = pi_ij(visc, xij, vij, hbar, cbar, 0.5 * (etai + etaj));
                    if pij != 0.0 {
                        let g = xij * (K::dw::<D>(rr, hbar) / rr);
                        r.a_visc -= g * (ps.m[j] * pij);
                        r.de += 0.5 * ps.m[j] * pij * vij.dot(g);
                        let mu =
                            (hbar * vij.dot(xij) / (r2 + visc.eta * visc.eta * hbar * hbar)).abs();
                        r.mu_max = r.mu_max.max(mu);
                    }
                }
            }
            *o = r;
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cartesian, Sym3};
    use crate::kernel::CubicSpline;

    fn params() -> ContactParams {
        ContactParams {
            d: 1e6,
            r0_over_dx: 1.0,
            p1: 12.0,
            p2: 4.0,
            viscosity: true,
        }
    }

    /// Particles of two bodies, unequal masses, approaching and receding.
    fn cloud() -> Particles<2> {
        let pos = [
            ([0.0, 0.0], 0u32, [10.0, 0.0]),
            ([0.9e-3, 0.1e-3], 1, [-20.0, 5.0]),
            ([0.2e-3, 0.8e-3], 0, [3.0, -4.0]),
            ([1.1e-3, 0.95e-3], 1, [-1.0, -30.0]),
            ([-0.7e-3, 0.3e-3], 1, [50.0, 1.0]),
        ];
        let mut ps = Particles::<2> {
            n: pos.len(),
            ..Default::default()
        };
        for (k, (x, b, v)) in pos.iter().enumerate() {
            let f = k as f64;
            ps.x.push(V(*x));
            ps.v.push(V(*v));
            ps.m.push(1e-3 * (1.0 + 0.3 * f));
            ps.rho.push(7850.0 * (1.0 + 0.01 * f));
            ps.e.push(0.0);
            ps.p.push(0.0);
            ps.c.push(4600.0 + 10.0 * f);
            ps.h.push(1.3e-3);
            ps.s.push(Sym3::ZERO);
            ps.r.push(Sym3::ZERO);
            ps.dp.push(1e-3);
            ps.mat.push(*b as u16);
            ps.body.push(*b);
            ps.damage.push(0.0);
            ps.free.push(0);
        }
        ps
    }

    /// The cross-body forces are equal and opposite (sum m a = 0 to round-off), and their work
    /// is the counterpart of the internal energy rates (sum m (v.a + de) = 0).
    #[test]
    fn pair_forces_conserve_momentum_and_viscous_energy() {
        let ps = cloud();
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let (same, cross) = split(&nl, &ps.body);
        assert_eq!(same.total() + cross.total(), nl.total());
        assert!(cross.total() > 0 && same.total() > 0);
        let mut out = Vec::new();
        rates::<2, Cartesian, CubicSpline>(&ps, &cross, &params(), &Viscosity::default(), &mut out);
        let (mut p, mut e, mut scale, mut escale) = (V::<2>::ZERO, 0.0, 0.0, 0.0);
        for i in 0..ps.n {
            p += (out[i].a_rep + out[i].a_visc) * ps.m[i];
            e += ps.m[i] * (ps.v[i].dot(out[i].a_visc + out[i].a_rep) + out[i].de + out[i].de_rep);
            scale += ps.m[i] * (out[i].a_rep.norm() + out[i].a_visc.norm());
            escale += ps.m[i]
                * (ps.v[i].norm() * (out[i].a_visc.norm() + out[i].a_rep.norm())
                    + out[i].de.abs()
                    + out[i].de_rep.abs());
        }
        assert!(out[0].a_rep.norm() > 0.0 && out[0].a_visc.norm() > 0.0);
        assert!(p.norm() < 1e-13 * scale, "{p:?} of {scale}");
        assert!(
            e.abs() < 1e-13 * escale,
            "viscous energy rate {e} of {escale}"
        );
    }

    /// One pair by hand: r = r0/2 gives a = (mu/m_i) D (2^12 - 2^4)/r along x_ij; beyond r0
    /// nothing, also for receding particles (no viscosity either: no tension).
    #[test]
    fn one_pair_by_hand() {
        let mut ps = cloud();
        ps.n = 2;
        for a in [&mut ps.m, &mut ps.rho, &mut ps.c, &mut ps.h, &mut ps.dp] {
            a.truncate(2);
        }
        ps.x = vec![V([0.0, 0.0]), V([0.5e-3, 0.0])];
        ps.v = vec![V([0.0, 0.0]), V([0.0, 0.0])];
        ps.body.truncate(2);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, 2, 2.0);
        let (_, cross) = split(&nl, &ps.body);
        let mut out = Vec::new();
        let c = params();
        rates::<2, Cartesian, CubicSpline>(&ps, &cross, &c, &Viscosity::default(), &mut out);
        let (m1, m2) = (ps.m[0], ps.m[1]);
        let mu = 2.0 * m1 * m2 / (m1 + m2);
        let want = mu / m1 * 1e6 * (4096.0 - 16.0) / 0.5e-3;
        assert!(
            (out[0].a_rep[0] + want).abs() < 1e-9 * want,
            "{:?}",
            out[0].a_rep
        );
        assert!((out[1].a_rep[0] * m2 - want * m1).abs() < 1e-9 * want * m1);
        // k = D (13 2^12 - 5 2^4)/r^2
        let k = mu / m1 * 1e6 * (13.0 * 4096.0 - 5.0 * 16.0) / (0.25e-6);
        assert!((out[0].stiffness - k).abs() < 1e-9 * k);
        // apart beyond r0 and receding: no force at all
        ps.x[1] = V([1.2e-3, 0.0]);
        ps.v[1] = V([100.0, 0.0]);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, 2, 2.0);
        let (_, cross) = split(&nl, &ps.body);
        assert_eq!(cross.count(0), 1);
        rates::<2, Cartesian, CubicSpline>(&ps, &cross, &c, &Viscosity::default(), &mut out);
        assert_eq!(out[0].a_rep, V::ZERO);
        assert_eq!(out[0].a_visc, V::ZERO);
        assert_eq!(out[0].de, 0.0);
    }
}
