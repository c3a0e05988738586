//! The heat state in a checkpoint (see [`crate::checkpoint`]): every film,
//! the totals, the records, the exchange counter and the sources the gas
//! holds until the next exchange.

use granflow_psychro::WetParticle;

use super::records::HeatRow;
use super::{Heat, HeatRates, HeatTotals};
use crate::checkpoint::bytes::{ReadError, Reader, Writer};

fn totals_list(t: &HeatTotals) -> [f64; 17] {
    [
        t.suspension_taken,
        t.water_to_films,
        t.refused,
        t.evaporated,
        t.deposited_enthalpy,
        t.to_gas,
        t.vapour[0],
        t.vapour[1],
        t.vapour[2],
        t.sensible[0],
        t.sensible[1],
        t.sensible[2],
        t.films_0,
        t.particles_0,
        t.vapour_0,
        t.gas_0,
        t.wall_heat,
    ]
}

fn totals_from(v: &[f64]) -> HeatTotals {
    HeatTotals {
        suspension_taken: v[0],
        water_to_films: v[1],
        refused: v[2],
        evaporated: v[3],
        deposited_enthalpy: v[4],
        to_gas: v[5],
        vapour: [v[6], v[7], v[8]],
        sensible: [v[9], v[10], v[11]],
        films_0: v[12],
        particles_0: v[13],
        vapour_0: v[14],
        gas_0: v[15],
        // Written since the wall heat (16 totals before).
        wall_heat: v.get(16).copied().unwrap_or(0.0),
    }
}

fn row_list(r: &HeatRow) -> [f64; 9] {
    [
        r.time,
        r.outlet_temperature,
        r.outlet_humidity,
        r.evaporation,
        r.liquid,
        r.mean_moisture,
        r.mean_particle_temperature,
        r.water_residual,
        r.energy_residual,
    ]
}

impl Heat {
    /// Append the state to a checkpoint.
    pub fn write_state(&self, w: &mut Writer) {
        let col = |f: fn(&WetParticle) -> f64| self.particles.iter().map(f).collect::<Vec<_>>();
        w.f64s(&col(|p| p.diameter));
        w.f64s(&col(|p| p.dry_mass));
        w.f64s(&col(|p| p.temperature));
        w.f64s(&col(|p| p.film_mass));
        w.f64s(&col(|p| p.film_temperature));
        w.f64s(&self.taken);
        w.f64s(&totals_list(&self.totals));
        w.f64s(&[
            self.last.evaporation,
            self.last.heat_to_particles,
            self.last.clamped as f64,
        ]);
        w.u64(self.exchanges);
        w.f64s(&self.source_t);
        w.f64s(&self.source_y);
        let r = &self.records;
        w.len(r.moisture.len());
        for (t, v) in &r.moisture {
            w.f64(*t);
            w.f64s(v);
        }
        w.len(r.layers.len());
        for (t, y, th) in &r.layers {
            w.f64(*t);
            w.f64s(y);
            w.f64s(th);
        }
        let rows: Vec<f64> = r.rows.iter().flat_map(row_list).collect();
        w.f64s(&rows);
    }

    /// Read the state a checkpoint holds (the scene's parameters stay).
    pub fn read_state(&mut self, r: &mut Reader) -> Result<(), ReadError> {
        let n = self.particles.len();
        let cols = [
            r.f64s("film diameters")?,
            r.f64s("dry masses")?,
            r.f64s("particle temperatures")?,
            r.f64s("film masses")?,
            r.f64s("film temperatures")?,
        ];
        let taken = r.f64s("suspension taken")?;
        if cols.iter().any(|c| c.len() != n) || taken.len() != n {
            return Err(ReadError(format!(
                "films of another batch size (this scene has {n} particles)"
            )));
        }
        for (i, p) in self.particles.iter_mut().enumerate() {
            *p = WetParticle {
                diameter: cols[0][i],
                dry_mass: cols[1][i],
                temperature: cols[2][i],
                film_mass: cols[3][i],
                film_temperature: cols[4][i],
            };
        }
        self.taken = taken;
        let t = r.f64s("heat totals")?;
        if t.len() != 16 && t.len() != 17 {
            return Err(ReadError(format!("{} heat totals, expected 17", t.len())));
        }
        self.totals = totals_from(&t);
        let l = r.f64s("last exchange")?;
        if l.len() != 3 {
            return Err(ReadError(format!("{} exchange rates, expected 3", l.len())));
        }
        self.last = HeatRates {
            evaporation: l[0],
            heat_to_particles: l[1],
            clamped: l[2] as usize,
        };
        self.exchanges = r.u64("exchanges")?;
        self.source_t = r.f64s("temperature sources")?;
        self.source_y = r.f64s("vapour sources")?;
        let k = r.len(16, "moisture records")?;
        self.records.moisture.clear();
        for _ in 0..k {
            let t = r.f64("moisture time")?;
            self.records.moisture.push((t, r.f64s("moisture")?));
        }
        let k = r.len(24, "layer records")?;
        self.records.layers.clear();
        for _ in 0..k {
            let t = r.f64("layer time")?;
            let y = r.f64s("layer humidity")?;
            let th = r.f64s("layer temperature")?;
            self.records.layers.push((t, y, th));
        }
        let rows = r.f64s("heat rows")?;
        if rows.len() % 9 != 0 {
            return Err(ReadError(format!(
                "{} heat row values, not rows of 9",
                rows.len()
            )));
        }
        self.records.rows = rows
            .chunks(9)
            .map(|v| HeatRow {
                time: v[0],
                outlet_temperature: v[1],
                outlet_humidity: v[2],
                evaporation: v[3],
                liquid: v[4],
                mean_moisture: v[5],
                mean_particle_temperature: v[6],
                water_residual: v[7],
                energy_residual: v[8],
            })
            .collect();
        Ok(())
    }
}
