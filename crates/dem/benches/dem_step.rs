//! One DEM step of a dense bed: 10,000 and 45,000 of the paper's particles packed on a
//! lattice in touching contact on a plate, Hertz-Mindlin with history.
//!
//! `cargo bench -p granflow-dem --bench dem_step`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_dem::fill::lattice_fill;
use granflow_dem::{Dem, DemConfig, Leaving, Particles};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step");
    for (n, l) in [(10_000usize, 0.07), (45_000, 0.15)] {
        let mut walls = WallSet::new();
        walls.push(
            Wall::primitive(Primitive::Plane {
                point: Vector3::zeros(),
                normal: Vector3::z(),
            })
            .unwrap(),
        );
        let mut p = Particles::new();
        // Lattice spacing a little under the diameter: every neighbour touches.
        let placed = lattice_fill(
            &mut p,
            &WallSet::new(),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(l, l, 0.2),
            n,
            1.5e-3,
            1500.0,
            -2e-6,
        )
        .unwrap();
        assert_eq!(placed, n);
        let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
        let cfg = DemConfig {
            dt: 2e-6,
            skin: 3e-4,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            lo: Vector3::new(-0.01, -0.01, -0.01),
            hi: Vector3::new(l + 0.01, l + 0.01, 0.25),
            material: granflow_contact::paper::material(),
            wall: WallMaterial::Rigid,
            leaving: Leaving::Error,
            sort_every: 20,
            rotation: true,
            max_initial_overlap: 0.05,
        };
        let mut dem = Dem::new(p, walls, model, cfg).unwrap();
        dem.run(100).unwrap();
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("lattice_bed_{n}"), |b| {
            b.iter(|| dem.step().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
