//! Kernel gradient correction (Randles & Libersky 1996; Bonet & Lok 1999): the matrix
//! M = sum_j V_j x_ji (x) grad W_ij and its inverse.

use crate::geometry::T3;

/// Kernel gradient correction (Randles & Libersky 1996; Bonet & Lok 1999).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Correction {
    #[default]
    Off,
    /// the velocity gradient only: linear velocity fields give the exact strain rate
    VelocityGradient,
    /// also the stress terms of momentum and energy, with the same corrected gradients
    Full,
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
