//! The one layer of global reductions. Every figure that combines all particles (h max and
//! min, the time step, the fault search, wall and contact power, energies and momentum) is
//! reduced locally, in a fixed order or by an exact min/max, and then across processes through
//! `Reduce`. One process is `Local`, the identity; an MPI back end is one more implementation.

/// Reductions across the processes of a run.
pub trait Reduce: Send + Sync {
    /// the largest of every process's value (exact in any order)
    fn max(&self, local: f64) -> f64;
    /// the smallest of every process's value (exact in any order)
    fn min(&self, local: f64) -> f64;
    /// the sum of every process's partial sums, in process order
    fn sum(&self, local: f64) -> f64;
}

/// A run in one process.
#[derive(Clone, Copy, Debug, Default)]
pub struct Local;

impl Reduce for Local {
    #[inline]
    fn max(&self, local: f64) -> f64 {
        local
    }
    #[inline]
    fn min(&self, local: f64) -> f64 {
        local
    }
    #[inline]
    fn sum(&self, local: f64) -> f64 {
        local
    }
}

/// The largest value (0 for none; NaN is ignored, as by `f64::max`).
#[inline]
pub fn max_of(xs: &[f64]) -> f64 {
    xs.iter().cloned().fold(0.0, f64::max)
}

/// The smallest value (infinity for none).
#[inline]
pub fn min_of(xs: &[f64]) -> f64 {
    xs.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// A sum in index order (the same bits for any thread count).
#[inline]
pub fn sum_ordered(xs: impl Iterator<Item = f64>) -> f64 {
    xs.sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_reductions_by_hand() {
        let xs = [3.0, -1.0, f64::NAN, 7.5];
        assert_eq!(Local.max(max_of(&xs)), 7.5);
        assert_eq!(Local.min(min_of(&xs)), -1.0);
        assert_eq!(max_of(&[]), 0.0);
        assert_eq!(min_of(&[]), f64::INFINITY);
        assert_eq!(
            Local.sum(sum_ordered([0.1, 0.2, 0.3].into_iter())),
            0.1 + 0.2 + 0.3
        );
    }
}
