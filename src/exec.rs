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
    /// the exact sums of every process's accumulators, each rounded once (`ExactSum`): the
    /// same bits for any split of the terms among processes and threads
    fn sums_exact(&self, local: &[ExactSum], out: &mut [f64]) {
        for (o, a) in out.iter_mut().zip(local) {
            *o = a.value();
        }
    }
    /// whether any process says yes (a decision every process must take alike)
    fn any(&self, local: bool) -> bool {
        local
    }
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

/// An exact sum of f64 terms as a list of non-overlapping partials (Shewchuk 1997, "Adaptive
/// precision floating-point arithmetic and fast robust geometric predicates", Discrete Comput.
/// Geom. 18, the grow-expansion of section 2.5, as Python's `math.fsum`). `value` rounds the
/// exact sum once, to nearest: the result does not depend on the order of the terms, so sums
/// over particles are the same on any number of processes. Non-finite terms are summed apart
/// (the result is then that sum). Overflow of an intermediate beyond 1.8e308 is not handled.
/// The partials occupy disjoint bit ranges (of at least one bit each) within the 2098 bits
/// from 2^-1074 to 2^1023, so there are at most 2098: a fixed array, no allocation (typical sums
/// use a few; a run of the ladder needed more than 48).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactSum {
    partials: [f64; MAX_PARTIALS],
    len: usize,
    special: f64,
}

const MAX_PARTIALS: usize = 2112;

impl Default for ExactSum {
    fn default() -> Self {
        ExactSum {
            partials: [0.0; MAX_PARTIALS],
            len: 0,
            special: 0.0,
        }
    }
}

impl ExactSum {
    /// Back to the empty sum.
    pub fn clear(&mut self) {
        self.len = 0;
        self.special = 0.0;
    }
    /// Add one term (two-sum of Knuth/Dekker against each partial).
    pub fn add(&mut self, mut x: f64) {
        if !x.is_finite() {
            self.special += x;
            return;
        }
        let mut i = 0;
        for j in 0..self.len {
            let mut y = self.partials[j];
            if x.abs() < y.abs() {
                std::mem::swap(&mut x, &mut y);
            }
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                self.partials[i] = lo;
                i += 1;
            }
            x = hi;
        }
        // i < MAX_PARTIALS: the partials left are non-overlapping (see above)
        self.partials[i] = x;
        self.len = i + 1;
    }
    /// Add every partial of another accumulator (exact).
    pub fn merge(&mut self, o: &ExactSum) {
        o.partials[..o.len].iter().for_each(|&p| self.add(p));
        self.special += o.special;
    }
    /// The partials (and, last, the sum of the non-finite terms): what travels between processes.
    pub fn to_words(&self) -> Vec<f64> {
        let mut w = self.partials[..self.len].to_vec();
        w.push(self.special);
        w
    }
    /// An accumulator from `to_words`.
    pub fn from_words(w: &[f64]) -> ExactSum {
        let mut s = ExactSum::default();
        if let Some((&special, parts)) = w.split_last() {
            parts.iter().for_each(|&p| s.add(p));
            s.special = special;
        }
        s
    }
    /// The exact sum rounded to nearest (ties to even), as `math.fsum`.
    pub fn value(&self) -> f64 {
        if self.special != 0.0 || self.special.is_nan() {
            return self.special;
        }
        let p = &self.partials[..self.len];
        let mut n = p.len();
        if n == 0 {
            return 0.0;
        }
        n -= 1;
        let mut hi = p[n];
        let mut lo = 0.0;
        while n > 0 {
            let x = hi;
            n -= 1;
            let y = p[n];
            hi = x + y;
            lo = y - (hi - x);
            if lo != 0.0 {
                break;
            }
        }
        // round half to even when the rest of the partials decides the tie
        if n > 0 && ((lo < 0.0 && p[n - 1] < 0.0) || (lo > 0.0 && p[n - 1] > 0.0)) {
            let y = lo * 2.0;
            let x = hi + y;
            if y == x - hi {
                hi = x;
            }
        }
        hi
    }
}

/// The exact sums of `K` terms per index over `0..n`, in parallel: each of a few chunks of
/// indices (two per thread) sums exactly into its own `K` accumulators of `scratch` (kept by
/// the caller: one accumulator is 17 KB, too large to pass through rayon's reduction on a
/// worker's stack, and the step allocates nothing), and the chunks merge exactly, so every
/// value has the same bits for any thread count. Returns the `K` merged accumulators (in
/// `scratch`, not copied out).
pub fn par_sums_exact<const K: usize>(
    n: usize,
    term: impl Fn(usize) -> [f64; K] + Sync,
    scratch: &mut Vec<ExactSum>,
) -> &[ExactSum] {
    use rayon::prelude::*;
    let chunks = (2 * rayon::current_num_threads()).clamp(1, n.div_ceil(4096).max(1));
    let per = n.div_ceil(chunks);
    if scratch.len() < K * chunks {
        scratch.resize(K * chunks, ExactSum::default());
    }
    let acc = &mut scratch[..K * chunks];
    acc.par_chunks_mut(K).enumerate().for_each(|(c, a)| {
        a.iter_mut().for_each(ExactSum::clear);
        for i in c * per..((c + 1) * per).min(n) {
            for (a, t) in a.iter_mut().zip(term(i)) {
                a.add(t);
            }
        }
    });
    let (first, rest) = acc.split_at_mut(K);
    for r in rest.chunks(K) {
        first.iter_mut().zip(r).for_each(|(a, b)| a.merge(b));
    }
    first
}

/// The exact sum of the terms (`ExactSum`).
pub fn sum_exact(xs: impl Iterator<Item = f64>) -> ExactSum {
    let mut s = ExactSum::default();
    xs.for_each(|x| s.add(x));
    s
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

    #[test]
    fn exact_sum_is_order_free_and_correctly_rounded() {
        // 1e100 + 1 - 1e100 is 1 exactly; the plain sum gives 0
        assert_eq!(sum_exact([1e100, 1.0, -1e100].into_iter()).value(), 1.0);
        assert_eq!(sum_exact([0.1, 0.2, 0.3].into_iter()).value(), 0.6);
        assert_eq!(sum_exact(std::iter::empty()).value(), 0.0);
        assert!(sum_exact([1.0, f64::NAN].into_iter()).value().is_nan());
        // a tie: 1 + 2^-53 + 2^-106 rounds up, 1 + 2^-53 alone rounds to even (1)
        let e = f64::EPSILON / 2.0;
        assert_eq!(sum_exact([1.0, e].into_iter()).value(), 1.0);
        assert_eq!(
            sum_exact([1.0, e, e * e].into_iter()).value(),
            1.0 + 2.0 * e
        );
        // any order, any split into parts merged later: the same bits
        let xs: Vec<f64> = (0..2000)
            .map(|k| ((k * 7919 % 1000) as f64 - 500.0) * 1.1f64.powi(k % 300 - 150))
            .collect();
        let a = sum_exact(xs.iter().copied()).value();
        let b = sum_exact(xs.iter().rev().copied()).value();
        let mut parts = sum_exact(xs[..700].iter().copied());
        let rest = ExactSum::from_words(&sum_exact(xs[700..].iter().copied()).to_words());
        parts.merge(&rest);
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(a.to_bits(), parts.value().to_bits());
        assert_ne!(a.to_bits(), 0);
        // in parallel chunks, on one thread and on three: the same bits as the serial sum
        let n = 50_000;
        let t = |k: usize| {
            let x = ((k * 7919 % 1000) as f64 - 500.0) * 1.1f64.powi((k % 300) as i32 - 150);
            [x, 1.0 / (k as f64 + 1.0)]
        };
        let serial = [
            sum_exact((0..n).map(|k| t(k)[0])).value(),
            sum_exact((0..n).map(|k| t(k)[1])).value(),
        ];
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut scratch = Vec::new();
            let par = pool.install(|| par_sums_exact(n, t, &mut scratch).to_vec());
            for k in 0..2 {
                assert_eq!(par[k].value().to_bits(), serial[k].to_bits());
            }
        }
        assert_ne!(
            serial[1].to_bits(),
            (0..n).map(|k| t(k)[1]).sum::<f64>().to_bits()
        );
    }
}
