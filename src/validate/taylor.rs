//! Figures and checks shared by the Taylor-bar rungs: the summary measurements of the scenario
//! (final length, impact-face diameter, undeformed length, maxima, rebound time) and the order
//! of the particle column next to the axis (no jet or hole along the axis).

use super::{Check, RungResult};
use crate::output::Frame;
use crate::run::RunResult;
use crate::scenario::Scenario;

/// The particle column next to the axis of a bar of revolution along z, at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisColumn {
    /// particles in the column (those whose initial distance from the axis is within a
    /// quarter spacing of the smallest)
    pub particles: usize,
    /// neighbours in the initial z order whose final z order is reversed (or equal)
    pub inversions: usize,
    /// largest outward move beyond the face's homogeneous stretch, max (d - d0 Dm/D0), in
    /// spacings: a hole opening along the axis
    pub excess_outward: f64,
    /// smallest d/d0: a particle squeezed onto the axis
    pub min_ratio: f64,
}

/// Distance from the z axis: |r| in axisymmetry, sqrt(x^2 + y^2) in 3D, |x| in plane strain
/// (the mid-plane of a slab along y).
fn axis_distance(f: &Frame, p: &[f64; 3]) -> f64 {
    if f.dim == 3 {
        (p[0] * p[0] + p[1] * p[1]).sqrt()
    } else {
        p[0].abs()
    }
}

/// The axial coordinate: z in axisymmetry and 3D, y in plane strain.
fn axial(f: &Frame, p: &[f64; 3]) -> f64 {
    if f.dim == 3 {
        p[2]
    } else {
        p[1]
    }
}

/// Order of the innermost column of `body` in `end` against its initial positions `start`
/// (frames list particles in their initial order). `stretch` is the face's Dm/D0.
pub fn axis_column(start: &Frame, end: &Frame, body: u32, stretch: f64) -> Option<AxisColumn> {
    let idx: Vec<usize> = (0..start.len())
        .filter(|&k| start.body[k] == body)
        .collect();
    let d0: Vec<f64> = start
        .positions
        .iter()
        .map(|p| axis_distance(start, p))
        .collect();
    let dmin = idx.iter().map(|&k| d0[k]).fold(f64::INFINITY, f64::min);
    let dx = idx.iter().map(|&k| start.spacing[k]).fold(0.0, f64::max);
    let mut col: Vec<usize> = idx
        .into_iter()
        .filter(|&k| d0[k] <= dmin + 0.25 * dx)
        .collect();
    if col.len() < 2 || end.len() != start.len() || !(dx > 0.0) {
        return None;
    }
    col.sort_by(|&a, &b| {
        axial(start, &start.positions[a])
            .total_cmp(&axial(start, &start.positions[b]))
            .then(a.cmp(&b))
    });
    let zf: Vec<f64> = col.iter().map(|&k| axial(end, &end.positions[k])).collect();
    let inversions = zf.windows(2).filter(|w| !(w[1] > w[0])).count();
    let (mut excess, mut ratio) = (f64::NEG_INFINITY, f64::INFINITY);
    for &k in &col {
        let d = axis_distance(end, &end.positions[k]);
        excess = excess.max((d - d0[k] * stretch) / dx);
        ratio = ratio.min(d / d0[k]);
    }
    Some(AxisColumn {
        particles: col.len(),
        inversions,
        excess_outward: excess,
        min_ratio: ratio,
    })
}

/// A named measurement of the run, or an error naming it.
pub fn measured(res: &RunResult, name: &str) -> Result<f64, String> {
    res.measure(name)
        .ok_or_else(|| format!("the scenario has no measure '{name}'"))
}

/// The initial frame of a scenario: positions, bodies and spacings in particle order.
pub fn initial_frame(sc: &Scenario) -> Result<Frame, String> {
    let bodies = sc.build().map_err(|e| e.to_string())?;
    let mut f = Frame {
        dim: sc.dim(),
        axisymmetric: sc.geometry == crate::geometry::GeometryKind::Axisymmetric,
        body_names: bodies.iter().map(|b| b.name.clone()).collect(),
        ..Default::default()
    };
    for (bi, b) in bodies.iter().enumerate() {
        for s in &b.seeds {
            f.positions.push(s.x);
            f.body.push(bi as u32);
            f.spacing.push(b.spacing);
        }
    }
    Ok(f)
}

/// The report rows of the summary measurements and the axis-column checks of a Taylor bar;
/// `d0` is the initial diameter (width of a slab). The column is disordered next to the face
/// at the documented resolutions (docs/validation.md, known gaps): the two order checks are
/// marked known issues, printed as `pass` where they pass.
pub fn summary_rows(
    id: &str,
    sc: &Scenario,
    res: &RunResult,
    d0: f64,
) -> Result<Vec<RungResult>, String> {
    let lu = measured(res, "undeformed_length")?;
    let tr = measured(res, "rebound_time")?;
    let dm = measured(res, "face_diameter")?;
    let start = initial_frame(sc)?;
    let col = axis_column(&start, &res.final_frame, 0, dm / d0)
        .ok_or("no axis column in the Taylor bar")?;
    let mut rows = vec![RungResult::new(
        id,
        "undeformed length (eps_p < 0.002 from rear)",
        lu,
        0.0,
        0.0,
        "m",
        Check::Report,
    )];
    if let Some(lr) = res.measure("undeformed_length_radius") {
        rows.push(RungResult::new(
            id,
            "undeformed length (r < R0 from rear)",
            lr,
            0.0,
            0.0,
            "m",
            Check::Report,
        ));
    }
    rows.extend([
        RungResult::new(
            id,
            "rebound time (axial momentum sign change)",
            tr,
            0.0,
            0.0,
            "s",
            Check::Report,
        ),
        RungResult::new(
            id,
            &format!("axis column ({} particles): z inversions", col.particles),
            col.inversions as f64,
            0.0,
            0.0,
            "-",
            Check::AtMost,
        )
        .known_issue(),
        RungResult::new(
            id,
            "axis column: move out beyond Dm/D0 (dx)",
            col.excess_outward,
            0.25,
            0.0,
            "-",
            Check::AtMost,
        )
        .known_issue(),
        RungResult::new(
            id,
            "axis column: smallest r/r0",
            col.min_ratio,
            0.5,
            0.0,
            "-",
            Check::AtLeast,
        ),
    ]);
    Ok(rows)
}

/// Figures of a Taylor bar at the end of a run, from the scenario's measures (docs/scenario.md):
/// (final length, impact-face diameter, maximum effective plastic strain, maximum temperature).
/// Surfaces lie half a spacing outside the outermost particle centres.
pub fn taylor_figures(res: &RunResult) -> Result<(f64, f64, f64, f64), String> {
    let m = |n: &str| measured(res, n);
    Ok((
        m("final_length")?,
        m("face_diameter")?,
        m("max_plastic_strain")?,
        m("max_temperature")?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column of three particles at r0 = 0.5 next to a second column at 1.5 (spacing 1).
    fn start() -> Frame {
        let mut f = Frame {
            dim: 2,
            axisymmetric: true,
            body_names: vec!["bar".into()],
            ..Default::default()
        };
        for j in 0..3 {
            for r in [0.5, 1.5] {
                f.positions.push([r, j as f64 + 0.5, 0.0]);
                f.body.push(0);
                f.spacing.push(1.0);
            }
        }
        f
    }

    #[test]
    fn ordered_column_passes_and_disorder_is_counted() {
        let s = start();
        // homogeneous: z shortened, r stretched by 1.5 (the face's Dm/D0)
        let mut e = s.clone();
        for p in &mut e.positions {
            p[0] *= 1.5;
            p[1] *= 0.8;
        }
        let c = axis_column(&s, &e, 0, 1.5).unwrap();
        assert_eq!(c.particles, 3);
        assert_eq!(c.inversions, 0);
        assert!(c.excess_outward.abs() < 1e-12, "{c:?}");
        assert!((c.min_ratio - 1.5).abs() < 1e-12);
        // a jet: the middle particle of the column overtakes the top one; a hole: the lowest
        // moves out to r = 1.25 (0.5 beyond 1.5 r0); a pinch: the top one onto r = 0.1
        e.positions[2][1] = 5.0;
        e.positions[0][0] = 1.25;
        e.positions[4][0] = 0.1;
        let c = axis_column(&s, &e, 0, 1.5).unwrap();
        assert_eq!(c.inversions, 1);
        assert!((c.excess_outward - 0.5).abs() < 1e-12, "{c:?}");
        assert!((c.min_ratio - 0.2).abs() < 1e-12);
    }

    #[test]
    fn three_d_column_and_plane_strain_distance() {
        // 3D quarter model: the innermost column at (0.5, 0.5), distance sqrt(0.5)
        let mut s = Frame {
            dim: 3,
            body_names: vec!["bar".into()],
            ..Default::default()
        };
        for j in 0..4 {
            for (x, y) in [(0.5, 0.5), (1.5, 0.5), (0.5, 1.5)] {
                s.positions.push([x, y, j as f64 + 0.5]);
                s.body.push(0);
                s.spacing.push(1.0);
            }
        }
        let c = axis_column(&s, &s, 0, 1.0).unwrap();
        assert_eq!((c.particles, c.inversions), (4, 0));
        assert!((c.min_ratio - 1.0).abs() < 1e-12);
        let mut p = start();
        p.axisymmetric = false;
        assert_eq!(axis_distance(&p, &[-2.0, 1.0, 0.0]), 2.0);
    }
}
