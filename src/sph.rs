//! The SPH equations (physics.md sections 3 and 6): continuity or summation density, strain
//! and rotation rates with the Jaumann stress rate, momentum and energy with Monaghan artificial
//! viscosity, artificial heat and artificial stress. Every loop gathers per particle over its
//! neighbour list: no shared writes, no atomics, the same result whatever the thread count.

use crate::geometry::{from_eigen, Geometry, Sym3, T3, V};
use crate::kernel::Kernel;
use crate::material::Material;
use crate::neighbours::{within, NeighbourList};
use crate::particles::Particles;
use rayon::prelude::*;

/// Monaghan (1992) artificial viscosity coefficients (also the scenario's `[solver.viscosity]`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Viscosity {
    pub alpha: f64,
    pub beta: f64,
    pub eta: f64,
    /// limiter of Pi_ij away from compression
    pub switch: ViscositySwitch,
}

impl Default for Viscosity {
    fn default() -> Self {
        // Liu & Liu (2003) companion code values
        Viscosity {
            alpha: 1.0,
            beta: 1.0,
            eta: 0.1,
            switch: ViscositySwitch::None,
        }
    }
}

/// Where the artificial viscosity acts. Pi_ij acts on every approaching pair, so it also resists
/// shear and isochoric (plastic) flow, where a hydrocode's bulk viscosity is off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscositySwitch {
    /// Pi_ij everywhere
    #[default]
    None,
    /// Balsara (1995): Pi_ij times the pair mean of f = |div v|/(|div v| + |curl v| + 1e-4 c/h)
    Balsara,
}

impl ViscositySwitch {
    /// The factor f of one particle from its velocity gradient `l` (3 x 3, hoop rate included).
    #[inline]
    pub fn factor(self, l: &T3, c: f64, h: f64) -> f64 {
        match self {
            ViscositySwitch::None => 1.0,
            ViscositySwitch::Balsara => {
                let div = (l.0[0][0] + l.0[1][1] + l.0[2][2]).abs();
                let w = [
                    l.0[2][1] - l.0[1][2],
                    l.0[0][2] - l.0[2][0],
                    l.0[1][0] - l.0[0][1],
                ];
                let curl = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
                let den = div + curl + 1e-4 * c / h;
                if den > 0.0 {
                    div / den
                } else {
                    1.0
                }
            }
        }
    }
}

/// Artificial heat (Liu & Liu 2003 eq. 4.74, after Fulk 1994 / Noh 1987).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heat {
    pub g1: f64,
    pub g2: f64,
}

/// Artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialStress {
    pub eps: f64,
    pub n: f64,
    pub form: ArtificialStressForm,
}

/// The pair weight of the artificial stress (docs/physics.md, "Artificial stress").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ArtificialStressForm {
    /// f^n as published (Monaghan 2000, Gray et al. 2001). Its continuum part acts like a
    /// stress -phi eps sigma+ (phi = 0.50 on a square lattice with h = 1.2 dx): tension is
    /// transmitted 15 % weaker at eps = 0.3, which lengthens the oscillating plate's period
    #[default]
    Monaghan,
    /// f^n - x_ij.(A_i + A_j).x_ij/(2 r^2), A the share tensor of f^n in the second moment of
    /// the particle's neighbourhood (`Rates::as_share`): the continuum part is removed, also in
    /// a stretched neighbourhood, so a smooth tension field is transmitted in full, while a pair
    /// closer than its neighbours is still pushed apart. For elastic dynamics (with n = 8: only the slope of f^n resists the tensile
    /// instability); in large plastic flow it orders the particles less well
    Consistent,
}

/// f^n with f = W(r)/W(dp) (Monaghan 2000 eq. 4.6).
#[inline(always)]
fn as_weight<const D: usize, K: Kernel>(ast: &ArtificialStress, r: f64, dp: f64, hbar: f64) -> f64 {
    let f = K::w::<D>(r, hbar) / K::w::<D>(dp, hbar);
    if ast.n == 4.0 {
        let f2 = f * f;
        f2 * f2
    } else {
        f.powf(ast.n)
    }
}

/// Kernel gradient correction (Randles & Libersky 1996; Bonet & Lok 1999).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Correction {
    #[default]
    Off,
    /// the velocity gradient only: linear velocity fields give the exact strain rate
    VelocityGradient,
    /// also the stress terms of momentum and energy, with the same corrected gradients
    Full,
}

/// The numerical options the passes need.
#[derive(Clone, Copy, Debug)]
pub struct Dissipation {
    pub viscosity: Viscosity,
    pub heat: Option<Heat>,
    pub art_stress: Option<ArtificialStress>,
    pub xsph: f64,
}

/// Monaghan (1992) viscosity Pi_ij for one pair (zero for receding pairs).
#[inline(always)]
pub fn pi_ij<const D: usize>(
    visc: &Viscosity,
    xij: V<D>,
    vij: V<D>,
    hbar: f64,
    cbar: f64,
    rhobar: f64,
) -> f64 {
    let vx = vij.dot(xij);
    if vx >= 0.0 {
        return 0.0;
    }
    let mu = hbar * vx / (xij.norm2() + visc.eta * visc.eta * hbar * hbar);
    (-visc.alpha * cbar * mu + visc.beta * mu * mu) / rhobar
}

/// Artificial stress tensor of a particle: in the principal frame of sigma = -p I + S,
/// R^aa = -eps sigma^aa / rho^2 where sigma^aa > 0 (tension), else 0 (Gray et al. 2001 eq. 3.x).
#[inline]
pub fn artificial_stress_tensor(eps: f64, p: f64, s: &Sym3, rho: f64) -> Sym3 {
    let sigma = s.add(&Sym3::iso(-p));
    if sigma.0[3] == 0.0 && sigma.0[4] == 0.0 && sigma.0[5] == 0.0 {
        let mut r = Sym3::ZERO;
        for k in 0..3 {
            if sigma.0[k] > 0.0 {
                r.0[k] = -eps * sigma.0[k] / (rho * rho);
            }
        }
        return r;
    }
    let (l, vecs) = sigma.eigen();
    let mut rl = [0.0; 3];
    for k in 0..3 {
        if l[k] > 0.0 {
            rl[k] = -eps * l[k] / (rho * rho);
        }
    }
    from_eigen(rl, &vecs)
}

/// Summation density rho_i = sum_j m_j W_ij + m_i W(0) (Liu & Liu 2003 eq. 4.26); the sum
/// gives the planar density eta, divided by the volume weight of the geometry.
pub fn summation_density<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    nl: &NeighbourList,
) -> Vec<f64> {
    (0..ps.n)
        .into_par_iter()
        .with_min_len(512)
        .map(|i| {
            let hi = ps.h[i];
            let mut rho = ps.m[i] / G::volume_weight(&ps.x[i]) * K::w::<D>(0.0, hi);
            for &j in nl.of(i) {
                let j = j as usize;
                let xij = ps.x[i] - ps.x[j];
                // a Verlet list holds skin candidates: only the pairs in range count
                if !within(K::SUPPORT, hi, ps.h[j], xij.norm2()) {
                    continue;
                }
                let hbar = 0.5 * (hi + ps.h[j]);
                rho += ps.m[j] / G::volume_weight(&ps.x[j]) * K::w::<D>(xij.norm(), hbar);
            }
            rho
        })
        .collect()
}

/// Output of the rate pass for one particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rates<const D: usize> {
    pub drho: f64,
    pub ds: Sym3,
    pub divv: f64,
    /// the viscosity switch factor of the particle (1 without a switch)
    pub visc_f: f64,
    pub xsph: V<D>,
    /// axisymmetry: the discrete inverse radius of the pair sums (0 in Cartesian geometries)
    pub inv_r: f64,
    /// the gradient correction C = M^-T (corrected grad W = C grad W); identity when off
    pub corr: T3,
    /// neighbours in range (support hbar), for output and the neighbour-count check
    pub neighbours: u32,
    /// the consistent artificial stress: the share tensor A of the weight f^n in the
    /// neighbourhood's second moment, sum_j V_j (f^n - x_ij.A.x_ij/r^2) x_ij (x) x_ij |W'|/r = 0
    /// (A = phi I on a square lattice; zero otherwise)
    pub as_share: T3,
}

/// Rate pass: continuity, velocity gradient, strain and rotation rates, Jaumann stress rate.
/// physics.md section 3: d rho_i/dt = sum_j m_j v_ij . grad W_ij;
/// edot, Omega from sum_j (m_j/rho_j) v_ji (x) grad W_ij;
/// dS/dt = 2G (edot - tr(edot)/3 I) + S Omega^T + Omega S.
/// In axisymmetry (section 8) the sums use the planar areas A_j = m_j/eta_j of the ring masses
/// (eta = 2 pi r rho), edot_thetatheta = v_r/r and d rho_i/dt = -rho_i tr L (hoop rate
/// included): the mirrored ghosts of the axis continue the velocity linearly, so L is exact
/// for linear fields next to the axis too (a continuity sum over the ring masses, whose
/// mirrored values 2 pi |r| are not a linear continuation, over-compressed the first column).
pub fn rates<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    nl: &NeighbourList,
    mats: &[Material],
    diss: &Dissipation,
    correct: Correction,
    out: &mut Vec<Rates<D>>,
) {
    let (xsph_eps, switch) = (diss.xsph, diss.viscosity.switch);
    let share_of = diss
        .art_stress
        .filter(|a| a.form == ArtificialStressForm::Consistent);
    let voigt: &[(usize, usize)] = match D {
        1 => &[(0, 0)],
        2 => &[(0, 0), (1, 1), (0, 1)],
        _ => &[(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)],
    };
    let nv = voigt.len();
    let r2 = |x: &V<D>| x.norm2();
    out.resize(ps.n, Rates::default());
    out.par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, o)| {
            let xi = ps.x[i];
            let vi = ps.v[i];
            let hi = ps.h[i];
            let rhoi = ps.rho[i];
            // axisymmetry: sum_j A_j |r_j| dW/dr (the discrete d r/d r of the ring volumes)
            let mut kappa_sum = 0.0;
            let mut count = 0u32;
            let mut drho = 0.0;
            let mut l = T3::ZERO;
            let mut mm = T3::ZERO;
            let mut xs = V::<D>::ZERO;
            // the share's moments: gm[l][k] = sum w b_k e_l, phi[l] = sum w f^n e_l (w = V r |W'|,
            // e_l = n_a n_b over the Voigt pairs, b_k the same with the off-diagonal doubled)
            let mut gm = [[0.0f64; 6]; 6];
            let mut phi = [0.0f64; 6];
            let (mut share_num, mut share_den) = (0.0, 0.0);
            for &j in nl.of(i) {
                let j = j as usize;
                let xij = xi - ps.x[j];
                // skin candidates of a Verlet list are skipped before anything is computed
                if !within(K::SUPPORT, hi, ps.h[j], xij.norm2()) {
                    continue;
                }
                count += 1;
                let r = xij.norm();
                if r <= 0.0 {
                    continue;
                }
                let hbar = 0.5 * (hi + ps.h[j]);
                let g = xij * (K::dw::<D>(r, hbar) / r);
                let vij = vi - ps.v[j];
                let mj = ps.m[j] / G::volume_weight(&ps.x[j]);
                let vol = mj / ps.rho[j];
                if G::AXISYMMETRIC {
                    // planar areas A_j = m_j/eta_j: -tr L of the same sums as L
                    drho += vol * vij.dot(g);
                    kappa_sum += vol * ps.x[j][0].abs() * g[0];
                } else {
                    drho += ps.m[j] * vij.dot(g);
                }
                // L^ab = sum vol_j v_ji^a d_b W
                for a in 0..D {
                    for b in 0..D {
                        l.0[a][b] -= vol * vij[a] * g[b];
                        mm.0[a][b] -= vol * xij[a] * g[b];
                    }
                }
                if let Some(ast) = &share_of {
                    let w = -vol * xij.dot(g);
                    let dpij = 0.5 * (ps.dp[i] + ps.dp[j]);
                    let fw = as_weight::<D, K>(ast, r, dpij, hbar);
                    share_num += w * fw;
                    share_den += w;
                    let mut e = [0.0; 6];
                    for (l, &(a, b)) in voigt.iter().enumerate() {
                        e[l] = xij[a] * xij[b] / r2(&xij);
                    }
                    for l in 0..nv {
                        for k in 0..nv {
                            let bk = if k < D { e[k] } else { 2.0 * e[k] };
                            gm[l][k] += w * bk * e[l];
                        }
                        phi[l] += w * fw * e[l];
                    }
                }
                if xsph_eps > 0.0 {
                    let rhobar = 0.5 * (rhoi + ps.rho[j]);
                    xs -= vij * (mj / rhobar * K::w::<D>(r, hbar));
                }
            }
            let mut as_share = T3::ZERO;
            if share_of.is_some() && share_den > 0.0 {
                match solve_small(nv, gm, phi) {
                    Some(a) => {
                        for (k, &(x, y)) in voigt.iter().enumerate() {
                            as_share.0[x][y] = a[k];
                            as_share.0[y][x] = a[k];
                        }
                    }
                    // too few directions for the tensor (a particle almost alone): the scalar share
                    None => {
                        for k in 0..D {
                            as_share.0[k][k] = share_num / share_den;
                        }
                    }
                }
            }
            let mut corr = T3::IDENTITY;
            if correct != Correction::Off {
                // Randles & Libersky (1996) / Bonet & Lok (1999) gradient correction:
                // L = L_raw M^-1 with M = sum_j V_j x_ji (x) grad W_ij, exact for linear fields
                if let Some(minv) = invert_block::<D>(&mm) {
                    for a in 0..D {
                        for b in 0..D {
                            corr.0[a][b] = minv.0[b][a];
                        }
                    }
                    let mut lc = T3::ZERO;
                    for a in 0..D {
                        for b in 0..D {
                            lc.0[a][b] = (0..D).map(|c| l.0[a][c] * minv.0[c][b]).sum();
                        }
                    }
                    l = lc;
                }
            }
            let hoop = G::hoop_rate(&xi, &vi, hi);
            let drho = if G::AXISYMMETRIC {
                // d rho/dt = -rho tr L, hoop rate included
                rhoi * drho - rhoi * hoop
            } else {
                drho
            };
            l.0[2][2] += hoop;
            let edot = l.sym();
            let omega = l.skew();
            let mat = &mats[ps.mat[i] as usize];
            let ds = if mat.strength.has_deviatoric() {
                edot.dev()
                    .scale(2.0 * mat.shear_modulus)
                    .add(&ps.s[i].jaumann(&omega))
            } else {
                Sym3::ZERO
            };
            *o = Rates {
                drho,
                ds,
                divv: l.trace(),
                visc_f: switch.factor(&l, ps.c[i], hi),
                inv_r: if G::AXISYMMETRIC {
                    // the inverse radius for which a uniform stress is in equilibrium with the
                    // pair sums of `forces`: (1/r) sum_j A_j |r_j| dW/dr (1.011/r on a regular
                    // lattice away from the axis), kept within [0, 2/r]
                    (kappa_sum / G::regularised_radius(&xi, hi))
                        .clamp(0.0, 2.0 * G::inv_radius(&xi, hi))
                } else {
                    0.0
                },
                xsph: xs * xsph_eps,
                corr,
                neighbours: count,
                as_share,
            };
        });
}

/// Solve the leading n x n system m a = rhs (Gauss elimination, partial pivoting); None when a
/// pivot is below 1e-9 of the largest diagonal entry.
fn solve_small(n: usize, mut m: [[f64; 6]; 6], mut rhs: [f64; 6]) -> Option<[f64; 6]> {
    let scale = (0..n).map(|k| m[k][k].abs()).fold(0.0, f64::max);
    for c in 0..n {
        let p = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if !(m[p][c].abs() > 1e-9 * scale) {
            return None;
        }
        m.swap(c, p);
        rhs.swap(c, p);
        for r in (c + 1)..n {
            let f = m[r][c] / m[c][c];
            for k in c..n {
                m[r][k] -= f * m[c][k];
            }
            rhs[r] -= f * rhs[c];
        }
    }
    let mut a = [0.0; 6];
    for c in (0..n).rev() {
        let v: f64 = rhs[c] - ((c + 1)..n).map(|k| m[c][k] * a[k]).sum::<f64>();
        a[c] = v / m[c][c];
    }
    Some(a)
}

/// Inverse of the leading D x D block of `m`, or None when it is near singular (a particle with
/// too few neighbours to correct).
pub fn invert_block<const D: usize>(m: &T3) -> Option<T3> {
    let a = &m.0;
    let mut o = T3::ZERO;
    match D {
        1 => {
            if a[0][0].abs() < 1e-3 {
                return None;
            }
            o.0[0][0] = 1.0 / a[0][0];
        }
        2 => {
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if det.abs() < 1e-3 {
                return None;
            }
            o.0[0][0] = a[1][1] / det;
            o.0[1][1] = a[0][0] / det;
            o.0[0][1] = -a[0][1] / det;
            o.0[1][0] = -a[1][0] / det;
        }
        _ => {
            let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
            if det.abs() < 1e-3 {
                return None;
            }
            for r in 0..3 {
                for c in 0..3 {
                    // cofactor transpose
                    let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
                    let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
                    o.0[r][c] = (a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1]) / det;
                }
            }
        }
    }
    Some(o)
}

/// Per-particle factors of the force pass's pair terms (scratch kept by the caller).
#[derive(Clone, Copy, Debug, Default)]
pub struct ForcePre {
    /// eta = rho times the geometry's volume weight (2 pi r in axisymmetry, else 1)
    pub eta: f64,
    /// p / (rho eta)
    pub p_r2: f64,
    /// S / (rho eta)
    pub s_r2: Sym3,
}

/// Output of the force pass for one particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Forces<const D: usize> {
    pub a: V<D>,
    pub de: f64,
    /// largest |mu_ij| seen (for the viscous time-step limit)
    pub mu_max: f64,
}

/// Force pass: momentum and energy (physics.md section 3) with artificial viscosity, heat and
/// stress (section 6). `rates` supplies div v and, in axisymmetry, the discrete 1/r (kappa).
/// Axisymmetry (ring masses m = 2 pi r rho A, eta = 2 pi r rho, after Petschek & Libersky 1993
/// and Garcia-Senz et al. 2009): the stress pair terms are m_j (sigma_i/(rho_i eta_j) +
/// sigma_j/(rho_j eta_i)) grad W, the exact adjoint of the velocity gradient of `rates` (sum_i
/// (m_i/rho_i) sigma_i : L_i is minus their power), plus the hoop force -sigma_tt kappa/rho e_r
/// and its work sigma_tt v_r kappa/rho. kappa -> 1/r away from the axis; next to it, it is what
/// keeps a uniform stress in equilibrium with the pair sums. The viscosity uses the mean eta.
/// Energy and axial momentum are conserved exactly. `corr` and `share` (the gradient correction
/// and the consistent artificial stress's share tensor) cover the ghosts too, mirrored.
#[allow(clippy::too_many_arguments)]
pub fn forces<const D: usize, G: Geometry<D>, K: Kernel>(
    ps: &Particles<D>,
    nl: &NeighbourList,
    rates: &[Rates<D>],
    diss: &Dissipation,
    corr: Option<&[T3]>,
    share: Option<&[T3]>,
    pre: &mut Vec<ForcePre>,
    out: &mut Vec<Forces<D>>,
) {
    let n = ps.n;
    out.resize(n, Forces::default());
    // per-particle factors of the pair terms, once per particle instead of once per pair (the
    // same expressions, so the same bits): eta, p/(rho eta), S/(rho eta); ghosts included
    pre.resize(ps.x.len(), ForcePre::default());
    pre.par_iter_mut()
        .with_min_len(1024)
        .enumerate()
        .for_each(|(k, o)| {
            let rho = ps.rho[k];
            let eta = rho * G::volume_weight(&ps.x[k]);
            *o = ForcePre {
                eta,
                p_r2: ps.p[k] / (rho * eta),
                s_r2: ps.s[k].scale(1.0 / (rho * eta)),
            };
        });
    let pre = &pre[..];
    let visc = diss.viscosity;
    // artificial heat coefficient q_i = g1 h c + g2 h^2 (|div v| - div v); ghosts take their source's
    let q_of = |k: usize| -> f64 {
        match diss.heat {
            Some(hc) => {
                let dv = rates[ps.owned_of(k)].divv;
                hc.g1 * ps.h[k] * ps.c[k] + hc.g2 * ps.h[k] * ps.h[k] * (dv.abs() - dv)
            }
            None => 0.0,
        }
    };
    // the viscosity switch factor; ghosts take their source's
    let switched = visc.switch != ViscositySwitch::None;
    let f_of = |k: usize| -> f64 { rates[ps.owned_of(k)].visc_f };
    out.par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, o)| {
            let xi = ps.x[i];
            let vi = ps.v[i];
            let hi = ps.h[i];
            let rhoi = ps.rho[i];
            let fi = if switched { f_of(i) } else { 1.0 };
            let ForcePre {
                eta: etai,
                p_r2: pi_r2,
                s_r2: si,
            } = pre[i];
            let ri = ps.r[i];
            let qi = q_of(i);
            let mut a = V::<D>::ZERO;
            let mut de = 0.0;
            let mut heat = 0.0;
            let mut mu_max: f64 = 0.0;
            for &j in nl.of(i) {
                let j = j as usize;
                let xij = xi - ps.x[j];
                let r2 = xij.norm2();
                // skin candidates of a Verlet list are skipped before anything is computed (the
                // viscosity's mu_max would see them)
                if r2 <= 0.0 || !within(K::SUPPORT, hi, ps.h[j], r2) {
                    continue;
                }
                let r = r2.sqrt();
                let hbar = 0.5 * (hi + ps.h[j]);
                let dw = K::dw::<D>(r, hbar);
                let g = xij * (dw / r);
                let vij = vi - ps.v[j];
                let mj = ps.m[j];
                let ForcePre {
                    eta: etaj,
                    p_r2: pj_r2,
                    s_r2: sj,
                } = pre[j];
                // axisymmetry: sigma_i/(rho_i eta_j) + sigma_j/(rho_j eta_i), the exact adjoint of
                // the velocity gradient of `rates` (volumes m_j/eta_j), so that the stress power
                // of the stress update is the work of these forces (energy) and no near-axis
                // mode is fed by a mismatch between them (which the form sigma_i/(rho_i eta_i) +
                // sigma_j/(rho_j eta_j) had: an elastic bar jetted along the axis)
                let (pi_r2, si, pj_r2, sj) = if G::AXISYMMETRIC {
                    let (fi, fj) = (etai / etaj, etaj / etai);
                    (pi_r2 * fi, si.scale(fi), pj_r2 * fj, sj.scale(fj))
                } else {
                    (pi_r2, si, pj_r2, sj)
                };
                let rhobar = 0.5 * (etai + etaj);
                let cbar = 0.5 * (ps.c[i] + ps.c[j]);
                let mut pij = pi_ij(&visc, xij, vij, hbar, cbar, rhobar);
                if switched && pij != 0.0 {
                    pij *= 0.5 * (fi + f_of(j));
                }
                if pij != 0.0 {
                    let mu = (hbar * vij.dot(xij) / (r2 + visc.eta * visc.eta * hbar * hbar)).abs();
                    mu_max = mu_max.max(mu);
                }
                if let Some(c) = corr {
                    // corrected SPH (Bonet & Lok 1999 eq. 40 form): the stress of each particle
                    // acts through its own corrected gradient, sum_j m_j (A_i C_i + A_j C_j) g
                    // with A = sigma/(rho eta); the pair force stays antisymmetric. Its work,
                    // -m_j v_ij . A_i C_i g, is sigma_i : L_i/rho_i with the corrected L.
                    let gi = c[i].mul_vec(g);
                    let gj = c[j].mul_vec(g);
                    for aa in 0..D {
                        let mut s = 0.0;
                        let mut wi = 0.0;
                        for bb in 0..D {
                            let ai = si.get(aa, bb) - if aa == bb { pi_r2 } else { 0.0 };
                            let aj = sj.get(aa, bb) - if aa == bb { pj_r2 } else { 0.0 };
                            s += ai * gi[bb] + aj * gj[bb];
                            wi += ai * gi[bb];
                        }
                        a[aa] += mj * s;
                        de -= mj * vij[aa] * wi;
                    }
                }
                // total stress over rho^2, sigma = -p I + S, plus viscosity and artificial stress
                // (only the dissipative and stabilising terms when the stress is corrected)
                let mut t = [[0.0; 3]; 3];
                let (sbar, pbar) = if corr.is_some() {
                    (0.0, 0.0)
                } else {
                    (1.0, pi_r2 + pj_r2)
                };
                for (aa, row) in t.iter_mut().enumerate().take(D) {
                    for (bb, x) in row.iter_mut().enumerate().take(D) {
                        *x = sbar * (si.get(aa, bb) + sj.get(aa, bb));
                    }
                    row[aa] -= pbar + pij;
                }
                // artificial stress (R_i + R_j) f^n, kept apart for its work term
                let mut rf = Sym3::ZERO;
                if let Some(ast) = diss.art_stress {
                    let rsum = ri.add(&ps.r[j]);
                    if rsum.0.iter().any(|&x| x != 0.0) {
                        let dpij = 0.5 * (ps.dp[i] + ps.dp[j]);
                        let mut fn_ = as_weight::<D, K>(&ast, r, dpij, hbar);
                        if let Some(sh) = share {
                            // less the pair's share of the continuum part, x.(A_i + A_j).x/(2 r^2)
                            let (ai, aj) = (&sh[i], &sh[j]);
                            let mut c = 0.0;
                            for a in 0..D {
                                for b in 0..D {
                                    c += xij[a] * xij[b] * (ai.0[a][b] + aj.0[a][b]);
                                }
                            }
                            fn_ -= 0.5 * c / r2;
                        }
                        rf = rsum.scale(fn_);
                        for (aa, row) in t.iter_mut().enumerate().take(D) {
                            for (bb, x) in row.iter_mut().enumerate().take(D) {
                                *x += rf.get(aa, bb);
                            }
                        }
                    }
                }
                let mut acc = V::<D>::ZERO;
                // work of the deviatoric and artificial stresses, the counterpart of their forces
                // (so that total energy is conserved): -m_j (S_i/(rho_i eta_i) + (R f^n)/2) : v_ij g
                let mut w = 0.0;
                for aa in 0..D {
                    let mut s = 0.0;
                    for bb in 0..D {
                        s += t[aa][bb] * g[bb];
                        w += (sbar * si.get(aa, bb) + 0.5 * rf.get(aa, bb)) * vij[aa] * g[bb];
                    }
                    acc[aa] = mj * s;
                }
                a += acc;
                if G::AXISYMMETRIC && corr.is_none() {
                    // the pressure work of the same L, p_i/rho_i^2 d rho_i/dt of `rates`
                    de += mj * pi_r2 * vij.dot(g) + 0.5 * mj * pij * vij.dot(g) - mj * w;
                } else {
                    de += 0.5 * mj * (pbar + pij) * vij.dot(g) - mj * w;
                }
                if diss.heat.is_some() {
                    let qbar = 0.5 * (qi + q_of(j));
                    heat += 2.0 * mj * qbar / (rhobar * (r2 + 0.01 * hbar * hbar))
                        * (ps.e[i] - ps.e[j])
                        * xij.dot(g);
                }
            }
            if G::AXISYMMETRIC {
                // -sigma_tt kappa/rho e_r, kappa the discrete 1/r of the pair sums, so that a
                // uniform stress is in equilibrium next to the axis too
                let inv_r = rates[i].inv_r;
                let sigma_tt = ps.s[i].0[2] - ps.p[i];
                a[0] -= sigma_tt / rhoi * inv_r;
                // hoop work sigma_thetatheta v_r/(rho r), the counterpart of the hoop force
                de += sigma_tt / rhoi * vi[0] * inv_r;
            }
            *o = Forces {
                a,
                de: de + heat,
                mu_max,
            };
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Axisymmetric, Cartesian};
    use crate::kernel::CubicSpline;
    use crate::material::library;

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
        let mut rr = Vec::new();
        let mut d = diss();
        d.viscosity.switch = sw;
        rates::<2, Cartesian, CubicSpline>(ps, nl, mats, &d, c, &mut rr);
        rr
    }

    fn diss() -> Dissipation {
        Dissipation {
            viscosity: Viscosity::default(),
            heat: Some(Heat { g1: 0.1, g2: 1.0 }),
            art_stress: None,
            xsph: 0.0,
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

    /// The momentum and energy sums conserve linear momentum and total energy exactly:
    /// sum m a = 0 and sum m (v.a + de) = 0 (Cartesian, with viscosity and heat).
    #[test]
    fn pair_sums_conserve_momentum_and_energy() {
        let (ps, mats) = cloud::<2>(&CLOUD4);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let rr = rates_for(&ps, &nl, &mats, Correction::Off, ViscositySwitch::None);
        let mut f = Vec::new();
        forces::<2, Cartesian, CubicSpline>(
            &ps,
            &nl,
            &rr,
            &diss(),
            None,
            None,
            &mut Vec::new(),
            &mut f,
        );
        assert!(f[0].a.norm() > 0.0);
        assert_conserved(&ps, &f);
    }

    /// Rate and force passes with the artificial stress (eps 0.3, n 4) of `form` added to `d`.
    fn art_stress_passes(
        ps: &Particles<2>,
        nl: &NeighbourList,
        mats: &[Material],
        mut d: Dissipation,
        form: ArtificialStressForm,
    ) -> (Vec<Rates<2>>, Vec<Forces<2>>) {
        d.art_stress = Some(ArtificialStress {
            eps: 0.3,
            n: 4.0,
            form,
        });
        let mut rr = Vec::new();
        rates::<2, Cartesian, CubicSpline>(ps, nl, mats, &d, Correction::Off, &mut rr);
        let sh: Vec<T3> = rr.iter().map(|r| r.as_share).collect();
        let share = (form == ArtificialStressForm::Consistent).then_some(&sh[..]);
        let mut f = Vec::new();
        forces::<2, Cartesian, CubicSpline>(ps, nl, &rr, &d, None, share, &mut Vec::new(), &mut f);
        (rr, f)
    }

    /// The artificial stress terms of both forms conserve momentum and energy too.
    #[test]
    fn artificial_stress_conserves_momentum_and_energy() {
        let (mut ps, mats) = cloud::<2>(&CLOUD4);
        for (k, r) in ps.r.iter_mut().enumerate() {
            *r = artificial_stress_tensor(0.3, -1e8 * k as f64, &ps.s[k], 2785.0);
        }
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        for form in [
            ArtificialStressForm::Consistent,
            ArtificialStressForm::Monaghan,
        ] {
            let (rr, f) = art_stress_passes(&ps, &nl, &mats, diss(), form);
            assert_eq!(
                rr[0].as_share != T3::ZERO,
                form == ArtificialStressForm::Consistent
            );
            assert_conserved(&ps, &f);
        }
    }

    /// A 9 x 9 lattice of spacings (sx, sy) about the origin (reference spacing dx = 1 mm, h =
    /// 1.2 dx) with R_xx = -1 + b x; returns the centre's share tensor and x-accelerations with
    /// the published and the consistent weight.
    fn lattice_art_stress(sx: f64, sy: f64, b: f64) -> (T3, [f64; 2], f64) {
        let (dx, rho) = (1e-3, 1000.0);
        let mut ps = Particles::<2>::default();
        for iy in -4..=4 {
            for ix in -4..=4 {
                let x = V([ix as f64 * sx, iy as f64 * sy]);
                ps.x.push(x);
                ps.v.push(V::ZERO);
                ps.m.push(rho * sx * sy);
                ps.rho.push(rho);
                ps.e.push(0.0);
                ps.p.push(0.0);
                ps.c.push(50.0);
                ps.h.push(1.2 * dx);
                ps.s.push(Sym3::ZERO);
                ps.r.push(Sym3::diag(-1.0 + b * x[0], 0.0, 0.0));
                ps.dp.push(dx);
                ps.mat.push(0);
                ps.body.push(0);
            }
        }
        ps.n = ps.x.len();
        let mats = vec![library::find("aluminium").unwrap()];
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let centre = 40;
        let mut ax = [0.0; 2];
        let mut share = T3::ZERO;
        let mut ay = 0.0f64;
        for (k, form) in [
            ArtificialStressForm::Monaghan,
            ArtificialStressForm::Consistent,
        ]
        .into_iter()
        .enumerate()
        {
            let mut d = diss();
            d.viscosity.alpha = 0.0;
            d.viscosity.beta = 0.0;
            d.heat = None;
            let (rr, f) = art_stress_passes(&ps, &nl, &mats, d, form);
            if form == ArtificialStressForm::Consistent {
                share = rr[centre].as_share;
            }
            ay = ay.max(f[centre].a[1].abs());
            ax[k] = f[centre].a[0];
        }
        (share, ax, ay)
    }

    /// The continuum part of the artificial stress on a square lattice (cubic spline, h = 1.2
    /// dx): for R_xx = b x the published weight f^n gives a_x = phi M rho b with phi = sum f^n
    /// x^2 |W'|/r / sum x^2 |W'|/r = 0.503916 and M = 0.990793 (summed by hand over the 9 x 9
    /// lattice, in Python), i.e. it acts as a stress -phi eps sigma+ and weakens tension by 15 %
    /// at eps = 0.3; the consistent weight (share tensor phi I here) leaves no force.
    #[test]
    fn consistent_artificial_stress_has_no_continuum_part() {
        let (rho, b) = (1000.0, 1e3);
        let (a, ax, ay) = lattice_art_stress(1e-3, 1e-3, b);
        for (k, l, v) in [(0, 0, 0.503916), (1, 1, 0.503916), (0, 1, 0.0)] {
            assert!((a.0[k][l] - v).abs() < 2e-6, "share {a:?}");
        }
        let phi_rho_b = 0.503916 * 0.990793 * rho * b;
        assert!(ay < 1e-9 * phi_rho_b);
        assert!((ax[0] - phi_rho_b).abs() < 1e-5 * phi_rho_b, "{}", ax[0]);
        assert!(ax[1].abs() < 1e-9 * phi_rho_b, "{}", ax[1]);
    }

    /// A lattice stretched 5 % along x and squeezed 2 % along y (a fibre in tension): f^n falls
    /// along the stretch, the share tensor is anisotropic (A_xx < A_yy), and the consistent
    /// weight still leaves no continuum force, where one scalar share could not.
    #[test]
    fn consistent_share_follows_a_stretched_neighbourhood() {
        let (a, ax, ay) = lattice_art_stress(1.05e-3, 0.98e-3, 1e3);
        assert!(a.0[0][0] < 0.9 * a.0[1][1], "share {a:?}");
        assert!(a.0[0][1].abs() < 1e-12, "share {a:?}");
        assert!(ax[0] > 0.0);
        assert!(
            ax[1].abs() < 1e-9 * ax[0] && ay < 1e-9 * ax[0],
            "{ax:?} {ay}"
        );
    }

    /// Balsara factor by hand (c = 1, h = 1, so the floor is 1e-4): compression gives
    /// |div|/(|div| + 1e-4), rigid rotation 0, a mixed gradient |div|/(|div| + |curl| + 1e-4).
    #[test]
    fn balsara_factor_by_hand() {
        let t = |r: [[f64; 3]; 3]| T3(r);
        let sw = ViscositySwitch::Balsara;
        let comp = t([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.0]]);
        assert!((sw.factor(&comp, 1.0, 1.0) - 2.0 / 2.0001).abs() < 1e-15);
        let rot = t([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
        assert_eq!(sw.factor(&rot, 1.0, 1.0), 0.0);
        // div = -1 (hoop rate included), curl_z = 1 - (-1) = 2
        let mixed = t([[-0.5, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -0.5]]);
        assert!((sw.factor(&mixed, 1.0, 1.0) - 1.0 / 3.0001).abs() < 1e-15);
        // a 3D rotation about x: curl_x = l_zy - l_yz = 2
        let rx = t([[-2.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]);
        assert!((sw.factor(&rx, 1.0, 1.0) - 2.0 / 4.0001).abs() < 1e-15);
        assert_eq!(ViscositySwitch::None.factor(&rot, 1.0, 1.0), 1.0);
    }

    /// The Balsara switch in the passes: with the corrected velocity gradient (exact for linear
    /// fields) a rigid rotation gives f = 0 at every particle, and rotation plus compression
    /// (div v = -1e5/s, curl v = 2e5/s) gives f = 1e5/(3e5 + 1e-4 c/h), which scales every pair's
    /// Pi_ij: with no stress the accelerations are f times those without the switch, and the
    /// sums still conserve momentum and energy.
    #[test]
    fn balsara_switch_in_the_passes() {
        let (mut ps, mats) = cloud::<2>(&CLOUD4);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let mut d = diss();
        d.heat = None;
        let field = |ps: &mut Particles<2>, w: f64, c: f64| {
            for k in 0..ps.n {
                let x = ps.x[k];
                ps.v[k] = V::from_slice(&[-w * x[1] + c * x[0], w * x[0] + c * x[1]]);
                ps.p[k] = 0.0;
                ps.s[k] = Sym3::ZERO;
            }
        };
        let run = |sw: ViscositySwitch, ps: &Particles<2>| {
            let mut d = d;
            d.viscosity.switch = sw;
            let mut rr = Vec::new();
            rates::<2, Cartesian, CubicSpline>(
                ps,
                &nl,
                &mats,
                &d,
                Correction::VelocityGradient,
                &mut rr,
            );
            let mut f = Vec::new();
            forces::<2, Cartesian, CubicSpline>(
                ps,
                &nl,
                &rr,
                &d,
                None,
                None,
                &mut Vec::new(),
                &mut f,
            );
            (rr, f)
        };
        field(&mut ps, 1e5, 0.0);
        let (rr, _) = run(ViscositySwitch::Balsara, &ps);
        assert!(rr.iter().all(|r| r.visc_f.abs() < 1e-9), "{}", rr[0].visc_f);
        field(&mut ps, 1e5, -0.5e5);
        let (_, plain) = run(ViscositySwitch::None, &ps);
        let (rr, switched) = run(ViscositySwitch::Balsara, &ps);
        let want = 1e5 / (3e5 + 1e-4 * 5000.0 / 1.3e-3);
        for k in 0..ps.n {
            assert!(
                (rr[k].visc_f - want).abs() < 1e-9,
                "{} {want}",
                rr[k].visc_f
            );
            assert!(plain[k].a.norm() > 0.0);
            let diff = (switched[k].a - plain[k].a * want).norm();
            assert!(diff < 1e-8 * plain[k].a.norm(), "{k}: {diff}");
        }
        assert_conserved(&ps, &switched);
    }

    /// With the full correction the pair sums still conserve momentum and energy exactly
    /// (the pair force (A_i C_i + A_j C_j) g is antisymmetric, its work is booked at i).
    #[test]
    fn corrected_sums_conserve_momentum_and_energy() {
        let (ps, mats) = cloud::<2>(&[
            [0.0, 0.0],
            [1e-3, 0.2e-3],
            [0.4e-3, 1.1e-3],
            [1.3e-3, 1.2e-3],
            [2.1e-3, 0.3e-3],
        ]);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let rr = rates_for(&ps, &nl, &mats, Correction::Full, ViscositySwitch::None);
        let corr: Vec<T3> = rr.iter().map(|r| r.corr).collect();
        assert!(
            corr.iter().any(|c| (c.0[0][0] - 1.0).abs() > 0.1),
            "no correction"
        );
        let mut f = Vec::new();
        forces::<2, Cartesian, CubicSpline>(
            &ps,
            &nl,
            &rr,
            &diss(),
            Some(&corr),
            None,
            &mut Vec::new(),
            &mut f,
        );
        let mut f0 = Vec::new();
        forces::<2, Cartesian, CubicSpline>(
            &ps,
            &nl,
            &rr,
            &diss(),
            None,
            None,
            &mut Vec::new(),
            &mut f0,
        );
        assert!(
            (f[0].a - f0[0].a).norm() > 1e-3 * f0[0].a.norm(),
            "correction unused"
        );
        assert_conserved(&ps, &f);
    }

    /// A linear velocity field v = A x on a small lattice with free edges: with the full
    /// correction every particle, corner included, gets the stress work de = sigma : A / rho
    /// (exact for linear fields); without it the corner does not.
    #[test]
    fn corrected_work_is_exact_for_linear_velocity() {
        let dx = 1e-3;
        let mut pos = Vec::new();
        for j in 0..5 {
            for i in 0..5 {
                pos.push([i as f64 * dx, j as f64 * dx]);
            }
        }
        let (mut ps, mats) = cloud::<2>(&pos);
        let a = [[30.0, -12.0], [7.0, -20.0]];
        for k in 0..ps.n {
            let x = ps.x[k];
            ps.v[k] = V([
                a[0][0] * x[0] + a[0][1] * x[1],
                a[1][0] * x[0] + a[1][1] * x[1],
            ]);
            ps.m[k] = 2785.0 * dx * dx;
            ps.rho[k] = 2785.0;
        }
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let quiet = Dissipation {
            viscosity: Viscosity {
                alpha: 0.0,
                beta: 0.0,
                ..Viscosity::default()
            },
            heat: None,
            art_stress: None,
            xsph: 0.0,
        };
        let work = |k: usize| {
            let (s, p) = (ps.s[k], ps.p[k]);
            ((s.get(0, 0) - p) * a[0][0]
                + s.get(0, 1) * (a[0][1] + a[1][0])
                + (s.get(1, 1) - p) * a[1][1])
                / ps.rho[k]
        };
        let rr = rates_for(&ps, &nl, &mats, Correction::Full, ViscositySwitch::None);
        let corr: Vec<T3> = rr.iter().map(|r| r.corr).collect();
        let mut f = Vec::new();
        forces::<2, Cartesian, CubicSpline>(
            &ps,
            &nl,
            &rr,
            &quiet,
            Some(&corr),
            None,
            &mut Vec::new(),
            &mut f,
        );
        for k in 0..ps.n {
            let want = work(k);
            assert!(
                (f[k].de - want).abs() < 1e-9 * want.abs(),
                "{k}: {} {want}",
                f[k].de
            );
        }
        // the uncorrected sums miss at the corner (half its neighbourhood is empty)
        let r0 = rates_for(&ps, &nl, &mats, Correction::Off, ViscositySwitch::None);
        let mut f0 = Vec::new();
        forces::<2, Cartesian, CubicSpline>(
            &ps,
            &nl,
            &r0,
            &quiet,
            None,
            None,
            &mut Vec::new(),
            &mut f0,
        );
        assert!((f0[0].de - work(0)).abs() > 0.1 * work(0).abs());
    }

    /// Two particles in 1D by hand: d rho_1/dt = m_2 v_12 dW/dx and the pressure force.
    #[test]
    fn two_particles_by_hand() {
        let mut ps = Particles::<1> {
            n: 2,
            ..Default::default()
        };
        let mut al = library::find("aluminium-hydro").unwrap();
        al.strength = crate::material::Strength::Hydro;
        for (x, v, p) in [(0.0, 1.0, 2e8), (1e-3, -1.0, 1e8)] {
            ps.x.push(V([x]));
            ps.v.push(V([v]));
            ps.m.push(2.0);
            ps.rho.push(2785.0);
            ps.e.push(0.0);
            ps.p.push(p);
            ps.c.push(5000.0);
            ps.h.push(1e-3);
            ps.s.push(Sym3::ZERO);
            ps.r.push(Sym3::ZERO);
            ps.dp.push(1e-3);
            ps.mat.push(0);
            ps.body.push(0);
        }
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, 2, 2.0);
        let mut r = Vec::new();
        rates::<1, Cartesian, CubicSpline>(&ps, &nl, &[al], &diss(), Correction::Off, &mut r);
        // cubic spline 1D at q = 1: dW/dr = (1/h^2)(-1/2); grad_1 W_12 = x_12/r dW/dr = +1/(2h^2)
        let g = 0.5 / (1e-3f64 * 1e-3);
        assert!((r[0].drho - 2.0 * 2.0 * g).abs() < 1e-9 * 4.0 * g);
        let d = Dissipation {
            viscosity: Viscosity {
                alpha: 0.0,
                beta: 0.0,
                ..Viscosity::default()
            },
            heat: None,
            art_stress: None,
            xsph: 0.0,
        };
        let mut f = Vec::new();
        forces::<1, Cartesian, CubicSpline>(&ps, &nl, &r, &d, None, None, &mut Vec::new(), &mut f);
        // a_1 = -m_2 (p_1 + p_2)/rho^2 g; de_1 = 1/2 m_2 (p_1 + p_2)/rho^2 v_12 g
        let k = 2.0 * 3e8 / (2785.0f64 * 2785.0);
        assert!((f[0].a[0] + k * g).abs() < 1e-9 * k * g);
        assert!((f[0].de - 0.5 * k * 2.0 * g).abs() < 1e-9 * k * g);
    }

    /// Mirror ghosts of the axis r = 0 for `ps`, then the rate and force passes (axisymmetric,
    /// all-pair lists, viscosity and heat).
    fn axis_passes(ps: &mut Particles<2>, mats: &[Material]) -> Vec<Forces<2>> {
        use crate::boundary::{Plane, Slip, WallKind};
        let axis = Plane {
            point: V([0.0, 0.0]),
            normal: V([1.0, 0.0]),
            kind: WallKind::Ghost,
            slip: Slip::Free,
            repulsion: None,
            is_wall: false,
        };
        crate::ghosts::make(ps, &[axis], 2.0, 0.0);
        let nl = crate::neighbours::all_pair(&ps.x, &ps.h, ps.n, 2.0);
        let mut r = Vec::new();
        rates::<2, Axisymmetric, CubicSpline>(ps, &nl, mats, &diss(), Correction::Off, &mut r);
        let mut f = Vec::new();
        forces::<2, Axisymmetric, CubicSpline>(
            ps,
            &nl,
            &r,
            &diss(),
            None,
            None,
            &mut Vec::new(),
            &mut f,
        );
        f
    }

    /// Axisymmetry: a uniform stress state is in equilibrium next to the axis too (the hoop
    /// force uses the discrete 1/r of the pair sums).
    #[test]
    fn axisymmetric_uniform_stress_is_in_equilibrium() {
        let dx = 1e-3;
        let mut pos = Vec::new();
        for i in 0..8 {
            for j in 0..12 {
                pos.push([(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx]);
            }
        }
        let (mut ps, mats) = cloud::<2>(&pos);
        for i in 0..ps.n {
            ps.v[i] = V::ZERO;
            ps.p[i] = 1e8;
            ps.s[i] = Sym3::ZERO;
            ps.rho[i] = 2785.0;
            ps.m[i] = 2785.0 * dx * dx * Axisymmetric::volume_weight(&ps.x[i]);
        }
        let f = axis_passes(&mut ps, &mats);
        // interior particles (two spacings from the free ends and the outer radius)
        let scale = 1e8 / (2785.0 * dx);
        for i in 0..ps.n {
            let (x, z) = (ps.x[i][0], ps.x[i][1]);
            if x < 5.0 * dx && z > 3.0 * dx && z < 9.0 * dx {
                assert!(
                    f[i].a[0].abs() < 1e-9 * scale,
                    "a_r {} at r = {x}",
                    f[i].a[0]
                );
                assert!(
                    f[i].a[1].abs() < 1e-9 * scale,
                    "a_z {} at r = {x}",
                    f[i].a[1]
                );
            }
        }
    }

    /// Axisymmetry: the pair sums with the axis's mirror ghosts, viscosity and heat conserve
    /// axial momentum and total energy exactly, sum m a_z = 0 and sum m (v.a + de) = 0 over the
    /// owned particles (the pair force is the adjoint of L, the hoop force and work share kappa).
    #[test]
    fn axisymmetric_sums_conserve_axial_momentum_and_energy() {
        let (mut ps, mats) = cloud::<2>(&[
            [0.3e-3, 0.0],
            [1.1e-3, 0.2e-3],
            [0.5e-3, 1.1e-3],
            [1.6e-3, 1.2e-3],
            [0.2e-3, 2.0e-3],
        ]);
        for i in 0..ps.n {
            ps.m[i] = ps.rho[i] * 1e-6 * Axisymmetric::volume_weight(&ps.x[i]);
        }
        let f = axis_passes(&mut ps, &mats);
        assert!(ps.x.len() > ps.n);
        let (mut pz, mut pe, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..ps.n {
            pz += ps.m[i] * f[i].a[1];
            pe += ps.m[i] * (ps.v[i].dot(f[i].a) + f[i].de);
            scale += ps.m[i] * (ps.v[i].norm() * f[i].a.norm() + f[i].de.abs());
        }
        assert!(scale > 0.0 && f[0].a.norm() > 0.0);
        assert!(
            pz.abs() < 1e-12 * scale,
            "axial momentum rate {pz} of {scale}"
        );
        assert!(pe.abs() < 1e-12 * scale, "energy rate {pe} of {scale}");
    }

    #[test]
    fn block_inverse() {
        let m = T3([[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]]);
        let inv = invert_block::<3>(&m).unwrap();
        for r in 0..3 {
            for c in 0..3 {
                let p: f64 = (0..3).map(|k| m.0[r][k] * inv.0[k][c]).sum();
                assert!((p - if r == c { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        let inv2 = invert_block::<2>(&m).unwrap();
        assert!((inv2.0[0][0] - 3.0 / 5.0).abs() < 1e-15);
        assert!((inv2.0[0][1] + 1.0 / 5.0).abs() < 1e-15);
        assert!(invert_block::<1>(&T3::ZERO).is_none());
    }

    #[test]
    fn viscosity_by_hand() {
        let v = Viscosity::default();
        // approaching pair along x: x_ij = (1,0), v_ij = (-2,0), h = 1, c = 3, rho = 2
        let p = pi_ij(&v, V([1.0, 0.0]), V([-2.0, 0.0]), 1.0, 3.0, 2.0);
        let mu = -2.0 / (1.0 + 0.01);
        let want = (-3.0 * mu + mu * mu) / 2.0; // alpha = 1, cbar = 3
        assert!((p - want).abs() < 1e-14);
        // receding pair: zero
        assert_eq!(pi_ij(&v, V([1.0, 0.0]), V([2.0, 0.0]), 1.0, 3.0, 2.0), 0.0);
    }

    #[test]
    fn artificial_stress_only_in_tension() {
        // uniaxial tension sigma_xx = 3 (p = -1, S = diag(2,-1,-1)): principal sigma = (3, 0, 0)
        let r = artificial_stress_tensor(0.3, -1.0, &Sym3::diag(2.0, -1.0, -1.0), 2.0);
        assert!((r.0[0] + 0.3 * 3.0 / 4.0).abs() < 1e-14);
        assert_eq!(r.0[1], 0.0);
        // compression: no artificial stress
        let r = artificial_stress_tensor(0.3, 5.0, &Sym3::ZERO, 2.0);
        assert!(r.0.iter().all(|&x| x == 0.0));
        // rotated tension: pure shear tau gives principal +tau, -tau at 45 degrees
        let r = artificial_stress_tensor(0.3, 0.0, &Sym3([0.0, 0.0, 0.0, 1.0, 0.0, 0.0]), 1.0);
        // R = -0.3 * 1 * n n^T with n = (1,1)/sqrt2: R_xx = R_yy = R_xy = -0.15
        for k in [0, 1, 3] {
            assert!((r.0[k] + 0.15).abs() < 1e-12, "{r:?}");
        }
    }
}
