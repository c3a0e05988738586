//! The DEM engine alone on a scene's checkpointed bed (gas off, the
//! scene's analytic walls): `ROUNDS` stretches of `STEPS` steps after
//! `WARMUP`, each with the engine's pass split and the state's hash, so
//! that two builds can be run in turn on the same state and compared pass
//! by pass (`benches/engine_ab.sh` does this on the peer bed).
//!
//! `[SKIN=m] [SORT_EVERY=n] cargo run --release --example dem_state_timing -- SCENE CHECKPOINT [STEPS] [ROUNDS] [WARMUP]`

use std::path::Path;

use granflow::{Scene, checkpoint};
use granflow_dem::Dem;

/// FNV-1a over the bits of every position and velocity.
fn state_hash(dem: &Dem) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for (x, v) in dem.particles.position.iter().zip(&dem.particles.velocity) {
        for c in x.iter().chain(v.iter()) {
            for byte in c.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: SCENE CHECKPOINT [STEPS] [ROUNDS] [WARMUP]";
    let scene = Scene::from_file(Path::new(args.get(1).ok_or(usage)?))?;
    let ckpt = args.get(2).ok_or(usage)?;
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
            let after = dem.timing();
            let d = |a: f64, b: f64| 1e3 * (a - b) / steps as f64;
            println!(
                "{total:.3} ms/step: integrate {:.3} lists {:.3} pairs {:.3} walls {:.3} sum {:.3}; {} pairs, {} touching; state {:016x}",
                d(after.integrate, before.integrate),
                d(after.lists, before.lists),
                d(after.pairs, before.pairs),
                d(after.walls, before.walls),
                d(after.sum, before.sum),
                dem.stats().pairs,
                dem.stats().contacts,
                state_hash(&dem)
            );
        }
        Ok::<(), granflow_dem::DemError>(())
    })?;
    Ok(())
}
