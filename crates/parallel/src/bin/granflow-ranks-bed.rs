//! The DEM on MPI ranks, on a bed read from a file or on the thrown bed
//! (`granflow_parallel::thrown_bed`): `mpirun -np N granflow-ranks-bed
//! [--bed BED.txt --side L] [--steps S] [--check] [--axis K]`. BED.txt
//! holds `x y z radius` lines (m), put in an L x L box of six plane walls
//! (the peer comparison's bed, `benches/peers/liggghts_poured_bed.sh`: the
//! paper's particles, Hertz with Mindlin tangential history as LIGGGHTS
//! runs it, dt 2e-6 s, skin 0.6 mm). Rank 0 prints the speed of the S
//! steps timed (after 100 not timed), the state hash, the slabs and each
//! rank's time by part, particles, ghosts and traffic
//! (`granflow_parallel::report`). With `--check`, rank 0 runs the one
//! engine too and exits 1 unless the hashes agree.

use granflow_dem::Dem;
use granflow_parallel::{
    MpiTransport, RankDem, Transport, check_one_engine, flag, peer_bed, report, thrown_bed,
};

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
    // The main thread a worker of the pool: a step's parallel loops then
    // run from a worker, not handed over from outside the pool.
    rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global()?;
    let steps: usize = flag(&args, "--steps")?.unwrap_or(2000);
    let axis: Option<usize> = flag(&args, "--axis")?;
    let check = args.iter().any(|a| a == "--check");
    let bed = match flag::<String>(&args, "--bed")? {
        Some(f) => peer_bed(
            &f,
            flag(&args, "--side")?.ok_or("--side: the box side (m)")?,
        )?,
        None => thrown_bed()?,
    };
    let n = bed.particles.len();
    let rank = comm.rank();
    let mut r = RankDem::new(
        comm,
        bed.particles.clone(),
        bed.walls.clone(),
        bed.model,
        bed.cfg,
        axis,
    )?;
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
        let one = Dem::new(bed.particles, bed.walls, bed.model, bed.cfg)?;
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
