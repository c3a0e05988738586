//! Range checks of a scene's heat and mass transfer: temperatures for
//! liquid films, humidities below saturation, the explicit exchange within
//! the gas's thermal relaxation time; a scene without heat still refuses
//! values no run could take.

use super::Scene;
use super::validate::{above, range};
use crate::error::SceneError;

impl Scene {
    pub(super) fn validate_heat(&self) -> Result<(), SceneError> {
        let h = &self.heat;
        if !h.enabled {
            return self.validate_unused_heat();
        }
        if !self.gas.enabled {
            return Err(SceneError::value(
                "heat.enabled",
                true,
                "heat and mass transfer needs the gas (gas.enabled = true)",
            ));
        }
        // Films freeze below 0 C (the film model refuses ice); the film
        // model's gas range ends at 450 K.
        let t_range =
            |key: &str, t: f64| range(key, t, 273.16, 450.0, "K (liquid films, 0 to 177 C)");
        t_range("gas.temperature", self.gas.temperature)?;
        let air = granflow_psychro::Psychrometrics::new(self.gas.pressure)
            .map_err(|e| SceneError::value("gas.pressure", self.gas.pressure, e.to_string()))?;
        let saturated = |key: &str, t: f64, y: f64| -> Result<(), SceneError> {
            let ys = air
                .saturation_humidity_ratio(t)
                .map_err(|e| SceneError::value(key, y, e.to_string()))?;
            if !(y.is_finite() && y >= 0.0 && y <= ys) {
                return Err(SceneError::value(
                    key,
                    y,
                    format!("expected 0 to the saturation moisture content {ys:.5} kg/kg at {t} K"),
                ));
            }
            Ok(())
        };
        saturated("heat.humidity", self.gas.temperature, h.humidity)?;
        let tn = h.nozzle_temperature.unwrap_or(self.gas.temperature);
        t_range("heat.nozzle_temperature", tn)?;
        saturated(
            "heat.nozzle_humidity",
            tn,
            h.nozzle_humidity.unwrap_or(h.humidity),
        )?;
        t_range(
            "heat.particle_temperature",
            h.particle_temperature.unwrap_or(self.gas.temperature),
        )?;
        t_range("heat.suspension_temperature", h.suspension_temperature)?;
        let r = 0.5
            * self
                .sizes()
                .iter()
                .map(|s| s[0])
                .fold(f64::INFINITY, f64::min);
        above(
            "heat.film_thickness",
            h.film_thickness,
            0.0,
            r,
            "m (at most the smallest particle radius)",
        )?;
        self.validate_heat_shares()?;
        if h.exchange_every == 0 || h.exchange_every > 1000 {
            return Err(SceneError::value(
                "heat.exchange_every",
                h.exchange_every,
                "expected 1 to 1000 gas steps",
            ));
        }
        // The exchange is explicit for the gas: an interval above the gas's
        // thermal relaxation time in a packed bed, eps rho_g c_g / (h a),
        // overshoots (packed-bed-heating's sweep: 1.9 of it diverges). The
        // estimate: eps 0.4, h of the scene's correlation at the fastest
        // plate zone's interstitial speed.
        let tau = self.gas_relaxation_time();
        let interval = h.exchange_every as f64 * self.scene.gas_dt;
        if tau.is_finite() && interval > tau {
            return Err(SceneError::value(
                "heat.exchange_every",
                h.exchange_every,
                format!(
                    "{interval:.3e} s of exchange interval is above the gas's thermal relaxation time in a packed bed ({tau:.3e} s): the explicit exchange would overshoot; at most {} gas steps",
                    (tau / self.scene.gas_dt).floor().max(1.0)
                ),
            ));
        }
        t_range(
            "heat.wall_temperature",
            h.wall_temperature.unwrap_or(self.gas.temperature),
        )?;
        if h.moisture_bins == 0 || h.moisture_bins > 10_000 {
            return Err(SceneError::value(
                "heat.moisture_bins",
                h.moisture_bins,
                "expected 1 to 10,000",
            ));
        }
        Ok(())
    }

    /// The heat keys of a scene without heat: not used, but a value no run
    /// could take (NaN, infinite, of the wrong sign) is still a mistake in
    /// the file, refused as in a heat scene; the ranges that depend on the
    /// gas (temperatures for liquid films, saturation) are not applied.
    fn validate_unused_heat(&self) -> Result<(), SceneError> {
        let h = &self.heat;
        range("heat.humidity", h.humidity, 0.0, 1.0, "kg/kg")?;
        if let Some(y) = h.nozzle_humidity {
            range("heat.nozzle_humidity", y, 0.0, 1.0, "kg/kg")?;
        }
        for (key, t) in [
            ("heat.nozzle_temperature", h.nozzle_temperature),
            ("heat.particle_temperature", h.particle_temperature),
            ("heat.wall_temperature", h.wall_temperature),
            (
                "heat.suspension_temperature",
                Some(h.suspension_temperature),
            ),
        ] {
            if let Some(t) = t {
                above(key, t, 0.0, 1e4, "K")?;
            }
        }
        above("heat.film_thickness", h.film_thickness, 0.0, 0.05, "m")?;
        self.validate_heat_shares()?;
        Ok(())
    }

    /// The heat keys whose range does not depend on the gas: the
    /// suspension's solids fraction, the wall coefficient and the moisture
    /// histograms' times; checked with or without heat.
    fn validate_heat_shares(&self) -> Result<(), SceneError> {
        let h = &self.heat;
        if !(h.solids_fraction >= 0.0 && h.solids_fraction < 1.0) {
            return Err(SceneError::value(
                "heat.solids_fraction",
                h.solids_fraction,
                "expected a mass fraction in [0, 1)",
            ));
        }
        range(
            "heat.wall_coefficient",
            h.wall_coefficient,
            0.0,
            1.0e4,
            "W/(m2 K) (0: adiabatic walls)",
        )?;
        if let Some(t) = h
            .moisture_times
            .iter()
            .find(|t| !(t.is_finite() && **t >= 0.0))
        {
            return Err(SceneError::value(
                "heat.moisture_times",
                t,
                "expected times of 0 s or more",
            ));
        }
        Ok(())
    }

    /// The gas's thermal relaxation time in a packed bed of the scene's
    /// smallest particles, `eps rho_g c_g / (h a)` with eps = 0.4,
    /// `a = 6 (1 - eps) / d`, and `h` of `heat.correlation` at the fastest
    /// plate zone's interstitial speed (s); infinite where it cannot be
    /// estimated.
    pub fn gas_relaxation_time(&self) -> f64 {
        use granflow_psychro::{GasProperties, TransferCoefficients, properties};
        let (t, y, p) = (self.gas.temperature, self.heat.humidity, self.gas.pressure);
        let d = self
            .sizes()
            .iter()
            .map(|s| s[0])
            .fold(f64::INFINITY, f64::min);
        let u = self
            .apparatus
            .distributor
            .zone
            .iter()
            .map(|z| z.velocity)
            .fold(0.0, f64::max);
        let eps = 0.4;
        let rho = granflow_psychro::Psychrometrics::new(p).and_then(|a| a.density(t, y));
        let est = (|| -> Result<f64, granflow_psychro::PsychroError> {
            let gas = GasProperties {
                density: rho.clone()?,
                viscosity: properties::moist_air_viscosity(t, y)?,
                conductivity: properties::moist_air_conductivity(t, y)?,
                heat_capacity: properties::moist_air_cp(t, y)?,
                diffusivity: properties::vapour_diffusivity(t, p)?,
            };
            let c = TransferCoefficients::new(
                self.heat.correlation.correlation(),
                &gas,
                d,
                u / eps,
                eps,
            )?;
            let a = 6.0 * (1.0 - eps) / d;
            Ok(eps * gas.density * gas.heat_capacity / (c.alpha * a))
        })();
        est.unwrap_or(f64::INFINITY)
    }
}
