//! XSPH (Monaghan 1989): particles move with the velocity smoothed over their neighbours,
//! dx/dt = v_i - eps sum_j (m_j/rho_bar) v_ij W_ij.

use crate::geometry::V;
use crate::kernel::Kernel;

/// The pair's (m_j/rho_bar) v_ij W_ij, subtracted from the particle's correction.
#[inline(always)]
pub fn pair_term<const D: usize, K: Kernel>(
    vij: V<D>,
    mj: f64,
    rhobar: f64,
    r: f64,
    hbar: f64,
) -> V<D> {
    vij * (mj / rhobar * K::w::<D>(r, hbar))
}
