//! Zone and level updates per step for 45,000 particles, 1 % in the zone.
//!
//! `cargo bench -p granflow-spray --bench spray_update`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granflow_spray::*;
use nalgebra::Vector3;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let n = 45_000;
    let zone = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cone {
            half_angle: 0.35,
            length: 0.045,
        },
    )
    .unwrap();
    // 1 % on the axis inside the cone, the rest spread over a 0.3 m bed.
    let pos: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            if i % 100 == 0 {
                Vector3::new(0.0, 0.0, 0.005 + 0.04 * (i as f64 / n as f64))
            } else {
                let a = i as f64 * 2.399_963;
                let r = 0.15 * ((i % 997) as f64 / 997.0).sqrt();
                Vector3::new(
                    r * a.cos(),
                    r * a.sin(),
                    0.05 + 0.2 * ((i % 31) as f64 / 31.0),
                )
            }
        })
        .collect();
    let rad = vec![1.5e-3; n];
    let refuse = vec![false; n];
    let mut g = c.benchmark_group("spray_update");
    g.throughput(Throughput::Elements(n as u64));
    let mut tr = ResidenceTracker::new(n, Membership::Centre, 1).unwrap();
    let mut t = 0.0;
    g.bench_function("residence_45k", |b| {
        b.iter(|| {
            t += 2e-6;
            tr.record(&zone, t, 2e-6, black_box(&pos), &rad).unwrap();
        })
    });
    let mut lv = LevelDeposition::new(zone.clone(), Levels::Count(10), Refusal::PassOn).unwrap();
    let mut dep = vec![0.0; n];
    g.bench_function("levels_45k", |b| {
        b.iter(|| {
            black_box(
                lv.deposit(black_box(&pos), &rad, &refuse, 5e-5, 2e-4, &mut dep)
                    .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
