//! The command line as a user meets it: exit codes, outputs, messages.

mod common;

use std::process::Command;

fn strike() -> Command {
    Command::new(env!("CARGO_BIN_EXE_strike"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp_dir("cli", name)
}

#[test]
fn run_writes_every_output() {
    let out = tmp("sod");
    let st = strike()
        .args(["run", "examples/sod.toml", "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    for f in [
        "sod.pvd",
        "sod_0000.vtu",
        "sod_0020.vtu",
        "history.csv",
        "measurements.csv",
        "summary.json",
        "density_200.000ms.png",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["particles"], 400);
    let xs = s["measurements"]["shock_position"].as_f64().unwrap();
    assert!((xs - 0.2969).abs() < 0.01, "shock at {xs}");
    // no temporary files left behind
    for e in std::fs::read_dir(&out).unwrap() {
        let n = e.unwrap().file_name().into_string().unwrap();
        assert!(!n.ends_with(".tmp") && !n.contains(".tmp."), "left {n}");
    }
}

#[test]
fn bad_input_exits_2_naming_key_and_line_and_writes_nothing() {
    let d = tmp("bad");
    let f = d.join("bad.toml");
    std::fs::write(
        &f,
        "geometry = \"plane-strain\"\n[solver]\nend_time = 1e-6\ncfl = 1.5\n[[body]]\nname = \"a\"\nmaterial = \"steel\"\nspacing = 1e-3\nshape = { type = \"rectangle\", min = [0.0, 0.0], max = [1e-2, 1e-2] }\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = strike()
        .args(["run"])
        .arg(&f)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("solver.cfl") && err.contains(":4:"), "{err}");
    assert!(!out.exists(), "output written for a bad file");
    let o = strike().args(["check"]).arg(&f).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn check_and_materials() {
    let o = strike()
        .args(["check", "examples/sod.toml"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("400 particles"));
    let o = strike().args(["materials"]).output().unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("ofhc-copper") && s.contains("42crmo4"));
    let o = strike()
        .args(["materials", "ofhc-copper"])
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("Johnson") && s.contains("rho0"), "{s}");
    let o = strike()
        .args(["materials", "unobtainium"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn validate_json_and_unknown_rung() {
    let d = tmp("val");
    let j = d.join("v.json");
    let o = strike()
        .args(["validate", "--quick", "--only", "kernels", "--json"])
        .arg(&j)
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    let rungs = v["rungs"].as_array().unwrap();
    assert!(rungs.len() >= 12);
    for k in [
        "id",
        "figure",
        "value",
        "reference",
        "tolerance",
        "unit",
        "passed",
    ] {
        assert!(rungs[0].get(k).is_some(), "missing {k}");
    }
    let o = strike()
        .args(["validate", "--only", "nope"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn every_example_and_rung_scenario_checks() {
    let mut n = 0;
    for dir in ["examples", "validation"] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            // the plate and ring rungs generate their particle CSV files at run time
            let generated = dir == "validation"
                && std::fs::read_to_string(&p).is_ok_and(|t| t.contains("type = \"csv\""));
            if p.extension().is_some_and(|x| x == "toml") && !generated {
                let o = strike().arg("check").arg(&p).output().unwrap();
                assert!(
                    o.status.success(),
                    "{}: {}",
                    p.display(),
                    String::from_utf8_lossy(&o.stderr)
                );
                n += 1;
            }
        }
    }
    assert!(n >= 9, "only {n} scenario files found");
}

#[test]
fn symmetry_planes_with_clip_cut_bodies_to_a_quarter() {
    let o = strike()
        .args(["check", "examples/taylor-42crmo4-3d.toml"])
        .output()
        .unwrap();
    assert!(o.status.success());
    // a quarter of the 3D bar at dx 0.3 mm: 90 lattice columns inside the quarter disc x 108
    // layers (a full disc would hold 4 x 90)
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("9720 particles"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// `strike bench --seconds` sets the timed window per case; a window that is not a positive
/// number is refused before any work.
#[test]
fn bench_takes_a_timed_window() {
    let o = strike()
        .args(["bench", "--quick", "--seconds", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--seconds"));
    let o = strike()
        .args(["bench", "--quick", "--seconds", "0.05", "--threads", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    // the 10^4 and 10^5 blocks with and without the skin, all-pair, the 1024 cell-list block
    assert_eq!(
        out.lines().filter(|l| l.contains("2d block")).count(),
        6,
        "{out}"
    );
}

/// `strike bench` names the machine above its table and in its JSON; `--speedup` times each
/// case on one thread too and prints the ratio; `--against` divides the rates by an earlier
/// run's, case by case, and a file that is not such a run is refused before any work.
#[test]
fn bench_names_the_machine_and_gives_ratios() {
    let dir = tmp("bench-ratios");
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("first.json");
    let o = strike()
        .args([
            "bench",
            "--quick",
            "--seconds",
            "0.05",
            "--threads",
            "2",
            "--speedup",
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let head = out.lines().next().unwrap_or_default();
    assert!(
        head.starts_with("strike bench on ") && head.contains("logical CPUs"),
        "{out}"
    );
    assert!(out.contains("speedup"), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        v["machine"]["cpu"].as_str().is_some_and(|c| !c.is_empty()),
        "{v}"
    );
    let rows = v["results"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for r in rows {
        let (s, x, p) = (
            r["one_thread_particle_steps_per_second"].as_f64().unwrap(),
            r["speedup"].as_f64().unwrap(),
            r["particle_steps_per_second"].as_f64().unwrap(),
        );
        assert!(s > 0.0 && (x - p / s).abs() <= 1e-12 * x, "{r}");
    }
    // the same run against itself: every case found, each ratio its own rate over the file's
    let o = strike()
        .args([
            "bench",
            "--quick",
            "--seconds",
            "0.05",
            "--threads",
            "1",
            "--against",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let from = out.find("against ").expect("an against table");
    assert_eq!(
        out[from..]
            .lines()
            .filter(|l| l.contains("2d block"))
            .count(),
        6,
        "{out}"
    );
    // not a bench file: refused at once, nothing timed
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"steps\": 3}").unwrap();
    let o = strike()
        .args(["bench", "--quick", "--against"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("results"));
    assert!(o.stdout.is_empty());
}

#[test]
fn materials_name_prints_a_table_with_units_and_sources() {
    let o = strike().args(["materials", "4340-steel"]).output().unwrap();
    assert!(o.status.success());
    let s = String::from_utf8(o.stdout).unwrap();
    let header = s
        .lines()
        .find(|l| l.starts_with("parameter"))
        .unwrap_or_else(|| panic!("no header in\n{s}"));
    for w in ["value", "unit", "source"] {
        assert!(header.contains(w), "{header}");
    }
    let rho0 = s
        .lines()
        .find(|l| l.starts_with("rho0 "))
        .unwrap_or_else(|| panic!("no rho0 row in\n{s}"));
    assert!(rho0.contains("7830") && rho0.contains("kg/m^3") && rho0.contains("Steinberg"));
    assert!(!s.contains("sources"), "raw dump:\n{s}");
}
