//! Verification of `granflow-dem`.
//!
//! One file for the crate's 5 cases (each a function with its reference,
//! tolerance and the reason for it), so that they read as the crate's rows
//! of the verification table; the file is above 600 lines for that reason.
//!
//! - `dem-pair-impact`: the `hertz-normal-impact` pair (two of the paper's
//!   particles, 1 and 11 m/s) run through the engine: contact duration
//!   against Hertz (e = 1) and the achieved restitution (e = 0.8).
//! - `energy-conservation`: 1,000 particles with random velocities in a box
//!   of planes, e = 1, mu = 0, no gravity: the drift of kinetic plus Hertz
//!   elastic energy (`--sweep`: its order in dt).
//! - `settled-bed`: 5,000 particles poured into a 0.07 m cylinder and
//!   settled: bulk packing of a core, the base force against the weight
//!   (Janssen), the kinetic energy left; the bed's H/D reported;
//! - `restitution-in-bed`: a particle dropped onto one resting on a plate,
//!   against LIGGGHTS 3.8 on the same scene (the pair's e is not the pair
//!   test's there: the plate contact acts during the pair contact);
//! - `two-thread-determinism`: a poured bed with friction and damping on 1
//!   and 2 threads: positions compared bit for bit.

use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, DampingQuadrature, Material, PairProperties, Sphere,
    TangentialModel, WallMaterial, hertz_impact,
};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::{Dem, DemConfig, Leaving, Particles};
use granflow_walls::{End, Frame, Primitive, Side, Touch, Wall, WallSet};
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
            name: "settled-bed",
            description: "5,000 of the paper's particles poured into a 0.07 m cylinder and settled: bulk packing, base force against weight (Janssen), kinetic energy decay",
            run: settled,
            sweep: None,
        },
        Case {
            name: "restitution-in-bed",
            description: "a particle dropped onto one resting on a plate: pair restitution and rebound against LIGGGHTS 3.8 on the same scene, and what the plate contact does to the pair's e",
            run: in_bed,
            sweep: None,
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
    granflow_contact::paper::material()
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
        leaving: Leaving::Error,
        sort_every: 20,
        rotation: true,
        max_initial_overlap: 0.05,
    }
}

/// Two spheres of radius `r` (the paper's material and density) meeting
/// head on at relative speed `v` through the engine with step `dt`, the
/// contact starting half a step in: the contact duration (interpolated
/// where the gap changes sign) and the restitution achieved.
pub(crate) fn pair_impact(r: f64, v: f64, e: f64, dt: f64) -> (f64, f64) {
    let mut p = Particles::new();
    // Gap so that contact begins half a step in (phase 0.5).
    let gap = v * 0.5 * dt;
    p.push(Vector3::new(0.0, 0.0, 0.0), r, 1500.0)
        .expect("valid");
    p.push(Vector3::new(0.0, 0.0, 2.0 * r + gap), r, 1500.0)
        .expect("valid");
    p.velocity[0] = Vector3::new(0.0, 0.0, 0.5 * v);
    p.velocity[1] = Vector3::new(0.0, 0.0, -0.5 * v);
    let model = ContactModel::new(ContactSpec::hertz_mindlin(e, 0.1)).expect("valid");
    let mut dem = Dem::new(
        p,
        WallSet::new(),
        model,
        config(dt, Vector3::repeat(-0.05), Vector3::repeat(0.05), 0.0),
    )
    .expect("valid");
    let (mut t_in, mut t_out, mut was) = (f64::NAN, f64::NAN, false);
    let mut prev_gap = gap;
    for _ in 0..200 {
        let t0 = dem.time();
        dem.step().expect("in bounds");
        let x = &dem.particles.position;
        let g = (x[1] - x[0]).norm() - 2.0 * r;
        if !was && g < 0.0 {
            t_in = t0 + dt * prev_gap / (prev_gap - g);
            was = true;
        } else if was && g >= 0.0 && t_out.is_nan() {
            t_out = t0 + dt * prev_gap / (prev_gap - g);
        }
        prev_gap = g;
    }
    let vr = dem.particles.velocity[1].z - dem.particles.velocity[0].z;
    (t_out - t_in, vr / v)
}

fn pair(_: &Options) -> Vec<Quantity> {
    const C: &str = "dem-pair-impact";
    let mut out = Vec::new();
    let sphere = Sphere::new(1.5e-3, 1500.0, material()).expect("valid");
    let pp = PairProperties::particle_particle(&sphere, &sphere);
    for v in [1.0, 11.0] {
        for e in [1.0, 0.8] {
            let ((dur, rest), wall) = timed(|| pair_impact(1.5e-3, v, e, 2e-6));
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

/// Pour `n` of the paper's particles into a cylinder of diameter `d` and let
/// them settle for `t_settle` s.
fn settled(opts: &Options) -> Vec<Quantity> {
    const C: &str = "settled-bed";
    let (n, d) = if opts.quick {
        (1_000usize, 0.035)
    } else {
        (5_000, 0.07)
    };
    let r: f64 = 1.5e-3;
    let radius = 0.5 * d;
    // Loose random fill at about 20 % solids, then free fall and settling.
    let vol = n as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let fill_h = vol / (0.2 * std::f64::consts::PI * (radius - r) * (radius - r));
    let mut walls = WallSet::new();
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .expect("valid"),
    );
    let frame = Frame::new(Vector3::zeros(), Vector3::z()).expect("valid");
    walls.push(
        Wall::primitive(Primitive::Cylinder {
            frame,
            radius,
            length: fill_h + 0.02,
            side: Side::Inside,
            ends: [End::Free; 2],
        })
        .expect("valid"),
    );
    // The box fill keeps clear of the walls, so every sphere lands inside the
    // cylinder.
    let mut p = Particles::new();
    let side = radius - r;
    random_fill(
        &mut p,
        &walls,
        Vector3::new(-side, -side, 0.0),
        Vector3::new(side, side, fill_h),
        n,
        |_| r,
        1500.0,
        2e-4,
        5,
    )
    .expect("loose fill fits");
    let n = p.len();
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).expect("valid");
    let cfg = config(
        2e-6,
        Vector3::new(-radius - 0.01, -radius - 0.01, -0.01),
        Vector3::new(radius + 0.01, radius + 0.01, fill_h + 0.03),
        9.81,
    );
    let mut dem = Dem::new(p, walls, model, cfg).expect("valid");
    let fall = (2.0 * fill_h / 9.81).sqrt();
    let steps = ((fall + 0.08) / 2e-6) as usize;
    let (ke_peak, wall) = timed(|| {
        let mut peak = 0.0f64;
        for _ in 0..steps / 1000 {
            dem.run(1000).expect("stays in the vessel");
            peak = peak.max(dem.particles.kinetic_energy());
        }
        peak
    });
    let pt = &dem.particles;
    let weight: f64 = pt.mass.iter().sum::<f64>() * 9.81;
    // Base force: the Hertz elastic force of every particle-plate contact
    // (the bed is at rest: damping and inertia are negligible).
    let base = &dem.walls.walls()[0];
    let mut ts: Vec<Touch> = Vec::new();
    let mut base_force = 0.0;
    let e_star = PairProperties::particle_wall(
        &Sphere::new(r, 1500.0, material()).expect("valid"),
        &WallMaterial::Rigid,
    )
    .e_eff;
    for i in 0..pt.len() {
        ts.clear();
        base.touches(&pt.position[i], r, &mut ts);
        for t in &ts {
            let delta = r - t.distance;
            if delta > 0.0 {
                base_force += 4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5);
            }
        }
    }
    // Bulk packing: the solid fraction of a core away from the wall, base and
    // surface (3 diameters), by sphere-slab volume intersection sampled on a
    // fine grid of points.
    let top = pt.position.iter().map(|x| x.z).fold(0.0, f64::max);
    let (z0, z1, rc) = (6.0 * r + 3.0 * r, top - 6.0 * r, radius - 6.0 * r);
    let mut inside = 0usize;
    let mut total = 0usize;
    let mut grid = std::collections::HashMap::<[i64; 3], Vec<usize>>::new();
    let cell = 2.0 * r;
    let key = |x: &Vector3<f64>| {
        [
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            (x.z / cell).floor() as i64,
        ]
    };
    for (i, x) in pt.position.iter().enumerate() {
        grid.entry(key(x)).or_default().push(i);
    }
    let h = r / 4.0;
    let mut z = z0;
    while z < z1 {
        let mut y = -rc;
        while y < rc {
            let mut x = -rc;
            while x < rc {
                if x * x + y * y < rc * rc {
                    total += 1;
                    let q = Vector3::new(x, y, z);
                    let c = key(&q);
                    let mut hit = false;
                    'n: for dz in -1..=1 {
                        for dy in -1..=1 {
                            for dx in -1..=1 {
                                let near = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]);
                                if near.is_some_and(|l| {
                                    l.iter()
                                        .any(|&j| (pt.position[j] - q).norm_squared() < r * r)
                                }) {
                                    hit = true;
                                    break 'n;
                                }
                            }
                        }
                    }
                    inside += usize::from(hit);
                }
                x += h;
            }
            y += h;
        }
        z += h;
    }
    let packing = inside as f64 / total.max(1) as f64;
    let ke = pt.kinetic_energy();
    let potential = weight * top;
    vec![
        // Poured frictional spheres (mu = 0.1) pack between random loose and
        // random close packing; the band 0.60-0.63 (frictional
        // jamming, e.g. Silbert, Soft Matter 6 (2010) 2918) widened to
        // 0.58-0.64 for a poured bed and the sampling of a small core.
        Quantity::new(C, "bulk_packing_fraction", 0.61, packing, 0.05, wall)
            .param("particles", n)
            .param("cylinder_diameter_m", d)
            .param("bed_height_m", top)
            .param("height_over_diameter", top / d)
            .param("core_samples", total),
        // Janssen: a bed this shallow (H/D about 0.45, reported above) hangs
        // at most a few % of its weight on the wall (full mobilisation,
        // K = 0.5, mu_w = 0.1: about 4 %): base force within 5 % of the
        // weight.
        Quantity::new(
            C,
            "base_force_over_weight",
            1.0,
            base_force / weight,
            5e-2,
            wall,
        )
        .param("weight_N", weight),
        // Settled: kinetic energy below 1e-3 of its peak during the fall
        // (what remains is the rattling of an e = 0.8 bed, decaying).
        Quantity::absolute(
            C,
            "kinetic_energy_over_peak",
            0.0,
            ke / ke_peak.max(1e-300),
            1e-3,
            wall,
        )
        .param("potential_scale_J", potential)
        .param("steps", steps),
    ]
}

/// What the three-body drop measured.
#[derive(Debug, Clone, Copy)]
pub struct DropOutcome {
    /// Relative normal velocity of the pair when its contact ends over the
    /// one when it began (the pair test's e).
    pub pair_restitution: f64,
    /// Upward velocity of the dropped particle after its last contact, over
    /// its impact speed.
    pub rebound: f64,
    /// Velocity of the resting particle when the pair contact ends, over the
    /// impact speed (positive up).
    pub lower_velocity: f64,
}

/// A particle of the paper falling at `v` (m/s) onto one resting on a rigid
/// plate (gravity on, the resting particle at its static overlap), through
/// the engine at dt 2e-6 s. The pair contact begins `phase` of a step in.
pub fn three_body_drop(v: f64, phase: f64, spec: ContactSpec, wall: WallMaterial) -> DropOutcome {
    let r: f64 = 1.5e-3;
    let dt = 2e-6;
    let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 1500.0;
    let sphere = Sphere::new(r, 1500.0, material()).expect("valid");
    let e_pw = PairProperties::particle_wall(&sphere, &wall).e_eff;
    // Static overlap: m g = 4/3 E* sqrt(R) delta^(3/2).
    let delta = (m * 9.81 / (4.0 / 3.0 * e_pw * r.sqrt())).powf(2.0 / 3.0);
    let mut walls = WallSet::new();
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .expect("valid"),
    );
    let mut p = Particles::new();
    let z_low = r - delta;
    p.push(Vector3::new(0.0, 0.0, z_low), r, 1500.0)
        .expect("valid");
    let gap = v * dt * phase;
    p.push(Vector3::new(0.0, 0.0, z_low + 2.0 * r + gap), r, 1500.0)
        .expect("valid");
    p.velocity[1] = Vector3::new(0.0, 0.0, -v);
    let model = ContactModel::new(spec).expect("valid");
    let cfg = DemConfig {
        wall,
        ..config(dt, Vector3::repeat(-0.02), Vector3::repeat(0.02), 9.81)
    };
    let mut dem = Dem::new(p, walls, model, cfg).expect("valid");
    let (mut v_in, mut out, mut was) = (f64::NAN, None, false);
    for _ in 0..400 {
        let before = dem.particles.velocity[1].z - dem.particles.velocity[0].z;
        dem.step().expect("in bounds");
        let x = &dem.particles.position;
        let g = (x[1] - x[0]).norm() - 2.0 * r;
        let vel = &dem.particles.velocity;
        if !was && g < 0.0 {
            v_in = -before;
            was = true;
        } else if was && g >= 0.0 && out.is_none() {
            out = Some(((vel[1].z - vel[0].z) / v_in, vel[0].z / v));
        }
    }
    let (pair_restitution, lower_velocity) = out.expect("the pair separates in 400 steps");
    DropOutcome {
        pair_restitution,
        rebound: dem.particles.velocity[1].z / v,
        lower_velocity,
    }
}

const LIGGGHTS_THREE_BODY: &str = include_str!("../data/liggghts_three_body.csv");

/// `restitution-in-bed`: the three-body drop against LIGGGHTS 3.8
/// (`crates/verify/data/liggghts_three_body.csv`, from
/// `benches/peers/liggghts_three_body.sh`: same particles, plate of the same
/// material, same start and step).
///
/// The issue expected the pair's e of the pair test. It is not, in either
/// engine: the resting particle is pressed into the plate during the pair
/// contact (the plate contact is as stiff and as fast), and the plate pushes
/// back before the pair separates, so the relative velocity at separation is
/// about 0.49 of the approach, not 0.8. The dropped particle then takes a
/// second, gentle hit from below and leaves at about 0.74 of its impact
/// speed. What the case checks is that the engine gets this three-body
/// dynamics right: granflow in LIGGGHTS's configuration (Tsuji mapping,
/// pointwise damping) against LIGGGHTS, and granflow's default reported
/// beside it.
fn in_bed(opts: &Options) -> Vec<Quantity> {
    const C: &str = "restitution-in-bed";
    let (h, rows) = super::csv(LIGGGHTS_THREE_BODY);
    let col = |n: &str| h.iter().position(|c| c == n).expect("column");
    let base = ContactSpec::hertz_mindlin(0.8, 0.1);
    let like = ContactSpec {
        mapping: DampingMapping::Tsuji,
        damping_quadrature: DampingQuadrature::Pointwise,
        ..base
    };
    let plate = WallMaterial::Elastic(material());
    let mut out = Vec::new();
    for row in &rows {
        let (v, phase) = (row[col("v")], row[col("phase")]);
        if opts.quick && phase != 0.0 {
            continue;
        }
        let (o, wall) = timed(|| three_body_drop(v, phase, like, plate));
        let d = three_body_drop(v, phase, base, plate);
        // 2 %: LIGGGHTS lets the normal force attract at the end of each of
        // the contacts (pair, plate, second hit) and granflow never does; the
        // pair test puts that difference at +1.0 % of e per contact (0.8081 vs
        // 0.8), and here measured 0.6-1.4 %.
        out.push(
            Quantity::new(
                C,
                format!("pair_restitution/v{v}/phase{phase}/vs_liggghts"),
                row[col("liggghts_pair_e")],
                o.pair_restitution,
                2e-2,
                wall,
            )
            .param("pair_test_e", 0.8)
            .param("granflow_default", d.pair_restitution)
            .param("lower_particle_velocity_over_v", o.lower_velocity),
        );
        // 1 %: the rebound after the second hit is an energy ratio the clamp
        // changes less (measured 0.1-0.3 %).
        out.push(
            Quantity::new(
                C,
                format!("rebound_after_400_steps/v{v}/phase{phase}/vs_liggghts"),
                row[col("liggghts_rebound")],
                o.rebound,
                1e-2,
                wall,
            )
            .param("granflow_default", d.rebound),
        );
    }
    out
}
