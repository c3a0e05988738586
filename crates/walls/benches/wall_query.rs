//! Sphere-wall queries per second: each primitive, and meshes of 10k and
//! 100k triangles.
//!
//! `cargo bench -p granflow-walls --bench wall_query`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use granflow_walls::*;
use nalgebra::Vector3;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let n = 4096;
    let pts: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let a = i as f64 * 2.399_963;
            let r = 0.0985 * ((i % 1013) as f64 / 1013.0).sqrt();
            Vector3::new(
                r * a.cos(),
                r * a.sin(),
                0.001 + 0.3 * ((i % 97) as f64 / 97.0),
            )
        })
        .collect();
    let f = Frame::new(Vector3::new(0.0, 0.0, 0.015), Vector3::z()).unwrap();
    let prims = [
        (
            "plane",
            Primitive::Plane {
                point: Vector3::zeros(),
                normal: Vector3::z(),
            },
        ),
        (
            "disk",
            Primitive::Disk {
                frame: f,
                radius: 0.05,
            },
        ),
        (
            "annulus",
            Primitive::Annulus {
                frame: f,
                inner: 0.02,
                outer: 0.05,
            },
        ),
        (
            "cylinder",
            Primitive::Cylinder {
                frame: f,
                radius: 0.1,
                length: 0.3,
                side: Side::Inside,
                ends: [End::Free; 2],
            },
        ),
        (
            "frustum",
            Primitive::Frustum {
                frame: f,
                r0: 0.05,
                r1: 0.1,
                length: 0.1,
                side: Side::Inside,
                ends: [End::Free; 2],
            },
        ),
        (
            "tube_rounded",
            Primitive::Tube {
                frame: f,
                inner: 0.025,
                outer: 0.027,
                length: 0.2,
                rim: Rim::Rounded,
            },
        ),
        (
            "tube_square",
            Primitive::Tube {
                frame: f,
                inner: 0.025,
                outer: 0.027,
                length: 0.2,
                rim: Rim::Square,
            },
        ),
    ];
    let mut g = c.benchmark_group("wall_query");
    g.throughput(Throughput::Elements(n as u64));
    for (name, p) in prims {
        let w = Wall::primitive(p).unwrap();
        let mut out = Vec::with_capacity(8);
        g.bench_function(BenchmarkId::new("primitive", name), |b| {
            b.iter(|| {
                let mut k = 0;
                for q in &pts {
                    out.clear();
                    w.contacts(black_box(q), 1.5e-3, &mut out);
                    k += out.len();
                }
                black_box(k)
            })
        });
    }
    // Cylinder meshes of about 10k and 100k triangles; the points near it.
    for (around, along) in [(500, 10), (1000, 50)] {
        let soup = tessellate::cylinder(0.1, 0.3, around, along).unwrap();
        let mesh = MeshWall::new("cyl", &soup, false).unwrap();
        let w = Wall::fixed(Geometry::Mesh(Box::new(mesh)));
        let near: Vec<Vector3<f64>> = pts
            .iter()
            .map(|p| {
                let r = (p.x * p.x + p.y * p.y).sqrt().max(1e-9);
                Vector3::new(p.x / r * 0.0995, p.y / r * 0.0995, p.z)
            })
            .collect();
        let mut out = Vec::with_capacity(8);
        g.bench_function(
            BenchmarkId::new("mesh_triangles", 2 * around * along),
            |b| {
                b.iter(|| {
                    let mut k = 0;
                    for q in &near {
                        out.clear();
                        w.contacts(black_box(q), 1.5e-3, &mut out);
                        k += out.len();
                    }
                    black_box(k)
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
