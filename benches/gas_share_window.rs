//! The gas's share of a coupled scene's interval, and its V-cycle's cost:
//! a scene forked from a checkpoint steps one gas step (to settle the
//! fork), then `GAS_STEPS` more, timed; it prints the wall time per gas
//! step, the gas stages' times per gas step and their share of it, and
//! the CG iterations. Then the pressure preconditioner (the scene's own
//! settings) is applied `REPS` times to one fixed pseudo-random residual,
//! and it prints the time per application and a checksum of the result
//! (the same checksum from two builds means the same bits), and a hash of
//! the gas's velocities and pressure after the window (likewise). Last, the
//! whole pressure solve (the CG and its passes) of `A x = A r` from zero,
//! `REPS` times: its iterations, time per solve and a checksum. Not part of
//! CI; the Performance chapter's gas-stage table was made with it, the build
//! before and the build after run in turn.
//!
//! `cargo bench --bench gas_share_window -- SCENE|- CHECKPOINT [GAS_STEPS] [REPS]`
//! (40 and 100 by default).
//!
//! SCENE is a scene file, or `-` for the scene the checkpoint carries.

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use std::time::Instant;

use granflow::checkpoint;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    engine_timing::in_pool(timed_main)
}

fn timed_main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let usage = "usage: SCENE CHECKPOINT [GAS_STEPS] [REPS]";
    let ckpt = args.get(2).ok_or(usage)?;
    let scene = engine_timing::scene_for(args.get(1).ok_or(usage)?, ckpt)?;
    let count = |i: usize, default: u64, name: &str| -> Result<u64, String> {
        match args.get(i) {
            None => Ok(default),
            Some(s) => match s.parse::<u64>() {
                Ok(v) if v > 0 => Ok(v),
                _ => Err(format!("{name} {s:?}: a positive whole number")),
            },
        }
    };
    let steps = count(3, 40, "GAS_STEPS")?;
    let reps = count(4, 100, "REPS")?;
    let bytes = std::fs::read(ckpt)?;
    let (mut sim, _) = checkpoint::fork_from_bytes(&bytes, scene, ckpt)?;
    let gas_steps = |sim: &granflow::Simulation| sim.gas().map(|g| g.steps()).ok_or("no gas");
    let s0 = gas_steps(&sim)?;
    while gas_steps(&sim)? < s0 + 1 {
        sim.step()?;
    }
    let t0 = sim.gas().ok_or("no gas")?.timing();
    let clock = Instant::now();
    while gas_steps(&sim)? < s0 + 1 + steps {
        sim.step()?;
    }
    let wall = clock.elapsed().as_secs_f64();
    let t = sim.gas().ok_or("no gas")?.timing();
    let stages = [
        ("ghosts", t.ghosts - t0.ghosts),
        ("momentum", t.momentum - t0.momentum),
        ("assembly", t.assembly - t0.assembly),
        ("solve", t.solve - t0.solve),
        ("correction", t.correction - t0.correction),
        ("scalars", t.scalars - t0.scalars),
    ];
    let gas: f64 = stages.iter().map(|(_, s)| s).sum();
    let per = |s: f64| 1e3 * s / steps as f64;
    println!(
        "interval {:.1} ms, gas {:.2} ms ({:.1} %), CG iterations {:.2} a gas step",
        per(wall),
        per(gas),
        100.0 * gas / wall,
        (t.pressure_iterations - t0.pressure_iterations) as f64 / steps as f64
    );
    let parts: Vec<String> = stages
        .iter()
        .map(|(name, s)| format!("{name} {:.2}", per(*s)))
        .collect();
    println!("gas stages (ms a gas step): {}", parts.join(", "));
    // FNV-1a of the gas's velocities and pressure after the window: two
    // builds that print the same hash stepped the same bits.
    let hash = engine_timing::gas_state_hash(sim.gas().ok_or("no gas")?);
    println!("gas state hash {hash:016x}");
    let solver = sim.engine.gas_mut().ok_or("no gas")?.pressure_solver_mut();
    let n = solver.level_cells()[0];
    // A fixed residual from a 64-bit LCG, uniform in [-0.5, 0.5).
    let mut state = 12345u64;
    let r: Vec<f64> = (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let mut z = vec![0.0; n];
    let clock = Instant::now();
    for _ in 0..reps {
        solver.apply_preconditioner(&r, &mut z);
    }
    let each = clock.elapsed().as_secs_f64() / reps as f64;
    let checksum: f64 = z.iter().enumerate().map(|(i, v)| v * (i % 7) as f64).sum();
    println!(
        "levels {:?}: preconditioner {:.3} ms an application, checksum {:e}",
        solver.level_cells(),
        1e3 * each,
        checksum
    );
    // The whole solve, CG passes and all: `A x = A r` from zero, to the
    // scene's tolerances, `REPS` times.
    let mut b = vec![0.0; n];
    solver.fine_mut().apply(&r, &mut b);
    let mut x = vec![0.0; n];
    let mut report = Default::default();
    let clock = Instant::now();
    for _ in 0..reps {
        x.iter_mut().for_each(|v| *v = 0.0);
        report = solver.solve(&b, &mut x);
    }
    let each = clock.elapsed().as_secs_f64() / reps as f64;
    let checksum: f64 = x.iter().enumerate().map(|(i, v)| v * (i % 7) as f64).sum();
    println!(
        "solve from zero: {} CG iterations, {:.3} ms a solve, checksum {:e}",
        report.iterations,
        1e3 * each,
        checksum
    );
    Ok(())
}
