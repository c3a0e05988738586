//! The run loop: output folder, filling and settling (or a restart from a
//! checkpoint), the coupled intervals with a progress bar (plain lines
//! when not on a terminal), the time series, VTK frames and checkpoints,
//! a clean stop on Ctrl-C (a checkpoint written), and a stop with the
//! reason when the run blows up (the last good checkpoint kept).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::Value;

use crate::checkpoint;
use crate::error::SceneError;
use crate::output::Output;
use crate::scene::Scene;
use crate::simulation::{Simulation, contact_model, dem_config};
use granflow_parallel::StartRanks;

/// Set to stop a run at the end of its present interval (with a
/// checkpoint); the command line sets it on Ctrl-C.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// How a run is asked for.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// The output folder (default: a new numbered one under
    /// `./granflow-out/`).
    pub out: Option<PathBuf>,
    /// Write into a folder that holds results.
    pub force: bool,
    /// Continue from this checkpoint (a settled bed or a run's).
    pub restart: Option<PathBuf>,
    /// Restart as a fork ([`checkpoint::FORK_MAY_CHANGE`] may differ).
    pub fork: bool,
    /// Print nothing but errors.
    pub quiet: bool,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    /// It reached the scene's end.
    Finished,
    /// It was stopped (Ctrl-C); the checkpoint continues it.
    Stopped,
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The output folder.
    pub dir: PathBuf,
    /// How it ended.
    pub ending: Ending,
    /// The summary written to `summary.json`.
    pub summary: Value,
    /// Wall time (s).
    pub wall_s: f64,
}

struct Reporter {
    bar: Option<ProgressBar>,
    quiet: bool,
    last_line: Instant,
}

impl Reporter {
    fn new(quiet: bool, len: u64) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new(len);
            b.set_style(
                ProgressStyle::with_template("{bar:30} {percent:>3}% {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b
        });
        Self {
            bar,
            quiet,
            last_line: Instant::now(),
        }
    }

    fn line(&self, s: &str) {
        if self.quiet {
            return;
        }
        match &self.bar {
            Some(b) => b.println(s),
            None => eprintln!("{s}"),
        }
    }

    fn update(&mut self, pos: u64, len: u64, msg: String) {
        if let Some(b) = &self.bar {
            b.set_position(pos);
            b.set_message(msg);
        } else if !self.quiet && (self.last_line.elapsed().as_secs_f64() > 10.0 || pos == len) {
            eprintln!("{:>5.1} % {msg}", 100.0 * pos as f64 / len.max(1) as f64);
            self.last_line = Instant::now();
        }
    }

    fn done(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Run `scene` with `opts`.
pub fn run(scene: Scene, opts: &RunOptions) -> Result<RunReport, SceneError> {
    run_on(scene, opts, None)
}

/// Run `scene` with `opts`, its DEM on `ranks` where given (every rank
/// calls this with the same scene and options: each holds the simulation
/// whole, the ranks step the particles, rank 0 writes the files and the
/// progress; see [`Simulation::on_ranks`]). The summary of a rank other
/// than 0 is null.
pub fn run_on(
    scene: Scene,
    opts: &RunOptions,
    ranks: Option<Box<dyn StartRanks>>,
) -> Result<RunReport, SceneError> {
    let threads = scene.scene.threads;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads);
    let refused =
        |e: rayon::ThreadPoolBuildError| SceneError::value("scene.threads", threads, e.to_string());
    let Some(ranks) = ranks else {
        let pool = pool.build().map_err(refused)?;
        return pool.install(|| run_in_pool(scene, opts, None));
    };
    // A rank's calls stay on its own thread (an MPI process's main
    // thread, as MPI's default thread level asks), made a worker of its
    // pool so that the parallel loops of a step do not hand their work
    // over from another thread.
    let _pool = pool.use_current_thread().build().map_err(refused)?;
    run_in_pool(scene, opts, Some(ranks))
}

/// On ranks, whether any rank failed: a rank whose own step went well
/// returns this in place of the others' error (each rank prints its own;
/// rank 0's names the cause where it is rank 0's).
fn agree<T>(ranks: Option<&dyn StartRanks>, done: Result<T, SceneError>) -> Result<T, SceneError> {
    let failed = ranks.is_some_and(|r| r.any(done.is_err()));
    match done {
        Ok(_) if failed => Err(SceneError::physics(
            "ranks",
            "another rank refused the run (its error is on its output)",
        )),
        d => d,
    }
}

fn run_in_pool(
    scene: Scene,
    opts: &RunOptions,
    ranks: Option<Box<dyn StartRanks>>,
) -> Result<RunReport, SceneError> {
    let wall = Instant::now();
    let writer = ranks.as_ref().is_none_or(|r| r.rank() == 0);
    let existed = opts.out.as_deref().is_some_and(Path::exists);
    let prepared = if writer {
        Output::prepare(opts.out.as_deref(), &scene.scene.name, opts.force).map(Some)
    } else {
        Ok(None)
    };
    let mut out = agree(ranks.as_deref(), prepared)?;
    // The state first: a run refused here (a checkpoint of another scene,
    // an apparatus that cannot be built) leaves no file behind, and a
    // folder it made is removed, so the same --out can be used again.
    let built = match &opts.restart {
        Some(path) if opts.fork => checkpoint::read_fork(path, scene.clone()),
        Some(path) => checkpoint::read(path, scene.clone()).map(|s| (s, Vec::new())),
        None => Simulation::new(scene.clone()).map(|s| (s, Vec::new())),
    };
    let built = agree(ranks.as_deref(), built).and_then(|(mut sim, forked)| {
        if let Some(r) = ranks {
            if sim.scene.binder.is_some() {
                return Err(SceneError::value(
                    "binder",
                    "given",
                    "wet contacts do not run on MPI ranks yet: run it without mpirun",
                ));
            }
            let started = r.start(
                sim.dem().state(),
                sim.apparatus.walls.clone(),
                contact_model(&sim.scene)?,
                dem_config(&sim.scene, &sim.apparatus)?,
            );
            sim.on_ranks(started.map_err(|e| SceneError::physics("ranks", e))?);
        }
        Ok((sim, forked))
    });
    let (mut sim, forked) = match built {
        Ok(b) => b,
        Err(e) => {
            if let Some(out) = &out
                && !existed
            {
                let _ = std::fs::remove_dir(&out.dir);
            }
            return Err(e);
        }
    };
    let dir = out.as_ref().map(|o| o.dir.clone()).unwrap_or_default();
    let resolved = scene.resolved_toml();
    if let Some(out) = &out {
        out.write("scene.resolved.toml", resolved.as_bytes())?;
    }
    let interval_s = scene.scene.gas_dt;
    let end = scene.scene.startup + scene.scene.duration;
    let total = (end / interval_s).round() as u64;
    let mut rep = Reporter::new(opts.quiet || !writer, total);
    rep.line(&format!(
        "granflow run: scene {} ({}), output {}{}",
        scene.scene.name,
        scene.scene.kind.name(),
        dir.display(),
        sim.ranks().map_or(String::new(), |r| format!(
            ", the DEM on {} ranks",
            r.size()
        ))
    ));
    if !opts.quiet && writer {
        for l in resolved.lines() {
            rep.line(&format!("  {l}"));
        }
    }
    match &opts.restart {
        Some(path) => {
            if opts.fork {
                rep.line(&format!(
                    "a fork of {}: {}",
                    path.display(),
                    if forked.is_empty() {
                        "no key differs".to_string()
                    } else {
                        forked.join("; ")
                    }
                ));
                if let Some(out) = &mut out {
                    out.forked_with = forked;
                }
            }
            // The time series continues: rows an earlier run wrote into
            // this folder up to the checkpoint's time are kept. A run
            // observes before it checkpoints in the same interval, and a
            // stopped run's last checkpoint follows its last row, so the
            // row at the checkpoint's time is the earlier run's own.
            let kept = match &mut out {
                Some(out) if sim.coupled() => out.keep_rows_before(sim.time + 0.5 * interval_s),
                _ => 0,
            };
            rep.line(&format!(
                "restarted from {} at t = {:.5} s ({}); {kept} earlier time-series rows kept",
                path.display(),
                sim.time,
                if sim.coupled() {
                    "coupled"
                } else {
                    "settled bed"
                }
            ));
        }
        None => {
            rep.line(&format!(
                "poured {} particles ({:.3} kg); settling ...",
                sim.dem().particles.len(),
                scene.batch_mass()
            ));
            let settled = sim.settle(|t, v| {
                if !opts.quiet && writer && ((t * 1e3).round() as u64).is_multiple_of(50) {
                    eprintln!("  settling t = {t:.3} s, rms speed {v:.2e} m/s");
                }
            })?;
            rep.line(&format!(
                "settled after {settled:.3} s (rms speed {:.2e} m/s)",
                sim.rms_speed()
            ));
            checkpoint::write(&sim, &dir.join("settled.ckpt"))?;
        }
    }
    sim.start_gas()?;
    let steps_at_start = sim.particle_steps();
    let pos_at_start = (sim.time / interval_s).round() as u64;
    let run_start = Instant::now();
    let every = scene.output.every;
    let half = 0.5 * interval_s;
    // The next row on the output grid: after a restart, the first grid
    // time after the checkpoint's (the rows up to it are kept), so that a
    // run stopped anywhere and continued gives the rows of one that was not;
    // from the start, the first interval's.
    let mut next_row = if opts.restart.is_some() && sim.coupled() {
        ((sim.time + half) / every).floor() * every + every
    } else {
        (sim.time / every).floor() * every
    };
    let vtk_every = scene.output.vtk_every;
    // The next frame: the first grid time after now (the frame at the
    // start is written below; after a restart, the one at the checkpoint's
    // time, if on the grid, is the earlier run's). The grid time at or
    // after now wrote a second frame one interval after each start.
    let mut next_vtk = if vtk_every > 0.0 {
        ((sim.time + half) / vtk_every).floor() * vtk_every + vtk_every
    } else {
        f64::INFINITY
    };
    let ckpt_every = scene.restart.every;
    let mut next_ckpt = if ckpt_every > 0.0 {
        (sim.time / ckpt_every).floor() * ckpt_every + ckpt_every
    } else {
        f64::INFINITY
    };
    let ckpt_path = dir.join("checkpoint.ckpt");
    let rate = |sim: &Simulation| {
        let w = run_start.elapsed().as_secs_f64();
        if w > 0.0 {
            (sim.particle_steps() - steps_at_start) / w
        } else {
            0.0
        }
    };
    let mut ending = Ending::Finished;
    if let Some(out) = &mut out
        && vtk_every > 0.0
        && sim.time <= half
    {
        out.write_vtk(&sim)?;
    }
    while sim.time < end - half {
        // On ranks all stop together (Ctrl-C reaches them one by one).
        let stop = STOP.load(Ordering::Relaxed);
        if sim.ranks().map_or(stop, |r| r.any(stop)) {
            ending = Ending::Stopped;
            break;
        }
        if let Err(e) = sim.step() {
            rep.done();
            return Err(blow_up(&sim, e.to_string(), &ckpt_path, out.as_ref()));
        }
        if let Some(why) = check_limits(&sim) {
            rep.done();
            return Err(blow_up(&sim, why, &ckpt_path, out.as_ref()));
        }
        if sim.time >= next_row - half {
            if let Some(out) = &mut out {
                out.observe(&sim, wall.elapsed().as_secs_f64(), rate(&sim));
            }
            sim.record_heat();
            next_row += every;
        }
        if sim.time >= next_vtk - half {
            if let Some(out) = &mut out {
                out.write_vtk(&sim)?;
            }
            next_vtk += vtk_every;
        }
        if sim.time >= next_ckpt - half {
            checkpoint::write(&sim, &ckpt_path)?;
            if let Some(out) = &out {
                out.write_series(&sim)?;
                out.write_heat_tables(&sim)?;
            }
            next_ckpt += ckpt_every;
        }
        let pos = (sim.time / interval_s).round() as u64;
        let zone = sim.spray.as_ref().map_or(0, |s| s.in_zone);
        let elapsed = run_start.elapsed().as_secs_f64();
        rep.update(
            pos,
            total,
            format!(
                "t = {:.4} s, {:.2e} particle-steps/s, {zone} in spray zone, {}",
                sim.time,
                rate(&sim),
                progress_times(
                    elapsed,
                    pos.saturating_sub(pos_at_start),
                    total.saturating_sub(pos)
                )
            ),
        );
    }
    rep.done();
    checkpoint::write(&sim, &ckpt_path)?;
    let wall_s = wall.elapsed().as_secs_f64();
    let summary = match &out {
        Some(out) => out.finish(&sim, wall_s, rate(&sim))?,
        None => Value::Null,
    };
    rep.line(&format!(
        "{} at t = {:.4} s after {wall_s:.1} s wall ({:.3e} particle-steps/s); results in {}",
        match ending {
            Ending::Finished => "finished",
            Ending::Stopped => "stopped (continue with --restart checkpoint.ckpt)",
        },
        sim.time,
        rate(&sim),
        dir.display()
    ));
    Ok(RunReport {
        dir,
        ending,
        summary,
        wall_s,
    })
}

/// `H:MM:SS`.
fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// The progress line's times: the wall time since the coupled loop began,
/// and the time left at the rate of the intervals done since then
/// (`done` of them, `left` to go).
pub fn progress_times(elapsed: f64, done: u64, left: u64) -> String {
    if done == 0 {
        return format!("elapsed {}, left unknown", clock(elapsed));
    }
    format!(
        "elapsed {}, left about {}",
        clock(elapsed),
        clock(elapsed / done as f64 * left as f64)
    )
}

/// The reason a run must stop, if any: a particle faster than the limit
/// (or not finite), the eps clamp holding more than its share.
fn check_limits(sim: &Simulation) -> Option<String> {
    let vmax = sim.scene.limits.max_speed;
    let p = &sim.dem().particles;
    let bad = p
        .velocity
        .par_iter()
        .zip(p.position.par_iter())
        .position_first(|(v, x)| {
            v.norm().is_nan() || v.norm() > vmax || !x.iter().all(|c| c.is_finite())
        });
    if let Some(i) = bad {
        let (v, x) = (p.velocity[i], p.position[i]);
        return Some(
            if v.iter().all(|c| c.is_finite()) && x.iter().all(|c| c.is_finite()) {
                format!(
                    "particle {} moves at {:.3} m/s, above limits.max_speed = {vmax} m/s (at [{:.4}, {:.4}, {:.4}] m)",
                    p.id[i],
                    v.norm(),
                    x.x,
                    x.y,
                    x.z
                )
            } else {
                format!(
                    "particle {} has a non-finite state (velocity {v:?}, position {x:?})",
                    p.id[i]
                )
            },
        );
    }
    let volume: f64 = p
        .radius
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let share = sim.last.clamped_volume / volume.max(f64::MIN_POSITIVE);
    if share > sim.scene.limits.max_clamp_share {
        return Some(format!(
            "the eps clamp holds {:.2} % of the particle volume, above limits.max_clamp_share = {}",
            100.0 * share,
            sim.scene.limits.max_clamp_share
        ));
    }
    None
}

fn blow_up(sim: &Simulation, why: String, ckpt: &Path, out: Option<&Output>) -> SceneError {
    if let Some(out) = out {
        let _ = out.write_series(sim);
    }
    let kept = if ckpt.exists() {
        format!("; the last good checkpoint is {}", ckpt.display())
    } else {
        "; no checkpoint was written before (the settled bed is settled.ckpt)".to_string()
    };
    SceneError::BlowUp {
        time: sim.time,
        why: format!("{why}{kept}"),
    }
}
