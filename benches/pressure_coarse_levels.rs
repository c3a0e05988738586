//! The pressure solver's coarsest level on a scene's own mesh: the same
//! restored state stepped for `STEPS` gas steps with the multigrid stopping
//! at a coarsest level of at most `D` cells (solved exactly by faer's sparse
//! Cholesky), for each `D` given, in one run. Prints the levels, the
//! factor's size, CG iterations per gas step, and milliseconds per gas step
//! for the pressure assembly (which includes the coarse factorisation) and
//! the solve, as a markdown table. Not part of CI; the gas chapter includes
//! its output (`book/src/measured/`).
//!
//! `SWEEPS` is the red-black sweeps before and after each coarse correction
//! (the solver's default is 2), each optionally with the smoother's
//! over-relaxation factor, `2:1.25` (1 by default, Gauss-Seidel), and
//! optionally the coarsening, `2:1.25:connected` (`blocks` by default), `TOL` the relative tolerance of the CG
//! (the scenes' default is 1e-6); both may be comma-separated lists, and
//! every combination with every `D` is run. The last column is the largest difference
//! of the gas velocity on the faces from the first row's, over the first
//! row's largest speed, at the end of the steps: the error a setting adds,
//! if the first row is the tightest.
//!
//! `cargo bench --bench pressure_coarse_levels -- SCENE|- CHECKPOINT STEPS SWEEPS TOL D1 [D2 ...]`
//!
//! SCENE is a scene file, or `-` for the scene the checkpoint carries.

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use granflow::checkpoint;
use granflow_gas::pressure::Coarsening;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    engine_timing::in_pool(timed_main)
}

fn timed_main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let usage = "usage: SCENE CHECKPOINT STEPS SWEEPS TOL D1 [D2 ...]";
    let ckpt = args.get(2).ok_or(usage)?;
    let scene = engine_timing::scene_for(args.get(1).ok_or(usage)?, ckpt)?;
    let steps: u64 = args.get(3).ok_or(usage)?.parse()?;
    let sweep_counts = args
        .get(4)
        .ok_or(usage)?
        .split(',')
        .map(|s| {
            let mut parts = s.split(':');
            let count = parts.next().unwrap_or(s);
            let omega = parts.next().unwrap_or("1");
            let coarsening = match parts.next() {
                None | Some("blocks") => Coarsening::Blocks,
                Some("connected") => Coarsening::Connected,
                Some(other) => return Err(format!("coarsening {other:?}: blocks or connected")),
            };
            let count = count
                .parse::<usize>()
                .map_err(|e| format!("sweeps {count:?}: {e}"))?;
            let omega = omega
                .parse::<f64>()
                .map_err(|e| format!("relaxation {omega:?}: {e}"))?;
            Ok::<_, String>((count, omega, coarsening))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tolerances = args
        .get(5)
        .ok_or(usage)?
        .split(',')
        .map(|s| s.parse::<f64>())
        .collect::<Result<Vec<_>, _>>()?;
    let sizes = args
        .get(6..)
        .filter(|s| !s.is_empty())
        .ok_or(usage)?
        .iter()
        .map(|s| s.parse::<usize>())
        .collect::<Result<Vec<_>, _>>()?;
    let bytes = std::fs::read(ckpt)?;
    println!(
        "| sweeps | relaxation | coarsening | tolerance | coarsest at most (cells) | level cells | factored unknowns | factor input non-zeros | CG iterations per gas step | assembly ms per gas step | solve ms per gas step | velocity difference |"
    );
    println!("|---:|---:|---|---:|---:|---|---:|---:|---:|---:|---:|---:|");
    let mut reference: Option<[Vec<f64>; 3]> = None;
    let mut settings = Vec::new();
    for &sweeps in &sweep_counts {
        for &tol in &tolerances {
            settings.extend(sizes.iter().map(|&d| (sweeps, tol, d)));
        }
    }
    for (sweeps, tol, d) in settings {
        // As a fork: the scene's tolerances may differ from the
        // checkpoint's (each row sets its own).
        let (mut sim, _) = checkpoint::fork_from_bytes(&bytes, scene.clone(), ckpt)?;
        let gas = sim.engine.gas_mut().ok_or("the scene has no gas")?;
        gas.pressure_solver_mut().direct_cells = d;
        gas.pressure_solver_mut().sweeps = sweeps.0;
        gas.pressure_solver_mut().relaxation = sweeps.1;
        gas.pressure_solver_mut().coarsening = sweeps.2;
        gas.pressure_solver_mut().tolerance = tol;
        let before = gas.timing();
        let steps0 = gas.steps();
        while sim.gas().ok_or("no gas")?.steps() < steps0 + steps {
            sim.step()?;
        }
        let gas = sim.engine.gas_mut().ok_or("no gas")?;
        let t = gas.timing();
        let reference = reference.get_or_insert_with(|| gas.u.clone());
        let (mut diff, mut scale) = (0.0f64, 0.0f64);
        for (u, r) in gas.u.iter().zip(reference.iter()) {
            for (u, r) in u.iter().zip(r) {
                diff = diff.max((u - r).abs());
                scale = scale.max(r.abs());
            }
        }
        let difference = diff / scale;
        let solver = gas.pressure_solver_mut();
        let (unknowns, nnz) = solver.direct_size().unwrap_or((0, 0));
        let levels: Vec<String> = solver.level_cells().iter().map(|c| c.to_string()).collect();
        let n = steps as f64;
        println!(
            "| {} | {} | {} | {:.0e} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.1e} |",
            sweeps.0,
            sweeps.1,
            match sweeps.2 {
                Coarsening::Blocks => "blocks",
                Coarsening::Connected => "connected",
            },
            tol,
            d,
            levels.join(" / "),
            unknowns,
            nnz,
            (t.pressure_iterations - before.pressure_iterations) as f64 / n,
            1e3 * (t.assembly - before.assembly) / n,
            1e3 * (t.solve - before.solve) / n,
            difference
        );
    }
    Ok(())
}
