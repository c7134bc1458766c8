//! PNG pictures: particle fields coloured on a perceptual map, and line plots.

use super::atomic::{commit, temp_path};
use super::{Frame, OutputError};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::collections::HashMap;
use std::path::Path;
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn plot_err<E: std::fmt::Display>(e: E) -> OutputError {
    OutputError::Plot(e.to_string())
}

/// Registers the embedded font once.
fn ensure_font() -> Result<(), OutputError> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, FONT).is_ok()
            && register_font(FAMILY, FontStyle::Bold, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(OutputError::Plot("cannot load the embedded font".into()))
    }
}

/// Renders into a temporary `.name.tmp.png` beside `path`, then renames it over `path`.
fn render_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    ensure_font()?;
    if size.0 < 100 || size.1 < 100 {
        return Err(OutputError::Plot(format!(
            "picture size {}x{} is too small",
            size.0, size.1
        )));
    }
    let io = |e: std::io::Error| OutputError::Io(path.to_path_buf(), e);
    let tmp = temp_path(path, ".tmp.png").map_err(io)?;
    let res = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit(&tmp, path).map_err(io)
}

// Viridis sampled at 11 evenly spaced points.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// Viridis colour of `t` in [0, 1] (clamped); grey for NaN.
pub fn viridis(t: f64) -> RGBColor {
    if t.is_nan() {
        return RGBColor(190, 190, 190);
    }
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let c = |k: usize| {
        let a = VIRIDIS[i][k] as f64;
        let b = VIRIDIS[i + 1][k] as f64;
        (a + (b - a) * f).round() as u8
    };
    RGBColor(c(0), c(1), c(2))
}

/// Distinct colours for line plots.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Number with `sig` significant digits, trailing zeros removed.
fn fmt_sig(v: f64, sig: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let dec = (sig - 1 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    trim(format!("{v:.dec$}"))
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Tick label for a value on an axis spanning `span`.
fn fmt_tick(v: f64, span: f64) -> String {
    let span = span.abs().max(f64::MIN_POSITIVE);
    if v.abs() < span * 1e-9 {
        return "0".into();
    }
    if v.abs() >= 1e6 || span < 1e-4 {
        let s = format!("{v:.3e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim(m.to_string())),
            None => s,
        };
    }
    let dec = (1 - (span / 8.0).log10().floor() as i32).clamp(0, 10) as usize;
    trim(format!("{v:.dec$}"))
}

/// Time with a sensible unit, e.g. "12.5 µs".
pub fn fmt_time(t: f64) -> String {
    let a = t.abs();
    let (f, u) = if a == 0.0 || (1e-6..1e-3).contains(&a) {
        (1e-6, "µs")
    } else if a < 1e-6 {
        (1e-9, "ns")
    } else if a < 1.0 {
        (1e-3, "ms")
    } else {
        (1.0, "s")
    };
    format!("{} {u}", fmt_sig(t / f, 4))
}

/// Display factor and unit of a field (from `catalogue::unit`): shown value = SI value / factor.
fn field_unit(name: &str, max_abs: f64, length: (f64, &str)) -> (f64, String) {
    use super::catalogue::{unit, Unit};
    let prefixed = |base: &str| {
        let (f, p) = if max_abs >= 1e9 {
            (1e9, "G")
        } else if max_abs >= 1e6 {
            (1e6, "M")
        } else if max_abs >= 1e3 {
            (1e3, "k")
        } else {
            (1.0, "")
        };
        (f, format!("{p}{base}"))
    };
    match unit(name) {
        Some(Unit::Stress) => prefixed("Pa"),
        Some(Unit::Temperature) => (1.0, "K".into()),
        Some(Unit::Density) => (1.0, "kg/m³".into()),
        Some(Unit::None) => (1.0, "-".into()),
        Some(Unit::Speed) => (1.0, "m/s".into()),
        Some(Unit::Acceleration) => prefixed("m/s²"),
        Some(Unit::SpecificEnergy) => {
            let (f, u) = prefixed("J");
            (f, format!("{u}/kg"))
        }
        Some(Unit::Mass) => (1.0, "kg".into()),
        Some(Unit::Length) => (length.0, length.1.to_string()),
        Some(Unit::Rate) => (1.0, "1/s".into()),
        None => (1.0, String::new()),
    }
}

fn with_unit(label: &str, unit: &str) -> String {
    if unit.is_empty() {
        label.to_string()
    } else {
        format!("{label} ({unit})")
    }
}

/// Options of [`field_picture`].
#[derive(Clone, Debug)]
pub struct PictureOptions {
    /// field to colour by (any name `Frame::scalar` accepts)
    pub field: String,
    pub width: u32,
    pub height: u32,
    /// position components plotted horizontally and vertically
    pub axes: (usize, usize),
    /// colour range in SI units; default min..max of the shown particles
    pub range: Option<(f64, f64)>,
    /// 3D: keep particles with |pos[k] - value| <= half_thickness: (k, value, half_thickness)
    pub section: Option<(usize, f64, f64)>,
    /// axisymmetric: also draw the mirror image at -r
    pub mirror_axis: bool,
    /// metres per display unit and its name
    pub length_unit: (f64, &'static str),
    pub title: Option<String>,
    /// polyline in metres (plotted axes) drawn in black, e.g. the initial outline
    pub outline: Vec<[f64; 2]>,
}

impl Default for PictureOptions {
    fn default() -> Self {
        Self {
            field: String::new(),
            width: 1000,
            height: 800,
            axes: (0, 1),
            range: None,
            section: None,
            mirror_axis: false,
            length_unit: (1e-3, "mm"),
            title: None,
            outline: Vec::new(),
        }
    }
}

impl PictureOptions {
    pub fn new(field: &str) -> Self {
        Self {
            field: field.to_string(),
            ..Self::default()
        }
    }
}

/// Median distance to the 4th nearest neighbour (a sample of points): about the
/// lattice spacing, also for unequal spacings in the two directions.
fn typical_spacing(p: &[(f64, f64)]) -> Option<f64> {
    const K: usize = 4;
    let n = p.len();
    if n < 2 {
        return None;
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in p {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (dx, dy) = (x1 - x0, y1 - y0);
    let cell = if dx > 0.0 && dy > 0.0 {
        (dx * dy / n as f64).sqrt()
    } else {
        dx.max(dy) / n as f64
    };
    if !(cell > 0.0 && cell.is_finite()) {
        return None;
    }
    let key = |x: f64, y: f64| (((x - x0) / cell) as i64, ((y - y0) / cell) as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &(x, y)) in p.iter().enumerate() {
        grid.entry(key(x, y)).or_default().push(i);
    }
    let mut d = Vec::new();
    for i in (0..n).step_by((n / 2000).max(1)) {
        let (x, y) = p[i];
        let (cx, cy) = key(x, y);
        let kth = K.min(n - 1);
        let mut near = [f64::INFINITY; K];
        for ring in 1..=4i64 {
            near = [f64::INFINITY; K];
            for gx in cx - ring..=cx + ring {
                for gy in cy - ring..=cy + ring {
                    for &j in grid.get(&(gx, gy)).map(Vec::as_slice).unwrap_or(&[]) {
                        let r = (p[j].0 - x).hypot(p[j].1 - y);
                        if r > 0.0 && r < near[K - 1] {
                            near[K - 1] = r;
                            near.sort_by(f64::total_cmp);
                        }
                    }
                }
            }
            if near[kth - 1] <= ring as f64 * cell {
                break;
            }
        }
        if near[kth - 1].is_finite() {
            d.push(near[kth - 1]);
        }
    }
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

fn finite_range(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    v.filter(|x| x.is_finite()).fold(None, |acc, x| match acc {
        None => Some((x, x)),
        Some((a, b)) => Some((a.min(x), b.max(x))),
    })
}

/// Widens an empty or degenerate range.
fn widen(r: Option<(f64, f64)>) -> (f64, f64) {
    match r {
        None => (0.0, 1.0),
        Some((a, b)) if b > a => (a, b),
        Some((a, _)) => {
            let d = if a == 0.0 { 1.0 } else { a.abs() * 0.05 };
            (a - d, a + d)
        }
    }
}

fn axis_name(frame: &Frame, k: usize) -> &'static str {
    match (frame.axisymmetric, k) {
        (true, 0) => "r",
        (true, 1) => "z",
        (_, 0) => "x",
        (_, 1) => "y",
        _ => "z",
    }
}

/// Scatter picture of the particles coloured by `opts.field` (a line plot against x in
/// 1D), with equal axis scales and a colour bar.
pub fn field_picture(path: &Path, frame: &Frame, opts: &PictureOptions) -> Result<(), OutputError> {
    let values = frame
        .scalar(&opts.field)
        .ok_or_else(|| OutputError::UnknownField {
            field: opts.field.clone(),
            available: frame.field_names(),
        })?;
    if values.len() != frame.len() {
        return Err(OutputError::Plot(format!(
            "field '{}' has {} values for {} particles",
            opts.field,
            values.len(),
            frame.len()
        )));
    }
    let (a, b) = opts.axes;
    if a > 2 || b > 2 || a == b {
        return Err(OutputError::Plot(format!("bad axes {:?}", opts.axes)));
    }
    let keep: Vec<usize> = (0..frame.len())
        .filter(|&i| match opts.section {
            Some((k, v, half)) if k < 3 => (frame.positions[i][k] - v).abs() <= half,
            _ => true,
        })
        .collect();
    let (lo, hi) = widen(
        opts.range
            .or_else(|| finite_range(keep.iter().map(|&i| values[i]))),
    );
    let (ufac, unit) = field_unit(&opts.field, lo.abs().max(hi.abs()), opts.length_unit);
    let title = opts
        .title
        .clone()
        .unwrap_or_else(|| format!("{} at t = {}", opts.field, fmt_time(frame.time)));
    let ctx = Ctx {
        frame,
        opts,
        values: &values,
        keep: &keep,
        range: (lo / ufac, hi / ufac),
        ufac,
        flabel: with_unit(&opts.field, &unit),
        title,
    };
    render_png(path, (opts.width, opts.height), |root| {
        if frame.dim == 1 {
            draw_1d(root, &ctx)
        } else {
            draw_2d(root, &ctx)
        }
    })
}

struct Ctx<'a> {
    frame: &'a Frame,
    opts: &'a PictureOptions,
    values: &'a [f64],
    keep: &'a [usize],
    /// colour range in display units
    range: (f64, f64),
    ufac: f64,
    flabel: String,
    title: String,
}

/// Font scale for the picture size.
fn font_scale(w: u32, h: u32) -> f64 {
    (w.min(h) as f64 / 800.0).clamp(0.6, 3.0)
}

fn draw_2d(root: &Area, c: &Ctx) -> Result<(), OutputError> {
    let (w, h) = root.dim_in_pixel();
    let f = font_scale(w, h);
    let px = |v: f64| (v * f).round() as i32;
    let (a, b) = c.opts.axes;
    let lu = c.opts.length_unit;
    let mirror_a = c.opts.mirror_axis && c.frame.axisymmetric && a == 0;
    let mirror_b = c.opts.mirror_axis && c.frame.axisymmetric && b == 0;
    let depth = 3 - a - b;
    let mut order = c.keep.to_vec();
    if c.frame.dim == 3 {
        order.sort_by(|&i, &j| c.frame.positions[i][depth].total_cmp(&c.frame.positions[j][depth]));
    }
    let pts: Vec<(f64, f64)> = order
        .iter()
        .map(|&i| {
            let p = c.frame.positions[i];
            (p[a] / lu.0, p[b] / lu.0)
        })
        .collect();
    let vals: Vec<f64> = order.iter().map(|&i| c.values[i] / c.ufac).collect();
    let mut shown: Vec<(f64, f64, f64)> =
        pts.iter().zip(&vals).map(|(p, v)| (p.0, p.1, *v)).collect();
    if mirror_a || mirror_b {
        for (p, v) in pts.iter().zip(&vals) {
            let m = if mirror_a { (-p.0, p.1) } else { (p.0, -p.1) };
            shown.push((m.0, m.1, *v));
        }
    }
    let mut outline: Vec<(f64, f64)> = c
        .opts
        .outline
        .iter()
        .map(|q| (q[0] / lu.0, q[1] / lu.0))
        .collect();
    let mirrored_outline: Vec<(f64, f64)> = if mirror_a {
        outline.iter().map(|q| (-q.0, q.1)).collect()
    } else if mirror_b {
        outline.iter().map(|q| (q.0, -q.1)).collect()
    } else {
        Vec::new()
    };
    let all = || {
        shown
            .iter()
            .map(|p| (p.0, p.1))
            .chain(outline.iter().copied())
            .chain(mirrored_outline.iter().copied())
    };
    let (x0, x1) = widen(finite_range(all().map(|p| p.0)));
    let (y0, y1) = widen(finite_range(all().map(|p| p.1)));
    // pad so that the discs of the edge particles stay inside the box
    let spacing = typical_spacing(&pts);
    let pad = (0.04 * (x1 - x0).max(y1 - y0)).max(0.8 * spacing.unwrap_or(0.0));
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);

    // layout: title, plot box hugging the data at equal scales, colour bar on the right
    let area = root
        .titled(&c.title, (FAMILY, 26.0 * f).into_font().color(&BLACK))
        .map_err(plot_err)?;
    let (aw, ah) = area.dim_in_pixel();
    let (m, xlab, ylab, cbw) = (px(12.0), px(60.0), px(85.0), px(170.0));
    let box_w = (aw as i32 - cbw - 2 * m - ylab).max(50) as f64;
    let box_h = (ah as i32 - 2 * m - xlab).max(50) as f64;
    let scale = (box_w / (x1 - x0)).min(box_h / (y1 - y0));
    let sx = (box_w - scale * (x1 - x0)).max(0.0) as i32;
    let sy = (box_h - scale * (y1 - y0)).max(0.0) as i32;
    let main_w = aw as i32 - cbw - sx;
    let main = area.clone().shrink((sx / 2, 0), (main_w, ah as i32));
    let cbar = area.clone().shrink((sx / 2 + main_w, 0), (cbw, ah as i32));
    let builder = || {
        let mut cb = ChartBuilder::on(&main);
        cb.margin_left(m)
            .margin_right(m)
            .margin_top(m + sy / 2)
            .margin_bottom(m + sy - sy / 2)
            .x_label_area_size(xlab)
            .y_label_area_size(ylab);
        cb
    };
    let (pw, ph) = builder()
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(plot_err)?
        .plotting_area()
        .dim_in_pixel();
    let scale = (pw as f64 / (x1 - x0)).min(ph as f64 / (y1 - y0));
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hx, hy) = (0.5 * pw as f64 / scale, 0.5 * ph as f64 / scale);
    let mut chart = builder()
        .build_cartesian_2d(cx - hx..cx + hx, cy - hy..cy + hy)
        .map_err(plot_err)?;
    let (sxr, syr) = (2.0 * hx, 2.0 * hy);
    let fx = |v: &f64| fmt_tick(*v, sxr);
    let fy = |v: &f64| fmt_tick(*v, syr);
    chart
        .configure_mesh()
        .x_desc(with_unit(axis_name(c.frame, a), lu.1))
        .y_desc(with_unit(axis_name(c.frame, b), lu.1))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FAMILY, 17.0 * f))
        .axis_desc_style((FAMILY, 20.0 * f))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .max_light_lines(4)
        .x_labels(8)
        .y_labels(8)
        .draw()
        .map_err(plot_err)?;

    let radius = spacing
        .map(|s| s * scale)
        .map_or(4.0, |s| (0.72 * s).clamp(1.0, 40.0))
        .round() as u32;
    let (lo, hi) = c.range;
    let col = |v: f64| viridis((v - lo) / (hi - lo));
    chart
        .draw_series(
            shown
                .iter()
                .map(|&(x, y, v)| Circle::new((x, y), radius, col(v).filled())),
        )
        .map_err(plot_err)?;
    for line in [&mut outline, &mut mirrored_outline.clone()] {
        if line.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    line.iter().copied(),
                    BLACK.stroke_width(px(2.0).max(1) as u32),
                ))
                .map_err(plot_err)?;
        }
    }
    // redraw the frame over particles touching the border
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [(xr.start, yr.start), (xr.end - 1, yr.end - 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(plot_err)?;
    colour_bar(&cbar, c, yr, f)
}

/// Vertical colour bar aligned with the plot box rows `yr` (absolute pixels).
fn colour_bar(area: &Area, c: &Ctx, yr: std::ops::Range<i32>, f: f64) -> Result<(), OutputError> {
    let px = |v: f64| (v * f).round() as i32;
    let (_, ah) = area.dim_in_pixel();
    let top0 = area.get_base_pixel().1;
    let (mut t, mut bot) = (yr.start - top0, ah as i32 - (yr.end - top0));
    let min_h = (ah as f64 * 0.5) as i32;
    if (yr.end - yr.start) < min_h {
        let mid = (yr.start + yr.end) / 2 - top0;
        t = mid - min_h / 2;
        bot = ah as i32 - (mid + min_h / 2);
    }
    let (lo, hi) = c.range;
    let mut chart = ChartBuilder::on(area)
        .margin_top(t.max(0))
        .margin_bottom(bot.max(0))
        .margin_left(px(22.0))
        .margin_right(px(8.0))
        .set_label_area_size(LabelAreaPosition::Right, px(95.0))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_err)?
        .set_secondary_coord(0.0..1.0, lo..hi);
    let n = 256;
    chart
        .draw_series((0..n).map(|k| {
            let v0 = lo + (hi - lo) * k as f64 / n as f64;
            let v1 = lo + (hi - lo) * (k + 1) as f64 / n as f64;
            Rectangle::new(
                [(0.0, v0), (1.0, v1)],
                viridis((k as f64 + 0.5) / n as f64).filled(),
            )
        }))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_axes()
        .draw()
        .map_err(plot_err)?;
    let span = hi - lo;
    // a gap between each tick mark and its label (plotters sets a label as far from its tick's
    // end as the tick is long, so the mark read as part of the number: 5000 as '.5000')
    let fy = |v: &f64| format!("  {}", fmt_tick(*v, span));
    chart
        .configure_secondary_axes()
        .x_labels(0)
        .y_labels(8)
        .y_label_formatter(&fy)
        .y_desc(c.flabel.clone())
        .label_style((FAMILY, 17.0 * f))
        .axis_desc_style((FAMILY, 20.0 * f))
        .draw()
        .map_err(plot_err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    area.draw(&Rectangle::new(
        [
            (xr.start - area.get_base_pixel().0, yr.start - top0),
            (xr.end - 1 - area.get_base_pixel().0, yr.end - 1 - top0),
        ],
        BLACK.stroke_width(1),
    ))
    .map_err(plot_err)
}

/// 1D: the field against x, one series per body.
fn draw_1d(root: &Area, c: &Ctx) -> Result<(), OutputError> {
    let lu = c.opts.length_unit;
    let nb = c
        .frame
        .body
        .iter()
        .copied()
        .max()
        .map_or(1, |m| m as usize + 1);
    let mut series = Vec::new();
    for body in 0..nb {
        let mut p: Vec<(f64, f64)> = c
            .keep
            .iter()
            .filter(|&&i| c.frame.body.get(i).copied().unwrap_or(0) as usize == body)
            .map(|&i| (c.frame.positions[i][0] / lu.0, c.values[i] / c.ufac))
            .collect();
        if p.is_empty() {
            continue;
        }
        p.sort_by(|u, v| u.0.total_cmp(&v.0));
        let name = if nb > 1 {
            c.frame
                .body_names
                .get(body)
                .cloned()
                .unwrap_or_else(|| format!("body {body}"))
        } else {
            String::new()
        };
        series.push(Series {
            name,
            points: p,
            style: SeriesStyle::Line,
        });
    }
    let yr = c.opts.range.map(|_| c.range);
    plot_lines(
        root,
        &c.title,
        &with_unit("x", lu.1),
        &c.flabel,
        &series,
        yr,
        true,
    )
}

/// How a [`Series`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    Line,
    Points,
    Dashed,
}

/// One curve of a [`line_plot`].
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
}

/// Line plot (1000 x 700 px) with a legend; non-finite points are skipped (lines break).
pub fn line_plot(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
) -> Result<(), OutputError> {
    line_plot_sized(path, (1000, 700), title, xlabel, ylabel, series)
}

/// [`line_plot`] with a chosen size in pixels.
pub fn line_plot_sized(
    path: &Path,
    size: (u32, u32),
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
) -> Result<(), OutputError> {
    render_png(path, size, |root| {
        plot_lines(root, title, xlabel, ylabel, series, None, false)
    })
}

/// [`line_plot`] with a fixed y range.
pub fn line_plot_yrange(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    yrange: (f64, f64),
) -> Result<(), OutputError> {
    render_png(path, (1000, 700), |root| {
        plot_lines(root, title, xlabel, ylabel, series, Some(yrange), false)
    })
}

fn finite_runs(p: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for &q in p {
        if q.0.is_finite() && q.1.is_finite() {
            runs.last_mut().unwrap().push(q);
        } else if !runs.last().unwrap().is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

fn plot_lines(
    root: &Area,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    yrange: Option<(f64, f64)>,
    markers: bool,
) -> Result<(), OutputError> {
    let (w, h) = root.dim_in_pixel();
    let f = font_scale(w, h);
    let px = |v: f64| (v * f).round() as i32;
    let runs: Vec<Vec<Vec<(f64, f64)>>> = series.iter().map(|s| finite_runs(&s.points)).collect();
    let all = || runs.iter().flatten().flatten();
    let (x0, x1) = widen(finite_range(all().map(|p| p.0)));
    let (x0, x1) = (x0 - 0.02 * (x1 - x0), x1 + 0.02 * (x1 - x0));
    let (y0, y1) = yrange.unwrap_or_else(|| {
        let (a, b) = widen(finite_range(all().map(|p| p.1)));
        let pad = 0.05 * (b - a);
        (a - pad, b + pad)
    });
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FAMILY, 26.0 * f))
        .margin(px(18.0))
        .x_label_area_size(px(60.0))
        .y_label_area_size(px(95.0))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_err)?;
    let (sx, sy) = (x1 - x0, y1 - y0);
    let fx = |v: &f64| fmt_tick(*v, sx);
    let fy = |v: &f64| fmt_tick(*v, sy);
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FAMILY, 17.0 * f))
        .axis_desc_style((FAMILY, 20.0 * f))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .max_light_lines(4)
        .draw()
        .map_err(plot_err)?;
    let lw = px(2.5).max(1) as u32;
    let mut labelled = false;
    for (k, (s, runs)) in series.iter().zip(&runs).enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let style = colour.stroke_width(lw);
        let mut first = true;
        for run in runs {
            let anno = match s.style {
                SeriesStyle::Line => chart.draw_series(LineSeries::new(run.iter().copied(), style)),
                SeriesStyle::Dashed => chart.draw_series(DashedLineSeries::new(
                    run.iter().copied(),
                    px(10.0),
                    px(7.0),
                    style,
                )),
                SeriesStyle::Points => chart.draw_series(
                    run.iter()
                        .map(|&p| Circle::new(p, px(3.5).max(2), colour.filled())),
                ),
            }
            .map_err(plot_err)?;
            if first && !s.name.is_empty() {
                labelled = true;
                let l = px(24.0);
                let st = s.style;
                anno.label(s.name.clone()).legend(
                    move |(x, y)| -> DynElement<BitMapBackend, (i32, i32)> {
                        match st {
                            SeriesStyle::Line => {
                                PathElement::new(vec![(x, y), (x + l, y)], style).into_dyn()
                            }
                            SeriesStyle::Dashed => DashedPathElement::new(
                                vec![(x, y), (x + l, y)],
                                l / 4,
                                l / 6,
                                style,
                            )
                            .into_dyn(),
                            SeriesStyle::Points => {
                                Circle::new((x + l / 2, y), 4, colour.filled()).into_dyn()
                            }
                        }
                    },
                );
            }
            first = false;
        }
        if markers && s.style == SeriesStyle::Line {
            for run in runs {
                chart
                    .draw_series(
                        run.iter()
                            .map(|&p| Circle::new(p, px(2.5).max(1), colour.filled())),
                    )
                    .map_err(plot_err)?;
            }
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 17.0 * f))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::test_dir;

    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
        assert_eq!(&b[12..16], b"IHDR");
        let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
        (w, h)
    }

    /// A 20 x 20 block (4 mm x 8 mm) with a pressure gradient.
    fn frame2d() -> Frame {
        let mut pos = Vec::new();
        let mut p = Vec::new();
        let mut v = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                let (x, y) = ((i as f64 + 0.5) * 0.2e-3, (j as f64 + 0.5) * 0.4e-3);
                pos.push([x, y, 0.0]);
                p.push(2.5e9 * (1.0 - y / 8e-3) + 0.5e9 * x / 4e-3);
                v.push([0.0, -500.0 * y / 8e-3, 0.0]);
            }
        }
        Frame {
            time: 12.5e-6,
            step: 100,
            dim: 2,
            axisymmetric: true,
            positions: pos,
            body: vec![0; 400],
            spacing: vec![],
            body_names: vec!["rod".into()],
            scalars: vec![("pressure".into(), p)],
            vectors: vec![("velocity".into(), v)],
        }
    }

    #[test]
    fn viridis_ends_and_middle() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(2.0), viridis(1.0));
        assert_eq!(viridis(0.5), RGBColor(33, 145, 140));
    }

    #[test]
    fn formats() {
        assert_eq!(fmt_time(12.5e-6), "12.5 µs");
        assert_eq!(fmt_time(3e-9), "3 ns");
        assert_eq!(fmt_time(0.0), "0 µs");
        assert_eq!(fmt_time(2.0e-3), "2 ms");
        assert_eq!(fmt_tick(2.5, 10.0), "2.5");
        assert_eq!(fmt_tick(0.125, 0.5), "0.125");
        assert_eq!(fmt_tick(1e-17, 1.0), "0");
        let (f, u) = field_unit("pressure", 3e9, (1e-3, "mm"));
        assert_eq!((f, u.as_str()), (1e9, "GPa"));
        assert_eq!(field_unit("effective_stress", 4e8, (1e-3, "mm")).1, "MPa");
        // the rate is not a strain (it was labelled '-' when units were guessed from names)
        assert_eq!(
            field_unit("plastic_strain_rate", 4e4, (1e-3, "mm")).1,
            "1/s"
        );
        assert_eq!(field_unit("plastic_strain", 1.5, (1e-3, "mm")).1, "-");
        assert_eq!(field_unit("temperature", 300.0, (1e-3, "mm")).1, "K");
        assert_eq!(field_unit("velocity_y", 300.0, (1e-3, "mm")).1, "m/s");
    }

    #[test]
    fn spacing_of_a_lattice() {
        let p: Vec<(f64, f64)> = (0..900)
            .map(|k| ((k % 30) as f64 * 0.5, (k / 30) as f64 * 0.5))
            .collect();
        let s = typical_spacing(&p).unwrap();
        assert!((s - 0.5).abs() < 1e-12, "{s}");
    }

    #[test]
    fn picture_of_a_2d_frame() {
        let d = test_dir("png");
        let p = d.join("pressure.png");
        let f = frame2d();
        let opts = PictureOptions {
            width: 640,
            height: 480,
            ..PictureOptions::new("pressure")
        };
        field_picture(&p, &f, &opts).unwrap();
        assert_eq!(png_size(&p), (640, 480));
        assert!(!d.join(".pressure.png.tmp.png").exists());
        // vector component and magnitude
        field_picture(&p, &f, &PictureOptions::new("velocity_magnitude")).unwrap();
        assert_eq!(png_size(&p), (1000, 800));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn unknown_field_is_named() {
        let d = test_dir("png-unknown");
        let p = d.join("x.png");
        let e = field_picture(&p, &frame2d(), &PictureOptions::new("nonsense")).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("nonsense") && msg.contains("pressure"),
            "{msg}"
        );
        assert!(matches!(e, OutputError::UnknownField { .. }));
        assert!(!p.exists());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn line_plot_two_series_and_empty() {
        let d = test_dir("lines");
        let p = d.join("h.png");
        let a = Series {
            name: "kinetic".into(),
            points: (0..50)
                .map(|i| (i as f64, (i as f64 * 0.2).sin()))
                .collect(),
            style: SeriesStyle::Line,
        };
        let mut pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, (i as f64 * 0.2).cos()))
            .collect();
        pts[10].1 = f64::NAN;
        let b = Series {
            name: "internal".into(),
            points: pts,
            style: SeriesStyle::Dashed,
        };
        line_plot(&p, "energy", "t (µs)", "E (J)", &[a, b]).unwrap();
        assert_eq!(png_size(&p), (1000, 700));
        let empty = Series {
            name: "none".into(),
            points: vec![],
            style: SeriesStyle::Points,
        };
        line_plot(&p, "empty", "x", "y", &[empty]).unwrap();
        line_plot(&p, "nothing", "x", "y", &[]).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A 1D flyer (50 particles) against a target (50), density rising along x.
    fn frame1d() -> Frame {
        let mut f = Frame {
            dim: 1,
            time: 1e-6,
            ..Frame::default()
        };
        for i in 0..100 {
            f.positions.push([i as f64 * 1e-4, 0.0, 0.0]);
            f.body.push((i >= 50) as u32);
        }
        f.body_names = vec!["flyer".into(), "target".into()];
        f.scalars.push((
            "density".into(),
            (0..100).map(|i| 7800.0 + i as f64).collect(),
        ));
        f
    }

    #[test]
    fn one_dimensional_and_3d_section() {
        let d = test_dir("png-1d");
        let f = frame1d();
        field_picture(&d.join("d.png"), &f, &PictureOptions::new("density")).unwrap();
        let mut g = frame2d();
        g.dim = 3;
        g.axisymmetric = false;
        let opts = PictureOptions {
            axes: (0, 2),
            section: Some((1, 4e-3, 0.5e-3)),
            ..PictureOptions::new("pressure")
        };
        field_picture(&d.join("s.png"), &g, &opts).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// Renders sample pictures to /tmp/strike-output-check for a visual check.
    #[test]
    #[ignore]
    fn sample_pictures() {
        let d = Path::new("/tmp/strike-output-check");
        std::fs::create_dir_all(d).unwrap();
        let f = frame2d();
        let opts = PictureOptions {
            mirror_axis: true,
            outline: vec![[0.0, 0.0], [4e-3, 0.0], [4e-3, 8e-3], [0.0, 8e-3]],
            ..PictureOptions::new("pressure")
        };
        field_picture(&d.join("pressure.png"), &f, &opts).unwrap();
        let mut wide = f.clone();
        for p in &mut wide.positions {
            p.swap(0, 1);
        }
        wide.axisymmetric = false;
        field_picture(
            &d.join("wide.png"),
            &wide,
            &PictureOptions::new("velocity_y"),
        )
        .unwrap();
        let a = Series {
            name: "kinetic".into(),
            points: (0..50)
                .map(|i| (i as f64, 1e3 * (i as f64 * 0.2).sin()))
                .collect(),
            style: SeriesStyle::Line,
        };
        let b = Series {
            name: "internal".into(),
            points: (0..50)
                .map(|i| (i as f64, 1e3 * (i as f64 * 0.2).cos()))
                .collect(),
            style: SeriesStyle::Dashed,
        };
        let c = Series {
            name: "measured".into(),
            points: (0..10)
                .map(|i| (i as f64 * 5.0, 800.0 - 50.0 * i as f64))
                .collect(),
            style: SeriesStyle::Points,
        };
        line_plot(
            &d.join("lines.png"),
            "Energy history",
            "t (µs)",
            "E (J)",
            &[a, b, c],
        )
        .unwrap();
        let g = frame1d();
        field_picture(&d.join("d1.png"), &g, &PictureOptions::new("density")).unwrap();
    }
}
