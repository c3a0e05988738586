//! Verification of `granflow-dem`.
//!
//! - `dem-pair-impact`: the `hertz-normal-impact` pair (two of the paper's
//!   particles, 1 and 11 m/s) run through the engine: contact duration
//!   against Hertz (e = 1) and the achieved restitution (e = 0.8).
//! - `energy-conservation`: 1,000 particles with random velocities in a box
//!   of planes, e = 1, mu = 0, no gravity: the drift of kinetic plus Hertz
//!   elastic energy (`--sweep`: its order in dt).
//! - `two-thread-determinism`: a poured bed with friction and damping on 1
//!   and 2 threads: positions compared bit for bit.

use granflow_contact::{
    ContactModel, ContactSpec, Material, PairProperties, Sphere, TangentialModel, WallMaterial,
    hertz_impact,
};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "dem-pair-impact",
            description: "the paper's particle pair at 1 and 11 m/s through the DEM engine: Hertz duration, restitution 0.8",
            run: pair,
            sweep: None,
        },
        Case {
            name: "energy-conservation",
            description: "1,000 elastic frictionless particles in a box: drift of kinetic + Hertz elastic energy, and its order in dt",
            run: energy,
            sweep: Some(energy_sweep),
        },
        Case {
            name: "two-thread-determinism",
            description: "a bed with friction and damping on 1 and 2 threads: positions bit for bit",
            run: determinism,
            sweep: None,
        },
    ]
}

fn material() -> Material {
    Material::from_shear_modulus(1.0e8, 0.25).expect("paper material")
}

fn config(dt: f64, lo: Vector3<f64>, hi: Vector3<f64>, gravity: f64) -> DemConfig {
    DemConfig {
        dt,
        skin: 3e-4,
        gravity: Vector3::new(0.0, 0.0, -gravity),
        lo,
        hi,
        material: material(),
        wall: WallMaterial::Rigid,
    }
}

fn pair(_: &Options) -> Vec<Quantity> {
    const C: &str = "dem-pair-impact";
    let mut out = Vec::new();
    let sphere = Sphere::new(1.5e-3, 1500.0, material()).expect("valid");
    let pp = PairProperties::particle_particle(&sphere, &sphere);
    for v in [1.0, 11.0] {
        for e in [1.0, 0.8] {
            let ((dur, rest), wall) = timed(|| {
                let mut p = Particles::new();
                // Gap so that contact begins half a step in (phase 0.5).
                let gap = v * 1e-6;
                p.push(Vector3::new(0.0, 0.0, 0.0), 1.5e-3, 1500.0)
                    .expect("valid");
                p.push(Vector3::new(0.0, 0.0, 3e-3 + gap), 1.5e-3, 1500.0)
                    .expect("valid");
                p.velocity[0] = Vector3::new(0.0, 0.0, 0.5 * v);
                p.velocity[1] = Vector3::new(0.0, 0.0, -0.5 * v);
                let model = ContactModel::new(ContactSpec::hertz_mindlin(e, 0.1)).expect("valid");
                let mut dem = Dem::new(
                    p,
                    WallSet::new(),
                    model,
                    config(2e-6, Vector3::repeat(-0.05), Vector3::repeat(0.05), 0.0),
                )
                .expect("valid");
                let (mut t_in, mut t_out, mut was) = (f64::NAN, f64::NAN, false);
                let mut prev_gap = gap;
                for _ in 0..200 {
                    let t0 = dem.time();
                    dem.step().expect("in bounds");
                    let x = &dem.particles.position;
                    let g = (x[1] - x[0]).norm() - 3e-3;
                    if !was && g < 0.0 {
                        t_in = t0 + 2e-6 * prev_gap / (prev_gap - g);
                        was = true;
                    } else if was && g >= 0.0 && t_out.is_nan() {
                        t_out = t0 + 2e-6 * prev_gap / (prev_gap - g);
                    }
                    prev_gap = g;
                }
                let vr = dem.particles.velocity[1].z - dem.particles.velocity[0].z;
                (t_out - t_in, vr / v)
            });
            if e == 1.0 {
                let tc = hertz_impact(&pp, v).expect("v > 0").duration;
                // 0.5 %: the bar for dt = 2e-6 s.
                out.push(
                    Quantity::new(C, format!("contact_duration/v{v}"), tc, dur, 5e-3, wall)
                        .param("dt", 2e-6),
                );
            } else {
                out.push(
                    Quantity::new(C, format!("restitution/v{v}"), e, rest, 5e-3, wall)
                        .param("dt", 2e-6),
                );
            }
        }
    }
    out
}

fn box_walls(l: f64) -> WallSet {
    let mut w = WallSet::new();
    for k in 0..3 {
        let mut n = Vector3::zeros();
        n[k] = 1.0;
        w.push(
            Wall::primitive(Primitive::Plane {
                point: Vector3::zeros(),
                normal: n,
            })
            .expect("valid"),
        );
        let mut p = Vector3::zeros();
        p[k] = l;
        w.push(
            Wall::primitive(Primitive::Plane {
                point: p,
                normal: -n,
            })
            .expect("valid"),
        );
    }
    w
}

/// The elastic box: returns the largest relative energy drift and the
/// particle-steps per second.
fn energy_run(n: usize, steps: usize, dt: f64) -> (f64, f64, u64) {
    let l = 0.04;
    let walls = box_walls(l);
    let mut p = Particles::new();
    random_fill(
        &mut p,
        &walls,
        Vector3::zeros(),
        Vector3::repeat(l),
        n,
        |_| 1.5e-3,
        1500.0,
        1e-4,
        7,
    )
    .expect("fits");
    let mut rng = Rng::new(11);
    for v in &mut p.velocity {
        *v = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
    }
    let spec = ContactSpec {
        tangential: TangentialModel::Frictionless,
        ..ContactSpec::hertz_mindlin(1.0, 0.0)
    };
    let model = ContactModel::new(spec).expect("valid");
    let mut dem = Dem::new(
        p,
        walls,
        model,
        config(dt, Vector3::repeat(-1e-3), Vector3::repeat(l + 1e-3), 0.0),
    )
    .expect("valid");
    let e0 = dem.particles.kinetic_energy() + dem.hertz_elastic_energy();
    let mut worst = 0.0f64;
    let t = std::time::Instant::now();
    for k in 0..steps {
        dem.step().expect("in bounds");
        if k % 10 == 0 || k + 1 == steps {
            let e = dem.particles.kinetic_energy() + dem.hertz_elastic_energy();
            worst = worst.max((e - e0).abs() / e0);
        }
    }
    (
        worst,
        (n * steps) as f64 / t.elapsed().as_secs_f64(),
        dem.stats().rebuilds,
    )
}

fn energy(opts: &Options) -> Vec<Quantity> {
    let steps = if opts.quick { 2_000 } else { 100_000 };
    let ((drift, rate, rebuilds), wall) = timed(|| energy_run(1000, steps, 2e-6));
    // 1e-3: velocity Verlet's bounded O(dt^2) energy error for contacts of
    // ~35 steps (the sweep shows it falling 4x per halving of dt), sampled
    // every 10 steps.
    vec![
        Quantity::absolute(
            "energy-conservation",
            "max_relative_energy_drift",
            0.0,
            drift,
            1e-3,
            wall,
        )
        .param("particles", 1000)
        .param("steps", steps)
        .param("dt", 2e-6)
        .param("particle_steps_per_s", rate)
        .param("rebuilds", rebuilds),
    ]
}

fn energy_sweep(_: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for dt in [8e-6, 4e-6, 2e-6, 1e-6] {
        let steps = (4e-3 / dt) as usize;
        let ((drift, rate, _), wall) = timed(|| energy_run(1000, steps, dt));
        out.push(
            Quantity::absolute(
                "energy-conservation",
                "max_relative_energy_drift",
                0.0,
                drift,
                1e-2,
                wall,
            )
            .param("dt", dt)
            .param("simulated_s", 4e-3)
            .param("particle_steps_per_s", rate),
        );
    }
    out
}

fn bed(threads: usize, steps: usize) -> Vec<Vector3<f64>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let l = 0.04;
        let walls = box_walls(l);
        let mut p = Particles::new();
        random_fill(
            &mut p,
            &walls,
            Vector3::zeros(),
            Vector3::new(l, l, 2.0 * l),
            1000,
            |r| 1.2e-3 + 6e-4 * r.next_f64(),
            1500.0,
            1e-4,
            3,
        )
        .expect("fits");
        let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).expect("valid");
        let mut dem = Dem::new(
            p,
            walls,
            model,
            config(
                2e-6,
                Vector3::repeat(-1e-3),
                Vector3::new(l, l, 2.0 * l) + Vector3::repeat(1e-3),
                9.81,
            ),
        )
        .expect("valid");
        dem.run(steps).expect("in bounds");
        dem.particles.position.clone()
    })
}

fn determinism(opts: &Options) -> Vec<Quantity> {
    let steps = if opts.quick { 1_000 } else { 5_000 };
    let ((a, b), wall) = timed(|| (bed(1, steps), bed(2, steps)));
    let diff = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| {
            x.iter()
                .zip(y.iter())
                .any(|(p, q)| p.to_bits() != q.to_bits())
        })
        .count();
    vec![
        Quantity::absolute(
            "two-thread-determinism",
            "particles_differing_in_any_bit",
            0.0,
            diff as f64,
            0.0,
            wall,
        )
        .param("particles", a.len())
        .param("steps", steps),
    ]
}
