//! `coarse-grain-parcels`: a coarse-grained parcel (`k` real diameters,
//! standing for `k^3` real particles, `CouplingConfig::coarse_grain`)
//! moves as the real particle does where the scaling says it must:
//!
//! - **Terminal velocity.** One parcel of k = 2 and k = 3 falling from rest
//!   in still air (the `terminal-velocity-coupled` column): the drag law at
//!   the real diameter on the parcel's volume is `k^3` times one real
//!   particle's drag, its weight `k^3` times one's, so it falls as the real
//!   particle (its own ODE and Schiller-Naumann's terminal velocity, the
//!   tolerances of that case).
//! - **u_mf.** A lattice bed of parcels (k = 2: 512 in the bed of 4,096 real
//!   particles of `packed-bed-coupled`, the same porosity, cells of 2
//!   parcel diameters) at 0.2, 0.4 and 0.6 m/s: its pressure gradient
//!   against Ergun at the real diameter (3 %, the packed-bed case's bar),
//!   and the u_mf where the Ergun line fitted to the three gradients
//!   (`a U + b U^2`) carries the bed's weight, against Ergun's own u_mf at
//!   the real diameter and the bed's porosity (3 %: the gradients' bar
//!   carried through the fit, which a 3 % error in both terms moves by
//!   3 %). Measured a cell and a half inside the bed's surface: in cells
//!   of 12 mm the eps jump there spreads the pressure drop over the cells
//!   beside it (7 % low one cell below it, for real particles as for
//!   parcels).
//! - **Restitution and contact time.** A parcel pair of k = 2 and 3 at 1
//!   and 11 m/s with the DEM step `k` times the real particles' 2e-6 s:
//!   the restitution 0.8 as set (the damping from e is size-free), and the
//!   Hertz duration `k` times the real pair's (Hertz's time is
//!   `2.87 (m*^2 / (R* E*^2 v))^(1/5)`, `m* ~ R^3`, so it scales with `R`
//!   at the same speed: the same steps per contact at a `k` times larger
//!   step). Both to 0.5 %, the `dem-pair-impact` bar.
//!
//! The parcels keep the real material (Bierwisch et al. 2009's
//! similarity: Hertz with unchanged E, nu and e makes the overlap scale
//! with the radius at the same impact speed, so that the strain, the
//! stress and the energy lost per unit volume are the real particles').

use granflow_contact::{PairProperties, Sphere, hertz_impact};
use granflow_drag::correlations::ergun_pressure_gradient;

use super::*;

pub const CASE: &str = "coarse-grain-parcels";

pub fn parcels(opts: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for k in [2.0, 3.0] {
        out.extend(terminal_with(opts, DragUpdate::EveryStep, k));
    }
    out.extend(packed_parcels(opts));
    out.extend(pair_parcels());
    out
}

fn packed_parcels(opts: &Options) -> Vec<Quantity> {
    let intervals = if opts.quick { 40 } else { 100 };
    let gas = air(1.0);
    let real = suspension(&gas);
    let mut fit = Vec::new();
    let mut out = Vec::new();
    let mut eps_bed = 0.0;
    let mut cost = 0.0;
    for u0 in [0.2, 0.4, 0.6] {
        let ((grad, eps, _), wall) =
            timed(|| run_packed_grained(u0, intervals, DragUpdate::EveryStep, 2));
        cost += wall;
        eps_bed = eps;
        fit.push((u0, grad));
        let want = ergun_pressure_gradient(&real, eps, u0);
        out.push(
            Quantity::new(
                CASE,
                format!("pressure_gradient/u{u0}/k2"),
                want,
                grad,
                3e-2,
                wall,
            )
            .param("measured_porosity", eps)
            .param("parcels", 512)
            .param("coarse_grain", 2.0)
            .param("intervals", intervals),
        );
    }
    // Least squares of grad = a U + b U^2 through the origin.
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(u, g) in &fit {
        let (f1, f2) = (u, u * u);
        s11 += f1 * f1;
        s12 += f1 * f2;
        s22 += f2 * f2;
        r1 += f1 * g;
        r2 += f2 * g;
    }
    let det = s11 * s22 - s12 * s12;
    let a = (r1 * s22 - r2 * s12) / det;
    let b = (s11 * r2 - s12 * r1) / det;
    let weight = (1.0 - eps_bed) * (RHO_P - gas.density) * 9.81;
    let umf = |a: f64, b: f64| (-a + (a * a + 4.0 * b * weight).sqrt()) / (2.0 * b);
    // Ergun's line at the real diameter: its linear and quadratic terms
    // from the gradient at two speeds.
    let (g1, g2) = (
        ergun_pressure_gradient(&real, eps_bed, 1.0),
        ergun_pressure_gradient(&real, eps_bed, 2.0),
    );
    let (ea, eb) = (2.0 * g1 - 0.5 * g2, 0.5 * g2 - g1);
    out.push(
        Quantity::new(CASE, "u_mf/k2", umf(ea, eb), umf(a, b), 3e-2, cost)
            .param("measured_porosity", eps_bed)
            .param("speeds", "0.2, 0.4, 0.6 m/s")
            .param("coarse_grain", 2.0),
    );
    out
}

fn pair_parcels() -> Vec<Quantity> {
    let material = granflow_contact::paper::material();
    let real = Sphere::new(R, RHO_P, material).expect("valid");
    let pp = PairProperties::particle_particle(&real, &real);
    let mut out = Vec::new();
    for k in [2.0, 3.0] {
        let dt = 2e-6 * k;
        for v in [1.0, 11.0] {
            let ((dur, _), w1) = timed(|| crate::dem::pair_impact(k * R, v, 1.0, dt));
            let tc = k * hertz_impact(&pp, v).expect("v > 0").duration;
            out.push(
                Quantity::new(
                    CASE,
                    format!("contact_duration/v{v}/k{k}"),
                    tc,
                    dur,
                    5e-3,
                    w1,
                )
                .param("dt", dt)
                .param("real_pair_duration_s", tc / k),
            );
            let ((_, rest), w2) = timed(|| crate::dem::pair_impact(k * R, v, 0.8, dt));
            out.push(
                Quantity::new(CASE, format!("restitution/v{v}/k{k}"), 0.8, rest, 5e-3, w2)
                    .param("dt", dt),
            );
        }
    }
    out
}
