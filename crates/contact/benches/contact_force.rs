//! Contact-force evaluations per second: Hertz-Mindlin with history, the
//! linear spring-dashpot, and the cost of run-time dispatch per call against
//! a monomorphised loop (`ContactModel::dispatch`); and the floor under
//! them: what one square root and one division cost on this machine, in a
//! dependent chain (latency) and in independent streams (throughput), to
//! bound a kernel whose every contact needs a few of each.
//!
//! `cargo bench -p granflow-contact --bench contact_force`

use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main,
};
use granflow_contact::paper;
use granflow_contact::*;
use nalgebra::Vector3;
use std::hint::black_box;

const N: usize = 4096;

struct Batch {
    kin: Vec<ContactKinematics>,
    hist: Vec<ContactHistory>,
    out: Vec<ContactForce>,
}

fn batch() -> Batch {
    // Deterministic pseudo-random contacts (64-bit LCG, Knuth's MMIX constants).
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut r = || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let kin = (0..N)
        .map(|_| {
            let n = Vector3::new(r(), r(), r()).normalize();
            ContactKinematics {
                normal: n,
                overlap: 1e-5 * (1.0 + r()),
                velocity: Vector3::new(r(), r(), r()),
                omega_rel: Vector3::new(r(), r(), r()) * 50.0,
            }
        })
        .collect();
    Batch {
        kin,
        hist: vec![ContactHistory::default(); N],
        out: vec![ContactForce::default(); N],
    }
}

struct Loop<'a> {
    pair: &'a PairProperties,
    b: &'a mut Batch,
}

impl KernelVisitor for Loop<'_> {
    type Output = ();
    fn visit<Nl: NormalLaw, T: TangentialLaw, R: RollingLaw>(self, k: &Kernel<Nl, T, R>) {
        let Batch { kin, hist, out } = self.b;
        for ((kin, h), o) in kin.iter().zip(hist.iter_mut()).zip(out.iter_mut()) {
            *o = k.evaluate(self.pair, kin, h, 2e-6);
        }
    }
}

fn bench(c: &mut Criterion) {
    let p = Sphere::new(1.5e-3, 1500.0, paper::material()).unwrap();
    let pair = PairProperties::particle_particle(&p, &p);
    let hm = ContactSpec::hertz_mindlin(0.8, 0.1);
    let models = [
        ("hertz_mindlin", hm),
        (
            "hertz_mindlin_pointwise_damping",
            ContactSpec {
                damping_quadrature: DampingQuadrature::Pointwise,
                ..hm
            },
        ),
        (
            "hertz_mindlin_epsd_rolling",
            ContactSpec {
                rolling: RollingModel::Epsd {
                    coefficient: 0.1,
                    damping_ratio: 0.3,
                },
                ..hm
            },
        ),
        (
            "linear",
            ContactSpec {
                normal: NormalModel::Linear { stiffness: 1e4 },
                tangential: TangentialModel::Linear { stiffness: 2857.0 },
                ..hm
            },
        ),
    ];
    let mut g = c.benchmark_group("contact_force");
    g.throughput(Throughput::Elements(N as u64));
    for (name, spec) in models {
        let model = ContactModel::new(spec).unwrap();
        let mut b = batch();
        g.bench_function(BenchmarkId::new("monomorphised", name), |bch| {
            bch.iter(|| {
                model.dispatch(Loop {
                    pair: &pair,
                    b: &mut b,
                });
                black_box(&b.out);
            })
        });
        let mut b = batch();
        g.bench_function(BenchmarkId::new("dispatch_per_call", name), |bch| {
            bch.iter(|| {
                for i in 0..N {
                    b.out[i] = model.evaluate(&pair, &b.kin[i], &mut b.hist[i], 2e-6);
                }
                black_box(&b.out);
            })
        });
    }
    g.finish();
}

/// Operations per sample of the floating-point floor.
const OPS: usize = 4096;

/// One dependent chain of `OPS` steps `x <- op(x)`: the latency of `op`.
fn chain(g: &mut BenchmarkGroup<'_, WallTime>, name: &str, op: impl Fn(f64) -> f64) {
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut x = black_box(1.1f64);
            for _ in 0..OPS {
                x = op(x);
            }
            black_box(x)
        })
    });
}

/// Eight independent chains of `OPS / 8` steps each: the throughput of
/// `op`.
fn streams(g: &mut BenchmarkGroup<'_, WallTime>, name: &str, op: impl Fn(f64) -> f64) {
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut x = black_box([1.1f64, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]);
            for _ in 0..OPS / 8 {
                for v in &mut x {
                    *v = op(*v);
                }
            }
            black_box(x)
        })
    });
}

/// The latency and throughput of `sqrt` and of a division, each step
/// with an addition of 1 (which keeps the values in range; a chain of
/// products and additions alone gives their share). Each element is one
/// operation.
fn floor(c: &mut Criterion) {
    let mut g = c.benchmark_group("floating_point_floor");
    g.throughput(Throughput::Elements(OPS as u64));
    chain(&mut g, "add_chain", |x| x * 0.999_999 + 1e-9);
    chain(&mut g, "sqrt_chain", |x| (x + 1.0).sqrt());
    chain(&mut g, "div_chain", |x| 1.0 / (x + 1.0));
    streams(&mut g, "sqrt_streams", |x| (x + 1.0).sqrt());
    streams(&mut g, "div_streams", |x| 1.0 / (x + 1.0));
    g.finish();
}

criterion_group!(benches, bench, floor);
criterion_main!(benches);
