//! `granflow check`'s binder lines: the wet contacts' scales at the
//! scene's particles (the capillary pull at contact and the largest
//! bridge's rupture distance against the particle's weight and size), the
//! viscous Stokes number of a pair meeting at a range of speeds and
//! whether it sticks, and the bonds' strength.
//!
//! Sticking: a pair of reduced mass `m*` and reduced radius `R*` meeting
//! at `v` has the viscous Stokes number `St = m* v / (6 pi mu R*^2)`; it
//! loses `(ln(h_0 / h_a) + 1/2) / St` of its speed through the films on
//! the way in (`h_0` the two films' thickness, `h_a` the asperities) and
//! `(ln(s_r / h_a) + 1/2) / St` on the way out to the bridge's rupture
//! distance `s_r` (the engine's bridge, `granflow-dem`), and the solids
//! restitute `e`: it sticks below `St* = A + B / e`. Ennis, Tardos and
//! Pfeffer's (1991) critical Stokes number `St_c = (1 + 1/e) (ln(h_0 /
//! h_a) + 1/2)` (the same film on both ways) is printed beside it.

use std::f64::consts::PI;
use std::fmt::Write as _;

use granflow_contact::wet::capillary;

use crate::error::SceneError;
use crate::scene::Scene;

/// The binder's lines (none without a binder).
pub(super) fn binder_section(scene: &Scene, o: &mut String) -> Result<(), SceneError> {
    let Some(b) = &scene.binder else {
        return Ok(());
    };
    let binder = b.binder()?;
    let r = 0.5 * scene.max_diameter();
    let m = scene.particles.density * 4.0 / 3.0 * PI * r.powi(3);
    let (m_eff, r_eff) = (0.5 * m, 0.5 * r);
    let v_max = scene.largest_bridge();
    let rupture = capillary::rupture_distance(&binder, v_max);
    let pull = capillary::force(&binder, capillary::pair_radius(r, Some(r)), v_max, 0.0);
    let _ = writeln!(
        o,
        "binder: surface tension {} N/m, contact angle {} rad, viscosity {:.3e} Pa s, asperities {:.1e} m; the largest bridge ({:.3e} m3, two films of {:.1e} m) pulls {:.3e} N at contact ({:.1} weights) and breaks {:.3e} m apart ({:.2} diameters): the pair lists reach that far beyond the skin",
        b.surface_tension,
        b.contact_angle,
        b.viscosity,
        b.asperities,
        v_max,
        scene.heat.film_thickness,
        pull,
        pull / (m * 9.81),
        rupture,
        rupture / (2.0 * r)
    );
    let e = scene.material.restitution;
    let h0 = 2.0 * scene.heat.film_thickness;
    let a = (h0 / b.asperities).max(1.0).ln() + 0.5;
    let bb = (rupture / b.asperities).max(1.0).ln() + 0.5;
    let st_engine = a + bb / e;
    let st_ennis = (1.0 + 1.0 / e) * a;
    let c = 6.0 * PI * b.viscosity * r_eff * r_eff;
    let speed = |st: f64| st * c / m_eff;
    let _ = writeln!(
        o,
        "  sticking: a pair meeting at v has St = m* v / (6 pi mu R*^2) = {:.3e} v (s/m); it sticks below St* = {st_engine:.2} (v < {:.3e} m/s; Ennis's St_c = {st_ennis:.2}, v < {:.3e} m/s), with full films ({h0:.1e} m) and e = {e}",
        m_eff / c,
        speed(st_engine),
        speed(st_ennis),
    );
    let mut row = String::from("  ");
    for v in [0.01, 0.1, 0.3, 1.0, 3.0, 10.0] {
        let st = v * m_eff / c;
        let _ = write!(
            row,
            "v = {v} m/s: St {st:.3e} ({}); ",
            if st < st_engine { "sticks" } else { "rebounds" }
        );
    }
    let _ = writeln!(o, "{}", row.trim_end_matches("; "));
    if let Some(bonds) = &b.bonds {
        let mat = bonds.material()?;
        let rho_l = granflow_psychro::FilmParams::paper().liquid_density;
        let per_liquid = bonds.solids_per_liquid(scene.heat.solids_fraction, rho_l);
        let solids = per_liquid * v_max;
        let neck = granflow_contact::bond::neck_radius(solids, r, Some(r));
        let hold = mat.tensile_strength * PI * neck * neck;
        let _ = writeln!(
            o,
            "  bonds: a bridge dried to {} of its liquid leaves its solids ({:.3} m3 per m3 of liquid); the largest ({:.3e} m3) makes a neck of {:.3e} m, holding {:.3e} N in tension ({:.0} weights)",
            bonds.below,
            per_liquid,
            solids,
            neck,
            hold,
            hold / (m * 9.81)
        );
    }
    Ok(())
}
