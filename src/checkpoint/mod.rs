//! Checkpoints: the whole evolving state of a [`Simulation`] in a versioned
//! binary file, written atomically (a temporary file, then a rename), so
//! that a run of `2T` and a run of `T`, a restart and `T` more give the same
//! particles and gas fields bit for bit.
//!
//! Layout (little-endian): the magic `GRANFLOW`, the format version, the
//! scene that wrote it (resolved TOML), the phase (settled or coupled), the
//! counters, the DEM state (particles with their extra columns, pair list
//! and histories, wall histories, positions at the last list build,
//! counters), the gas state if coupled (face velocities, pressure, eps,
//! scalars), the spray and draft-tube trackers and the liquid totals, the
//! heat state of a coupled heat run (films, totals, records, the pending
//! sources), and an FNV-1a checksum of everything before it. Nothing random is drawn
//! after the filling, so no generator state is kept.
//!
//! A checkpoint of another scene is refused with the first key that
//! differs (the duration, start-up, threads, outputs, checkpoints, limits
//! and filling may change between runs; from a settled bed, before the gas
//! starts, the gas, spray, distributor and nozzle flows too; as a fork,
//! [`FORK_MAY_CHANGE`]); one of another format version, or truncated, or
//! damaged, is refused with what was found.

pub mod bytes;
mod hash;
mod scene_match;
mod state;
mod wet;

pub use hash::{state_hash, state_hash_hex};
pub use scene_match::FORK_MAY_CHANGE;
use scene_match::{differences, refused_differences};
use state::*;

use std::path::Path;

use granflow_coupling::Coupling;
use granflow_dem::Dem;
use granflow_spray::ResidenceTracker;

use crate::apparatus::Apparatus;
use crate::error::SceneError;
use crate::scene::Scene;
use crate::simulation::{Engine, LiquidTotals, Simulation, StageTimes, contact_model, dem_config};
use bytes::{ReadError, Reader, Writer, fnv1a};

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"GRANFLOW";
/// The format version this build writes and reads.
pub const VERSION: u32 = 1;

/// Keys that may differ between the scene of a checkpoint and the scene
/// continuing it.
pub const MAY_CHANGE: [&str; 7] = [
    "scene.startup",
    "scene.duration",
    "scene.threads",
    "output.",
    "restart.",
    "limits.",
    "filling.",
];

/// The checkpoint of `sim`, as bytes.
pub fn to_bytes(sim: &Simulation) -> Vec<u8> {
    let mut w = Writer::default();
    w.bytes.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.str(env!("CARGO_PKG_VERSION"));
    w.str(&sim.scene.resolved_toml());
    w.u8(u8::from(sim.coupled()));
    w.f64(sim.time);
    w.f64(sim.settle_time);
    w.u64(sim.dem_steps);
    w.u64(sim.intervals);
    let t = sim.timers.list();
    w.len(t.len());
    for (_, s) in t {
        w.f64(s);
    }
    write_dem(&mut w, &sim.dem_state());
    if let Engine::Coupled(c) = &sim.engine {
        write_gas(&mut w, &c.gas.state());
        w.u64(c.intervals());
    }
    match &sim.spray {
        Some(s) => {
            w.u8(1);
            write_tracker(&mut w, &s.tracker.state());
            w.f64s(&s.deposited);
            for v in [
                s.totals.sprayed,
                s.totals.deposited,
                s.totals.overspray,
                s.totals.refused_lost,
            ] {
                w.f64(v);
            }
            w.len(s.in_zone);
        }
        None => w.u8(0),
    }
    match sim.tube_trackers.first() {
        Some(t) => {
            w.u8(1);
            write_tracker(&mut w, &t.state());
        }
        None => w.u8(0),
    }
    // The further tubes' and the probes' trackers (as many as the stored
    // scene has: a scene without them writes none, the format as before).
    for t in sim.tube_trackers.iter().skip(1) {
        write_tracker(&mut w, &t.state());
    }
    for p in &sim.probes {
        w.f64(p.start);
        write_tracker(&mut w, &p.tracker.state());
    }
    // Heat (added within format version 1: a checkpoint without it ends
    // here, and a scene without heat reads it as absent).
    match &sim.heat {
        Some(h) if sim.coupled() => {
            w.u8(1);
            h.write_state(&mut w);
            // The binder's bridges and bonds after it (a scene without
            // a binder writes none: the format as before).
            if sim.dem().wetting().is_some() {
                wet::write(&mut w, sim.dem(), sim.coalescence.as_ref());
            }
        }
        _ => w.u8(0),
    }
    let sum = fnv1a(&w.bytes);
    w.u64(sum);
    w.bytes
}

/// Write the checkpoint of `sim` to `path` atomically.
pub fn write(sim: &Simulation, path: &Path) -> Result<(), SceneError> {
    // On ranks the state is gathered from all (collective), and rank 0
    // writes it.
    let bytes = to_bytes(sim);
    if !sim.writes() {
        return Ok(());
    }
    crate::write_atomically(path, &bytes).map_err(|e| SceneError::Io {
        file: path.display().to_string(),
        message: format!("cannot write the checkpoint: {e}"),
    })
}

/// The header of checkpoint bytes checked (magic, format version,
/// checksum): a reader after the version, and the body (all but the
/// checksum).
fn open<'a>(bytes: &'a [u8], file: &str) -> Result<(Reader<'a>, &'a [u8]), SceneError> {
    let bad = |why: String| SceneError::Checkpoint {
        file: file.to_string(),
        why,
    };
    if bytes.len() < MAGIC.len() + 12 || &bytes[..8] != MAGIC {
        return Err(bad("not a granflow checkpoint (no GRANFLOW header)".into()));
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    let mut r = Reader::new(bytes);
    r.u64("magic").map_err(|e| bad(e.0))?;
    let version = r.u32("format version").map_err(|e| bad(e.0))?;
    if version != VERSION {
        return Err(bad(format!(
            "format version {version}; this granflow ({}) reads version {VERSION}",
            env!("CARGO_PKG_VERSION")
        )));
    }
    let stored_sum = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
    if fnv1a(body) != stored_sum {
        return Err(bad(
            "checksum mismatch: the file is truncated or damaged".into()
        ));
    }
    Ok((r, body))
}

/// The scene a checkpoint was written for: its resolved TOML as stored,
/// parsed and validated by this build (a key added since takes its
/// default). `granflow run --restart CKPT` with no scene continues it.
pub fn stored_scene(path: &Path) -> Result<Scene, SceneError> {
    let bytes = file_bytes(path)?;
    let file = path.display().to_string();
    let (mut r, _) = open(&bytes, &file)?;
    let text = r
        .str("granflow version")
        .and_then(|_| r.str("scene"))
        .map_err(|e| SceneError::Checkpoint {
            file: file.clone(),
            why: e.0,
        })?;
    Scene::load(&text, &format!("{file} (the scene it was written for)"))
}

/// Restore a simulation of `scene` from checkpoint bytes (`file` names
/// them in errors).
pub fn from_bytes(bytes: &[u8], scene: Scene, file: &str) -> Result<Simulation, SceneError> {
    restore(bytes, scene, file, false).map(|(s, _)| s)
}

/// Restore a simulation of `scene` from checkpoint bytes as a fork: the
/// keys of [`FORK_MAY_CHANGE`] may differ from the scene that wrote them;
/// the simulation and those that do (`key: stored -> current`).
pub fn fork_from_bytes(
    bytes: &[u8],
    scene: Scene,
    file: &str,
) -> Result<(Simulation, Vec<String>), SceneError> {
    restore(bytes, scene, file, true)
}

/// The restored step count in this scene's DEM step. The clock is
/// `steps * dem_dt`, so a fork that changes `scene.dem_dt` re-expresses the
/// checkpoint's time in the new step (else the clock jumps: 250,000 steps
/// of 2e-6 s read as 1.0 s with 4e-6 s, and a 0.7 s statistics window
/// shrinks to 0.2 s unseen). A time that is no whole number of new steps
/// (within 1e-6 of a step) is refused with both numbers.
fn steps_in(stored: u64, time: f64, dem_dt: f64) -> Result<u64, SceneError> {
    if (stored as f64 * dem_dt - time).abs() <= 1e-6 * dem_dt {
        return Ok(stored);
    }
    let steps = (time / dem_dt).round();
    if (steps * dem_dt - time).abs() > 1e-6 * dem_dt {
        return Err(SceneError::value(
            "scene.dem_dt",
            dem_dt,
            format!("a whole number of steps in the checkpoint's time, {time} s"),
        ));
    }
    Ok(steps as u64)
}

fn restore(
    bytes: &[u8],
    scene: Scene,
    file: &str,
    fork: bool,
) -> Result<(Simulation, Vec<String>), SceneError> {
    let bad = |why: String| SceneError::Checkpoint {
        file: file.to_string(),
        why,
    };
    let (mut r, body) = open(bytes, file)?;
    let mut forked = Vec::new();
    let mut read = |r: &mut Reader| -> Result<Simulation, ReadError> {
        let _writer = r.str("granflow version")?;
        let stored = r.str("scene")?;
        let coupled = r.u8("phase")? != 0;
        let current = scene.resolved_toml();
        if let Some(d) = refused_differences(&stored, &current, !coupled, fork) {
            return Err(ReadError(d));
        }
        forked = if fork {
            differences(&stored, &current, &FORK_MAY_CHANGE)
        } else {
            Vec::new()
        };
        let time = r.f64("time")?;
        let settle_time = r.f64("settle time")?;
        let dem_steps = r.u64("dem steps")?;
        let intervals = r.u64("intervals")?;
        let nt = r.len(8, "timers")?;
        let times: Vec<f64> = (0..nt).map(|_| r.f64("timer")).collect::<Result<_, _>>()?;
        let dem_state = read_dem(r)?;
        let gas_state = if coupled {
            Some((read_gas(r)?, r.u64("coupling intervals")?))
        } else {
            None
        };
        let spray = if r.u8("spray flag")? != 0 {
            let t = read_tracker(r)?;
            let dep = r.f64s("deposited")?;
            let totals = LiquidTotals {
                sprayed: r.f64("sprayed")?,
                deposited: r.f64("deposited total")?,
                overspray: r.f64("overspray")?,
                refused_lost: r.f64("refused")?,
            };
            // A count, not the length of what follows: read as a number
            // (checked against the bytes left, a top-spray checkpoint with
            // more particles in the zone than bytes after it was refused).
            let in_zone = usize::try_from(r.u64("in zone")?)
                .map_err(|_| ReadError("in zone: count too large".into()))?;
            Some((t, dep, totals, in_zone))
        } else {
            None
        };
        let tube = if r.u8("tube flag")? != 0 {
            Some(read_tracker(r)?)
        } else {
            None
        };
        // As many further tubes and probes as the stored scene has.
        let written = Scene::parse(&stored, "checkpoint")
            .map_err(|e| ReadError(format!("its scene: {e}")))?;
        let parts = written.parts();
        let mut extra = Vec::new();
        for _ in 1..parts.tubes.len() {
            extra.push(read_tracker(r)?);
        }
        let mut probe_states = Vec::new();
        for _ in parts.zones.iter().filter(|z| !z.deposit) {
            let start = r.f64("probe start")?;
            probe_states.push((start, read_tracker(r)?));
        }
        // The probes continue where the scene's are the stored ones; added
        // or changed probes start at the restart.
        let same_probes = written.zone == scene.zone;
        let heat_at = if r.position() < body.len() && r.u8("heat flag")? != 0 {
            Some(r.position())
        } else {
            None
        };
        let mut heat_state = Vec::new();
        if let Some(at) = heat_at {
            heat_state = body[at..].to_vec();
            r.skip_to(body.len());
        }
        if r.position() != body.len() {
            return Err(ReadError(format!(
                "{} bytes left over before the checksum",
                body.len() - r.position()
            )));
        }
        let build = || -> Result<Simulation, SceneError> {
            let app = Apparatus::build(&scene)?;
            let dem = Dem::from_state(
                dem_state,
                app.walls.clone(),
                contact_model(&scene)?,
                dem_config(&scene, &app)?,
            )
            .map_err(|e| SceneError::physics("dem (restoring)", e))?;
            let mut sim = Simulation::from_dem(scene.clone(), app, dem)?;
            sim.time = time;
            sim.settle_time = settle_time;
            sim.dem_steps = steps_in(dem_steps, time, scene.scene.dem_dt)?;
            sim.intervals = intervals;
            let mut timers = StageTimes::default();
            let slots = [
                &mut timers.gas_at_particles,
                &mut timers.gas_forces,
                &mut timers.dem,
                &mut timers.spray_zone,
                &mut timers.deposition,
                &mut timers.sources_to_gas,
                &mut timers.gas,
                &mut timers.heat,
            ];
            for (slot, v) in slots.into_iter().zip(&times) {
                *slot = *v;
            }
            sim.timers = timers;
            if let Some((gs, ci)) = gas_state {
                let gas = sim.build_gas()?;
                let cfg = sim.coupling_config();
                let stand_in = Engine::Dem(sim.placeholder_dem()?);
                let Engine::Dem(dem) = std::mem::replace(&mut sim.engine, stand_in) else {
                    unreachable!("from_dem builds a DEM engine")
                };
                let mut c = Coupling::new(dem, gas, cfg)
                    .map_err(|e| SceneError::physics("coupling (restoring)", e))?;
                c.gas
                    .restore(gs)
                    .map_err(|e| SceneError::physics("gas (restoring)", e))?;
                c.set_intervals(ci);
                sim.engine = Engine::Coupled(Box::new(c));
            }
            let membership = scene.spray.membership.membership();
            if let (Some(s), Some((t, dep, totals, in_zone))) = (&mut sim.spray, spray) {
                s.tracker = ResidenceTracker::from_state(t, membership, 1)
                    .map_err(|e| SceneError::physics("spray (restoring)", e))?;
                if dep.len() != s.deposited.len() {
                    return Err(SceneError::physics(
                        "spray (restoring)",
                        "deposited masses of another batch size",
                    ));
                }
                s.deposited = dep;
                s.totals = totals;
                s.in_zone = in_zone;
            }
            if let (Some(tr), Some(t)) = (sim.tube_trackers.first_mut(), tube) {
                *tr = ResidenceTracker::from_state(t, granflow_spray::Membership::Centre, 1)
                    .map_err(|e| SceneError::physics("tube tracker (restoring)", e))?;
            }
            let mut extra = extra.into_iter();
            for tr in sim.tube_trackers.iter_mut().skip(1) {
                if let Some(t) = extra.next() {
                    *tr = ResidenceTracker::from_state(t, granflow_spray::Membership::Centre, 1)
                        .map_err(|e| SceneError::physics("tube tracker (restoring)", e))?;
                }
            }
            if same_probes {
                for (p, (start, t)) in sim.probes.iter_mut().zip(probe_states) {
                    p.start = start;
                    p.tracker = ResidenceTracker::from_state(t, membership, 1)
                        .map_err(|e| SceneError::physics("probe tracker (restoring)", e))?;
                }
            } else {
                let from = time.max(scene.scene.startup);
                for p in sim.probes.iter_mut() {
                    p.start = from;
                }
            }
            match (&mut sim.heat, heat_at.is_some(), coupled) {
                (Some(h), true, _) => {
                    let mut hr = Reader::new(&heat_state);
                    h.read_state(&mut hr)
                        .map_err(|e| SceneError::physics("heat (restoring)", e.0))?;
                    if let (Engine::Coupled(c), Some(wetting)) =
                        (&mut sim.engine, crate::simulation::wetting(&scene)?)
                    {
                        let counted = wet::read(&mut hr, &mut c.dem, wetting)
                            .map_err(|e| SceneError::physics("binder (restoring)", e.0))?;
                        if scene.binder.as_ref().is_some_and(|b| b.bonds.is_some()) {
                            sim.coalescence = Some(counted.unwrap_or_default());
                        }
                    }
                    if hr.position() != heat_state.len() {
                        return Err(SceneError::physics(
                            "heat (restoring)",
                            format!("{} bytes left over", heat_state.len() - hr.position()),
                        ));
                    }
                    if let Engine::Coupled(c) = &mut sim.engine {
                        h.apply_sources(&mut c.gas);
                    }
                }
                (Some(_), false, true) => {
                    return Err(SceneError::physics(
                        "heat (restoring)",
                        "the checkpoint of a coupled run has no heat state (written by a scene without [heat])",
                    ));
                }
                _ => {}
            }
            Ok(sim)
        };
        build().map_err(|e| ReadError(e.to_string()))
    };
    let sim = read(&mut r).map_err(|e| bad(e.0))?;
    Ok((sim, forked))
}

/// Read a checkpoint file and restore the simulation of `scene` from it.
pub fn read(path: &Path, scene: Scene) -> Result<Simulation, SceneError> {
    from_bytes(&file_bytes(path)?, scene, &path.display().to_string())
}

/// Read a checkpoint file and restore it as a fork ([`fork_from_bytes`]).
pub fn read_fork(path: &Path, scene: Scene) -> Result<(Simulation, Vec<String>), SceneError> {
    fork_from_bytes(&file_bytes(path)?, scene, &path.display().to_string())
}

fn file_bytes(path: &Path) -> Result<Vec<u8>, SceneError> {
    std::fs::read(path).map_err(|e| SceneError::Checkpoint {
        file: path.display().to_string(),
        why: format!("cannot read it: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::steps_in;

    /// The clock is `steps * dem_dt`: the same step keeps the count, a
    /// doubled one halves it, and a time that is no whole number of the new
    /// steps is refused naming the key.
    #[test]
    fn step_count_follows_the_dem_step() {
        let t = 250_000.0 * 2e-6;
        assert_eq!(steps_in(250_000, t, 2e-6).unwrap(), 250_000);
        assert_eq!(steps_in(250_000, t, 4e-6).unwrap(), 125_000);
        let e = steps_in(250_001, 250_001.0 * 2e-6, 4e-6).unwrap_err();
        assert!(e.to_string().contains("scene.dem_dt"), "{e}");
    }
}
