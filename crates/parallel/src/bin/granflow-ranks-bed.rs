//! The DEM on MPI ranks, on a bed read from a file or on the tests' thrown
//! bed: `mpirun -np N granflow-ranks-bed [--bed BED.txt --side L] [--steps S]
//! [--check] [--axis K]`. BED.txt holds `x y z radius` lines (m), put in
//! an L x L box of six plane walls (the peer comparison's bed,
//! `benches/peers/liggghts_poured_bed.sh`: the paper's particles, Hertz
//! with Mindlin tangential history as LIGGGHTS runs it, dt 2e-6 s, skin
//! 0.6 mm). Rank 0 prints one line: ranks, threads per rank, particles,
//! timed steps (after 100 not timed), their seconds and particle-steps
//! per second, the state hash; then each rank's particles, ghosts and
//! bytes and messages sent per step. With `--check`, rank 0 runs the one
//! engine too and exits 1 unless the hashes agree.

use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, DampingQuadrature, WallMaterial,
};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_parallel::{MpiTransport, RankDem, Transport, dem_hash, report};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

type Setup = (Particles, WallSet, ContactModel, DemConfig);

fn box_walls(side: f64, height: f64) -> Result<WallSet, Box<dyn std::error::Error>> {
    let mut walls = WallSet::new();
    for (point, normal) in [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::new(0.0, 0.0, height), -Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(side, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, side, 0.0), -Vector3::y()),
    ] {
        walls.push(Wall::primitive(Primitive::Plane { point, normal })?);
    }
    Ok(walls)
}

/// The peer comparison's bed and model.
fn from_file(file: &str, side: f64) -> Result<Setup, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("--bed {file}: {e}"))?;
    let mut p = Particles::new();
    let mut top = 0.0f64;
    for (k, line) in text.lines().enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .filter_map(|s| s.parse().ok())
            .collect();
        if v.len() < 4 {
            continue;
        }
        p.push(Vector3::new(v[0], v[1], v[2]), v[3], 1500.0)
            .map_err(|e| format!("--bed {file} line {}: {e}", k + 1))?;
        top = top.max(v[2] + v[3]);
    }
    let height = (2.0 * top).max(0.05);
    let material = granflow_contact::paper::material();
    let mut cfg = DemConfig::new(
        2e-6,
        6e-4,
        Vector3::repeat(-0.005),
        Vector3::new(side, side, height) + Vector3::repeat(0.005),
        material,
    );
    cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    cfg.wall = WallMaterial::Elastic(material);
    let mut spec = ContactSpec::hertz_mindlin(0.8, 0.1);
    spec.mapping = DampingMapping::Tsuji;
    spec.damping_quadrature = DampingQuadrature::Pointwise;
    Ok((p, box_walls(side, height)?, ContactModel::new(spec)?, cfg))
}

/// The tests' bed: 900 spheres thrown about in a 30 x 30 x 60 mm box.
fn thrown() -> Result<Setup, Box<dyn std::error::Error>> {
    let (side, height) = (0.03, 0.06);
    let walls = box_walls(side, height)?;
    let mut p = Particles::new();
    random_fill(
        &mut p,
        &walls,
        Vector3::zeros(),
        Vector3::new(side, side, height),
        900,
        |rng| rng.range(1.2e-3, 1.8e-3),
        1500.0,
        1e-5,
        7,
    )?;
    let mut rng = Rng::new(11);
    for i in 0..p.len() {
        p.velocity[i] = Vector3::new(
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
        );
        p.omega[i] = Vector3::new(rng.range(-50.0, 50.0), 0.0, rng.range(-50.0, 50.0));
    }
    let material = granflow_contact::paper::material();
    let mut cfg = DemConfig::new(
        2e-6,
        4e-4,
        Vector3::repeat(-0.002),
        Vector3::new(side, side, height) + Vector3::repeat(0.002),
        material,
    );
    cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    cfg.wall = WallMaterial::Elastic(material);
    cfg.sort_every = 3;
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.3))?;
    Ok((p, walls, model, cfg))
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str) -> Result<Option<T>, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(None),
        Some(k) => {
            let v = args
                .get(k + 1)
                .ok_or(format!("{name}: a value is missing"))?;
            v.parse()
                .map(Some)
                .map_err(|_| format!("{name} {v:?}: not a valid value"))
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let comm = MpiTransport::init().ok_or("MPI was initialised already")?;
    // The main thread a worker of the pool: a step's parallel loops then
    // run from a worker, not handed over from outside the pool.
    rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global()?;
    let steps: usize = arg(&args, "--steps")?.unwrap_or(2000);
    let axis: Option<usize> = arg(&args, "--axis")?;
    let check = args.iter().any(|a| a == "--check");
    let setup = || -> Result<Setup, Box<dyn std::error::Error>> {
        match arg::<String>(&args, "--bed")? {
            Some(f) => from_file(&f, arg(&args, "--side")?.ok_or("--side: the box side (m)")?),
            None => thrown(),
        }
    };
    let (p, walls, model, cfg) = setup()?;
    let n = p.len();
    let (rank, size) = (comm.rank(), comm.size());
    let mut r = RankDem::new(comm, p, walls, model, cfg, axis)?;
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
        let (p, walls, model, cfg) = setup()?;
        let mut one = Dem::new(p, walls, model, cfg)?;
        one.run(warm + steps)?;
        let want = dem_hash(&one);
        if want != hash {
            eprintln!("{size} ranks: {hash:016x}, the one engine: {want:016x}");
            std::process::exit(1);
        }
        println!("the one engine: {want:016x} (the same)");
    }
    Ok(())
}
