//! The `strike` command line: a thin layer over the library.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use strike::{bench, material, run, scenario, validate};

#[derive(Parser)]
#[command(
    name = "strike",
    version,
    about = "SPH for high-velocity impact of solids"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scenario file
    Run {
        file: PathBuf,
        /// output folder (default: the scenario's output.dir or out/<name>)
        #[arg(long)]
        out: Option<PathBuf>,
        /// worker threads (default: all cores)
        #[arg(long)]
        threads: Option<usize>,
        /// no progress bar
        #[arg(long)]
        quiet: bool,
        /// go on from a checkpoint of this scenario (default --out: the checkpoint's folder)
        #[arg(long, value_name = "CHECKPOINT")]
        restart: Option<PathBuf>,
    },
    /// Check a scenario file without running it
    Check { file: PathBuf },
    /// List the material library, or print one material with its sources
    Materials { name: Option<String> },
    /// Run the validation ladder
    Validate {
        /// CI resolutions
        #[arg(long)]
        quick: bool,
        /// run only these rungs (repeatable)
        #[arg(long)]
        only: Vec<String>,
        /// write the results as JSON
        #[arg(long)]
        json: Option<PathBuf>,
        /// write each rung's outputs and pictures under this folder
        #[arg(long)]
        out: Option<PathBuf>,
        /// write a self-contained HTML report (index.html, plots/) into this folder
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Run a scenario over the cartesian product of a set of values per key
    Sweep {
        file: PathBuf,
        /// KEY=V1,V2,...: a dotted TOML key (`body.bar.velocity`, `solver.cfl`) and its values
        /// (repeatable; every combination runs)
        #[arg(long = "set", value_name = "KEY=V1,V2,...", required = true)]
        sets: Vec<strike::sweep::SetSpec>,
        /// output folder (default: out/<name>-sweep); one subfolder per case, sweep.csv
        #[arg(long)]
        out: Option<PathBuf>,
        /// PNG of this measurement against the first key's value (<out>/<MEASURE>.png)
        #[arg(long, value_name = "MEASURE")]
        plot: Vec<String>,
        /// cases run at the same time (default: as many as the threads allow, at most the cases)
        #[arg(long)]
        jobs: Option<usize>,
        /// worker threads in all, split among the jobs (default: all cores)
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Measure particle-steps per second
    Bench {
        #[arg(long)]
        json: Option<PathBuf>,
        /// smaller sizes only
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        threads: Option<usize>,
        /// PNG of the cost per particle-step against the particle count (2D, cell list)
        #[arg(long)]
        plot: Option<PathBuf>,
        /// seconds timed per case (longer windows average out a noisy machine)
        #[arg(long, default_value_t = 2.0)]
        seconds: f64,
        /// time each case on one thread too, just before, and print the speed-up
        #[arg(long)]
        speedup: bool,
        /// an earlier run's --json (this build or another, e.g. an older commit): print this
        /// run's rate over its rate, case by case
        #[arg(long)]
        against: Option<PathBuf>,
    },
}

/// "1 thread", "2 threads".
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// An earlier `strike bench --json` file, checked to hold a list of results.
fn read_bench_json(path: &std::path::Path) -> Result<serde_json::Value, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--against {}: {e}", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("--against {}: not JSON: {e}", path.display()))?;
    if !v.get("results").is_some_and(|r| r.is_array()) {
        return Err(format!(
            "--against {}: no \"results\" list (a file of `strike bench --json`?)",
            path.display()
        ));
    }
    Ok(v)
}

fn threads(n: Option<usize>) {
    if let Some(n) = n {
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
}

/// Run the ladder, printing each rung's rows on stdout as it finishes. While a rung runs, a
/// spinner with its name and elapsed time on a terminal's stderr; elsewhere (CI logs) a plain
/// line when it starts and one every minute it goes on.
fn validate_streaming(
    quick: bool,
    only: &[String],
    out: Option<&std::path::Path>,
) -> Vec<validate::RungResult> {
    use std::io::{IsTerminal, Write};
    use std::sync::mpsc;
    use std::time::Duration;
    let total = validate::selected(only).len();
    let tty = std::io::stderr().is_terminal() && strike::progress::ANIMATED;
    print!("{}", validate::table_header());
    let _ = std::io::stdout().flush();
    // the spinner (terminal) or the heartbeat thread (elsewhere) of the running rung, and its start
    type Beat = (mpsc::Sender<()>, std::thread::JoinHandle<()>);
    let state: std::cell::RefCell<(
        Option<strike::progress::Spinner>,
        Option<Beat>,
        std::time::Instant,
    )> = std::cell::RefCell::new((None, None, std::time::Instant::now()));
    validate::run_each(
        quick,
        only,
        out,
        |k, r| {
            let label = format!("[{}/{total}] {}", k + 1, r.id);
            let mut st = state.borrow_mut();
            st.2 = std::time::Instant::now();
            let spinner = if tty {
                strike::progress::Spinner::start(format!("{label}: {}", r.description))
            } else {
                None
            };
            if spinner.is_some() {
                st.0 = spinner;
            } else {
                eprintln!("validate: {label} running: {}", r.description);
                let (tx, rx) = mpsc::channel::<()>();
                let t0 = std::time::Instant::now();
                let h = std::thread::spawn(move || {
                    while let Err(mpsc::RecvTimeoutError::Timeout) =
                        rx.recv_timeout(Duration::from_secs(60))
                    {
                        eprintln!(
                            "validate: {label} still running ({:.0} s)",
                            t0.elapsed().as_secs_f64()
                        );
                    }
                });
                st.1 = Some((tx, h));
            }
        },
        |r, rows| {
            let mut st = state.borrow_mut();
            if let Some(pb) = st.0.take() {
                pb.finish();
            }
            if let Some((tx, h)) = st.1.take() {
                let _ = tx.send(());
                let _ = h.join();
            }
            if !tty {
                eprintln!(
                    "validate: {} done in {:.1} s",
                    r.id,
                    st.2.elapsed().as_secs_f64()
                );
            }
            for row in rows {
                print!("{}", validate::table_row(row));
            }
            let _ = std::io::stdout().flush();
        },
    )
}

/// `strike sweep`: every case checked before any runs (exit 2 naming key and line), then run;
/// exit 1 when a case failed or an output cannot be written.
fn sweep(
    file: &std::path::Path,
    sets: &[strike::sweep::SetSpec],
    out: Option<PathBuf>,
    plots: &[String],
    jobs: Option<usize>,
    threads: Option<usize>,
) -> ExitCode {
    use strike::sweep;
    let cases = match sweep::cases(file, sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let sc0 = &cases[0].scenario;
    for p in plots {
        if !sc0.measures.iter().any(|m| &m.name == p) {
            let names: Vec<&str> = sc0.measures.iter().map(|m| m.name.as_str()).collect();
            eprintln!(
                "error: --plot {p}: no measure of that name in {}; measures: {}",
                file.display(),
                names.join(", ")
            );
            return ExitCode::from(2);
        }
    }
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-sweep", sc0.name)));
    let threads = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let jobs = jobs.unwrap_or(threads).clamp(1, cases.len());
    eprintln!(
        "strike: sweep of '{}': {} cases, {jobs} at a time, {} threads each, into {}",
        sc0.name,
        cases.len(),
        (threads / jobs).max(1),
        out.display()
    );
    let results = sweep::run_cases(&cases, sets, &out, jobs, threads, |r| match &r.result {
        Ok(x) => eprintln!(
            "  {}: {} steps, {:.1} s",
            r.dir.display(),
            x.steps,
            x.wall_seconds
        ),
        Err(e) => eprintln!("  {}: failed: {e}", r.dir.display()),
    });
    let csv = out.join("sweep.csv");
    let table = sweep::table(sets, &results);
    if let Err(e) = strike::output::atomic::write_atomic(&csv, table.as_bytes()) {
        eprintln!("error: {}: {e}", csv.display());
        return ExitCode::from(1);
    }
    print!("{table}");
    println!("sweep table: {}", csv.display());
    for p in plots {
        let unit = sc0
            .measures
            .iter()
            .find(|m| &m.name == p)
            .map_or("", strike::scenario::measure::unit);
        let png = out.join(format!("{p}.png"));
        match sweep::plot(&png, sets, &results, p, unit) {
            Ok(()) => println!("plot: {}", png.display()),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        }
    }
    if results.iter().any(|r| r.result.is_err()) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Run {
            file,
            out,
            threads: t,
            quiet,
            restart,
        } => {
            threads(t);
            // under mpirun/srun: MPI up for the whole run (finalized when this is dropped)
            #[cfg(feature = "mpi")]
            let _universe = strike::domain::mpi::init_if_launched();
            let root = strike::domain::is_root();
            let sc = match scenario::load(&file) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let out = out.or_else(|| {
                restart.as_ref().map(|c| {
                    let dir = c.parent().map(PathBuf::from).unwrap_or_default();
                    // a process's checkpoint of an MPI run lies in <out>/rank-NNNN/
                    match dir.file_name().and_then(|n| n.to_str()) {
                        Some(n) if n.starts_with("rank-") => {
                            dir.parent().map(PathBuf::from).unwrap_or_default()
                        }
                        _ => dir,
                    }
                })
            });
            let opts = run::RunOptions {
                out_dir: out,
                progress: !quiet,
                write: true,
            };
            if let Err(e) = run::install_signal_handlers() {
                eprintln!("warning: cannot catch SIGINT/SIGTERM: {e}");
            }
            let ctl = run::RunControl {
                restart,
                ..Default::default()
            };
            let ranks = strike::domain::world().map_or(1, |c| c.size());
            if root {
                eprintln!(
                    "strike: running '{}' ({}, {}, end time {:e} s, {}{})",
                    sc.name,
                    sc.geometry.name(),
                    count(sc.bodies.len(), "body", "bodies"),
                    sc.solver.end_time,
                    count(rayon::current_num_threads(), "thread", "threads"),
                    if ranks > 1 {
                        format!(" on each of {ranks} processes")
                    } else {
                        String::new()
                    }
                );
            }
            match run::run_with(&sc, &opts, &ctl) {
                Ok(_) if !root => ExitCode::SUCCESS,
                Ok(r) => {
                    println!(
                        "{} particles, {} steps, t = {:.6e} s, {:.2} s wall, {:.3e} particle-steps/s, energy drift {:.2e}",
                        r.particles,
                        r.steps,
                        r.final_time,
                        r.wall_seconds,
                        r.particles as f64 * r.steps as f64 / r.wall_seconds.max(1e-9),
                        r.energy_drift()
                    );
                    for (n, v) in &r.measures {
                        println!("  {n} = {v:.6e}");
                    }
                    if let Some(d) = &r.out_dir {
                        println!("outputs in {}", d.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(run::RunError::Interrupted(p)) => {
                    eprintln!(
                        "strike: interrupted; checkpoint written to {p}\ncontinue with: strike run {} --restart {p}",
                        file.display(),
                        p = p.display()
                    );
                    ExitCode::from(130)
                }
                Err(e) => {
                    if root || !matches!(e, run::RunError::Numerical(_)) {
                        eprintln!("error: {e}");
                    }
                    // a numerical fault is agreed by every process; any other error may be
                    // this process's alone: stop them all with its code
                    match strike::domain::world() {
                        Some(c) if c.size() > 1 && !matches!(e, run::RunError::Numerical(_)) => {
                            c.abort(e.exit_code())
                        }
                        _ => ExitCode::from(e.exit_code() as u8),
                    }
                }
            }
        }
        Cmd::Check { file } => match scenario::load(&file) {
            Ok(sc) => match sc.build() {
                Ok(b) => {
                    let n: usize = b.iter().map(|b| b.seeds.len()).sum();
                    println!(
                        "{}: ok ({}, {} bodies, {} particles)",
                        file.display(),
                        sc.geometry.name(),
                        b.len(),
                        n
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            },
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Cmd::Materials { name } => match name {
            None => {
                println!(
                    "{:<18} {:<14} {:<16} {:>9}",
                    "name", "eos", "strength", "rho0"
                );
                for m in material::library::all() {
                    println!(
                        "{:<18} {:<14} {:<16} {:>9}",
                        m.name,
                        m.eos.name(),
                        m.strength.name(),
                        m.rho0
                    );
                }
                println!("\n`strike materials NAME` prints one with the source of every number.");
                ExitCode::SUCCESS
            }
            Some(n) => match material::library::find(&n) {
                Some(m) => {
                    print!("{}", material::library::table_text(&m));
                    ExitCode::SUCCESS
                }
                None => {
                    eprintln!("error: no material '{n}' in the library (see `strike materials`)");
                    ExitCode::from(2)
                }
            },
        },
        Cmd::Validate {
            quick,
            only,
            json,
            out,
            report,
            threads: t,
        } => {
            threads(t);
            let known: Vec<&str> = validate::ladder().iter().map(|r| r.id).collect();
            if let Some(bad) = only.iter().find(|o| !known.contains(&o.as_str())) {
                eprintln!("error: no rung '{bad}'; rungs: {}", known.join(", "));
                return ExitCode::from(2);
            }
            let rows = validate_streaming(quick, &only, out.as_deref());
            let failed = rows.iter().filter(|r| r.counts_as_failure()).count();
            let known = rows.iter().filter(|r| !r.passed && r.known_issue).count();
            let passed = rows.iter().filter(|r| r.passed).count();
            if known > 0 {
                println!("known failures (documented in docs/validation.md): {known}");
            }
            println!("validate: {passed} passed, {failed} failed");
            if let Some(j) = json {
                let text = serde_json::to_string_pretty(&validate::json(&rows)).unwrap_or_default();
                if let Err(e) = strike::output::atomic::write_atomic(&j, text.as_bytes()) {
                    eprintln!("error: {e}");
                    return ExitCode::from(1);
                }
            }
            if let Some(dir) = report {
                let title = format!(
                    "strike validate{}{}",
                    if quick { " --quick" } else { "" },
                    only.iter()
                        .map(|o| format!(" --only {o}"))
                        .collect::<String>()
                );
                match validate::report::write(&dir, &rows, &title) {
                    Ok(p) => println!("report: {}", p.display()),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(1);
                    }
                }
            }
            if failed > 0 {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            }
        }
        Cmd::Sweep {
            file,
            sets,
            out,
            plot,
            jobs,
            threads: t,
        } => sweep(&file, &sets, out, &plot, jobs, t),
        Cmd::Bench {
            json,
            quick,
            threads: t,
            plot,
            seconds,
            speedup,
            against,
        } => {
            threads(t);
            if !(seconds > 0.0 && seconds.is_finite()) {
                eprintln!("error: --seconds must be a positive number, not {seconds}");
                return ExitCode::from(2);
            }
            // the earlier run is read before any work, so that a bad file costs nothing
            let earlier = match against.as_deref().map(read_bench_json).transpose() {
                Ok(e) => e,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let one = if speedup {
                match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
                    Ok(p) => Some(p),
                    Err(e) => {
                        eprintln!("error: a one-thread pool for --speedup: {e}");
                        return ExitCode::from(1);
                    }
                }
            } else {
                None
            };
            let machine = bench::machine();
            println!(
                "strike bench on {machine}; {}",
                count(rayon::current_num_threads(), "thread", "threads")
            );
            let extra = if speedup {
                format!(" {:>14} {:>7}", "1-thr p-st/s", "speedup")
            } else {
                String::new()
            };
            println!(
                "{:<36} {:>9} {:<10} {:>5} {:>6} {:>8} {:>9} {:>14} {:>8} {:>6} {:>7}{extra}",
                "case",
                "particles",
                "search",
                "skin",
                "steps",
                "rebuilds",
                "seconds",
                "p-steps/s",
                "nbrs",
                "B/part",
                "B total"
            );
            let rows = bench::run(quick, seconds, one.as_ref(), |r| {
                let extra = match (r.one_thread_particle_steps_per_second, r.speedup) {
                    (Some(s), Some(x)) => format!(" {s:>14.4e} {x:>7.3}"),
                    _ => String::new(),
                };
                println!(
                    "{:<36} {:>9} {:<10} {:>5} {:>6} {:>8} {:>9.3} {:>14.4e} {:>8.1} {:>6} {:>7.0}{extra}",
                    r.case,
                    r.particles,
                    r.search,
                    r.skin,
                    r.steps,
                    r.rebuilds,
                    r.seconds,
                    r.particle_steps_per_second,
                    r.neighbours_per_particle,
                    r.bytes_per_particle,
                    r.memory_bytes_per_particle
                )
            });
            if let (Some(e), Some(path)) = (&earlier, &against) {
                let theirs = e
                    .get("machine")
                    .and_then(|m| m.get("cpu"))
                    .and_then(|c| c.as_str())
                    .unwrap_or("not recorded");
                println!(
                    "against {} (its machine: {theirs}): this run's rate over that run's",
                    path.display()
                );
                let ratios = bench::against(&rows, e);
                if ratios.is_empty() {
                    println!("  no case of this run is in that file");
                }
                for (k, x) in ratios {
                    let r = &rows[k];
                    println!(
                        "  {:<36} {:>9} {:<10} {:>5} {:>7.3}",
                        r.case, r.particles, r.search, r.skin, x
                    );
                }
            }
            if let Some(j) = json {
                let text = serde_json::to_string_pretty(&serde_json::json!({
                    "machine": machine,
                    "threads": rayon::current_num_threads(),
                    "results": rows
                }))
                .unwrap_or_default();
                if let Err(e) = strike::output::atomic::write_atomic(&j, text.as_bytes()) {
                    eprintln!("error: {e}");
                    return ExitCode::from(1);
                }
            }
            if let Some(p) = plot {
                if let Err(e) = bench::plot_scaling(&p, &rows) {
                    eprintln!("error: {e}");
                    return ExitCode::from(1);
                }
            }
            ExitCode::SUCCESS
        }
    }
}
