//! The three-body drop of `restitution-in-bed` (a particle at `v` onto one
//! resting on a plate) in granflow's default contact configuration and in the
//! LIGGGHTS-like one (Tsuji mapping, pointwise damping), one line per
//! (speed, phase): for `benches/peers/liggghts_three_body.sh`.
//!
//! `cargo bench --bench three_body_drop_table`

use granflow::verify::three_body_drop;
use granflow_contact::{ContactSpec, DampingMapping, DampingQuadrature, WallMaterial};

fn main() {
    let base = ContactSpec::hertz_mindlin(0.8, 0.1);
    let like = ContactSpec {
        mapping: DampingMapping::Tsuji,
        damping_quadrature: DampingQuadrature::Pointwise,
        ..base
    };
    // The plate of the same material as the particles (LIGGGHTS's
    // wall/gran takes the wall's material from the atom type).
    let plate = WallMaterial::Elastic(granflow_contact::paper::material());
    println!("v phase pair_e_liggghts_like rebound_liggghts_like pair_e_default rebound_default");
    for v in [0.5, 1.0, 5.0] {
        for k in 0..4 {
            let phase = k as f64 / 4.0;
            let a = three_body_drop(v, phase, like, plate);
            let b = three_body_drop(v, phase, base, plate);
            println!(
                "{v} {phase} {:.6} {:.6} {:.6} {:.6}",
                a.pair_restitution, a.rebound, b.pair_restitution, b.rebound
            );
        }
    }
}
