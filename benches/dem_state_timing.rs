//! The DEM engine alone on a scene's checkpointed bed (gas off, the
//! scene's analytic walls): `ROUNDS` runs of `STEPS` steps after
//! `WARMUP`, each with the engine's pass split and the state's hash, so
//! that two builds can be run in turn on the same state and compared pass
//! by pass (`benches/engine_ab.sh` does this on the peer bed).
//!
//! `[SKIN=m] [SORT_EVERY=n] cargo bench --bench dem_state_timing -- SCENE|- CHECKPOINT [STEPS] [ROUNDS] [WARMUP]`
//!
//! SCENE is a scene file, or `-` for the scene the checkpoint carries.

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use granflow::checkpoint;
use granflow_dem::Dem;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let usage = "usage: SCENE CHECKPOINT [STEPS] [ROUNDS] [WARMUP]";
    let ckpt = args.get(2).ok_or(usage)?;
    let scene = engine_timing::scene_for(args.get(1).ok_or(usage)?, ckpt)?;
    let steps: usize = args.get(3).map_or(Ok(200), |s| s.parse())?;
    let rounds: usize = args.get(4).map_or(Ok(3), |s| s.parse())?;
    let warmup: usize = args.get(5).map_or(Ok(50), |s| s.parse())?;
    let bytes = std::fs::read(ckpt)?;
    let (sim, _) = checkpoint::fork_from_bytes(&bytes, scene.clone(), ckpt)?;
    let model = granflow::simulation::contact_model(&scene)?;
    let mut cfg = granflow::simulation::dem_config(&scene, &sim.apparatus)?;
    // The engine's settings to try on the same state (the scene's keys
    // would refuse the checkpoint): `SKIN` (m) and `SORT_EVERY`.
    if let Ok(s) = std::env::var("SKIN") {
        cfg.skin = s.parse()?;
    }
    if let Ok(s) = std::env::var("SORT_EVERY") {
        cfg.sort_every = s.parse()?;
    }
    let mut dem = Dem::from_state(sim.dem().state(), sim.apparatus.walls.clone(), model, cfg)?;
    drop(sim);
    // `STEPWISE=1`: one `Dem::step` call per step (as a coupled run
    // steps), not `Dem::run`.
    let stepwise = std::env::var("STEPWISE").is_ok_and(|s| s == "1");
    rayon::ThreadPoolBuilder::new().build()?.install(|| {
        dem.run(warmup)?;
        for _ in 0..rounds {
            let before = dem.timing();
            let t = std::time::Instant::now();
            if stepwise {
                for _ in 0..steps {
                    dem.step()?;
                }
            } else {
                dem.run(steps)?;
            }
            let total = 1e3 * t.elapsed().as_secs_f64() / steps as f64;
            println!(
                "{total:.3} ms/step: {}; {} pairs, {} acting, {} touching; state {:016x}",
                engine_timing::pass_split(&before, &dem.timing(), steps),
                dem.stats().pairs,
                dem.stats().acting_pairs,
                dem.stats().contacts,
                engine_timing::state_hash(&dem)
            );
        }
        Ok::<(), granflow_dem::DemError>(())
    })?;
    Ok(())
}
