//! Range and consistency checks of a scene: each error names the key, the
//! value and what was expected. The ranges are wide physical bounds: they
//! catch a wrong unit scale (a diameter of 3 for 3e-3 m, a temperature of
//! 75 for 348 K), not unusual choices.

use std::f64::consts::PI;

use super::{Scene, VoidFractionKey};
use crate::error::SceneError;

/// `lo <= value <= hi`, finite.
pub(super) fn range(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SceneError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(SceneError::value(
            key,
            value,
            format!("expected a value in [{lo:e}, {hi:e}] {unit}"),
        ))
    }
}

/// `lo < value <= hi`, finite.
pub(super) fn above(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SceneError> {
    if value.is_finite() && value > lo && value <= hi {
        Ok(())
    } else {
        Err(SceneError::value(
            key,
            value,
            format!("expected a value in ({lo:e}, {hi:e}] {unit}"),
        ))
    }
}

impl Scene {
    /// Check every value and the apparatus's consistency.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.validate_scene()?;
        self.validate_particles()?;
        self.validate_gas()?;
        self.validate_coarse_grain()?;
        self.validate_parts()?;
        self.validate_apparatus()?;
        self.validate_spray()?;
        self.validate_heat()?;
        self.validate_binder()?;
        self.validate_rest()?;
        Ok(())
    }

    fn validate_scene(&self) -> Result<(), SceneError> {
        let s = &self.scene;
        // The name becomes part of the output folder's path: a separator or
        // a leading dot (`..`) would put the run outside ./granflow-out/.
        let name_ok = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if s.name.is_empty()
            || s.name.len() > 100
            || s.name.starts_with('.')
            || !s.name.chars().all(name_ok)
        {
            return Err(SceneError::value(
                "scene.name",
                format!("{:?}", s.name),
                "expected 1 to 100 letters, digits, '-', '_' or '.' (not leading): the name is part of the output folder's path",
            ));
        }
        range("scene.duration", s.duration, 0.0, 1e5, "s")?;
        range("scene.startup", s.startup, 0.0, 1e5, "s")?;
        above("scene.dem_dt", s.dem_dt, 0.0, 1e-3, "s")?;
        above("scene.gas_dt", s.gas_dt, 0.0, 1.0, "s")?;
        let ratio = s.gas_dt / s.dem_dt;
        if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(SceneError::value(
                "scene.gas_dt",
                s.gas_dt,
                format!(
                    "expected a whole number of DEM steps (scene.dem_dt = {}); the ratio is {ratio}",
                    s.dem_dt
                ),
            ));
        }
        if s.threads > 4096 {
            return Err(SceneError::value(
                "scene.threads",
                s.threads,
                "expected at most 4096 (0: one per core)",
            ));
        }
        Ok(())
    }

    fn validate_particles(&self) -> Result<(), SceneError> {
        let p = &self.particles;
        if p.count == 0 || p.count > 100_000_000 {
            return Err(SceneError::value(
                "particles.count",
                p.count,
                "expected 1 to 1e8 particles",
            ));
        }
        match (&p.diameter, &p.sizes) {
            (Some(_), Some(_)) => {
                return Err(SceneError::value(
                    "particles.sizes",
                    "(given with particles.diameter)",
                    "expected either particles.diameter or particles.sizes, not both",
                ));
            }
            (None, None) => {
                return Err(SceneError::value(
                    "particles.diameter",
                    "(missing)",
                    "expected particles.diameter (m) or particles.sizes",
                ));
            }
            (Some(d), None) => range("particles.diameter", *d, 1e-5, 0.05, "m")?,
            (None, Some(list)) => {
                if list.is_empty() {
                    return Err(SceneError::value(
                        "particles.sizes",
                        "[]",
                        "expected at least one [diameter, fraction]",
                    ));
                }
                for (k, s) in list.iter().enumerate() {
                    range(&format!("particles.sizes[{k}][0]"), s[0], 1e-5, 0.05, "m")?;
                    above(&format!("particles.sizes[{k}][1]"), s[1], 0.0, 1.0, "")?;
                }
            }
        }
        range(
            "particles.coarse_grain",
            p.coarse_grain,
            1.0,
            20.0,
            "(a parcel of k d for k^3 particles)",
        )?;
        range("particles.density", p.density, 10.0, 25_000.0, "kg/m3")?;
        above(
            "particles.heat_capacity",
            p.heat_capacity,
            0.0,
            1e5,
            "J/(kg K)",
        )?;
        let m = &self.material;
        range("material.shear_modulus", m.shear_modulus, 1e3, 1e12, "Pa")?;
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(SceneError::value(
                "material.poisson_ratio",
                m.poisson_ratio,
                "expected a value in (-1, 0.5)",
            ));
        }
        above("material.restitution", m.restitution, 0.0, 1.0, "")?;
        range("material.friction", m.friction, 0.0, 10.0, "")?;
        range(
            "material.rolling_friction",
            m.rolling_friction,
            0.0,
            10.0,
            "",
        )?;
        let d = self.max_diameter();
        above(
            "contact.skin",
            self.contact.skin,
            0.0,
            2.0 * d,
            "m (up to 2 diameters)",
        )?;
        // The time step against the Rayleigh step of the smallest particle.
        let dmin = self
            .sizes()
            .iter()
            .map(|s| s[0])
            .fold(f64::INFINITY, f64::min);
        let nu = m.poisson_ratio;
        let rayleigh =
            PI * 0.5 * dmin * (p.density / m.shear_modulus).sqrt() / (0.1631 * nu + 0.8766);
        if self.scene.dem_dt > 0.3 * rayleigh {
            return Err(SceneError::value(
                "scene.dem_dt",
                self.scene.dem_dt,
                format!(
                    "expected at most 0.3 of the Rayleigh step {rayleigh:.3e} s ({:.3e} s) of the smallest particle",
                    0.3 * rayleigh
                ),
            ));
        }
        Ok(())
    }

    fn validate_gas(&self) -> Result<(), SceneError> {
        let g = &self.gas;
        if !(g.temperature.is_finite() && (273.15..=1500.0).contains(&g.temperature)) {
            return Err(SceneError::value(
                "gas.temperature",
                g.temperature,
                "expected a temperature in [273.15, 1500] K (in kelvin; 0 C and below are refused: films would freeze)",
            ));
        }
        range("gas.pressure", g.pressure, 1e3, 1e7, "Pa")?;
        if let Some(q) = g.flow_rate {
            above("gas.flow_rate", q, 0.0, 100.0, "m3/s")?;
        }
        above("gas.eps_min", g.eps_min, 0.0, 0.99, "")?;
        range(
            "gas.void_fraction_spread",
            g.void_fraction_spread,
            1.0,
            10.0,
            "particle radii",
        )?;
        if g.void_fraction_spread != 1.0 && g.void_fraction != VoidFractionKey::Divided {
            return Err(SceneError::value(
                "gas.void_fraction_spread",
                g.void_fraction_spread,
                "spreads the divided rule's sphere: it needs gas.void_fraction = \"divided\"",
            ));
        }
        let d = self.max_diameter();
        for (k, h) in g.cell_size.iter().enumerate() {
            range(
                &format!("gas.cell_size[{k}]"),
                *h,
                d,
                0.5,
                "m (at least one particle diameter)",
            )?;
        }
        if g.max_substeps == 0 || g.max_substeps > 1000 {
            return Err(SceneError::value(
                "gas.max_substeps",
                g.max_substeps,
                "expected 1 to 1000",
            ));
        }
        above("gas.pressure_tolerance", g.pressure_tolerance, 0.0, 0.1, "")?;
        // Above 2 the smoother diverges; 2 itself is its edge.
        if !(g.pressure_relaxation > 0.0 && g.pressure_relaxation < 2.0) {
            return Err(SceneError::value(
                "gas.pressure_relaxation",
                g.pressure_relaxation,
                "expected a value in (0, 2)",
            ));
        }
        above(
            "gas.divergence_tolerance",
            g.divergence_tolerance,
            0.0,
            1.0,
            "1/s",
        )?;
        range("gas.ramp_time", g.ramp_time, 0.0, 1e3, "s")?;
        Ok(())
    }

    fn validate_rest(&self) -> Result<(), SceneError> {
        let f = &self.filling;
        let top = self.chamber_top();
        let d = self.max_diameter();
        above("filling.settle_rms", f.settle_rms, 0.0, 10.0, "m/s")?;
        range("filling.min_time", f.min_time, 0.0, 100.0, "s")?;
        range(
            "filling.max_time",
            f.max_time,
            f.min_time,
            100.0,
            "s (at least filling.min_time)",
        )?;
        let plate = PI * self.chamber_radius(0.0).powi(2);
        let needed = self.parcel_count() as f64 * self.mean_particle_volume() / (0.3 * plate);
        let height = f.height.unwrap_or(needed + 2.0 * d);
        if let Some(h) = f.height {
            above("filling.height", h, 2.0 * d, top, "m (inside the chamber)")?;
        }
        if needed > 0.8 * top || height > top {
            return Err(SceneError::value(
                "particles.count",
                self.particles.count,
                format!(
                    "the batch ({:.3e} m3 of solids) needs a fill height of {needed:.3} m at 30 % solids over the plate, more than the chamber holds (top {top} m)",
                    self.parcel_count() as f64 * self.mean_particle_volume()
                ),
            ));
        }
        let o = &self.output;
        above("output.every", o.every, 0.0, 1e5, "s")?;
        range("output.vtk_every", o.vtk_every, 0.0, 1e5, "s (0: none)")?;
        if o.rtd_bins == 0 || o.rtd_bins > 100_000 {
            return Err(SceneError::value(
                "output.rtd_bins",
                o.rtd_bins,
                "expected 1 to 100,000",
            ));
        }
        range(
            "restart.every",
            self.restart.every,
            0.0,
            1e5,
            "s (0: only at the end)",
        )?;
        above("limits.max_speed", self.limits.max_speed, 0.0, 1e4, "m/s")?;
        above(
            "limits.max_clamp_share",
            self.limits.max_clamp_share,
            0.0,
            1.0,
            "",
        )?;
        Ok(())
    }
}
