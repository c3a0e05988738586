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
    ContactModel, ContactSpec, DampingMapping, DampingQuadrature, TangentialModel,
};
use granflow_dem::Dem;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let file = args.get(1).ok_or("usage: BED.txt BOX_SIDE STEPS")?;
    let side: f64 = args.get(2).ok_or("box side (m)")?.parse()?;
    let steps: usize = args.get(3).map_or(Ok(5000), |s| s.parse())?;
    // The bed and its box, the material and the step: the peer
    // comparison's, as granflow-parallel's rank programs read it.
    let bed = granflow_parallel::peer_bed(file, side)?;
    let (p, walls, cfg) = (bed.particles, bed.walls, bed.cfg);
    let n = p.len();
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
