//! Quantities derived from a scene's values that the checks, the apparatus
//! and `granflow check` share: the chamber's radius and top, the
//! distributor's flow, the nozzle's exit speed against the speed of sound,
//! the filling height.

use std::f64::consts::PI;

use super::Scene;

impl Scene {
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

    /// Each distributor zone's area (m2): a patch's own; a ring's annulus
    /// less the patches whose centre lies in it.
    pub fn distributor_areas(&self) -> Vec<f64> {
        let zones = &self.apparatus.distributor.zone;
        let mut inner = 0.0;
        let mut rings = Vec::new();
        let mut areas: Vec<f64> = zones
            .iter()
            .enumerate()
            .map(|(k, z)| {
                if z.is_patch() {
                    z.patch_area()
                } else {
                    rings.push((k, inner, z.outer_radius));
                    let a = PI * (z.outer_radius.powi(2) - inner * inner);
                    inner = z.outer_radius;
                    a
                }
            })
            .collect();
        for z in zones.iter().filter(|z| z.is_patch()) {
            let (c, _) = z.patch_circle();
            let rho = (c[0] * c[0] + c[1] * c[1]).sqrt();
            if let Some(&(k, _, _)) = rings.iter().find(|r| rho < r.2).or(rings.last()) {
                areas[k] -= z.patch_area();
            }
        }
        areas
    }

    /// Gas flow the distributor zones pass (m3/s, operating conditions).
    pub fn distributor_flow(&self) -> f64 {
        self.apparatus
            .distributor
            .zone
            .iter()
            .zip(self.distributor_areas())
            .map(|(z, a)| z.velocity * a)
            .sum()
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

    /// The preset nozzle's exit velocity, `flow_rate / exit_area` (m/s;
    /// a custom scene's first nozzle's, 0 without one).
    pub fn nozzle_exit_velocity(&self) -> f64 {
        match &self.apparatus.nozzle {
            Some(n) => n.flow_rate / n.exit_area,
            None => self
                .nozzle
                .first()
                .map_or(0.0, |n| n.flow_rate / n.exit_area),
        }
    }

    /// The atomizing gas's temperature at the nozzle (K): the heat
    /// section's nozzle temperature where heat is on and it is given, else
    /// the gas's.
    pub fn nozzle_gas_temperature(&self) -> f64 {
        match (self.heat.enabled, self.heat.nozzle_temperature) {
            (true, Some(t)) => t,
            _ => self.gas.temperature,
        }
    }

    /// The speed of sound in the atomizing air at the nozzle,
    /// `sqrt(gamma R T)` with gamma = 1.4 and R = 287.05 J/(kg K) for dry
    /// air (m/s; 374 m/s at 348.15 K).
    pub fn nozzle_sound_speed(&self) -> f64 {
        (1.4 * 287.05 * self.nozzle_gas_temperature()).sqrt()
    }

    /// The top of the random-insertion region (m).
    pub fn fill_height(&self) -> f64 {
        let plate = PI * self.chamber_radius(0.0).powi(2);
        let needed = self.parcel_count() as f64 * self.mean_particle_volume() / (0.3 * plate);
        self.filling
            .height
            .unwrap_or(needed + 2.0 * self.max_diameter())
            .min(self.chamber_top())
    }
}
