//! `hertz-normal-impact`: the paper's particle (d = 3 mm, 1500 kg/m3,
//! G = 1e8 Pa, nu = 0.25) against a rigid wall and against a second particle.
//!
//! - e = 1: contact duration and maximum overlap against Hertz's closed form
//!   (Johnson 1985, §11.4), tolerance 0.5 % at dt = 2e-6 s (the issue's), the
//!   worst of four contact phases within a step;
//! - e = 0.8: achieved restitution with the no-attraction clamp, for the
//!   no-attraction mapping (reference: the requested 0.8, tolerance 0.5 %) and
//!   for the Tsuji mapping (reference: the continuous-time clamped restitution
//!   of the dimensionless impact equation, 0.8081, tolerance 0.5 %): the drift
//!   of the Tsuji mapping is measured, and predicted;
//! - the no-attraction mapping over e in [0.1, 0.99] at dt = Rayleigh/80,
//!   tolerance 0.5 % (at dt = 2e-6 strongly damped contacts, e < 0.5, have a
//!   time-step error above 0.5 %: see the sweep).

use granflow_contact::impact::{ImpactOutcome, ImpactSetup, Scheme, Target};
use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, NormalShape, PairProperties, Sphere, WallMaterial,
    achieved_restitution, damping_coefficient, hertz_impact, rayleigh_time_step,
};
use granflow_dem::impact::engine_impact;
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

const NAME: &str = "hertz-normal-impact";
const SPEEDS: [f64; 4] = [0.1, 1.0, 5.0, 11.0];

pub fn case() -> Case {
    Case {
        name: NAME,
        description: "paper's particle on a wall and a particle, 0.1-11 m/s: Hertz t_c, delta_max; restitution of both damping mappings",
        run,
        sweep: Some(sweep),
    }
}

pub(crate) fn paper_particle() -> Sphere {
    let m = granflow_contact::paper::material();
    Sphere::new(1.5e-3, 1500.0, m).expect("paper particle is valid")
}

fn targets() -> [(&'static str, Target); 2] {
    [
        ("wall", Target::Wall(WallMaterial::Rigid)),
        ("particle", Target::Sphere(paper_particle())),
    ]
}

fn pair_of(target: &Target) -> PairProperties {
    let p = paper_particle();
    match target {
        Target::Wall(w) => PairProperties::particle_wall(&p, w),
        Target::Sphere(s) => PairProperties::particle_particle(&p, s),
    }
}

fn impact(model: &ContactModel, target: Target, v: f64, dt: f64, phase: f64) -> ImpactOutcome {
    engine_impact(
        model,
        &ImpactSetup {
            a: paper_particle(),
            b: target,
            velocity_a: Vector3::new(0.0, 0.0, -v),
            omega_a: Vector3::zeros(),
            velocity_b: Vector3::zeros(),
            omega_b: Vector3::zeros(),
            dt,
            phase,
            scheme: Scheme::Predicted,
        },
    )
    .expect("valid impact setup")
}

fn model(e: f64, mapping: DampingMapping) -> ContactModel {
    let mut spec = ContactSpec::hertz_mindlin(e, 0.1);
    spec.mapping = mapping;
    ContactModel::new(spec).expect("valid contact model")
}

fn phases(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| k as f64 / n as f64)
}

/// The value, among those given, farthest from the reference.
fn worst(values: impl Iterator<Item = f64>, reference: f64) -> f64 {
    values.fold(reference, |w, v| {
        if (v - reference).abs() > (w - reference).abs() {
            v
        } else {
            w
        }
    })
}

/// Elastic duration and overlap at one speed: two quantities.
fn elastic(target_name: &str, target: Target, v: f64, dt: f64, nphase: usize) -> Vec<Quantity> {
    let elastic = model(1.0, DampingMapping::NoAttraction);
    let hz = hertz_impact(&pair_of(&target), v).expect("v > 0");
    let (outs, wall) = timed(|| {
        phases(nphase)
            .map(|ph| impact(&elastic, target, v, dt, ph))
            .collect::<Vec<_>>()
    });
    let steps = outs.iter().map(|o| o.contact_steps).max().unwrap_or(0);
    let per = wall / nphase as f64;
    [
        (
            "contact_duration",
            hz.duration,
            worst(outs.iter().map(|o| o.duration), hz.duration),
        ),
        (
            "max_overlap",
            hz.max_overlap,
            worst(outs.iter().map(|o| o.max_overlap), hz.max_overlap),
        ),
    ]
    .into_iter()
    .map(|(q, r, val)| {
        Quantity::new(NAME, format!("{q}/{target_name}/v{v}"), r, val, 5e-3, wall)
            .param("dt", dt)
            .param("v", v)
            .param("e", 1.0)
            .param("phases", nphase)
            .param("steps_per_contact", steps)
            .param("cost_per_impact_s", per)
    })
    .collect()
}

/// Restitution of one mapping at one speed, worst of `nphase` phases.
fn restitution(
    target_name: &str,
    target: Target,
    v: f64,
    e: f64,
    mapping: DampingMapping,
    dt: f64,
    nphase: usize,
) -> Quantity {
    let m = model(e, mapping);
    let reference = match mapping {
        DampingMapping::NoAttraction => e,
        DampingMapping::Tsuji => {
            achieved_restitution(NormalShape::Hertz, m.damping_coefficient(), true)
        }
    };
    let (outs, wall) = timed(|| {
        phases(nphase)
            .map(|ph| impact(&m, target, v, dt, ph))
            .collect::<Vec<_>>()
    });
    let label = match mapping {
        DampingMapping::NoAttraction => "restitution",
        DampingMapping::Tsuji => "restitution_tsuji_clamped",
    };
    Quantity::new(
        NAME,
        format!("{label}/{target_name}/v{v}"),
        reference,
        worst(outs.iter().map(|o| o.restitution), reference),
        5e-3,
        wall,
    )
    .param("dt", dt)
    .param("v", v)
    .param("e_requested", e)
    .param("phases", nphase)
    .param("c_d", m.damping_coefficient())
    .param(
        "steps_per_contact",
        outs.iter().map(|o| o.contact_steps).max().unwrap_or(0),
    )
    .param("cost_per_impact_s", wall / nphase as f64)
}

fn run(opts: &Options) -> Vec<Quantity> {
    let dt = 2.0e-6;
    let mut out = Vec::new();
    for (name, target) in targets() {
        for v in SPEEDS {
            out.extend(elastic(name, target, v, dt, 4));
        }
        for v in SPEEDS {
            out.push(restitution(
                name,
                target,
                v,
                0.8,
                DampingMapping::NoAttraction,
                dt,
                8,
            ));
            out.push(restitution(
                name,
                target,
                v,
                0.8,
                DampingMapping::Tsuji,
                dt,
                8,
            ));
        }
    }
    // The mapping itself, in continuous time: the dimensionless impact
    // equation solved to 1e-9 (tolerance 1e-8 covers the RK4 error).
    let es: &[f64] = if opts.quick {
        &[0.1, 0.5, 0.8, 0.99]
    } else {
        &[0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.99]
    };
    for &e in es {
        let (got, wall) = timed(|| {
            let c = damping_coefficient(NormalShape::Hertz, e, DampingMapping::NoAttraction)
                .expect("e in (0, 1]");
            achieved_restitution(NormalShape::Hertz, c, true)
        });
        out.push(
            Quantity::new(NAME, "restitution_mapping_continuous", e, got, 1e-8, wall)
                .param("e_requested", e),
        );
    }
    // And in the DEM integrator at a step that resolves strong damping.
    let fine = rayleigh_time_step(&paper_particle()) / 80.0;
    let speeds: &[f64] = if opts.quick { &[1.0, 11.0] } else { &SPEEDS };
    for &e in es {
        for (name, target) in targets() {
            let q = speeds
                .iter()
                .map(|&v| restitution(name, target, v, e, DampingMapping::NoAttraction, fine, 8))
                .max_by(|a, b| a.error().total_cmp(&b.error()))
                .expect("at least one speed");
            let mut q = q;
            q.quantity = format!("restitution_mapping/{name}");
            out.push(q.param("dt_over_rayleigh", 1.0 / 80.0));
        }
    }
    out
}

fn sweep(opts: &Options) -> Vec<Quantity> {
    let tr = rayleigh_time_step(&paper_particle());
    let divisors: &[f64] = if opts.quick {
        &[2.0, 10.0, 40.0]
    } else {
        &[2.0, 4.0, 5.0, 10.0, 20.0, 40.0]
    };
    let mut out = Vec::new();
    let (name, target) = ("particle", Target::Sphere(paper_particle()));
    for &k in divisors {
        let dt = tr / k;
        for v in [1.0, 11.0] {
            for q in elastic(name, target, v, dt, 4) {
                out.push(q.param("dt_over_rayleigh", 1.0 / k));
            }
            for mapping in [DampingMapping::NoAttraction, DampingMapping::Tsuji] {
                out.push(
                    restitution(name, target, v, 0.8, mapping, dt, 8)
                        .param("dt_over_rayleigh", 1.0 / k),
                );
            }
        }
    }
    out
}
