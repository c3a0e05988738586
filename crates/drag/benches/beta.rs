//! beta evaluations per second, per law.
//!
//! `cargo bench -p granflow-drag --bench beta`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use granflow_drag::{DragLaw, Slip};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let n = 4096;
    let states: Vec<Slip> = (0..n)
        .map(|i| Slip {
            eps: 0.5 + 0.49 * (i as f64 / n as f64),
            slip: 0.1 + 12.0 * ((i * 7919) % n) as f64 / n as f64,
            diameter: 3e-3,
            density: 1.0139,
            viscosity: 2.0656e-5,
        })
        .collect();
    let mut g = c.benchmark_group("beta");
    g.throughput(Throughput::Elements(n as u64));
    for law in DragLaw::ALL {
        g.bench_function(BenchmarkId::from_parameter(law.name()), |b| {
            b.iter(|| {
                let mut s = 0.0;
                for st in &states {
                    s += law.beta(black_box(st));
                }
                black_box(s)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
