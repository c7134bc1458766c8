//! Monaghan (1992) artificial viscosity and the Balsara (1995) switch (docs/physics.md,
//! "Artificial viscosity").

use crate::geometry::{T3, V};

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

/// Monaghan (1992) mu_ij = h v_ij.x_ij/(r^2 + eta^2 h^2) of an approaching pair (Liu & Liu 2003
/// eq. 4.67); None for a receding pair. Computed once per pair: the viscosity and the viscous
/// time-step limit read the same value.
#[inline(always)]
pub fn mu_ij<const D: usize>(
    visc: &Viscosity,
    xij: V<D>,
    vij: V<D>,
    r2: f64,
    hbar: f64,
) -> Option<f64> {
    let vx = vij.dot(xij);
    if vx >= 0.0 {
        return None;
    }
    Some(hbar * vx / (r2 + visc.eta * visc.eta * hbar * hbar))
}

/// Pi_ij = (-alpha c_bar mu + beta mu^2)/rho_bar for an approaching pair's mu (Monaghan 1992).
#[inline(always)]
pub fn pi_of_mu(visc: &Viscosity, mu: f64, cbar: f64, rhobar: f64) -> f64 {
    (-visc.alpha * cbar * mu + visc.beta * mu * mu) / rhobar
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
    mu_ij(visc, xij, vij, xij.norm2(), hbar).map_or(0.0, |mu| pi_of_mu(visc, mu, cbar, rhobar))
}
