//! Restitution of two of the paper's particles (e = 0.8 requested) at 1 and
//! 11 m/s and 8 contact phases, in three configurations of
//! granflow-contact, one line per (speed, phase): for the LIGGGHTS
//! comparison in `benches/peers/liggghts_restitution.sh`.
//!
//! `cargo bench --bench pair_restitution_table`

use granflow_contact::impact::{ImpactSetup, Scheme, Target, simulate_impact};
use granflow_contact::*;
use nalgebra::Vector3;

fn main() -> Result<(), ContactError> {
    let p = Sphere::new(1.5e-3, 1500.0, granflow_contact::paper::material())?;
    let base = ContactSpec::hertz_mindlin(0.8, 0.1);
    // LIGGGHTS-like: Tsuji mapping, damping at the half-step velocity and at
    // the instant (but still never attractive); granflow's default.
    let liggghts_like = ContactModel::new(ContactSpec {
        mapping: DampingMapping::Tsuji,
        damping_quadrature: DampingQuadrature::Pointwise,
        ..base
    })?;
    let default = ContactModel::new(base)?;
    println!("v phase tsuji_halfstep_pointwise_clamped granflow_default");
    for v in [1.0, 11.0] {
        for k in 0..8 {
            let phase = k as f64 / 8.0;
            let run = |m: &ContactModel, scheme| {
                simulate_impact(
                    m,
                    &ImpactSetup {
                        a: p,
                        b: Target::Sphere(p),
                        velocity_a: Vector3::new(0.0, 0.0, -v),
                        omega_a: Vector3::zeros(),
                        velocity_b: Vector3::zeros(),
                        omega_b: Vector3::zeros(),
                        dt: 2e-6,
                        phase,
                        scheme,
                    },
                )
                .map(|o| o.restitution)
            };
            println!(
                "{v} {phase} {:.6} {:.6}",
                run(&liggghts_like, Scheme::HalfStep)?,
                run(&default, Scheme::Predicted)?
            );
        }
    }
    Ok(())
}
