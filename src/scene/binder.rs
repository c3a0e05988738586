//! The binder table `[binder]` (wet contacts: liquid bridges from the heat
//! model's films, their capillary and viscous forces) and its bonds
//! `[binder.bonds]` (solid bridges left by dried bridges), with their
//! range checks and the models of `granflow-contact` they become.

use granflow_contact::bond::BondMaterial;
use granflow_contact::wet::{Binder, liquid};
use serde::{Deserialize, Serialize};

use super::Scene;
use super::validate::above;
use crate::error::SceneError;

/// The films' liquid as a binder between particles. Defaults: water at 40
/// C (surface tension 0.0696 N/m, IAPWS 2014; viscosity 0.653 mPa s,
/// IAPWS 2008), wetting fully, on surfaces rough to 10 um.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BinderSection {
    /// Surface tension (N/m).
    #[serde(default = "d_surface_tension")]
    pub surface_tension: f64,
    /// Contact angle on the particles (rad).
    #[serde(default)]
    pub contact_angle: f64,
    /// Dynamic viscosity (Pa s).
    #[serde(default = "d_viscosity")]
    pub viscosity: f64,
    /// The asperities' height (m): the smallest gap the lubrication sees.
    #[serde(default = "d_asperities")]
    pub asperities: f64,
    /// Solid bridges, when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bonds: Option<BondSection>,
    /// The process time (s) the population balance extends the
    /// agglomerate sizes to, with the kernel the run counted (with bonds;
    /// default 10 min).
    #[serde(default = "d_process_time")]
    pub process_time: f64,
    /// A wet collision has stuck when its bridge has held this long (s):
    /// a pair that rebounds breaks its bridge within milliseconds, the
    /// time to separate to the rupture distance (0.7 mm at 0.1 m/s: 7
    /// ms). The population balance's kernel counts the stuck pairs.
    #[serde(default = "d_stuck_after")]
    pub stuck_after: f64,
}

/// Dried bridges as bonds of the suspension's solids
/// (`heat.solids_fraction`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondSection {
    /// Young's modulus of the dried binder (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    #[serde(default = "d_poisson")]
    pub poisson_ratio: f64,
    /// Tensile strength (Pa).
    pub tensile_strength: f64,
    /// Shear strength (Pa; default the tensile strength).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_strength: Option<f64>,
    /// Damping, a fraction of critical.
    #[serde(default = "d_damping")]
    pub damping_ratio: f64,
    /// Density of the dried solids (kg/m3; default glucose's 1,540).
    #[serde(default = "d_solids_density")]
    pub density: f64,
    /// A bridge dried to this fraction of the liquid it formed with
    /// becomes a bond.
    #[serde(default = "d_below")]
    pub below: f64,
}

fn d_surface_tension() -> f64 {
    0.0696
}
fn d_viscosity() -> f64 {
    6.53e-4
}
fn d_asperities() -> f64 {
    1e-5
}
fn d_stuck_after() -> f64 {
    0.01
}
fn d_process_time() -> f64 {
    600.0
}
fn d_poisson() -> f64 {
    0.25
}
fn d_damping() -> f64 {
    0.3
}
fn d_solids_density() -> f64 {
    1540.0
}
fn d_below() -> f64 {
    0.1
}

/// A `granflow-contact` error as the scene's key.
fn keyed(table: &str, e: granflow_contact::ContactError) -> SceneError {
    match e {
        granflow_contact::ContactError::InvalidParameter {
            name,
            value,
            expected,
        } => {
            let key = match name {
                "min_gap" => "asperities".to_string(),
                n => n.to_string(),
            };
            SceneError::value(&format!("{table}.{key}"), value, expected)
        }
        e => SceneError::value(table, "?", e.to_string()),
    }
}

impl BinderSection {
    /// The liquid as `granflow-contact` takes it (refused with the key).
    pub fn binder(&self) -> Result<Binder, SceneError> {
        Binder::new(
            self.surface_tension,
            self.contact_angle,
            self.viscosity,
            self.asperities,
        )
        .map_err(|e| keyed("binder", e))
    }
}

impl BondSection {
    /// The bonds' solid (refused with the key).
    pub fn material(&self) -> Result<BondMaterial, SceneError> {
        BondMaterial::new(
            self.youngs_modulus,
            self.poisson_ratio,
            self.tensile_strength,
            self.shear_strength.unwrap_or(self.tensile_strength),
            self.damping_ratio,
        )
        .map_err(|e| keyed("binder.bonds", e))
    }

    /// Solids per volume of a bridge's liquid (m3/m3): the suspension's
    /// solids by mass `x` are `x / (1 - x)` kg per kg of its water, at
    /// the liquid's and the solids' densities.
    pub fn solids_per_liquid(&self, solids_fraction: f64, liquid_density: f64) -> f64 {
        solids_fraction / (1.0 - solids_fraction) * liquid_density / self.density
    }
}

impl Scene {
    /// The largest bridge (m3) the films can make: two particles of the
    /// largest size, each covered whole at `heat.film_thickness`, give
    /// their facing caps.
    pub fn largest_bridge(&self) -> f64 {
        let r = 0.5 * self.max_diameter();
        let full = 4.0 * std::f64::consts::PI * r * r * self.heat.film_thickness;
        2.0 * liquid::facing_fraction(r, Some(r)) * full
    }

    pub(super) fn validate_binder(&self) -> Result<(), SceneError> {
        let Some(b) = &self.binder else {
            return Ok(());
        };
        b.binder()?;
        above("binder.process_time", b.process_time, 0.0, 1e6, "s")?;
        above("binder.stuck_after", b.stuck_after, 0.0, 1e3, "s")?;
        if !self.heat.enabled {
            return Err(SceneError::value(
                "binder",
                "given",
                "the binder's films come from the heat model: set heat.enabled = true",
            ));
        }
        if self.coarse_grain() != 1.0 {
            return Err(SceneError::value(
                "binder",
                "given",
                "wet contacts between coarse-grained parcels are not modelled: particles.coarse_grain = 1",
            ));
        }
        let Some(bonds) = &b.bonds else {
            return Ok(());
        };
        let mat = bonds.material()?;
        above("binder.bonds.density", bonds.density, 0.0, 1e5, "kg/m3")?;
        if !(bonds.below > 0.0 && bonds.below < 1.0) {
            return Err(SceneError::value(
                "binder.bonds.below",
                bonds.below,
                "expected a fraction in (0, 1)",
            ));
        }
        let x = self.heat.solids_fraction;
        if !(x > 0.0 && x < 1.0) {
            return Err(SceneError::value(
                "heat.solids_fraction",
                x,
                "bonds need solids in the suspension: a mass fraction in (0, 1)",
            ));
        }
        // The stiffest bond (of the largest bridge's solids) resolved by
        // the DEM step: `sqrt(k / m*) dt` at most 0.5 (10 steps a period
        // of its oscillation and more; velocity Verlet is stable to 2).
        let r = 0.5 * self.max_diameter();
        let rho_l = granflow_psychro::FilmParams::paper().liquid_density;
        let solids = bonds.solids_per_liquid(x, rho_l) * self.largest_bridge();
        let a = granflow_contact::bond::neck_radius(solids, r, Some(r));
        let k = mat.youngs_modulus * std::f64::consts::PI * a * a / (2.0 * r);
        let m_eff = 0.5 * self.particles.density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let w_dt = (k / m_eff).sqrt() * self.scene.dem_dt;
        if w_dt > 0.5 {
            return Err(SceneError::value(
                "binder.bonds.youngs_modulus",
                bonds.youngs_modulus,
                format!(
                    "the stiffest bond oscillates at {:.3e} rad/s, {w_dt:.2} rad a DEM step (at most 0.5): lower it or scene.dem_dt",
                    (k / m_eff).sqrt()
                ),
            ));
        }
        Ok(())
    }
}
