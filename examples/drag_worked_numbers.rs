//! The drag chapter's worked numbers: the paper's 3 mm, 1500 kg/m3 particles
//! in dry air at 75 deg C (properties from granflow-psychro), as markdown.
//!
//! `cargo run --release --example drag_worked_numbers`
//!
//! Takes well under a second on 2 cores.

use granflow_drag::correlations::{self, Suspension};
use granflow_drag::{Convention, DragLaw, SingleSphere, Slip};
use granflow_psychro::{Psychrometrics, properties};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t = 348.15;
    let air = Psychrometrics::new(101_325.0)?;
    let s = Suspension {
        diameter: 3e-3,
        particle_density: 1500.0,
        gas_density: air.density(t, 0.0)?,
        viscosity: properties::air_viscosity(t)?,
        gravity: 9.81,
    };
    let slip = |eps: f64, v: f64| Slip {
        eps,
        slip: v,
        diameter: s.diameter,
        density: s.gas_density,
        viscosity: s.viscosity,
    };
    println!("| quantity | value |");
    println!("|---|---|");
    println!(
        "| gas density, ideal gas at 75 C (kg/m3) | {:.5} |",
        s.gas_density
    );
    println!("| gas viscosity, Sutherland (Pa s) | {:.5e} |", s.viscosity);
    println!(
        "| Re = rho d s / mu at 4 m/s slip | {:.1} |",
        slip(1.0, 4.0).reynolds()
    );
    println!("| Re at 11 m/s slip | {:.1} |", slip(1.0, 11.0).reynolds());
    println!("| Archimedes number | {:.4e} |", s.archimedes());
    let wy = correlations::minimum_fluidization_wen_yu(&s)?;
    println!("| u_mf, Wen-Yu correlation (m/s) | {wy:.4} |");
    for e in [0.4, 0.45] {
        println!(
            "| u_mf, Gidaspow law at eps_mf = {e} (m/s) | {:.4} |",
            correlations::minimum_fluidization_from_law(DragLaw::Gidaspow, &s, e)?
        );
    }
    for (v, name) in [(4.0, "annulus"), (11.0, "draft tube"), (5.5, "top spray")] {
        println!("| {name}: {v} m/s / u_mf(Wen-Yu) | {:.2} |", v / wy);
    }
    println!(
        "| terminal velocity, Schiller-Naumann capped (m/s) | {:.3} |",
        correlations::terminal_velocity(SingleSphere::SchillerNaumann, &s)?
    );
    println!(
        "| terminal velocity, Brown-Lawler (m/s) | {:.3} |",
        correlations::terminal_velocity(SingleSphere::BrownLawler, &s)?
    );
    println!();
    println!(
        "| beta (kg/(m3 s)) at slip | eps | {} |",
        DragLaw::ALL.map(|l| l.name()).join(" | ")
    );
    println!("|---|---|{}", "---|".repeat(DragLaw::ALL.len()));
    for v in [4.0, 11.0] {
        for eps in [0.4, 0.6, 0.79, 0.8, 0.9, 0.99] {
            let row: Vec<String> = DragLaw::ALL
                .iter()
                .map(|l| {
                    if eps < l.eps_min() {
                        "-".to_string()
                    } else {
                        format!("{:.4e}", l.beta(&slip(eps, v)))
                    }
                })
                .collect();
            println!("| {v} m/s | {eps} | {} |", row.join(" | "));
        }
    }
    println!();
    println!("| slip (m/s) | Ergun / Wen-Yu at eps = 0.8: the Gidaspow jump |");
    println!("|---|---|");
    for v in [0.1, 1.0, 4.0, 11.0, 20.0] {
        let s8 = slip(0.8, v);
        println!(
            "| {v} | {:.3} |",
            DragLaw::Ergun.beta(&s8) / DragLaw::WenYu.beta(&s8)
        );
    }
    println!();
    let vol = std::f64::consts::PI / 6.0 * s.diameter.powi(3);
    let beta = DragLaw::Gidaspow.beta(&slip(0.9, 9.0));
    println!("| Gidaspow at eps = 0.9, slip 9 m/s, in each convention | value |");
    println!("|---|---|");
    for (c, unit) in [
        (Convention::ModelA, "kg/(m3 s)"),
        (Convention::ModelB, "kg/(m3 s)"),
        (Convention::PerParticleModelA, "kg/s"),
        (Convention::PerParticleModelB, "kg/s"),
    ] {
        println!(
            "| {c:?} ({unit}) | {:.5e} |",
            c.from_granflow(beta, 0.9, vol)
        );
    }
    let f = Convention::PerParticleModelA.from_granflow(beta, 0.9, vol) * 9.0;
    println!("| drag on one particle (N) | {f:.4e} |");
    println!("| its weight (N) | {:.4e} |", vol * 1500.0 * 9.81);
    Ok(())
}
