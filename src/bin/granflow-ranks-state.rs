//! The DEM of a granflow checkpoint on MPI ranks (gas off, the scene's
//! walls): `mpirun -np N granflow-ranks-state CHECKPOINT [--scene SCENE]
//! [--steps S] [--check] [--axis K]`. The bed of the checkpoint (a
//! fluidized Wurster's at 5.5 s, say) falls and slumps without its gas:
//! particles crossing the slabs, the chamber's, plate's and tube's walls.
//! Rank 0 prints the particle-steps per second of the S steps timed (after
//! 100 not timed), the state hash, the slabs and each rank's particles,
//! ghosts and traffic (`granflow_parallel::report`); with `--check` it
//! runs the one engine from the same state too and exits 1 unless the
//! hashes agree. Threads per rank: `RAYON_NUM_THREADS`. The scene is the
//! one the checkpoint carries unless `--scene` names a file.

use granflow::checkpoint;
use granflow_dem::{Dem, DemConfig, DemState};
use granflow_parallel::{MpiTransport, RankDem, Transport, check_one_engine, flag, report};

type Setup = (
    DemState,
    granflow_walls::WallSet,
    granflow_contact::ContactModel,
    DemConfig,
);

fn setup(ckpt: &str, scene: Option<&str>) -> Result<Setup, Box<dyn std::error::Error>> {
    let scene = match scene {
        Some(f) => granflow::Scene::from_file(std::path::Path::new(f))?,
        None => checkpoint::stored_scene(std::path::Path::new(ckpt))?,
    };
    let bytes = std::fs::read(ckpt).map_err(|e| format!("{ckpt}: {e}"))?;
    let (sim, _) = checkpoint::fork_from_bytes(&bytes, scene.clone(), ckpt)?;
    let model = granflow::simulation::contact_model(&scene)?;
    let cfg = granflow::simulation::dem_config(&scene, &sim.apparatus)?;
    Ok((sim.dem().state(), sim.apparatus.walls.clone(), model, cfg))
}

fn main() {
    // The error's own words (the figures of a refused decomposition, the
    // file of a bad bed), exit status 2.
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let comm = MpiTransport::init().ok_or("MPI was initialised already")?;
    rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global()?;
    let ckpt = args
        .get(1)
        .filter(|a| !a.starts_with("--"))
        .ok_or("usage: granflow-ranks-state CHECKPOINT [--scene SCENE] [--steps S] [--check] [--axis K]")?
        .clone();
    let scene: Option<String> = flag(&args, "--scene")?;
    let steps: usize = flag(&args, "--steps")?.unwrap_or(1000);
    let axis: Option<usize> = flag(&args, "--axis")?;
    let check = args.iter().any(|a| a == "--check");
    let (state, walls, model, cfg) = setup(&ckpt, scene.as_deref())?;
    let n = state.particles.len();
    let rank = comm.rank();
    let mut r = RankDem::from_state(comm, state, walls, model, cfg, axis)?;
    let warm = 100;
    r.run(warm)?;
    let t = std::time::Instant::now();
    r.run(steps)?;
    let s = t.elapsed().as_secs_f64();
    let hash = r.state_hash();
    if let Some(lines) = report(&r, n, steps, s, warm + steps) {
        println!("{lines}");
    }
    if check && rank == 0 {
        let (state, walls, model, cfg) = setup(&ckpt, scene.as_deref())?;
        let one = Dem::from_state(state, walls, model, cfg)?;
        match check_one_engine(one, warm + steps, hash, r.slabs().cuts().len() + 1) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
    }
    Ok(())
}
