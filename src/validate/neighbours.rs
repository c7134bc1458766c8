//! Rung `neighbours`: the cell-list neighbour lists are identical to an all-pair search, on
//! random points with variable h in 1D, 2D and 3D and on a square lattice.

use super::{Check, RungResult};
use crate::geometry::V;
use crate::neighbours::{self, CellGrid};
use std::path::Path;

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

fn mismatches<const D: usize>(x: &[V<D>], h: &[f64]) -> (usize, usize) {
    let mut g = CellGrid::default();
    let a = neighbours::cell_list(&mut g, x, h, x.len(), 2.0);
    let b = neighbours::all_pair(x, h, x.len(), 2.0);
    let bad = (0..x.len()).filter(|&i| a.of(i) != b.of(i)).count();
    (bad, b.total())
}

pub(super) fn neighbours_rung(quick: bool, _out: Option<&Path>) -> Result<Vec<RungResult>, String> {
    let n = if quick { 2000 } else { 8000 };
    let mut s = 12345u64;
    let mut rows = Vec::new();
    let mut push = |label: &str, (bad, pairs): (usize, usize)| {
        rows.push(RungResult::new(
            "neighbours",
            &format!("{label}: lists differing from all-pair ({pairs} pairs)"),
            bad as f64,
            0.0,
            0.0,
            "-",
            Check::Within,
        ));
    };
    let x1: Vec<V<1>> = (0..n).map(|_| V([lcg(&mut s)])).collect();
    let h1: Vec<f64> = (0..n)
        .map(|_| (0.5 + lcg(&mut s)) * 2.0 / n as f64)
        .collect();
    push("random 1D, variable h", mismatches(&x1, &h1));
    let x2: Vec<V<2>> = (0..n).map(|_| V([lcg(&mut s), lcg(&mut s)])).collect();
    let h2: Vec<f64> = (0..n)
        .map(|_| (0.5 + lcg(&mut s)) * 1.5 / (n as f64).sqrt())
        .collect();
    push("random 2D, variable h", mismatches(&x2, &h2));
    let x3: Vec<V<3>> = (0..n)
        .map(|_| V([lcg(&mut s), lcg(&mut s), lcg(&mut s)]))
        .collect();
    let h3 = vec![1.3 / (n as f64).cbrt(); n];
    push("random 3D", mismatches(&x3, &h3));
    let side = (n as f64).sqrt() as usize;
    let mut xl = Vec::new();
    for i in 0..side {
        for j in 0..side {
            xl.push(V([i as f64 * 0.01, j as f64 * 0.01]));
        }
    }
    let hl = vec![0.012; xl.len()];
    push("2D square lattice, h = 1.2 dx", mismatches(&xl, &hl));
    Ok(rows)
}
