//! Time integration: the leap-frog of Liu & Liu (2003, section 4.5 and their companion code)
//! with the CFL and force time-step limits (physics.md section 9).
//!
//! Between steps x is at step n, while v, rho, e and S are at the half step n-1/2. A step
//! predicts the half-step values to step n with the previous rates (u_n = u_{n-1/2} + dt/2 du),
//! evaluates the rates there, then advances u_{n+1/2} = u_{n-1/2} + dt du_n and
//! x_{n+1} = x_n + dt v_{n+1/2}. The first step starts from step 0 with a half step.

use crate::geometry::{Sym3, V};
use crate::material::{constitutive, MaterialParams};
use crate::particles::{heap_bytes, Particles};
use rayon::prelude::*;

/// Time-step limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// Courant number C_cfl in dt = C_cfl h/(c + |v|)
    pub cfl: f64,
    /// upper bound on dt (s)
    pub dt_max: f64,
    /// a step below this is a numerical failure (s)
    pub dt_min: f64,
}

impl Default for StepLimits {
    fn default() -> Self {
        StepLimits {
            cfl: 0.3,
            dt_max: f64::INFINITY,
            dt_min: 0.0,
        }
    }
}

/// Which criterion set a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// C_cfl h/(c + |v| + viscous speed)
    Courant,
    /// 0.25 sqrt(h/|a|)
    Force,
    /// the contact repulsion's spring, 2 C_cfl/sqrt(k)
    Contact,
    /// the scenario's dt_max
    DtMax,
    /// damage growth: the damage variable changes by at most C_cfl per step
    Damage,
}

impl Limit {
    pub fn describe(self) -> &'static str {
        match self {
            Limit::Courant => "Courant limit",
            Limit::Force => "force limit",
            Limit::Contact => "contact stiffness limit",
            Limit::DtMax => "dt_max",
            Limit::Damage => "damage growth limit",
        }
    }
}

/// The step a state allows, the criterion and the (local) particle that set it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vote {
    pub dt: f64,
    pub limit: Limit,
    pub particle: usize,
}

impl Vote {
    /// No vote: an infinite step.
    pub const NONE: Vote = Vote {
        dt: f64::INFINITY,
        limit: Limit::DtMax,
        particle: usize::MAX,
    };
    /// The smaller step; of equal steps the lower particle index (the same in any order). A NaN
    /// step never wins, as in `f64::min`.
    #[inline]
    pub fn min(self, o: Vote) -> Vote {
        if o.dt < self.dt || (o.dt == self.dt && o.particle < self.particle) {
            o
        } else {
            self
        }
    }
}

/// The step one particle allows, C_cfl h/(c + |v| + viscous speed) or 0.25 sqrt(h/|a|), and
/// which of the two set it.
#[inline]
pub fn particle_vote(
    lim: &StepLimits,
    h: f64,
    c: f64,
    speed: f64,
    acc: f64,
    visc_speed: f64,
) -> (f64, Limit) {
    let cfl = lim.cfl * h / (c + speed + visc_speed);
    let force = if acc > 0.0 {
        0.25 * (h / acc).sqrt()
    } else {
        f64::INFINITY
    };
    if force < cfl {
        (force, Limit::Force)
    } else {
        (cfl.min(force), Limit::Courant)
    }
}

/// The step one particle allows: CFL h/(c + |v|) (with the Monaghan 1992 viscous term
/// 0.6 (alpha c + beta mu_max)), and the force criterion 0.25 sqrt(h/|a|).
#[inline]
pub fn particle_dt(lim: &StepLimits, h: f64, c: f64, speed: f64, acc: f64, visc_speed: f64) -> f64 {
    particle_vote(lim, h, c, speed, acc, visc_speed).0
}

/// The half-step values v, rho, e and S (at n - 1/2) kept through a step.
#[derive(Clone, Debug, Default)]
pub struct HalfStep<const D: usize> {
    pub v: Vec<V<D>>,
    pub rho: Vec<f64>,
    pub e: Vec<f64>,
    pub s: Vec<Sym3>,
}

impl<const D: usize> HalfStep<D> {
    pub fn heap_bytes(&self) -> usize {
        heap_bytes(&self.v) + heap_bytes(&self.rho) + heap_bytes(&self.e) + heap_bytes(&self.s)
    }
}

/// Predict the half-step values of the owned particles to step n with the previous rates,
/// u_n = u_{n-1/2} + dt/2 du (`hdt` = dt/2), keeping u_{n-1/2} in `half`. Fixed particles keep
/// their velocity; with summation density rho is not integrated.
pub fn predict<const D: usize>(
    ps: &mut Particles<D>,
    half: &mut HalfStep<D>,
    hdt: f64,
    continuity: bool,
) {
    let n = ps.n;
    // the half-step copies are taken inside the parallel loop (a serial copy was about 1.5 %
    // of a 2-thread step at 10^5 particles); `resize` allocates only when n grows
    half.v.resize(n, V::ZERO);
    half.rho.resize(n, 0.0);
    half.e.resize(n, 0.0);
    half.s.resize(n, Sym3::ZERO);
    let (fixed, acc, drho, de, ds, flow) = (&ps.fixed, &ps.a, &ps.drho, &ps.de, &ps.ds, &ps.flow);
    (
        (
            ps.v[..n].par_iter_mut(),
            ps.e[..n].par_iter_mut(),
            ps.rho[..n].par_iter_mut(),
            ps.s[..n].par_iter_mut(),
        ),
        (
            half.v.par_iter_mut(),
            half.e.par_iter_mut(),
            half.rho.par_iter_mut(),
            half.s.par_iter_mut(),
        ),
    )
        .into_par_iter()
        .with_min_len(1024)
        .enumerate()
        .for_each(|(i, ((v, e, rho, s), (hv, he, hrho, hs)))| {
            (*hv, *he, *hrho, *hs) = (*v, *e, *rho, *s);
            if !fixed[i] {
                *v += acc[i] * hdt;
            }
            *e += de[i] * hdt;
            if continuity {
                *rho += drho[i] * hdt;
            }
            *s = s.add(&ds[i].scale(hdt));
            *s = constitutive::clamp_to_yield(*s, flow[i]);
        });
}

/// How `correct` advances.
#[derive(Clone, Copy, Debug)]
pub struct Correct {
    /// the step dt
    pub dt: f64,
    /// the first step: from step 0 by half a step, with no half-step values
    pub first: bool,
    /// density from summation (not integrated)
    pub summation: bool,
    /// h = h0 (rho0/rho)^(1/d)
    pub smoothing_density: bool,
    /// h <= h_max h0 with `smoothing_density` (infinite: no bound)
    pub h_max: f64,
}

/// Advance the owned particles' v, rho, e and S to n + 1/2 with the rates at step n
/// (u_{n+1/2} = u_{n-1/2} + dt du_n; the first step u_{1/2} = u_0 + dt/2 du_0), then the
/// constitutive update of each particle and its smoothing length. Per particle, no shared
/// writes: the same bits whatever the thread count.
pub fn correct<const D: usize>(
    ps: &mut Particles<D>,
    half: &HalfStep<D>,
    params: &[MaterialParams],
    c: Correct,
) {
    let n = ps.n;
    let first = c.first;
    let (adv_dt, base_v, base_rho, base_e, base_s): (f64, &[V<D>], &[f64], &[f64], &[Sym3]) =
        if first {
            (0.5 * c.dt, &[], &[], &[], &[])
        } else {
            (c.dt, &half.v, &half.rho, &half.e, &half.s)
        };
    let (summation, smoothing_density, h_max) = (c.summation, c.smoothing_density, c.h_max);
    let (fixed, acc, drho, de, ds, mat) = (&ps.fixed, &ps.a, &ps.drho, &ps.de, &ps.ds, &ps.mat);
    let (e_ref, h0, rho_ref) = (&ps.e0, &ps.h0, &ps.rho0);
    let flaws = &ps.flaws;
    let has_flaws = flaws.rows() == n;
    (
        ps.v[..n].par_iter_mut(),
        ps.rho[..n].par_iter_mut(),
        ps.e[..n].par_iter_mut(),
        ps.s[..n].par_iter_mut(),
        ps.eps_p[..n].par_iter_mut(),
        ps.eps_p_rate[..n].par_iter_mut(),
        ps.flow[..n].par_iter_mut(),
        ps.temp[..n].par_iter_mut(),
        ps.h[..n].par_iter_mut(),
        ps.damage[..n].par_iter_mut(),
        ps.damage_rate[..n].par_iter_mut(),
    )
        .into_par_iter()
        .with_min_len(512)
        .enumerate()
        .for_each(
            |(i, (v, rho, e, s, eps_p, rate, flow, temp, h, dmg, dmg_rate))| {
                let (v0, rho0, e0, s0) = if first {
                    (*v, *rho, *e, *s)
                } else {
                    (base_v[i], base_rho[i], base_e[i], base_s[i])
                };
                *v = if fixed[i] { v0 } else { v0 + acc[i] * adv_dt };
                if !summation {
                    *rho = rho0 + drho[i] * adv_dt;
                }
                *e = e0 + de[i] * adv_dt;
                let trial = s0.add(&ds[i].scale(adv_dt));
                let mut pt = constitutive::Point {
                    s: *s,
                    eps_p: *eps_p,
                    rate: *rate,
                    flow: *flow,
                    temp: *temp,
                    damage: *dmg,
                    damage_rate: *dmg_rate,
                };
                let local = constitutive::Local {
                    h: *h,
                    flaws: if has_flaws { flaws.row(i) } else { &[] },
                };
                constitutive::update_point(
                    &params[mat[i] as usize],
                    trial,
                    adv_dt,
                    *e,
                    e_ref[i],
                    *rho,
                    local,
                    &mut pt,
                );
                (*s, *eps_p, *rate, *flow, *temp) = (pt.s, pt.eps_p, pt.rate, pt.flow, pt.temp);
                (*dmg, *dmg_rate) = (pt.damage, pt.damage_rate);
                if smoothing_density && *rho > 0.0 {
                    *h = h0[i] * (rho_ref[i] / *rho).powf(1.0 / D as f64);
                    if h_max.is_finite() {
                        // a bound, as LS-DYNA's HMAX: an expanding spray keeps its neighbours few
                        *h = h.min(h_max * h0[i]);
                    }
                }
            },
        );
}

/// Move the owned particles, x_{n+1} = x_n + dt (v_{n+1/2} + XSPH), then let `constrain` act
/// on each (a wall reflecting a particle that crossed it).
pub fn drift<const D: usize>(
    ps: &mut Particles<D>,
    dt: f64,
    constrain: impl Fn(&mut V<D>, &mut V<D>) + Sync,
) {
    let n = ps.n;
    let xsph = &ps.xsph;
    ps.x[..n]
        .par_iter_mut()
        .zip(ps.v[..n].par_iter_mut())
        .with_min_len(1024)
        .enumerate()
        .for_each(|(i, (x, v))| {
            *x += (*v + xsph[i]) * dt;
            constrain(x, v);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_limits_by_hand() {
        let lim = StepLimits::default();
        // h = 1e-3, c = 5000, |v| = 1000: 0.3e-3/6000 = 5e-8
        assert!((particle_dt(&lim, 1e-3, 5000.0, 1000.0, 0.0, 0.0) - 5e-8).abs() < 1e-20);
        // a huge acceleration takes over: 0.25 sqrt(1e-3/1e12) = 7.9e-9
        let dt = particle_dt(&lim, 1e-3, 5000.0, 1000.0, 1e12, 0.0);
        assert!((dt - 0.25 * (1e-15f64).sqrt()).abs() < 1e-22);
        assert_eq!(
            particle_vote(&lim, 1e-3, 5000.0, 1000.0, 1e12, 0.0),
            (dt, Limit::Force)
        );
        assert_eq!(
            particle_vote(&lim, 1e-3, 5000.0, 1000.0, 0.0, 0.0).1,
            Limit::Courant
        );
    }

    /// h from the density, by hand in 2D: rho = rho0/9 gives h = 3 h0, bounded to 2 h0 with
    /// h_max = 2; a compressed particle (rho = 4 rho0: h0/2) is not touched by the bound.
    #[test]
    fn smoothing_from_density_with_h_max() {
        let al = crate::material::library::find("aluminium").unwrap();
        let params = [al.params()];
        let mut ps = Particles::<2> {
            n: 2,
            ..Default::default()
        };
        for rho in [al.rho0 / 9.0, 4.0 * al.rho0] {
            ps.x.push(V::ZERO);
            ps.v.push(V::ZERO);
            ps.a.push(V::ZERO);
            ps.rho.push(rho);
            ps.rho0.push(al.rho0);
            ps.drho.push(0.0);
            ps.e.push(0.0);
            ps.e0.push(0.0);
            ps.de.push(0.0);
            ps.s.push(Sym3::ZERO);
            ps.ds.push(Sym3::ZERO);
            ps.eps_p.push(0.0);
            ps.eps_p_rate.push(0.0);
            ps.flow.push(f64::INFINITY);
            ps.temp.push(293.0);
            ps.h.push(1e-3);
            ps.h0.push(1e-3);
            ps.damage.push(0.0);
            ps.free.push(0);
            ps.damage_rate.push(0.0);
            ps.mat.push(0);
            ps.fixed.push(false);
        }
        let step = |h_max: f64| Correct {
            dt: 1e-9,
            first: true,
            summation: true,
            smoothing_density: true,
            h_max,
        };
        let mut free = ps.clone();
        correct(
            &mut free,
            &HalfStep::default(),
            &params,
            step(f64::INFINITY),
        );
        assert!((free.h[0] - 3e-3).abs() < 1e-15, "{}", free.h[0]);
        correct(&mut ps, &HalfStep::default(), &params, step(2.0));
        assert_eq!(ps.h[0], 2e-3);
        assert_eq!(ps.h[1], free.h[1]);
        assert!((ps.h[1] - 0.5e-3).abs() < 1e-15);
    }

    /// The smaller step wins; a tie goes to the lower index; NaN never wins.
    #[test]
    fn votes_combine_in_any_order() {
        let v = |dt, particle| Vote {
            dt,
            limit: Limit::Courant,
            particle,
        };
        let (a, b, c, d) = (v(2.0, 0), v(1.0, 5), v(1.0, 3), v(f64::NAN, 1));
        for order in [[a, b, c, d], [d, c, b, a], [b, d, a, c]] {
            let w = order.iter().fold(Vote::NONE, |x, &y| x.min(y));
            assert_eq!(w, c);
        }
    }
}
