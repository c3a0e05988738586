//! The coupling's own stages on the bubbling bed of `examples/bubbling_bed.rs`
//! (5,000 of the paper's particles in a 0.108 m box, cells of 2 diameters,
//! 16,200 cells, Gidaspow drag frozen per interval), after a short settle
//! and a few coupled intervals: freezing the gas at the particles (the
//! interval's start), the eps and sources (its end), the gas step alone
//! (against the frozen particles) and the whole interval of 50 DEM steps
//! for the ratios.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_coupling::{Coupling, CouplingConfig, DragUpdate, VoidFraction};
use granflow_dem::fill::random_fill;
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_drag::{DragLaw, DragModel};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, ModelForm, Side};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;
use std::time::{Duration, Instant};

const N: usize = 5000;

fn bed() -> Coupling {
    let (r, rho_p, w, l) = (1.5e-3, 1500.0, 0.108, 0.3);
    let mut walls = WallSet::new();
    for (point, normal) in [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::new(0.0, 0.0, l), -Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(w, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, w, 0.0), -Vector3::y()),
    ] {
        walls.push(Wall::primitive(Primitive::Plane { point, normal }).unwrap());
    }
    let mut p = Particles::new();
    random_fill(
        &mut p,
        &walls,
        Vector3::repeat(r),
        Vector3::new(w - r, w - r, 0.06),
        N,
        |_| r,
        rho_p,
        1e-4,
        23,
    )
    .unwrap();
    let dt = 4e-6;
    let mut dcfg = DemConfig::new(
        dt,
        3e-4,
        Vector3::repeat(-1e-3),
        Vector3::new(w, w, l) + Vector3::repeat(1e-3),
        granflow_contact::paper::material(),
    );
    dcfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    dcfg.wall = WallMaterial::Rigid;
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
    let mut dem = Dem::new(p, walls, model, dcfg).unwrap();
    dem.run(2000).unwrap();
    let mut gcfg = GasConfig::air_75c(50.0 * dt);
    gcfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(w, w, l), [18, 18, 50]).unwrap();
    let inlet = Side {
        axis: 2,
        high: false,
    };
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::inlet_uniform(&mesh, inlet, 2.8),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let gas = Gas::new(mesh, bc, gcfg).unwrap();
    let cfg = CouplingConfig {
        drag: DragModel::new(DragLaw::Gidaspow),
        model: ModelForm::A,
        void_fraction: VoidFraction::Divided,
        eps_min: 0.3,
        interval: 50,
        drag_update: DragUpdate::Frozen,
        implicit_drag: false,
        coarse_grain: 1.0,
        void_fraction_spread: 1.0,
    };
    let mut c = Coupling::new(dem, gas, cfg).unwrap();
    c.run(5).unwrap();
    c
}

/// `iters` calls of `f` timed on a worker of the rayon pool, as the coupled
/// run calls them (`Coupling::run`): a parallel loop started from a worker
/// is not injected into the pool from outside.
fn on_worker(iters: u64, c: &mut Coupling, f: fn(&mut Coupling)) -> Duration {
    rayon::scope(|_| {
        let t = Instant::now();
        for _ in 0..iters {
            f(c);
        }
        t.elapsed()
    })
}

fn bench(cr: &mut Criterion) {
    let mut c = bed();
    let mut g = cr.benchmark_group("coupling_stages");
    g.sample_size(20);
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("begin_interval", |b| {
        b.iter_custom(|n| on_worker(n, &mut c, |c| c.begin_interval()))
    });
    g.bench_function("end_interval", |b| {
        b.iter_custom(|n| on_worker(n, &mut c, |c| c.end_interval().unwrap()))
    });
    g.sample_size(10);
    g.bench_function("gas_step", |b| {
        b.iter_custom(|n| {
            on_worker(n, &mut c, |c| {
                c.gas.step().unwrap();
            })
        })
    });
    g.bench_function("interval", |b| {
        b.iter_custom(|n| {
            on_worker(n, &mut c, |c| {
                c.step().unwrap();
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
