//! Times the DEM engine on a poured and settled bed written by another
//! code, for the peer comparison (`benches/peers/liggghts_poured_bed.sh`):
//! reads `x y z radius` lines (m), puts the bed in a box of six plane walls
//! of the particles' material, and times `STEPS` steps of the paper's
//! contact (Hertz, Mindlin tangential with history, e = 0.8, mu = 0.1) at
//! dt = 2e-6 s with a skin of 0.6 mm, as LIGGGHTS runs it (Tsuji's damping
//! mapping, damping sampled at the step, as its `hertz` model does).
//! Threads: RAYON_NUM_THREADS.
//!
//! `cargo bench --bench dem_poured_bed_timing -- BED.txt BOX_SIDE STEPS [MODEL]`
//!
//! MODEL is `liggghts-like` (the default, as above), `default` (granflow's
//! own damping: the no-attraction mapping, step-averaged) or
//! `frictionless`: the liggghts-like model with mu = 0, so no tangential
//! spring, history, Coulomb test or torque. Its time bounds from below
//! what any change to the tangential law could give on this bed: the same
//! pair list, kinematics, normal law, walls, sums and integration remain.
//! (Without friction the bed slumps: it keeps about 91 % of its contacts
//! over 1,000 steps and 65 % over 5,000, so time it over the first
//! 1,000.)

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, DampingQuadrature, TangentialModel, WallMaterial,
};
use granflow_dem::{Dem, DemConfig, Leaving, Particles};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let file = args.get(1).ok_or("usage: BED.txt BOX_SIDE STEPS")?;
    let side: f64 = args.get(2).ok_or("box side (m)")?.parse()?;
    let steps: usize = args.get(3).map_or(Ok(5000), |s| s.parse())?;
    let text = std::fs::read_to_string(file)?;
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
            .map_err(|e| format!("line {}: {e}", k + 1))?;
        top = top.max(v[2] + v[3]);
    }
    let n = p.len();
    let height = (2.0 * top).max(0.05);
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
    cfg.leaving = Leaving::Error;
    let model = args.get(4).map_or("liggghts-like", |s| s.as_str());
    if !matches!(model, "liggghts-like" | "default" | "frictionless") {
        return Err(
            format!("MODEL {model:?}: expected liggghts-like, default or frictionless").into(),
        );
    }
    let mut spec = ContactSpec::hertz_mindlin(0.8, 0.1);
    if model != "default" {
        spec.mapping = DampingMapping::Tsuji;
        spec.damping_quadrature = DampingQuadrature::Pointwise;
    }
    if model == "frictionless" {
        spec.friction = 0.0;
        spec.tangential = TangentialModel::Frictionless;
        spec.tangential_damping = false;
    }
    let mut dem = Dem::new(p, walls, ContactModel::new(spec)?, cfg)?;
    dem.run(100)?;
    let before = dem.timing();
    let t = std::time::Instant::now();
    dem.run(steps)?;
    let s = t.elapsed().as_secs_f64();
    let hash = engine_timing::state_hash(&dem);
    println!(
        "granflow particles {n} steps {steps} threads {} seconds {s:.3} particle_steps_per_s {:.4e} contacts {} pairs {} rebuilds {} model {} state_fnv {hash:016x}",
        rayon::current_num_threads(),
        (n * steps) as f64 / s,
        dem.stats().contacts,
        dem.stats().pairs,
        dem.stats().rebuilds,
        model
    );
    // The split by pass (the engine's own timers), on stderr so that the
    // peer script's one line stays as it is.
    eprintln!(
        "ms per step: {} (of {:.3})",
        engine_timing::pass_split(&before, &dem.timing(), steps),
        1e3 * s / steps as f64,
    );
    Ok(())
}
