//! What the heat and mass transfer holds and what it has exchanged: the
//! water in the films and the gas, the enthalpy of the particles and the
//! gas, the water and energy balances of a run with their residuals, and
//! the records a run's tables are made from.

use granflow_gas::Gas;
use granflow_psychro::film::T_REF;

use super::*;

/// A balance: its terms and the residual.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Balance {
    /// What came in (kg or J).
    pub inflow: f64,
    /// What went out.
    pub outflow: f64,
    /// What accumulated.
    pub accumulation: f64,
    /// `inflow - outflow - accumulation`.
    pub residual: f64,
    /// The residual over the largest of the flows and the content held
    /// (the contents' sums set the rounding: early in a run the flows are
    /// tiny next to them).
    pub relative: f64,
}

impl Balance {
    fn new(inflow: f64, outflow: f64, accumulation: f64, content: f64) -> Self {
        let residual = inflow - outflow - accumulation;
        let scale = inflow
            .abs()
            .max(outflow.abs())
            .max(accumulation.abs())
            .max(content.abs());
        Self {
            inflow,
            outflow,
            accumulation,
            residual,
            relative: if scale > 0.0 { residual / scale } else { 0.0 },
        }
    }
}

impl Heat {
    /// Water in the films (kg).
    pub fn film_water(&self) -> f64 {
        self.particles.iter().map(|p| p.film_mass).sum::<f64>() * self.multiplicity
    }

    /// Enthalpy of the particles and films (J, referred to `T_0`).
    pub fn particle_enthalpy(&self) -> f64 {
        self.particles
            .iter()
            .map(|p| p.enthalpy(&self.film))
            .sum::<f64>()
            * self.multiplicity
    }

    /// Vapour in the gas (kg).
    pub fn gas_vapour(&self, gas: &Gas) -> f64 {
        self.indices
            .map_or(0.0, |(_, ky)| self.density * gas.scalar_content(ky))
    }

    /// Gas enthalpy `sum rho eps V (c_h theta + h_0 Y)` (J).
    pub fn gas_enthalpy(&self, gas: &Gas) -> f64 {
        self.indices.map_or(0.0, |(kt, ky)| {
            self.density
                * (self.humid_heat * gas.scalar_content(kt) + self.h0 * gas.scalar_content(ky))
        })
    }

    /// The water balance since the gas started (kg): in, the water of the
    /// sprayed suspension and the vapour through the plate and nozzle;
    /// out, overspray, refused liquid and the vapour out of the top; held,
    /// suspension deposited but not yet handed over, the films and the gas.
    /// `spray` is (sprayed, overspray + lost, deposited not yet taken)
    /// suspension (kg).
    pub fn water_balance(&self, gas: &Gas, spray: (f64, f64, f64)) -> Balance {
        let w = 1.0 - self.suspension.0;
        let t = &self.totals;
        let (boundary, nozzle) = (t.vapour[0], t.vapour[2]);
        let inflow = w * spray.0 + nozzle + boundary.max(0.0);
        let outflow = w * (spray.1 + t.refused) + (-boundary).max(0.0);
        let accumulation = w * spray.2 + (self.film_water() - t.films_0)
            + (self.gas_vapour(gas) - t.vapour_0)
            // Evaporated, not yet released to the gas (an exchange of
            // several gas steps).
            + (t.evaporated - t.vapour[1]);
        let content = self.film_water() + self.gas_vapour(gas);
        Balance::new(inflow, outflow, accumulation, content)
    }

    /// The energy balance since the gas started (J): in, the deposited
    /// suspension's enthalpy and the gas enthalpy through the plate and
    /// nozzle; held, the particles, films and gas.
    pub fn energy_balance(&self, gas: &Gas) -> Balance {
        let t = &self.totals;
        let sides = t.sensible[0] + self.h0 * t.vapour[0];
        let nozzle = t.sensible[2] + self.h0 * t.vapour[2];
        let released = t.sensible[1] + self.h0 * t.vapour[1];
        let inflow = t.deposited_enthalpy + nozzle + sides.max(0.0) + t.wall_heat.max(0.0);
        let outflow = (-sides).max(0.0) + (-t.wall_heat).max(0.0);
        let accumulation = (self.particle_enthalpy() - t.particles_0)
            + (self.gas_enthalpy(gas) - t.gas_0)
            + (t.to_gas + t.wall_heat - released);
        let content = self.particle_enthalpy().abs() + self.gas_enthalpy(gas).abs();
        Balance::new(inflow, outflow, accumulation, content)
    }

    /// Record a row of the time series and the layer means at `time`, and
    /// the moisture of every particle once the statistics time passes the
    /// next of `moisture_times` (sorted). `spray` as for
    /// [`Heat::water_balance`].
    pub fn record(
        &mut self,
        gas: &Gas,
        time: f64,
        stats_time: f64,
        moisture_times: &[f64],
        spray: (f64, f64, f64),
    ) {
        let Some((kt, ky)) = self.indices else {
            return;
        };
        let (to, yo) = records::outlet_means(gas, kt, ky);
        let liquid = self.film_water();
        let dry: f64 = self.particles.iter().map(|p| p.dry_mass).sum::<f64>() * self.multiplicity;
        let row = HeatRow {
            time,
            outlet_temperature: to + T_REF,
            outlet_humidity: yo,
            evaporation: self.last.evaporation,
            liquid,
            mean_moisture: liquid / dry.max(f64::MIN_POSITIVE),
            mean_particle_temperature: self.mean_temperature(),
            water_residual: self.water_balance(gas, spray).relative,
            energy_residual: self.energy_balance(gas).relative,
        };
        self.records.rows.push(row);
        let (y, th) = records::layer_means(gas, ky, kt);
        self.records.layers.push((time, y, th));
        let k = self.records.moisture.len();
        if let Some(&t) = moisture_times.get(k)
            && stats_time >= t - 1e-9
        {
            let m = self.moisture();
            self.records.moisture.push((t, m));
        }
    }

    /// The energy balance's description of the walls: `(theta_wall,
    /// coefficient, wetted wall area)` when the walls exchange heat.
    pub fn wall(&self) -> Option<(f64, f64, f64)> {
        self.wall
            .as_ref()
            .map(|(t, h, f)| (*t + T_REF, *h, f.iter().map(|x| x.1).sum()))
    }

    /// Each particle's moisture content (kg water per kg dry solids), by id.
    pub fn moisture(&self) -> Vec<f64> {
        self.particles.iter().map(|p| p.moisture()).collect()
    }

    /// Mean particle temperature (K).
    pub fn mean_temperature(&self) -> f64 {
        let n = self.particles.len().max(1) as f64;
        self.particles.iter().map(|p| p.temperature).sum::<f64>() / n
    }
}
