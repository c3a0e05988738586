//! Times gas steps on a granulator-like column: `NX x NY x NZ` cells over
//! 0.2 x 0.2 x 0.6 m, air at 75 C entering at 1.5 m/s through the base,
//! a pressure outlet at the top, a packed bed (eps 0.4, the paper's 3 mm
//! particles, Ergun drag) in the lower third. Prints cell-steps per second
//! and the mean CG iterations. Threads: RAYON_NUM_THREADS.
//!
//! `cargo bench -p granflow-gas --bench gas_bed_timing -- 40 40 120 STEPS [jacobi]`

use granflow_gas::{Boundary, Gas, GasConfig, Mesh, Preconditioner, Side};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let arg = |k: usize, d: usize| a.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
    let n = [arg(1, 40), arg(2, 40), arg(3, 120)];
    let steps = arg(4, 50);
    let jacobi = a.get(5).is_some_and(|s| s == "jacobi");
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.2, 0.2, 0.6), n)?;
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::inlet_uniform(
            &mesh,
            Side {
                axis: 2,
                high: false,
            },
            1.5,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let h = 0.6 / n[2] as f64;
    let mut cfg = GasConfig::air_75c((0.5 * h / 4.0).min(2e-4));
    cfg.pressure_tolerance = 1e-8;
    cfg.divergence_tolerance = 1e-8;
    let mut gas = Gas::new(mesh, bc, cfg)?;
    if jacobi {
        gas.pressure_solver_mut().preconditioner = Preconditioner::Jacobi;
        gas.pressure_solver_mut().max_iterations = 5000;
    }
    let cells: Vec<usize> = gas.cells().to_vec();
    let mut eps = gas.eps().to_vec();
    for &c in &cells {
        if gas.mesh().centre(gas.mesh().coords(c)).z < 0.2 {
            eps[c] = 0.4;
            // Ergun beta at the superficial 1.5 m/s, fixed.
            let (mu, rho, d, u) = (cfg.viscosity, cfg.density, 3e-3, 1.5 / 0.4);
            gas.drag[c] = 150.0 * 0.36 * mu / (0.4 * d * d) + 1.75 * 0.6 * rho * u / d;
        }
    }
    gas.set_eps(&eps)?;
    gas.run(5)?;
    let mut iters = 0usize;
    let t = std::time::Instant::now();
    for _ in 0..steps {
        iters += gas.run(1)?.pressure.iterations;
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "cells {} steps {steps} threads {} seconds {s:.3} ms_per_step {:.2} cell_steps_per_s {:.4e} mean_cg_iterations {:.1} levels {}",
        cells.len(),
        rayon::current_num_threads(),
        1e3 * s / steps as f64,
        (cells.len() * steps) as f64 / s,
        iters as f64 / steps as f64,
        gas.pressure_solver_mut().depth()
    );
    Ok(())
}
