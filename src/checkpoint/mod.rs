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

use std::path::Path;

use granflow_contact::ContactHistory;
use granflow_coupling::Coupling;
use granflow_dem::{Dem, DemState, Particles, Stats};
use granflow_gas::GasState;
use granflow_spray::{ResidenceTracker, TrackerState};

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

fn write_particles(w: &mut Writer, p: &Particles) {
    w.vec3s(&p.position);
    w.vec3s(&p.velocity);
    w.vec3s(&p.omega);
    w.vec3s(&p.force);
    w.vec3s(&p.torque);
    w.vec3s(&p.external_force);
    w.vec3s(&p.external_torque);
    w.f64s(&p.radius);
    w.f64s(&p.mass);
    w.f64s(&p.inertia);
    w.u64s(&p.id);
    w.u64(p.next_id());
    let names = p.field_names().to_vec();
    w.len(names.len());
    for name in &names {
        w.str(name);
    }
    let mut q = p.clone();
    for name in &names {
        let id = q.field(name);
        w.f64s(q.values(id));
    }
}

fn read_particles(r: &mut Reader) -> Result<Particles, ReadError> {
    let position = r.vec3s("positions")?;
    let n = position.len();
    let mut p = Particles::new();
    let velocity = r.vec3s("velocities")?;
    let omega = r.vec3s("angular velocities")?;
    let force = r.vec3s("forces")?;
    let torque = r.vec3s("torques")?;
    let ext_f = r.vec3s("external forces")?;
    let ext_t = r.vec3s("external torques")?;
    let radius = r.f64s("radii")?;
    let mass = r.f64s("masses")?;
    let inertia = r.f64s("inertias")?;
    let ids = r.u64s("ids")?;
    let next = r.u64("next id")?;
    let lens = [
        velocity.len(),
        omega.len(),
        force.len(),
        torque.len(),
        ext_f.len(),
        ext_t.len(),
        radius.len(),
        mass.len(),
        inertia.len(),
        ids.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(ReadError(format!(
            "particle arrays of different lengths ({n} positions, {lens:?})"
        )));
    }
    for i in 0..n {
        p.push(position[i], radius[i].max(f64::MIN_POSITIVE), 1.0)
            .map_err(|e| ReadError(format!("particle {i}: {e}")))?;
    }
    p.velocity = velocity;
    p.omega = omega;
    p.force = force;
    p.torque = torque;
    p.external_force = ext_f;
    p.external_torque = ext_t;
    p.radius = radius;
    p.mass = mass;
    p.inertia = inertia;
    p.set_ids(ids)
        .map_err(|e| ReadError(format!("particle ids: {e}")))?;
    p.set_next_id(next)
        .map_err(|e| ReadError(format!("next particle id: {e}")))?;
    let nf = r.len(1, "extra column count")?;
    let names: Vec<String> = (0..nf)
        .map(|_| r.str("extra column name"))
        .collect::<Result<_, _>>()?;
    for name in &names {
        let v = r.f64s("extra column")?;
        if v.len() != n {
            return Err(ReadError(format!(
                "extra column {name:?} has {} values for {n} particles",
                v.len()
            )));
        }
        let id = p.field(name);
        p.values_mut(id).copy_from_slice(&v);
    }
    Ok(p)
}

fn write_history(w: &mut Writer, h: &ContactHistory) {
    w.vec3(&h.tangential);
    w.vec3(&h.rolling);
}

fn read_history(r: &mut Reader) -> Result<ContactHistory, ReadError> {
    Ok(ContactHistory {
        tangential: r.vec3("tangential history")?,
        rolling: r.vec3("rolling history")?,
    })
}

fn write_stats(w: &mut Writer, s: &Stats) {
    for v in [
        s.steps,
        s.rebuilds,
        s.pairs as u64,
        s.contacts as u64,
        s.wall_contacts as u64,
        s.removed,
        s.sorts,
    ] {
        w.u64(v);
    }
}

fn read_stats(r: &mut Reader) -> Result<Stats, ReadError> {
    Ok(Stats {
        steps: r.u64("dem steps")?,
        rebuilds: r.u64("rebuilds")?,
        pairs: r.u64("pairs")? as usize,
        contacts: r.u64("contacts")? as usize,
        wall_contacts: r.u64("wall contacts")? as usize,
        removed: r.u64("removed")?,
        sorts: r.u64("sorts")?,
        // The candidate counts describe the lists, which a restart remakes.
        ..Stats::default()
    })
}

fn write_dem(w: &mut Writer, s: &DemState) {
    write_particles(w, &s.particles);
    w.len(s.pairs.len());
    for (&(i, j), h) in s.pairs.iter().zip(&s.histories) {
        w.u32(i);
        w.u32(j);
        write_history(w, h);
    }
    w.len(s.wall_histories.len());
    for wh in &s.wall_histories {
        w.len(wh.len());
        for (wall, feature, h) in wh {
            w.u32(*wall);
            w.u32(*feature);
            write_history(w, h);
        }
    }
    w.vec3s(&s.positions_at_build);
    write_stats(w, &s.stats);
    w.f64(s.time);
}

fn read_dem(r: &mut Reader) -> Result<DemState, ReadError> {
    let particles = read_particles(r)?;
    let np = r.len(56, "pair count")?;
    let mut pairs = Vec::with_capacity(np);
    let mut histories = Vec::with_capacity(np);
    for _ in 0..np {
        pairs.push((r.u32("pair")?, r.u32("pair")?));
        histories.push(read_history(r)?);
    }
    let nw = r.len(8, "wall history count")?;
    let mut wall_histories = Vec::with_capacity(nw);
    for _ in 0..nw {
        let k = r.len(56, "wall contacts of a particle")?;
        let mut v = Vec::with_capacity(k);
        for _ in 0..k {
            v.push((r.u32("wall")?, r.u32("feature")?, read_history(r)?));
        }
        wall_histories.push(v);
    }
    Ok(DemState {
        particles,
        pairs,
        histories,
        wall_histories,
        positions_at_build: r.vec3s("positions at the last build")?,
        stats: read_stats(r)?,
        time: r.f64("dem time")?,
    })
}

fn write_gas(w: &mut Writer, g: &GasState) {
    for a in 0..3 {
        w.f64s(&g.u[a]);
    }
    w.f64s(&g.p);
    w.f64s(&g.eps);
    w.f64s(&g.eps_next);
    w.len(g.scalars.len());
    for s in &g.scalars {
        w.f64s(s);
    }
    w.u64(g.steps);
    w.f64(g.time);
}

fn read_gas(r: &mut Reader) -> Result<GasState, ReadError> {
    let u = [r.f64s("gas u")?, r.f64s("gas v")?, r.f64s("gas w")?];
    let p = r.f64s("gas pressure")?;
    let eps = r.f64s("gas eps")?;
    let eps_next = r.f64s("gas eps next")?;
    let ns = r.len(8, "scalar count")?;
    let scalars = (0..ns)
        .map(|_| r.f64s("scalar"))
        .collect::<Result<_, _>>()?;
    Ok(GasState {
        u,
        p,
        eps,
        eps_next,
        scalars,
        steps: r.u64("gas steps")?,
        time: r.f64("gas time")?,
    })
}

fn write_tracker(w: &mut Writer, t: &TrackerState) {
    w.u64(t.calls);
    w.f64s(&t.total);
    w.u32s(&t.passes);
    w.bools(&t.inside);
    w.f64s(&t.current);
    w.f64s(&t.last_entry);
    w.f64s(&t.pass_durations);
    w.f64s(&t.cycle_times);
}

fn read_tracker(r: &mut Reader) -> Result<TrackerState, ReadError> {
    Ok(TrackerState {
        calls: r.u64("tracker calls")?,
        total: r.f64s("residence totals")?,
        passes: r.u32s("passes")?,
        inside: r.bools("inside flags")?,
        current: r.f64s("open passes")?,
        last_entry: r.f64s("last entries")?,
        pass_durations: r.f64s("pass durations")?,
        cycle_times: r.f64s("cycle times")?,
    })
}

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
    write_dem(&mut w, &sim.dem().state());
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
    match &sim.tube_tracker {
        Some(t) => {
            w.u8(1);
            write_tracker(&mut w, &t.state());
        }
        None => w.u8(0),
    }
    // Heat (added within format version 1: a checkpoint without it ends
    // here, and a scene without heat reads it as absent).
    match &sim.heat {
        Some(h) if sim.coupled() => {
            w.u8(1);
            h.write_state(&mut w);
        }
        _ => w.u8(0),
    }
    let sum = fnv1a(&w.bytes);
    w.u64(sum);
    w.bytes
}

/// Write the checkpoint of `sim` to `path` atomically.
pub fn write(sim: &Simulation, path: &Path) -> Result<(), SceneError> {
    crate::write_atomically(path, &to_bytes(sim)).map_err(|e| SceneError::Io {
        file: path.display().to_string(),
        message: format!("cannot write the checkpoint: {e}"),
    })
}

/// The flattened `key = value` lines of a resolved scene.
fn flatten(text: &str) -> Vec<(String, String)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let mut out = Vec::new();
    if let Ok(t) = text.parse::<toml::Table>() {
        walk("", &toml::Value::Table(t), &mut out);
    }
    out
}

/// Keys that a settled bed (a checkpoint before the gas starts) does not
/// depend on: a run may start its gas from it with other values.
const SETTLED_MAY_CHANGE: [&str; 8] = [
    "gas.",
    "spray.",
    "heat.",
    "scene.gas_dt",
    "apparatus.distributor.",
    "apparatus.nozzle.flow_rate",
    "apparatus.nozzle.exit_area",
    "apparatus.nozzle.momentum_",
];

/// What a fork of a coupled checkpoint may change besides [`MAY_CHANGE`]
/// (`granflow run --restart CKPT --fork`): the models and steps of a
/// sensitivity study that leave the state's layout as it is (the DEM
/// step, the drag law and its update, the void fraction, the spray zone,
/// the nozzle momentum's spreading, the tolerances, the smoother's
/// relaxation and the coarsening of the gas's pressure solve). The DEM engine, the coupling, the spray zone, the gas's solver
/// settings and the apparatus are rebuilt from the scene at a restore, so
/// the checkpointed state continues under the new settings. A fork is a
/// new run from the same state, bit-identical to nothing.
pub const FORK_MAY_CHANGE: [&str; 11] = [
    "scene.dem_dt",
    "gas.drag",
    "gas.drag_update",
    "gas.void_fraction",
    "gas.eps_min",
    "gas.pressure_tolerance",
    "gas.divergence_tolerance",
    "gas.pressure_relaxation",
    "gas.pressure_coarsening",
    "spray.",
    "apparatus.nozzle.momentum_",
];

/// The keys where two resolved scenes differ, in order, with the stored
/// and the current value (`(absent)` where a scene lacks the key). The
/// stored scene takes this build's defaults for keys it did not have (a
/// key added since takes its default, the old behaviour).
fn changed_keys(stored: &str, current: &str) -> Vec<(String, String, String)> {
    let stored = Scene::parse(stored, "checkpoint")
        .map(|s| s.resolved_toml())
        .unwrap_or_else(|_| stored.to_string());
    let (a, b) = (flatten(&stored), flatten(current));
    let get = |v: &[(String, String)], k: &str| v.iter().find(|x| x.0 == k).map(|x| x.1.clone());
    let mut keys: Vec<&String> = a.iter().chain(b.iter()).map(|x| &x.0).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter_map(|k| {
            let (x, y) = (get(&a, k), get(&b, k));
            (x != y).then(|| {
                let absent = || "(absent)".to_string();
                (
                    k.clone(),
                    x.unwrap_or_else(absent),
                    y.unwrap_or_else(absent),
                )
            })
        })
        .collect()
}

fn key_matches(k: &str, m: &str) -> bool {
    k == m || ((m.ends_with('.') || m.ends_with('_')) && k.starts_with(m))
}

/// The keys of `allowed` (prefixes ending in `.` or `_` match a family)
/// where two resolved scenes differ, as `key: stored -> current`.
fn differences(stored: &str, current: &str, allowed: &[&str]) -> Vec<String> {
    changed_keys(stored, current)
        .into_iter()
        .filter(|(k, _, _)| allowed.iter().any(|m| key_matches(k, m)))
        .map(|(k, x, y)| format!("{k}: {x} -> {y}"))
        .collect()
}

/// The first key (outside [`MAY_CHANGE`], for a settled bed outside
/// [`SETTLED_MAY_CHANGE`], for a fork outside [`FORK_MAY_CHANGE`]) where
/// two resolved scenes differ.
fn first_difference(stored: &str, current: &str, settled: bool, fork: bool) -> Option<String> {
    let within = |k: &str, list: &[&str]| list.iter().any(|m| key_matches(k, m));
    changed_keys(stored, current)
        .into_iter()
        .find(|(k, _, _)| {
            !(within(k, &MAY_CHANGE)
                || (settled && within(k, &SETTLED_MAY_CHANGE))
                || (fork && within(k, &FORK_MAY_CHANGE)))
        })
        .map(|(k, x, y)| format!("written for a scene with {k} = {x}, this scene has {y}"))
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
    let mut forked = Vec::new();
    let mut read = |r: &mut Reader| -> Result<Simulation, ReadError> {
        let _writer = r.str("granflow version")?;
        let stored = r.str("scene")?;
        let coupled = r.u8("phase")? != 0;
        let current = scene.resolved_toml();
        if let Some(d) = first_difference(&stored, &current, !coupled, fork) {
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
            if let (Some(tr), Some(t)) = (&mut sim.tube_tracker, tube) {
                *tr = ResidenceTracker::from_state(t, granflow_spray::Membership::Centre, 1)
                    .map_err(|e| SceneError::physics("tube tracker (restoring)", e))?;
            }
            match (&mut sim.heat, heat_at.is_some(), coupled) {
                (Some(h), true, _) => {
                    let mut hr = Reader::new(&heat_state);
                    h.read_state(&mut hr)
                        .map_err(|e| SceneError::physics("heat (restoring)", e.0))?;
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
