//! The validation ladder (../shared/reference/validation.md): every rung is a problem with a
//! known answer, kept as a scenario file under `validation/` (embedded in the binary) plus the
//! check of its figures. `quick` uses resolutions that fit CI; the default the documented ones.
//! `registry` lists the rungs in ladder order; each rung lives in a file named for it, with the
//! helpers they share in `common` (and those of the Taylor bars in `taylor`).

mod armco;
mod axis_expansion;
mod common;
mod elastic_wave;
mod flyer_hel;
mod flyer_hugoniot;
mod hvi;
mod hvi_rz;
mod hvi_tillotson;
mod jaumann;
mod kernels;
mod neighbours;
mod plate;
mod plate_impact;
mod registry;
pub mod report;
pub mod riemann;
mod rings;
mod sod;
mod spall_plate;
pub mod taylor;
mod taylor_42crmo4;
mod taylor_copper;
mod taylor_copper_mushroom;
mod taylor_copper_za;
mod tensile_rod;
mod tillotson_hugoniot;
mod whipple;

use serde::Serialize;

/// How a value is judged against its reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Check {
    /// |value - reference| <= tolerance
    Within,
    /// value <= reference + tolerance
    AtMost,
    /// value >= reference - tolerance
    AtLeast,
    /// reported only (a figure without a pass criterion, e.g. a gap to an experiment)
    Report,
}

/// One checked figure of a rung.
#[derive(Clone, Debug, Serialize)]
pub struct RungResult {
    pub id: String,
    pub figure: String,
    pub value: f64,
    pub reference: f64,
    /// absolute tolerance, in `unit`
    pub tolerance: f64,
    pub unit: String,
    pub check: Check,
    pub passed: bool,
    /// wall time of the run behind the figure (s)
    pub seconds: f64,
    /// a failure the project knows of and documents (docs/validation.md): shown as
    /// "FAIL (known)", not counted against the exit code
    pub known_issue: bool,
}

impl RungResult {
    pub fn new(
        id: &str,
        figure: &str,
        value: f64,
        reference: f64,
        tolerance: f64,
        unit: &str,
        check: Check,
    ) -> Self {
        let passed = value.is_finite()
            && match check {
                Check::Within => (value - reference).abs() <= tolerance,
                Check::AtMost => value <= reference + tolerance,
                Check::AtLeast => value >= reference - tolerance,
                Check::Report => true,
            };
        RungResult {
            id: id.into(),
            figure: figure.into(),
            value,
            reference,
            tolerance,
            unit: unit.into(),
            check,
            passed,
            seconds: 0.0,
            known_issue: false,
        }
    }
    /// Mark a figure as a documented, known gap.
    pub fn known_issue(self) -> Self {
        self.known_issue_if(true)
    }
    /// [`RungResult::known_issue`] where `known` holds (a gap at one resolution only, say).
    pub fn known_issue_if(mut self, known: bool) -> Self {
        self.known_issue |= known;
        self
    }
    /// Whether this row makes the ladder fail.
    pub fn counts_as_failure(&self) -> bool {
        !self.passed && !self.known_issue
    }
    /// Relative tolerance helper: |value - reference| <= rel |reference|.
    pub fn relative(
        id: &str,
        figure: &str,
        value: f64,
        reference: f64,
        rel: f64,
        unit: &str,
    ) -> Self {
        Self::new(
            id,
            figure,
            value,
            reference,
            rel * reference.abs(),
            unit,
            Check::Within,
        )
    }
}

/// A rung of the ladder.
pub struct Rung {
    pub id: &'static str,
    pub description: &'static str,
    /// run it; `quick` for the CI resolution; `out` a folder for its pictures, if any
    pub run: fn(quick: bool, out: Option<&std::path::Path>) -> Result<Vec<RungResult>, String>,
}

/// Every rung, in ladder order.
pub fn ladder() -> Vec<Rung> {
    registry::all()
}

/// Run the ladder (or the rungs named in `only`). Errors of a rung become a failed row.
pub fn run(quick: bool, only: &[String], out: Option<&std::path::Path>) -> Vec<RungResult> {
    run_each(quick, only, out, |_, _| {}, |_, _| {})
}

/// The rungs `only` names (every rung when empty), in ladder order.
pub fn selected(only: &[String]) -> Vec<Rung> {
    ladder()
        .into_iter()
        .filter(|r| only.is_empty() || only.iter().any(|o| o == r.id))
        .collect()
}

/// [`run`], calling `start(k, rung)` before the k-th selected rung (from 0) runs and
/// `done(rung, rows)` with its rows as soon as it has finished (`strike validate` streams them).
pub fn run_each(
    quick: bool,
    only: &[String],
    out: Option<&std::path::Path>,
    mut start: impl FnMut(usize, &Rung),
    mut done: impl FnMut(&Rung, &[RungResult]),
) -> Vec<RungResult> {
    let mut rows = Vec::new();
    for (k, r) in selected(only).iter().enumerate() {
        start(k, r);
        let t0 = std::time::Instant::now();
        let res = (r.run)(quick, out);
        let secs = t0.elapsed().as_secs_f64();
        let mut v = match res {
            Ok(v) => v,
            Err(e) => vec![RungResult {
                id: r.id.into(),
                figure: format!("error: {e}"),
                value: f64::NAN,
                reference: f64::NAN,
                tolerance: f64::NAN,
                unit: String::new(),
                check: Check::Within,
                passed: false,
                seconds: secs,
                known_issue: false,
            }],
        };
        for x in &mut v {
            x.seconds = secs;
        }
        done(r, &v);
        rows.extend(v);
    }
    rows
}

/// The rows as a table for the terminal.
pub fn table(rows: &[RungResult]) -> String {
    let mut s = table_header();
    for r in rows {
        s.push_str(&table_row(r));
    }
    s
}

/// The header line of [`table`].
pub fn table_header() -> String {
    format!(
        "{:<22} {:<44} {:>13} {:>13} {:>11} {:<6} {:<5}\n",
        "id", "figure", "value", "reference", "tolerance", "unit", "result"
    )
}

/// The verdict of a row as the table prints it.
pub fn verdict(r: &RungResult) -> &'static str {
    if r.check == Check::Report {
        "report"
    } else if r.passed {
        "pass"
    } else if r.known_issue {
        "FAIL (known)"
    } else {
        "FAIL"
    }
}

/// The tolerance of a row as text.
pub fn tolerance_text(r: &RungResult) -> String {
    match r.check {
        Check::Within => format!("±{:.3e}", r.tolerance),
        Check::AtMost => format!("<= +{:.2e}", r.tolerance),
        Check::AtLeast => format!(">= -{:.2e}", r.tolerance),
        Check::Report => "report".into(),
    }
}

/// One line of [`table`].
pub fn table_row(r: &RungResult) -> String {
    format!(
        "{:<22} {:<44} {:>13.6e} {:>13.6e} {:>11} {:<6} {}\n",
        r.id,
        r.figure,
        r.value,
        r.reference,
        tolerance_text(r),
        r.unit,
        verdict(r)
    )
}

/// The rows as the JSON document of `strike validate --json`.
pub fn json(rows: &[RungResult]) -> serde_json::Value {
    serde_json::json!({ "rungs": rows })
}
