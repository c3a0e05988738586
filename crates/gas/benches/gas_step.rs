//! One gas step on a 40 x 40 x 120 mesh (0.2 x 0.2 x 0.6 m, 192,000 cells)
//! with a packed bed (eps 0.4, Ergun drag of the paper's particles) in the
//! lower third, air at 75 C at 1.5 m/s: cell-steps per second; the same with
//! the Jacobi-preconditioned CG for the comparison of pressure solvers.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, Preconditioner, Side};
use nalgebra::Vector3;

fn column(n: [usize; 3], pre: Preconditioner) -> Gas {
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.2, 0.2, 0.6), n).unwrap();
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
    let mut cfg = GasConfig::air_75c(1e-4);
    cfg.pressure_tolerance = 1e-8;
    cfg.divergence_tolerance = 1e-8;
    let mut gas = Gas::new(mesh, bc, cfg).unwrap();
    gas.pressure_solver_mut().preconditioner = pre;
    gas.pressure_solver_mut().max_iterations = 5000;
    let cells = gas.cells().to_vec();
    let mut eps = gas.eps().to_vec();
    for &c in &cells {
        if gas.mesh().centre(gas.mesh().coords(c)).z < 0.2 {
            eps[c] = 0.4;
            gas.drag[c] = 1640.0;
        }
    }
    gas.set_eps(&eps).unwrap();
    gas.run(20).unwrap();
    gas
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("gas_step");
    g.sample_size(10);
    for (name, n) in [("40x40x120", [40, 40, 120]), ("40x40x30", [40, 40, 30])] {
        for (pname, pre) in [
            ("multigrid", Preconditioner::Multigrid),
            ("jacobi", Preconditioner::Jacobi),
        ] {
            let mut gas = column(n, pre);
            g.throughput(Throughput::Elements(gas.cells().len() as u64));
            g.bench_function(format!("{name}/{pname}"), |b| {
                b.iter(|| gas.run(1).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
