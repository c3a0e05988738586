//! Achieved restitution of the paper's particle on a rigid wall and on a
//! second particle, for the Tsuji and the no-attraction damping mappings,
//! over impact speed and the phase at which contact starts in a step.
//!
//! `cargo run --release -p granflow-contact --example restitution_drift`
use granflow_contact::impact::{ImpactSetup, Scheme, Target, simulate_impact};
use granflow_contact::paper;
use granflow_contact::*;
use nalgebra::Vector3;

fn main() -> Result<(), ContactError> {
    let p = Sphere::new(1.5e-3, 1500.0, paper::material())?;
    let dt: f64 = std::env::args()
        .nth(1)
        .map_or(2.0e-6, |s| s.parse().unwrap());
    println!("dt = {dt:e} s");
    println!("mapping       e_req  target   min e    max e    (v in 0.1..11 m/s, 8 phases)");
    let scheme = if std::env::args().nth(2).as_deref() == Some("half") {
        Scheme::HalfStep
    } else {
        Scheme::Predicted
    };
    println!("{scheme:?}");
    for mapping in [DampingMapping::Tsuji, DampingMapping::NoAttraction] {
        for e in [0.1, 0.3, 0.5, 0.8, 0.9, 0.99] {
            let mut spec = ContactSpec::hertz_mindlin(e, 0.1);
            spec.mapping = mapping;
            let model = ContactModel::new(spec)?;
            for target in [Target::Wall(WallMaterial::Rigid), Target::Sphere(p)] {
                let (mut lo, mut hi) = (f64::MAX, f64::MIN);
                for v in [0.1, 1.0, 5.0, 11.0] {
                    for k in 0..8 {
                        let o = simulate_impact(
                            &model,
                            &ImpactSetup {
                                a: p,
                                b: target,
                                velocity_a: Vector3::new(0.0, 0.0, -v),
                                omega_a: Vector3::zeros(),
                                velocity_b: Vector3::zeros(),
                                omega_b: Vector3::zeros(),
                                dt,
                                phase: k as f64 / 8.0,
                                scheme,
                            },
                        )?;
                        lo = lo.min(o.restitution);
                        hi = hi.max(o.restitution);
                    }
                }
                let name = if matches!(target, Target::Wall(_)) {
                    "wall"
                } else {
                    "pair"
                };
                println!(
                    "{mapping:13?} {e:5.2} {name}  {lo:.5}  {hi:.5}  ({:+.3}% .. {:+.3}%)",
                    (lo / e - 1.0) * 100.0,
                    (hi / e - 1.0) * 100.0
                );
            }
        }
    }
    for e in [0.1, 0.5, 0.8, 0.99] {
        let c = damping_coefficient(NormalShape::Hertz, e, DampingMapping::Tsuji)?;
        println!(
            "Tsuji c_d for e={e}: continuous-time e free {:.6}, clamped {:.6}; no-attraction c_d {:.6}",
            achieved_restitution(NormalShape::Hertz, c, false),
            achieved_restitution(NormalShape::Hertz, c, true),
            damping_coefficient(NormalShape::Hertz, e, DampingMapping::NoAttraction)?
        );
    }
    Ok(())
}
