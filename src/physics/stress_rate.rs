//! The Jaumann stress rate of hypoelastic solids (physics.md, "Deviatoric stress"):
//! dS/dt = 2G (edot - tr(edot)/3 I) + S Omega^T + Omega S.

use crate::geometry::{Sym3, T3};

/// dS/dt from the strain rate `edot`, the spin `omega`, the stress `s` and the shear modulus.
#[inline(always)]
pub fn jaumann(edot: &Sym3, omega: &T3, s: &Sym3, shear_modulus: f64) -> Sym3 {
    edot.dev().scale(2.0 * shear_modulus).add(&s.jaumann(omega))
}
