//! The SPH equations, one file per term (docs/physics.md), composed statically in the two pair
//! passes (`rate_pass`, `force_pass`) with no dispatch per pair. Every loop gathers per particle
//! over its in-range pairs (`neighbours::pairs`): no shared writes, no atomics, the same result
//! whatever the thread count.

pub mod artificial_stress;
pub mod correction;
pub mod density;
pub mod force_pass;
pub mod heat;
pub mod rate_pass;
pub mod stress_rate;
pub mod viscosity;
pub mod xsph;

pub use artificial_stress::{artificial_stress_tensor, ArtificialStress, ArtificialStressForm};
pub use correction::{invert_block, Correction};
pub use density::summation_density;
pub use force_pass::{forces, forces_tiled, ForcePre, ForceScratch, Forces, Payload};
pub use heat::Heat;
pub use rate_pass::{rates, RateTensors, Rates};
pub use viscosity::{pi_ij, Viscosity, ViscositySwitch};

/// The numerical options the passes need.
#[derive(Clone, Copy, Debug)]
pub struct Dissipation {
    pub viscosity: Viscosity,
    pub heat: Option<Heat>,
    pub art_stress: Option<ArtificialStress>,
    pub xsph: f64,
    /// the axial pair force across the axis of an axisymmetric run
    pub axis: AxisForce,
}

/// The axial pair force of a pair across the axis of an (r, z) run (the scenario's
/// `axis_force`; docs/physics.md, "Axisymmetric (r, z)").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxisForce {
    /// the exact adjoint of the velocity gradient: ring weights |r|, energy from sigma : L
    #[default]
    Adjoint,
    /// the axial row with signed ring weights r across the axis (a consistent divergence of
    /// r sigma there), its extra work shared into the two particles' internal energies
    Consistent,
}

#[cfg(test)]
mod tests;
