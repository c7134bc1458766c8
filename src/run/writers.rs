//! The output writers of a run: VTU snapshots with their PVD series, history.csv,
//! measurements.csv, PNG pictures, the measurement plots, the outlines and summary.json.
//! Over MPI processes each writes its piece of a snapshot (`rank-NNNN/NAME_SSSS.vtu`, its owned
//! particles with their ids) and rank 0 the `NAME_SSSS.pvtu` that lists them, which the .pvd
//! series points at; the other files come from rank 0.

use super::restart::RunState;
use super::{tag_fragments, RunError, RunResult};
use crate::fragments::Fragments;
use crate::output;
use crate::output::png::{field_picture, PictureOptions};
use crate::output::{csv::CsvWriter, pvd::PvdSeries, pvtu, summary, vtu, Frame};
use crate::scenario::{self, Scenario};
use crate::solver::{Fault, Globals, Simulation};
use serde_json::json;
use std::path::{Path, PathBuf};

pub(super) fn out_err(p: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Output(format!("{}: {e}", p.display()))
}

fn time_label(t: f64) -> String {
    if t < 1e-3 {
        format!("{:.2}us", t * 1e6)
    } else if t < 1.0 {
        format!("{:.3}ms", t * 1e3)
    } else {
        format!("{t:.3}s")
    }
}

const HISTORY_COLUMNS: [&str; 12] = [
    "time",
    "step",
    "dt",
    "kinetic",
    "internal",
    "total",
    "wall_work",
    "contact_work",
    "balance",
    "momentum_x",
    "momentum_y",
    "momentum_z",
];

/// The rows of the particles `ids` of a whole run's frame (in id order: the row of a particle
/// is its id, the ids being 0..n).
fn rows_by_id(whole: &Frame, ids: &[u32]) -> Result<Frame, RunError> {
    if ids.iter().any(|&i| i as usize >= whole.len()) {
        return Err(RunError::Output(
            "a particle id beyond the gathered frame".into(),
        ));
    }
    let take = |v: &[f64]| -> Vec<f64> { ids.iter().map(|&i| v[i as usize]).collect() };
    let take3 = |v: &[[f64; 3]]| -> Vec<[f64; 3]> { ids.iter().map(|&i| v[i as usize]).collect() };
    Ok(Frame {
        positions: take3(&whole.positions),
        body: ids.iter().map(|&i| whole.body[i as usize]).collect(),
        spacing: take(&whole.spacing),
        scalars: whole
            .scalars
            .iter()
            .map(|(n, v)| (n.clone(), take(v)))
            .collect(),
        vectors: whole
            .vectors
            .iter()
            .map(|(n, v)| (n.clone(), take3(v)))
            .collect(),
        body_names: whole.body_names.clone(),
        ..*whole
    })
}

/// The files of one run, opened in its output folder (appended to on a restart). Over several
/// processes every one keeps the series' state and rank 0 (`root`) writes the files; each
/// writes its own checkpoints (`ck_dir`).
pub(super) struct Writers<'a> {
    sc: &'a Scenario,
    pub dir: PathBuf,
    /// this process's checkpoint folder: `dir`, or `dir/rank-NNNN` over several processes
    pub ck_dir: PathBuf,
    root: bool,
    /// over MPI processes (even one): (this rank, the number of processes); snapshots in pieces
    pieces: Option<(usize, usize)>,
    pvd: PvdSeries,
    history: Option<CsvWriter>,
    measures: Option<CsvWriter>,
    /// number of the next snapshot file
    pub snapshot: usize,
    /// the bodies' outlines at t = 0 (axisymmetric runs), drawn beside the final ones
    outlines0: Vec<Option<crate::output::outline::Outline>>,
}

impl<'a> Writers<'a> {
    pub fn open(
        sc: &'a Scenario,
        dir: PathBuf,
        restored: Option<&RunState>,
        (rank, size): (usize, usize),
    ) -> Result<Self, RunError> {
        let root = rank == 0;
        let ck_dir = if size > 1 {
            dir.join(format!("rank-{rank:04}"))
        } else {
            dir.clone()
        };
        std::fs::create_dir_all(&dir).map_err(|e| {
            RunError::Output(format!(
                "cannot create the output folder {}: {e}",
                dir.display()
            ))
        })?;
        let st0 = restored.cloned().unwrap_or_default();
        let mut pvd = PvdSeries::new(dir.join(format!("{}.pvd", sc.name)));
        for (t, f) in &st0.pvd {
            pvd.push(*t, f.clone());
        }
        let open_csv = |p: &Path, cols: &[&str], bytes: u64| match restored {
            Some(_) => CsvWriter::append(p, cols, bytes),
            None => CsvWriter::new(p, cols),
        };
        let p = dir.join("history.csv");
        let history = match root {
            true => Some(
                open_csv(&p, &HISTORY_COLUMNS, st0.history_bytes).map_err(|e| out_err(&p, e))?,
            ),
            false => None,
        };
        let measures = if sc.measures.is_empty() || !root {
            None
        } else {
            let p = dir.join("measurements.csv");
            let mut cols = vec!["time"];
            cols.extend(sc.measures.iter().map(|m| m.name.as_str()));
            Some(open_csv(&p, &cols, st0.measures_bytes).map_err(|e| out_err(&p, e))?)
        };
        let pieces = crate::domain::world().map(|_| (rank, size));
        Ok(Self {
            sc,
            dir,
            ck_dir,
            root,
            pieces,
            pvd,
            history,
            measures,
            snapshot: st0.snapshot as usize,
            outlines0: Vec::new(),
        })
    }

    /// The first outputs of a run from t = 0: its outlines and snapshot 0. `frame`: the whole
    /// run's frame if the caller has it (gathered when needed).
    pub fn start(
        &mut self,
        sim: &dyn Simulation,
        frame: &mut Option<Frame>,
    ) -> Result<(), RunError> {
        // outlines are of axisymmetric runs only: gather only for them
        if self.pieces.is_none() || sim.geometry() == "axisymmetric" {
            let f = frame.get_or_insert_with(|| sim.frame());
            self.outlines0 = (0..f.body_names.len())
                .map(|b| crate::output::outline::outline(f, b as u32))
                .collect();
        }
        self.snapshot(sim, frame)
    }

    /// One row of history.csv.
    pub fn history(&mut self, sim: &dyn Simulation, g: &Globals) -> Result<(), RunError> {
        let row = [
            sim.time(),
            sim.steps() as f64,
            sim.dt(),
            g.kinetic,
            g.internal,
            g.total(),
            g.wall_work,
            g.contact_work,
            g.balance(),
            g.momentum[0],
            g.momentum[1],
            g.momentum[2],
        ];
        match self.history.as_mut() {
            Some(h) => h.row(&row).map_err(|e| out_err(&self.dir, e)),
            None => Ok(()),
        }
    }

    /// The next VTU snapshot, added to the PVD series (with `[output.fragments]`: the
    /// `fragment` field and the snapshot's fragment table). `frame`: the whole run's frame if
    /// the caller has it; made here when needed (gathered over the processes only for the
    /// fragments: a decomposed run writes each process's piece from its own particles).
    pub fn snapshot(
        &mut self,
        sim: &dyn Simulation,
        frame: &mut Option<Frame>,
    ) -> Result<(), RunError> {
        let base = format!("{}_{:04}", self.sc.name, self.snapshot);
        let Some((rank, size)) = self.pieces else {
            let frame = frame.get_or_insert_with(|| sim.frame());
            let file = format!("{base}.vtu");
            let p = self.dir.join(&file);
            self.fragment_table(frame)?;
            let enc = self.sc.output.vtu.encoding(frame.len());
            vtu::write_vtu_with(&p, frame, enc).map_err(|e| out_err(&p, e))?;
            return self.push_series(frame.time, file);
        };
        let (local, ids) = sim
            .piece()
            .ok_or_else(|| RunError::Output("a decomposed run without its piece".into()))?;
        let piece = match self.sc.output.fragments {
            // the fragments are the whole run's: tag the gathered frame, keep this piece's rows
            Some(_) => {
                let whole = match frame {
                    Some(f) => f,
                    None => frame.insert(sim.frame()),
                };
                self.fragment_table(whole)?;
                rows_by_id(whole, &ids)?
            }
            None => local,
        };
        let piece_file = |r: usize| format!("rank-{r:04}/{base}.vtu");
        let p = self.dir.join(piece_file(rank));
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|e| out_err(parent, e))?;
        }
        let n_global = sim.particles();
        let enc = self.sc.output.vtu.encoding(n_global);
        vtu::write_piece(&p, &piece, &ids, enc).map_err(|e| out_err(&p, e))?;
        let file = format!("{base}.pvtu");
        if self.root {
            let p = self.dir.join(&file);
            let sources: Vec<String> = (0..size).map(piece_file).collect();
            pvtu::write_pvtu(&p, &piece, &sources).map_err(|e| out_err(&p, e))?;
        }
        self.push_series(piece.time, file)
    }

    /// `[output.fragments]`: the `fragment` field on the (whole) frame and, from rank 0, the
    /// snapshot's fragment table.
    fn fragment_table(&self, frame: &mut Frame) -> Result<(), RunError> {
        if let Some(fr) = tag_fragments(self.sc, frame)? {
            if self.root {
                let p = self.dir.join(format!("fragments_{:04}.csv", self.snapshot));
                output::fragments::write_fragment_table(&p, frame, &fr)
                    .map_err(|e| out_err(&p, e))?;
            }
        }
        Ok(())
    }

    /// The snapshot `file` into the series (written by rank 0), and the next number.
    fn push_series(&mut self, time: f64, file: String) -> Result<(), RunError> {
        self.pvd.push(time, file);
        if self.root {
            self.pvd.write().map_err(|e| out_err(&self.dir, e))?;
        }
        self.snapshot += 1;
        Ok(())
    }

    /// One row of measurements.csv.
    pub fn measures(&mut self, time: f64, values: &[f64]) -> Result<(), RunError> {
        if let Some(m) = self.measures.as_mut() {
            let mut row = vec![time];
            row.extend(values);
            m.row(&row).map_err(|e| out_err(&self.dir, e))?;
        }
        Ok(())
    }

    /// The pictures `ks` of `[[output.pictures]]` of this frame.
    pub fn pictures(&self, frame: &Frame, ks: &[usize]) -> Result<(), RunError> {
        for &k in ks.iter().filter(|_| self.root) {
            let pic = &self.sc.output.pictures[k];
            let mut o = PictureOptions {
                field: pic.field.clone(),
                range: pic.range.map(|r| (r[0], r[1])),
                mirror_axis: pic.mirror,
                ..Default::default()
            };
            if let Some(ax) = pic.axes {
                o.axes = match ax {
                    scenario::PictureAxes::Xy | scenario::PictureAxes::Rz => (0, 1),
                    scenario::PictureAxes::Xz => (0, 2),
                    scenario::PictureAxes::Yz => (1, 2),
                };
            }
            if let Some(sec) = &pic.section {
                o.section = Some((
                    sec.axis.component(frame.axisymmetric),
                    sec.value,
                    0.5 * sec.thickness,
                ));
            }
            let p = self
                .dir
                .join(format!("{}_{}.png", pic.field, time_label(frame.time)));
            field_picture(&p, frame, &o).map_err(|e| out_err(&p, e))?;
        }
        Ok(())
    }

    /// Where the outputs stand, for a checkpoint's run state.
    pub fn state(&self) -> RunState {
        RunState {
            snapshot: self.snapshot as u64,
            pvd: self.pvd.entries().to_vec(),
            history_bytes: self.history.as_ref().map_or(0, |h| h.bytes()),
            measures_bytes: self.measures.as_ref().map_or(0, |h| h.bytes()),
            ..Default::default()
        }
    }

    /// After a numerical fault: the last snapshot and a summary naming the fault (best effort).
    pub fn failed(&mut self, sim: &dyn Simulation, fault: &Fault) {
        let _ = self.snapshot(sim, &mut None);
        if !self.root {
            return;
        }
        let _ = summary::write_json(
            &self.dir.join("summary.json"),
            &json!({"scenario": self.sc.name, "failed": fault.to_string(),
                    "time": sim.time(), "steps": sim.steps()}),
        );
    }

    /// summary.json, the measurement plots and the outlines at the end of the run.
    pub fn finish(
        &self,
        sim: &dyn Simulation,
        result: &RunResult,
        frame: &Frame,
        fragments: Option<&Fragments>,
        stopped_early: Option<&str>,
        restarted_from: Option<&Path>,
    ) -> Result<(), RunError> {
        // collective: every process, before rank 0 writes it
        let decomposition = sim.decomposition();
        if !self.root {
            return Ok(());
        }
        let sc = self.sc;
        let temps: Vec<_> = sc
            .bodies
            .iter()
            .filter_map(|b| sc.material(&b.material).and_then(|m| m.ok()))
            .map(|m| json!({"material": m.name, "temperature_model": format!("{:?}", m.thermal.model).to_lowercase()}))
            .collect();
        let measures: serde_json::Map<String, serde_json::Value> = result
            .measures
            .iter()
            .map(|(n, v)| (n.clone(), json!(v)))
            .collect();
        let memory = sim.memory_bytes();
        let mut s = json!({
            "scenario": sc.name,
            "geometry": sim.geometry(),
            "kernel": sim.kernel(),
            "particles": result.particles,
            "steps": result.steps,
            "final_time": result.final_time,
            "wall_time_s": result.wall_seconds,
            "particle_steps_per_second": result.particles as f64 * result.steps as f64 / result.wall_seconds.max(1e-9),
            "threads": rayon::current_num_threads(),
            "memory_bytes": memory,
            "memory_bytes_per_particle": memory as f64 / result.particles.max(1) as f64,
            "energy": {
                "initial": result.initial.total(),
                "final": result.last.total(),
                "wall_work": result.last.wall_work,
                "contact_work": result.last.contact_work,
                "relative_drift": result.energy_drift(),
            },
            "temperature": temps,
            "xsph": sc.solver.xsph,
            "viscosity": sc.solver.viscosity,
            "gradient_correction": sc.solver.gradient_correction,
            "contact": sc.solver.contact.enabled,
            "stopped_early": stopped_early,
            "restarted_from": restarted_from,
            "measurements": measures,
            "fragments": fragments.map(|fr| output::fragments::summary(frame, fr)),
        });
        if let (Some(d), Some(m)) = (decomposition, s.as_object_mut()) {
            m.insert("decomposition".into(), d);
        }
        if let Some(fr) = fragments {
            output::fragments::write_distribution(&self.dir, frame, fr)
                .map_err(RunError::Output)?;
        }
        summary::write_json(&self.dir.join("summary.json"), &s)
            .map_err(|e| out_err(&self.dir, e))?;
        // the measurements against time (not those timed over the run) and the outlines r(z)
        let named: Vec<(String, Option<&str>)> = sc
            .measures
            .iter()
            .map(|m| {
                let u = (!m.temporal()).then(|| scenario::measure::unit(m));
                (m.name.clone(), u)
            })
            .collect();
        crate::output::timeseries::write_measure_plots(&self.dir, &named, &result.measure_history)
            .map_err(|e| out_err(&self.dir, e))?;
        crate::output::outline::write_outlines(&self.dir, frame, &self.outlines0)
            .map_err(|e| out_err(&self.dir, e))
    }
}
