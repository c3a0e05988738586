//! Contact-force evaluations per second: Hertz-Mindlin with history, the
//! linear spring-dashpot, and the cost of run-time dispatch per call against
//! a monomorphised loop (`ContactModel::dispatch`).
//!
//! `cargo bench -p granflow-contact --bench contact_force`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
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

criterion_group!(benches, bench);
criterion_main!(benches);
