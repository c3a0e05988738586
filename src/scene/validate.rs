//! Range and consistency checks of a scene: each error names the key, the
//! value and what was expected. The ranges are wide physical bounds: they
//! catch a wrong unit scale (a diameter of 3 for 3e-3 m, a temperature of
//! 75 for 348 K), not unusual choices.

use std::f64::consts::PI;

use super::{Kind, Scene};
use crate::error::SceneError;

/// `lo <= value <= hi`, finite.
fn range(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SceneError> {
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
fn above(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SceneError> {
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
        self.validate_apparatus()?;
        self.validate_spray()?;
        self.validate_heat()?;
        self.validate_rest()?;
        Ok(())
    }

    fn validate_scene(&self) -> Result<(), SceneError> {
        let s = &self.scene;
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

    /// Chamber radius at height `z` (m), linear between profile points.
    pub fn chamber_radius(&self, z: f64) -> f64 {
        let c = &self.apparatus.chamber;
        for w in c.windows(2) {
            if z <= w[1][0] {
                let t = ((z - w[0][0]) / (w[1][0] - w[0][0])).clamp(0.0, 1.0);
                return 0.5 * (w[0][1] + t * (w[1][1] - w[0][1]));
            }
        }
        0.5 * c.last().map_or(0.0, |p| p[1])
    }

    /// Chamber top (m).
    pub fn chamber_top(&self) -> f64 {
        self.apparatus.chamber.last().map_or(0.0, |p| p[0])
    }

    /// Gas flow the distributor zones pass (m3/s, operating conditions).
    pub fn distributor_flow(&self) -> f64 {
        let mut inner = 0.0;
        let mut q = 0.0;
        for z in &self.apparatus.distributor.zone {
            q += z.velocity * PI * (z.outer_radius.powi(2) - inner * inner);
            inner = z.outer_radius;
        }
        q
    }

    /// `gas.flow_rate` at operating conditions (m3/s), if given.
    pub fn operating_flow_rate(&self) -> Option<f64> {
        self.gas.flow_rate.map(|q| match self.gas.flow_conditions {
            super::FlowConditions::Operating => q,
            super::FlowConditions::Normal => {
                q * (self.gas.temperature / 273.15) * (101_325.0 / self.gas.pressure)
            }
        })
    }

    fn validate_apparatus(&self) -> Result<(), SceneError> {
        let a = &self.apparatus;
        let d = self.max_diameter();
        if a.chamber.len() < 2 {
            return Err(SceneError::value(
                "apparatus.chamber",
                format!("{} points", a.chamber.len()),
                "expected at least two [height, diameter] points",
            ));
        }
        if a.chamber[0][0] != 0.0 {
            return Err(SceneError::value(
                "apparatus.chamber[0][0]",
                a.chamber[0][0],
                "expected the profile to start at the plate, height 0",
            ));
        }
        for (k, p) in a.chamber.iter().enumerate() {
            range(&format!("apparatus.chamber[{k}][0]"), p[0], 0.0, 20.0, "m")?;
            range(
                &format!("apparatus.chamber[{k}][1]"),
                p[1],
                4.0 * d,
                20.0,
                "m (at least 4 particle diameters)",
            )?;
            if k > 0 && p[0] <= a.chamber[k - 1][0] {
                return Err(SceneError::value(
                    &format!("apparatus.chamber[{k}][0]"),
                    p[0],
                    "expected heights increasing up the profile",
                ));
            }
        }
        let zones = &a.distributor.zone;
        if zones.is_empty() {
            return Err(SceneError::value(
                "apparatus.distributor.zone",
                "[]",
                "expected at least one zone",
            ));
        }
        let plate = 0.5 * a.chamber[0][1];
        let mut inner = 0.0;
        for (k, z) in zones.iter().enumerate() {
            let key = format!("apparatus.distributor.zone[{k}].outer_radius");
            if !(z.outer_radius > inner && z.outer_radius <= plate * (1.0 + 1e-9)) {
                return Err(SceneError::value(
                    &key,
                    z.outer_radius,
                    format!(
                        "expected a radius above the previous zone's ({inner} m) and at most the plate's ({plate} m)"
                    ),
                ));
            }
            inner = z.outer_radius;
            range(
                &format!("apparatus.distributor.zone[{k}].velocity"),
                z.velocity,
                0.0,
                200.0,
                "m/s",
            )?;
            above(
                &format!("apparatus.distributor.zone[{k}].porosity"),
                z.porosity,
                0.0,
                1.0,
                "",
            )?;
        }
        if (inner - plate).abs() > 1e-9 * plate {
            return Err(SceneError::value(
                &format!(
                    "apparatus.distributor.zone[{}].outer_radius",
                    zones.len() - 1
                ),
                inner,
                format!(
                    "expected the last zone to reach the plate's edge, radius {plate} m (apparatus.chamber[0][1] / 2)"
                ),
            ));
        }
        if let Some(q) = self.operating_flow_rate() {
            let zq = self.distributor_flow();
            if (zq - q).abs() > 0.01 * q {
                return Err(SceneError::value(
                    "gas.flow_rate",
                    q,
                    format!(
                        "the distributor zones pass {zq:.5} m3/s at operating conditions; expected them to agree within 1 %"
                    ),
                ));
            }
        }
        let top = self.chamber_top();
        match (self.scene.kind, &a.draft_tube) {
            (Kind::Wurster, None) => {
                return Err(SceneError::value(
                    "apparatus.draft_tube",
                    "(missing)",
                    "a Wurster scene needs a draft tube",
                ));
            }
            (Kind::TopSpray, Some(_)) => {
                return Err(SceneError::value(
                    "apparatus.draft_tube",
                    "(given)",
                    "a top-spray scene has no draft tube (scene.kind = \"wurster\" has one)",
                ));
            }
            (Kind::Wurster, Some(t)) => {
                range(
                    "apparatus.draft_tube.inner_diameter",
                    t.inner_diameter,
                    3.0 * d,
                    10.0,
                    "m (at least 3 particle diameters)",
                )?;
                above(
                    "apparatus.draft_tube.wall_thickness",
                    t.wall_thickness,
                    0.0,
                    0.1,
                    "m",
                )?;
                above("apparatus.draft_tube.length", t.length, 0.0, 20.0, "m")?;
                range(
                    "apparatus.draft_tube.gap",
                    t.gap,
                    1.5 * d,
                    10.0,
                    "m (particles must pass under the tube: at least 1.5 diameters)",
                )?;
                let outer = 0.5 * t.inner_diameter + t.wall_thickness;
                let room = (0..=20)
                    .map(|k| self.chamber_radius(t.gap + t.length * k as f64 / 20.0))
                    .fold(f64::INFINITY, f64::min);
                if outer + 1.5 * d > room {
                    return Err(SceneError::value(
                        "apparatus.draft_tube.inner_diameter",
                        t.inner_diameter,
                        format!(
                            "the tube (outer radius {outer} m) does not fit the chamber (radius {room} m along the tube) with an annulus of 1.5 particle diameters"
                        ),
                    ));
                }
                if t.gap + t.length >= top {
                    return Err(SceneError::value(
                        "apparatus.draft_tube.length",
                        t.length,
                        format!(
                            "the tube's top ({} m) is above the chamber's top ({top} m)",
                            t.gap + t.length
                        ),
                    ));
                }
            }
            (Kind::TopSpray, None) => {}
        }
        let n = &a.nozzle;
        if !(n.tip_height > 0.0 && n.tip_height < top) {
            return Err(SceneError::value(
                "apparatus.nozzle.tip_height",
                n.tip_height,
                format!(
                    "expected the tip inside the chamber and the gas mesh, above the plate and below the top ({top} m)"
                ),
            ));
        }
        range("apparatus.nozzle.flow_rate", n.flow_rate, 0.0, 10.0, "m3/s")?;
        above("apparatus.nozzle.exit_area", n.exit_area, 0.0, 1.0, "m2")?;
        above(
            "apparatus.nozzle.momentum_length",
            n.momentum_length,
            0.0,
            top,
            "m",
        )?;
        range(
            "apparatus.nozzle.body_diameter",
            n.body_diameter,
            0.0,
            1.0,
            "m",
        )?;
        if n.body_diameter > 0.0 {
            if n.direction != super::Direction::Up {
                return Err(SceneError::value(
                    "apparatus.nozzle.body_diameter",
                    n.body_diameter,
                    "a nozzle body standing on the plate needs direction = \"up\"",
                ));
            }
            let limit = a
                .draft_tube
                .as_ref()
                .map_or(plate, |t| 0.5 * t.inner_diameter);
            if 0.5 * n.body_diameter >= limit {
                return Err(SceneError::value(
                    "apparatus.nozzle.body_diameter",
                    n.body_diameter,
                    format!("expected a body narrower than the tube or plate (radius {limit} m)"),
                ));
            }
        }
        Ok(())
    }

    fn validate_spray(&self) -> Result<(), SceneError> {
        let s = &self.spray;
        above("spray.angle", s.angle, 0.0, PI * 0.999, "rad (full angle)")?;
        above(
            "spray.length",
            s.length,
            0.0,
            self.chamber_top(),
            "m (inside the chamber)",
        )?;
        if s.levels == 0 || s.levels > 10_000 {
            return Err(SceneError::value(
                "spray.levels",
                s.levels,
                "expected 1 to 10,000",
            ));
        }
        range(
            "spray.suspension_rate",
            s.suspension_rate,
            0.0,
            10.0,
            "kg/s",
        )?;
        if s.sample_every == 0 || s.sample_every > self.interval().max(1) * 100 {
            return Err(SceneError::value(
                "spray.sample_every",
                s.sample_every,
                "expected 1 DEM step or more, at most 100 gas steps",
            ));
        }
        match s.shape {
            super::ZoneShapeKey::Bicone => {
                if !(s.inner_angle >= 0.0 && s.inner_angle < s.angle) {
                    return Err(SceneError::value(
                        "spray.inner_angle",
                        s.inner_angle,
                        format!("expected a value in [0, spray.angle = {})", s.angle),
                    ));
                }
            }
            super::ZoneShapeKey::Cylinder => {
                above("spray.radius", s.radius, 0.0, 10.0, "m")?;
            }
            super::ZoneShapeKey::Cone => {}
        }
        Ok(())
    }

    fn validate_heat(&self) -> Result<(), SceneError> {
        let h = &self.heat;
        if !h.enabled {
            return Ok(());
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
        if !(h.solids_fraction >= 0.0 && h.solids_fraction < 1.0) {
            return Err(SceneError::value(
                "heat.solids_fraction",
                h.solids_fraction,
                "expected a mass fraction in [0, 1)",
            ));
        }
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
        range(
            "heat.wall_coefficient",
            h.wall_coefficient,
            0.0,
            1.0e4,
            "W/(m2 K) (0: adiabatic walls)",
        )?;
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
        let needed = self.particles.count as f64 * self.mean_particle_volume() / (0.3 * plate);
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
                    self.particles.count as f64 * self.mean_particle_volume()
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

    /// The top of the random-insertion region (m).
    pub fn fill_height(&self) -> f64 {
        let plate = PI * self.chamber_radius(0.0).powi(2);
        let needed = self.particles.count as f64 * self.mean_particle_volume() / (0.3 * plate);
        self.filling
            .height
            .unwrap_or(needed + 2.0 * self.max_diameter())
            .min(self.chamber_top())
    }
}
