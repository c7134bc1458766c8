//! Bad input refused clearly, end to end through the CLI: every case exits with code 2, names
//! the key and the line (the line marked `# <-`; none where the case has no line), and writes
//! no output folder.

use std::path::{Path, PathBuf};
use std::process::Command;

const HEAD: &str = "geometry = \"plane-strain\"\n[solver]\nend_time = 1e-5\n";
const BAR: &str = "[[body]]\nname = \"bar\"\nmaterial = \"ofhc-copper\"\nspacing = 1e-3\nshape = { type = \"rectangle\", min = [0.0, 0.0], max = [4e-3, 1e-2] }\n";

/// What a case feeds the CLI.
enum Input {
    Text(String),
    Bytes(Vec<u8>),
    /// no scenario file at all
    Missing,
}

struct Case {
    label: &'static str,
    input: Input,
    /// the key the message must name ("" for none)
    key: &'static str,
}

fn t(label: &'static str, text: String, key: &'static str) -> Case {
    Case {
        label,
        input: Input::Text(text),
        key,
    }
}

fn cases() -> Vec<Case> {
    let h = HEAD;
    let body = |extra: &str| format!("{h}{BAR}{extra}");
    let bar = |from: &str, to: &str| format!("{h}{}", BAR.replace(from, to));
    let mut non_utf8 = format!("{h}{BAR}[[measure]]\nname = \"").into_bytes();
    non_utf8.extend([0xff, 0xfe]);
    non_utf8.extend(b"\" # <-\nkind = \"max\"\nfield = \"density\"\n");
    vec![
        t("syntax error", format!("{h}cfl = = 1 # <-\n{BAR}"), ""),
        t("unknown top-level key", format!("colour = 1 # <-\n{h}{BAR}"), "colour"),
        t("unknown solver key", format!("{h}cfl_max = 1 # <-\n{BAR}"), "solver.cfl_max"),
        t("unknown body key", body("spin = 1 # <-\n"), "body[0].spin"),
        t(
            "unknown nested key",
            format!("{h}[solver.viscosity]\ngamma = 1 # <-\n{BAR}"),
            "solver.viscosity.gamma",
        ),
        t("wrong type", bar("spacing = 1e-3", "spacing = \"fine\" # <-"), "body[0].spacing"),
        t("wrong type of table", format!("{h}viscosity = 3 # <-\n{BAR}"), "solver.viscosity"),
        t(
            "missing required key",
            format!("{h}[[body]] # <-\nname = \"a\"\nmaterial = \"steel\"\nshape = {{ type = \"circle\", center = [0.0, 0.0], radius = 1.0 }}\n"),
            "body[0].spacing",
        ),
        t("missing geometry", format!("[solver]\nend_time = 1.0\n{BAR}"), "geometry"),
        t("negative spacing", bar("spacing = 1e-3", "spacing = -1e-3 # <-"), "body[0].spacing"),
        t("zero spacing", bar("spacing = 1e-3", "spacing = 0.0 # <-"), "body[0].spacing"),
        t("zero density", body("density = 0.0 # <-\n"), "body[0].density"),
        t("negative temperature", body("temperature = -5.0 # <-\n"), "body[0].temperature"),
        t(
            "zero end time",
            format!("{}{BAR}", h.replace("end_time = 1e-5", "end_time = 0.0 # <-")),
            "solver.end_time",
        ),
        t("cfl above 1", format!("{h}cfl = 1.5 # <-\n{BAR}"), "solver.cfl"),
        t("zero h_over_dx", format!("{h}h_over_dx = 0.0 # <-\n{BAR}"), "solver.h_over_dx"),
        t(
            "unknown material",
            bar("material = \"ofhc-copper\"", "material = \"unobtainium\" # <-"),
            "body[0].material",
        ),
        t("unknown kernel", format!("{h}kernel = \"quintic\" # <-\n{BAR}"), "solver.kernel"),
        t(
            "unknown viscosity switch",
            format!("{h}[solver.viscosity]\nswitch = \"balsarra\" # <-\n{BAR}"),
            "solver.viscosity.switch",
        ),
        t(
            "overlapping bodies",
            body("[[body]] # <-\nname = \"b\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = { type = \"circle\", center = [2e-3, 5e-3], radius = 2e-3 }\n"),
            "body[1]",
        ),
        t(
            "body smaller than its spacing",
            format!("{h}[[body]] # <-\nname = \"a\"\nmaterial = \"steel\"\nspacing = 1.0\nshape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [1e-3, 1e-3] }}\n"),
            "body[0]",
        ),
        t(
            "wall crossing a body",
            body("[[wall]] # <-\npoint = [0.0, 5e-3]\nnormal = [0.0, 1.0]\n"),
            "wall[0]",
        ),
        t(
            "particle CSV with a bad row",
            format!("{h}[[body]]\nname = \"a\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = {{ type = \"csv\", file = \"bad.csv\" }} # <-\n"),
            "body[0].shape.file",
        ),
        t(
            "particle CSV with two particles at one position",
            format!("{h}[[body]]\nname = \"a\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = {{ type = \"csv\", file = \"dup.csv\" }} # <-\n"),
            "body[0].shape.file",
        ),
        t(
            "missing CSV file",
            format!("{h}[[body]]\nname = \"a\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = {{ type = \"csv\", file = \"nowhere.csv\" }} # <-\n"),
            "body[0].shape.file",
        ),
        Case {
            label: "missing scenario file",
            input: Input::Missing,
            key: "",
        },
        Case {
            label: "non-UTF-8 file",
            input: Input::Bytes(non_utf8),
            key: "",
        },
        t(
            "absurd particle count",
            bar("spacing = 1e-3", "spacing = 1e-9 # <-"),
            "body[0].spacing",
        ),
        t(
            "absurd snapshot count",
            body("[output]\nsnapshots = 4000000000 # <-\n"),
            "output.snapshots",
        ),
        t(
            "absurd snapshot interval",
            body("[output]\ninterval = 1e-30 # <-\n"),
            "output.interval",
        ),
        t(
            "checkpoint every zero",
            body("[output]\ncheckpoint = { every = 0.0 } # <-\n"),
            "output.checkpoint.every",
        ),
        t(
            "checkpoint unknown key",
            body("[output]\ncheckpoint = { evry = 1e-6 } # <-\n"),
            "output.checkpoint.evry",
        ),
        t(
            "checkpoint keep negative",
            body("[output.checkpoint]\nkeep = -1 # <-\n"),
            "output.checkpoint.keep",
        ),
        t(
            "checkpoint wall_minutes negative",
            body("[output.checkpoint]\nwall_minutes = -1.0 # <-\n"),
            "output.checkpoint.wall_minutes",
        ),
        t(
            "bounds of the wrong dimension",
            format!("{h}bounds = {{ min = [0.0], max = [1.0, 1.0] }} # <-\n{BAR}"),
            "solver.bounds.min",
        ),
        t(
            "bounds with min above max",
            format!("{h}bounds = {{ min = [1.0, 0.0], max = [0.0, 1.0] }} # <-\n{BAR}"),
            "solver.bounds.max",
        ),
        t(
            "body outside the bounds",
            format!("{h}bounds = {{ min = [0.0, 0.0], max = [1e-3, 1e-3] }} # <-\n{BAR}"),
            "solver.bounds",
        ),
        t(
            "measure of an unknown body",
            body("[[measure]]\nname = \"len\"\nkind = \"extent\"\nbody = \"rod\" # <-\naxis = \"y\"\n"),
            "measure[0].body",
        ),
    ]
}

fn marked_line(bytes: &[u8]) -> Option<usize> {
    String::from_utf8_lossy(bytes)
        .lines()
        .position(|l| l.contains("# <-"))
        .map(|i| i + 1)
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("strike-bad-inputs-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("bad.csv"), "x,y\n0.0,0.0\n1.0,oops\n").unwrap();
    std::fs::write(
        d.join("dup.csv"),
        "x,y\n0.0,0.0\n1e-3,0.0\n2e-3,0.0\n1e-3,1e-12\n",
    )
    .unwrap();
    d
}

fn check(dir: &Path, k: usize, case: &Case) {
    let file = dir.join(format!("case{k:02}.toml"));
    let bytes = match &case.input {
        Input::Text(s) => Some(s.clone().into_bytes()),
        Input::Bytes(b) => Some(b.clone()),
        Input::Missing => None,
    };
    if let Some(b) = &bytes {
        std::fs::write(&file, b).unwrap();
    }
    let out = dir.join(format!("out{k:02}"));
    let o = Command::new(env!("CARGO_BIN_EXE_strike"))
        .arg("run")
        .arg(&file)
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let label = case.label;
    assert_eq!(o.status.code(), Some(2), "{label}: {err}");
    assert!(!err.contains("panicked"), "{label}: {err}");
    assert!(!out.exists(), "{label}: output folder written");
    let line = bytes.as_deref().and_then(marked_line);
    // "FILE:LINE: KEY: message", each part only where it exists
    let mut want = format!("error: {}", file.display());
    if let Some(l) = line {
        want += &format!(":{l}");
    }
    if !case.key.is_empty() {
        want += &format!(": {}:", case.key);
    }
    assert!(err.contains(&want), "{label}: wanted '{want}' in {err}");
}

#[test]
fn every_bad_input_exits_2_naming_key_and_line() {
    let dir = scratch("table");
    let cases = cases();
    assert!(cases.len() >= 25);
    for (k, c) in cases.iter().enumerate() {
        check(&dir, k, c);
    }
    // `check` refuses the same files the same way
    let o = Command::new(env!("CARGO_BIN_EXE_strike"))
        .arg("check")
        .arg(dir.join("case00.toml"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_restart_checkpoint_exits_2() {
    let dir = scratch("restart");
    let file = dir.join("ok.toml");
    std::fs::write(&file, format!("{HEAD}{BAR}")).unwrap();
    let junk = dir.join("junk.ckpt");
    std::fs::write(&junk, b"not a checkpoint").unwrap();
    for (ck, what) in [
        (junk, "no STRIKECK magic"),
        (dir.join("absent.ckpt"), "cannot read"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_strike"))
            .arg("run")
            .arg(&file)
            .args(["--quiet", "--restart"])
            .arg(&ck)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains(what) && err.contains(&*ck.to_string_lossy()),
            "{err}"
        );
    }
}

#[test]
fn coincident_csv_particles_are_refused_naming_body_and_particles() {
    let dir = scratch("coincident");
    let file = dir.join("dup.toml");
    std::fs::write(
        &file,
        format!("{HEAD}[[body]]\nname = \"plate\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = {{ type = \"csv\", file = \"dup.csv\" }}\n"),
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_strike"))
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("body 'plate'"), "{err}");
    assert!(
        err.contains("coincident") && err.contains("#1") && err.contains("#3"),
        "{err}"
    );
}
