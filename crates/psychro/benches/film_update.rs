//! Film updates per second: a coupled run does 10,000 per step.
//!
//! `cargo bench -p granflow-psychro --bench film_update`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granflow_psychro::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let params = FilmParams::paper();
    let n = 10_000;
    let d = 3e-3;
    let m = 1500.0 * std::f64::consts::PI / 6.0 * d * d * d;
    let gas = Surroundings {
        temperature: 348.15,
        humidity_ratio: 0.005,
        pressure: 101_325.0,
        alpha: 150.0,
        beta_mass: 0.15,
        curve: SaturationCurve::AshraeHylandWexler,
    };
    let make = |wet: bool| -> Vec<WetParticle> {
        (0..n)
            .map(|i| {
                let mut p = WetParticle::dry(d, m, 320.0 + (i % 10) as f64).unwrap();
                if wet {
                    let full = p.full_cover_mass(&params);
                    deposit(
                        &mut p,
                        &params,
                        &Suspension {
                            mass: full * (0.1 + 0.9 * (i % 7) as f64 / 6.0),
                            solids_fraction: 0.1,
                            temperature: 300.0,
                        },
                    )
                    .unwrap();
                }
                p
            })
            .collect()
    };
    let mut g = c.benchmark_group("film_update");
    g.throughput(Throughput::Elements(n as u64));
    for (name, wet) in [("wet", true), ("dry", false)] {
        let init = make(wet);
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || init.clone(),
                |ps| {
                    for p in ps.iter_mut() {
                        black_box(dry(p, &params, &gas, 2e-4).unwrap());
                    }
                },
                criterion::BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
