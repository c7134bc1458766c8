//! Rung `kernels`: every smoothing kernel integrates to 1 and the lattice sum of its gradient
//! vanishes, in 1D, 2D and 3D (exact properties of a normalised, even kernel).

use super::{Check, RungResult};
use crate::kernel;
use std::path::Path;

pub(super) fn kernels(_quick: bool, _out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let mut rows = Vec::new();
    let mut worst_g: f64 = 0.0;
    for (label, integral, grad) in kernel::integral_checks() {
        worst_g = worst_g.max(grad.abs());
        rows.push(RungResult::new(
            "kernels",
            &format!("{label}: integral of W"),
            integral,
            1.0,
            1e-6,
            "-",
            Check::Within,
        ));
    }
    rows.push(RungResult::new(
        "kernels",
        "max |lattice sum of grad W| (all kernels, 1-3D)",
        worst_g,
        0.0,
        1e-10,
        "1/m",
        Check::AtMost,
    ));
    Ok(rows)
}
