//! What each module of a scene costs: the same restored state stepped for
//! `INTERVALS` gas steps with everything on, with the spray zone and the
//! draft-tube tracking off, with the rotation off, and with the gas off
//! (the DEM alone), in one run; milliseconds per interval and the stage
//! split. A module a scene leaves out should cost nothing measurable.
//!
//! `cargo bench --bench module_costs -- SCENE|- CHECKPOINT [INTERVALS] [MOMENTUM_SCENE]`
//!
//! With `MOMENTUM_SCENE` (a scene of the same apparatus but another nozzle
//! spreading, `momentum_radius` or `momentum_length`), the restored gas
//! takes that scene's nozzle momentum in place of the checkpoint's and runs
//! `INTERVALS` gas steps to adjust before the timings.
//!
//! SCENE is a scene file, or `-` for the scene the checkpoint carries.

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use std::path::Path;
use std::time::Instant;

use granflow::{Scene, Simulation, checkpoint};

fn time(
    label: &str,
    sim: &mut Simulation,
    intervals: usize,
) -> Result<f64, Box<dyn std::error::Error>> {
    sim.timers = Default::default();
    let gas_before = sim.gas().map(|g| g.timing());
    let dem_before = sim.dem().timing();
    let t = Instant::now();
    for _ in 0..intervals {
        sim.step()?;
    }
    let ms = 1e3 * t.elapsed().as_secs_f64() / intervals as f64;
    let per = |s: f64| 1e3 * s / intervals as f64;
    let split: Vec<String> = sim
        .timers
        .list()
        .iter()
        .filter(|(_, s)| *s > 0.0)
        .map(|(k, s)| format!("{k} {:.2}", 1e3 * s / intervals as f64))
        .collect();
    println!(
        "{label:<28} {ms:>9.2} ms per interval  ({})",
        split.join(", ")
    );
    // The DEM stage by its engine's passes.
    let a = dem_before;
    let b = sim.dem().timing();
    println!(
        "{:<28} dem engine: integrate {:.2}, lists {:.2}, pairs {:.2}, walls {:.2}, sum {:.2}; {} pairs, {} touching, {} list builds",
        "",
        per(b.integrate - a.integrate),
        per(b.lists - a.lists),
        per(b.pairs - a.pairs),
        per(b.walls - a.walls),
        per(b.sum - a.sum),
        sim.dem().stats().pairs,
        sim.dem().stats().contacts,
        sim.dem().stats().rebuilds,
    );
    // The gas stage by its own timers (what the stage's time is spent on).
    if let (Some(a), Some(b)) = (gas_before, sim.gas().map(|g| g.timing())) {
        println!(
            "{:<28} gas solver: ghosts {:.2}, momentum {:.2}, assembly {:.2}, solve {:.2} ({:.1} CG iterations per interval), correction {:.2}, scalars {:.2}",
            "",
            per(b.ghosts - a.ghosts),
            per(b.momentum - a.momentum),
            per(b.assembly - a.assembly),
            per(b.solve - a.solve),
            (b.pressure_iterations - a.pressure_iterations) as f64 / intervals as f64,
            per(b.correction - a.correction),
            per(b.scalars - a.scalars),
        );
    }
    Ok(ms)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    engine_timing::in_pool(timed_main)
}

fn timed_main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let scene_path = args.get(1).ok_or("usage: SCENE CHECKPOINT [INTERVALS]")?;
    let ckpt = args.get(2).ok_or("usage: SCENE CHECKPOINT [INTERVALS]")?;
    let intervals: usize = args.get(3).map_or(Ok(50), |s| s.parse())?;
    let scene = engine_timing::scene_for(scene_path, ckpt)?;
    let bytes = std::fs::read(ckpt)?;
    let momentum = match args.get(4) {
        Some(path) => {
            let other = Scene::from_file(Path::new(path))?;
            Some(granflow::apparatus::Apparatus::build(&other)?)
        }
        None => None,
    };
    // The other scene's nozzle momentum in place of the checkpoint's (the
    // body force is built from the scene, not checkpointed).
    let swap = |sim: &mut Simulation| {
        if let (Some(other), Some(gas)) = (&momentum, sim.engine.gas_mut()) {
            for component in gas.body_force.iter_mut() {
                component.iter_mut().for_each(|f| *f = 0.0);
            }
            other.add_nozzle_momentum(gas);
        }
    };
    // Restored as a fork, so that a checkpoint written at other solver
    // tolerances (or another DEM step, drag law or spray zone, the keys a
    // fork may change) is timed at the scene's; the keys that differ are
    // printed once. With a swap, the gas adjusts once; every variant
    // starts from that state (a restart is bit-identical).
    let bytes = if momentum.is_some() {
        let (mut sim, _) = checkpoint::fork_from_bytes(&bytes, scene.clone(), ckpt)?;
        swap(&mut sim);
        for _ in 0..intervals {
            sim.step()?;
        }
        checkpoint::to_bytes(&sim)
    } else {
        bytes
    };
    let printed = std::cell::Cell::new(false);
    let restore = || -> Result<Simulation, Box<dyn std::error::Error>> {
        let (mut sim, forked) = checkpoint::fork_from_bytes(&bytes, scene.clone(), ckpt)?;
        if !printed.replace(true) {
            forked.iter().for_each(|key| println!("forked: {key}"));
        }
        swap(&mut sim);
        Ok(sim)
    };
    let mut all = restore()?;
    let base = time("everything on", &mut all, intervals)?;
    let simulated = scene.scene.startup + scene.scene.duration;
    let gas_steps = (simulated / scene.scene.gas_dt).round();
    println!(
        "{:<28} {:>9.2} h for the scene's start-up and statistics ({simulated} s, {gas_steps} gas steps)",
        "at this speed",
        base * 1e-3 * gas_steps / 3600.0
    );
    let mut no_spray = restore()?;
    no_spray.spray = None;
    no_spray.tube_trackers.clear();
    let a = time("spray zone and tube off", &mut no_spray, intervals)?;
    let mut no_rot = restore()?;
    no_rot.engine.dem_mut().set_rotation(false);
    let b = time("rotation off", &mut no_rot, intervals)?;
    let c = {
        let s = restore()?;
        let mut dem_scene = scene.clone();
        dem_scene.gas.enabled = false;
        let dem = granflow_dem::Dem::from_state(
            s.dem().state(),
            s.apparatus.walls.clone(),
            granflow::simulation::contact_model(&dem_scene)?,
            granflow::simulation::dem_config(&dem_scene, &s.apparatus)?,
        )?;
        let mut d = Simulation::from_dem(dem_scene, s.apparatus.clone(), dem)?;
        d.time = s.time;
        d.spray = None;
        d.tube_trackers.clear();
        time("gas, spray and tube off", &mut d, intervals)?
    };
    println!(
        "saved: spray+tube {:.1} %, rotation {:.1} %, gas {:.1} % of the interval",
        100.0 * (base - a) / base,
        100.0 * (base - b) / base,
        100.0 * (base - c) / base
    );
    Ok(())
}
