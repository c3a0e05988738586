//! The spray chapter's worked example of Eq. 6-7: a cone of 20 deg
//! half-angle and 45 mm (the paper's injection depth; it gives no angle),
//! the paper's spray rate 5e-5 kg/s over one CFD step of 2e-4 s, three
//! levels, one 3 mm particle on the axis in the middle of each.
//!
//! `cargo run --release --example spray_worked_numbers`
//!
//! Takes well under a second on 2 cores.

use granflow_spray::*;
use nalgebra::Vector3;

fn main() -> Result<(), SprayError> {
    let zone = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cone {
            half_angle: 20f64.to_radians(),
            length: 0.045,
        },
    )?;
    let mut lv = LevelDeposition::new(zone.clone(), Levels::Count(3), Refusal::PassOn)?;
    let pos = [0.0075, 0.0225, 0.0375].map(|s| Vector3::new(0.0, 0.0, s));
    let rad = [1.5e-3; 3];
    let mut dep = [0.0; 3];
    let s = lv.deposit(&pos, &rad, &[false; 3], 5e-5, 2e-4, &mut dep)?;
    let ap = std::f64::consts::PI * 1.5e-3f64.powi(2);
    println!(
        "| level j | span (mm) | A_level (m2) | A_pp / A_level | M_j reaching (kg) | deposited (kg) |"
    );
    println!("|---|---|---|---|---|---|");
    let mut m = s.sprayed;
    for j in 0..3 {
        let e = lv.edges();
        let a = lv.areas()[j];
        println!(
            "| {} | {:.0}-{:.0} | {a:.4e} | {:.4} | {m:.4e} | {:.4e} |",
            j + 1,
            e[j] * 1e3,
            e[j + 1] * 1e3,
            ap / a,
            dep[j]
        );
        m -= dep[j];
    }
    println!();
    println!("| total | kg |");
    println!("|---|---|");
    println!("| sprayed M_1 = 5e-5 kg/s x 2e-4 s | {:.4e} |", s.sprayed);
    println!("| deposited | {:.4e} |", s.deposited);
    println!("| overspray | {:.4e} |", s.overspray);
    println!(
        "| sprayed - deposited - overspray - lost | {:.1e} |",
        s.imbalance()
    );
    Ok(())
}
