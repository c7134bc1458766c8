//! Artificial heat (Liu & Liu 2003 eq. 4.74, after Fulk 1994 / Noh 1987): a conduction of the
//! specific internal energy between neighbours of the same material (the contact of two
//! materials is not conducted across: e jumps there at equal pressure), q_i = g1 h c +
//! g2 h^2 (|div v| - div v).

use crate::geometry::V;

/// Artificial heat (Liu & Liu 2003 eq. 4.74, after Fulk 1994 / Noh 1987).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heat {
    pub g1: f64,
    pub g2: f64,
}

impl Heat {
    /// The coefficient q of one particle from its h, c and div v.
    #[inline(always)]
    pub fn coefficient(&self, h: f64, c: f64, divv: f64) -> f64 {
        self.g1 * h * c + self.g2 * h * h * (divv.abs() - divv)
    }
}

/// The pair's contribution to de_i/dt: 2 m_j q_bar/(rho_bar (r^2 + 0.01 h_bar^2)) (e_i - e_j)
/// x_ij . grad W.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_term<const D: usize>(
    mj: f64,
    qbar: f64,
    rhobar: f64,
    r2: f64,
    hbar: f64,
    ei: f64,
    ej: f64,
    xij: V<D>,
    g: V<D>,
) -> f64 {
    2.0 * mj * qbar / (rhobar * (r2 + 0.01 * hbar * hbar)) * (ei - ej) * xij.dot(g)
}
