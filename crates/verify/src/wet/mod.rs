//! Verification of the wet contacts of `granflow-contact` (`wet`).
//!
//! - `liquid-bridge-force`: the capillary force of a bridge between two
//!   equal spheres, Willett et al.'s closed form as granflow evaluates it,
//!   against the Young-Laplace equation solved numerically for the same
//!   volume, gap and contact angle (`young_laplace.rs`), over the gap
//!   from contact to three quarters of the rupture distance and over the
//!   volume; the rupture distance of Lian et al. against the largest gap
//!   at which the Young-Laplace bridge of that volume exists; and the
//!   solver itself against the Derjaguin limit `2 pi R gamma cos(theta)`
//!   of a vanishing bridge at contact.
//! - `wet-restitution` (`restitution.rs`): a particle through a viscous
//!   film onto a wall, integrated, against the lubrication's closed form
//!   and Ennis's critical Stokes number.
//! - `bridge-liquid-balance` (`balance.rs`): the liquid of the DEM
//!   engine's films and bridges in a shaken wet bed, conserved through
//!   formation, rupture and drying.

mod balance;
mod restitution;
mod young_laplace;

use granflow_contact::wet::{Binder, capillary};

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "liquid-bridge-force",
            description: "capillary force of Willett's closed form and Lian's rupture distance against the Young-Laplace bridge between equal spheres",
            run: bridge_force,
            sweep: None,
        },
        restitution::case(),
        balance::case(),
    ]
}

const NAME: &str = "liquid-bridge-force";

/// The paper's particle and water.
const R: f64 = 1.5e-3;
const GAMMA: f64 = 0.072;

fn binder(theta: f64) -> Binder {
    Binder::new(GAMMA, theta, 1e-3, 1e-6).expect("water is a valid binder")
}

fn bridge_force(opts: &Options) -> Vec<Quantity> {
    let volumes: &[f64] = if opts.quick {
        &[0.01]
    } else {
        &[0.001, 0.01, 0.05]
    };
    let angles: &[f64] = if opts.quick {
        &[0.0]
    } else {
        &[0.0, 20f64.to_radians()]
    };
    let mut out = Vec::new();
    // The solver at the Derjaguin limit: a vanishing bridge between
    // touching spheres pulls with 2 pi R gamma; a bridge of 1e-6 R^3 (a
    // filling angle of 0.045 rad) with 1.1 % less (its neck's share,
    // which falls with the filling angle): tolerance 2 %, the limit to
    // within that share.
    let (limit, wall_s) = timed(|| young_laplace::of_volume(1e-6, 0.0, 0.0));
    let limit = limit.map_or(f64::NAN, |b| b.force);
    out.push(Quantity::new(
        NAME,
        "Young-Laplace force at contact, V = 1e-6 R^3 / (2 pi gamma R)",
        1.0,
        limit / (2.0 * std::f64::consts::PI),
        0.02,
        wall_s,
    ));
    for &theta in angles {
        let b = binder(theta);
        for &v in volumes {
            let volume = v * R.powi(3);
            let rupture = capillary::rupture_distance(&b, volume);
            let fracs: &[f64] = if opts.quick {
                &[0.0, 0.25, 0.5]
            } else {
                &[0.0, 0.1, 0.25, 0.5, 0.75]
            };
            for &frac in fracs {
                let gap = frac * rupture;
                let (yl, wall_s) = timed(|| young_laplace::of_volume(v, theta, 0.5 * gap / R));
                let reference = yl.map_or(f64::NAN, |br| br.force * GAMMA * R);
                let filling = yl.map_or(f64::NAN, |br| br.filling_angle);
                let value = capillary::force(&b, R, volume, gap);
                // The closed form is a model, not the bridge: too strong
                // at contact by the filling angle's share (7-24 % from
                // 0.001 to 0.05 R^3, more with the contact angle), close
                // at a tenth to a quarter of the rupture distance (2-14
                // %), too weak toward the rupture (13-29 %). The
                // tolerance, 30 %, is its worst over this range as
                // measured against this solver, so that a change of
                // either shows; the book tables each point.
                let mut q = Quantity::new(
                    NAME,
                    format!(
                        "capillary force, V = {v} R^3, theta = {:.0} deg, s = {frac} s_rupture",
                        theta.to_degrees()
                    ),
                    reference,
                    value,
                    0.30,
                    wall_s,
                );
                q.params.insert("volume_r3".into(), v.into());
                q.params
                    .insert("theta_deg".into(), theta.to_degrees().into());
                q.params.insert("gap_m".into(), gap.into());
                q.params.insert("filling_angle_rad".into(), filling.into());
                out.push(q);
            }
            let (yl, wall_s) = timed(|| young_laplace::rupture_gap(v, theta, 5e-3));
            // Lian et al.'s fit to their Young-Laplace ruptures: within
            // 3.5 % of this solver's (found to 0.5 % of the gap) over
            // this range; tolerance 5 %.
            let mut q = Quantity::new(
                NAME,
                format!(
                    "rupture distance, V = {v} R^3, theta = {:.0} deg",
                    theta.to_degrees()
                ),
                yl * R,
                rupture,
                0.05,
                wall_s,
            );
            q.params.insert("volume_r3".into(), v.into());
            out.push(q);
        }
    }
    out
}
