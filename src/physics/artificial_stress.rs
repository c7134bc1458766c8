//! Artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001) against the tensile
//! instability, with the published pair weight f^n or the consistent weight (f^n less its share
//! of the neighbourhood's second moment; docs/physics.md, "Artificial stress").

use crate::geometry::{from_eigen, Sym3, T3, V};
use crate::kernel::Kernel;

/// Artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialStress {
    pub eps: f64,
    pub n: f64,
    pub form: ArtificialStressForm,
}

/// The pair weight of the artificial stress (docs/physics.md, "Artificial stress").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArtificialStressForm {
    /// f^n as published (Monaghan 2000, Gray et al. 2001). Its continuum part acts like a
    /// stress -phi eps sigma+ (phi = 0.50 on a square lattice with h = 1.2 dx): tension is
    /// transmitted 15 % weaker at eps = 0.3, which lengthens the oscillating plate's period
    #[default]
    Monaghan,
    /// f^n - x_ij.(A_i + A_j).x_ij/(2 r^2), A the share tensor of f^n in the second moment of
    /// the particle's neighbourhood (`RateTensors::share`): the continuum part is removed, also in
    /// a stretched neighbourhood, so a smooth tension field is transmitted in full, while a pair
    /// closer than its neighbours is still pushed apart. For elastic dynamics (with n = 8: only the slope of f^n resists the tensile
    /// instability); in large plastic flow it orders the particles less well
    Consistent,
}

/// f^n with f = W(r)/W(dp) (Monaghan 2000 eq. 4.6).
#[inline(always)]
pub fn as_weight<const D: usize, K: Kernel>(
    ast: &ArtificialStress,
    r: f64,
    dp: f64,
    hbar: f64,
) -> f64 {
    let f = K::w::<D>(r, hbar) / K::w::<D>(dp, hbar);
    if ast.n == 4.0 {
        let f2 = f * f;
        f2 * f2
    } else {
        f.powf(ast.n)
    }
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

/// Solve the leading n x n system m a = rhs (Gauss elimination, partial pivoting); None when a
/// pivot is below 1e-9 of the largest diagonal entry.
pub fn solve_small(n: usize, mut m: [[f64; 6]; 6], mut rhs: [f64; 6]) -> Option<[f64; 6]> {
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

/// The pair weight of the artificial stress: f^n, less x.(A_i + A_j).x/(2 r^2) with the share
/// tensors `share` = (A_i, A_j) of the consistent form.
#[inline(always)]
pub fn pair_weight<const D: usize, K: Kernel>(
    ast: &ArtificialStress,
    r: f64,
    dpij: f64,
    hbar: f64,
    xij: V<D>,
    r2: f64,
    share: Option<(&T3, &T3)>,
) -> f64 {
    let mut fn_ = as_weight::<D, K>(ast, r, dpij, hbar);
    if let Some((ai, aj)) = share {
        // less the pair's share of the continuum part, x.(A_i + A_j).x/(2 r^2)
        let mut c = 0.0;
        for a in 0..D {
            for b in 0..D {
                c += xij[a] * xij[b] * (ai.0[a][b] + aj.0[a][b]);
            }
        }
        fn_ -= 0.5 * c / r2;
    }
    fn_
}

/// The Voigt pairs of D dimensions (the unknowns of the share tensor).
#[inline(always)]
const fn voigt(d: usize) -> &'static [(usize, usize)] {
    match d {
        1 => &[(0, 0)],
        2 => &[(0, 0), (1, 1), (0, 1)],
        _ => &[(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)],
    }
}

/// The moments of a neighbourhood from which the consistent form's share tensor A is solved:
/// gm[l][k] = sum w b_k e_l, phi[l] = sum w f^n e_l (w = V r |W'|, e_l = n_a n_b over the Voigt
/// pairs, b_k the same with the off-diagonal doubled), so that
/// sum_j V_j (f^n - x_ij.A.x_ij/r^2) x_ij (x) x_ij |W'|/r = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShareMoments {
    gm: [[f64; 6]; 6],
    phi: [f64; 6],
    num: f64,
    den: f64,
}

impl ShareMoments {
    /// Add the pair (volume `vol` of j, x_ij, grad W, r^2, r, mean spacing, h_bar).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn add<const D: usize, K: Kernel>(
        &mut self,
        ast: &ArtificialStress,
        vol: f64,
        xij: V<D>,
        g: V<D>,
        r2: f64,
        r: f64,
        dpij: f64,
        hbar: f64,
    ) {
        let voigt = voigt(D);
        let nv = voigt.len();
        let w = -vol * xij.dot(g);
        let fw = as_weight::<D, K>(ast, r, dpij, hbar);
        self.num += w * fw;
        self.den += w;
        let mut e = [0.0; 6];
        for (l, &(a, b)) in voigt.iter().enumerate() {
            e[l] = xij[a] * xij[b] / r2;
        }
        for l in 0..nv {
            for k in 0..nv {
                let bk = if k < D { e[k] } else { 2.0 * e[k] };
                self.gm[l][k] += w * bk * e[l];
            }
            self.phi[l] += w * fw * e[l];
        }
    }

    /// The share tensor A (zero for a particle without neighbours).
    pub fn solve<const D: usize>(&self) -> T3 {
        let voigt = voigt(D);
        let mut as_share = T3::ZERO;
        if self.den > 0.0 {
            match solve_small(voigt.len(), self.gm, self.phi) {
                Some(a) => {
                    for (k, &(x, y)) in voigt.iter().enumerate() {
                        as_share.0[x][y] = a[k];
                        as_share.0[y][x] = a[k];
                    }
                }
                // too few directions for the tensor (a particle almost alone): the scalar share
                None => {
                    for k in 0..D {
                        as_share.0[k][k] = self.num / self.den;
                    }
                }
            }
        }
        as_share
    }
}
