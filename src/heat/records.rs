//! What a heat run records for its outputs: the moisture of every particle
//! at the scene's histogram times, the gas humidity and temperature per
//! cell layer over time (horizontal averages weighted by the gas mass
//! `eps V` of the open cells), and a time series of the exchange.

use granflow_gas::Gas;

/// One row of `heat_series.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeatRow {
    /// Coupled time (s).
    pub time: f64,
    /// Gas temperature leaving the top, flow-weighted (K).
    pub outlet_temperature: f64,
    /// Its moisture content (kg/kg).
    pub outlet_humidity: f64,
    /// Evaporation rate of the last exchange (kg/s).
    pub evaporation: f64,
    /// Liquid on the particles (kg).
    pub liquid: f64,
    /// Mean particle moisture content (kg/kg).
    pub mean_moisture: f64,
    /// Mean particle temperature (K).
    pub mean_particle_temperature: f64,
    /// Relative residual of the water balance.
    pub water_residual: f64,
    /// Relative residual of the energy balance.
    pub energy_residual: f64,
}

impl HeatRow {
    /// The CSV header.
    pub const HEADER: &'static str = "time_s,outlet_temperature_k,outlet_humidity_kg_kg,evaporation_kg_s,liquid_on_particles_kg,mean_moisture_kg_kg,mean_particle_temperature_k,water_balance_residual,energy_balance_residual";

    /// The row.
    pub fn csv(&self) -> String {
        format!(
            "{:.6},{:.4},{:.6e},{:.5e},{:.6e},{:.6e},{:.4},{:.3e},{:.3e}",
            self.time,
            self.outlet_temperature,
            self.outlet_humidity,
            self.evaporation,
            self.liquid,
            self.mean_moisture,
            self.mean_particle_temperature,
            self.water_residual,
            self.energy_residual
        )
    }
}

/// The records of a heat run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Records {
    /// Exchange every this many gas steps.
    pub exchange_every: u64,
    /// `(statistics time, moisture of each particle by id)`.
    pub moisture: Vec<(f64, Vec<f64>)>,
    /// `(time, Y per layer, T per layer)`.
    pub layers: Vec<(f64, Vec<f64>, Vec<f64>)>,
    /// The time series.
    pub rows: Vec<HeatRow>,
}

/// Gas-mass-weighted horizontal means of two cell scalars per layer of
/// cells (bottom to top); `NaN` for a layer without open cells.
pub fn layer_means(gas: &Gas, a: usize, b: usize) -> (Vec<f64>, Vec<f64>) {
    let m = gas.mesh();
    let n = m.n();
    let (va, vb, eps) = (&gas.scalars[a].values, &gas.scalars[b].values, gas.eps());
    let mut out = (Vec::with_capacity(n[2]), Vec::with_capacity(n[2]));
    for k in 0..n[2] as isize {
        let (mut w, mut sa, mut sb) = (0.0, 0.0, 0.0);
        for j in 0..n[1] as isize {
            for i in 0..n[0] as isize {
                let c = m.idx(i, j, k);
                if m.is_solid(c) {
                    continue;
                }
                w += eps[c];
                sa += eps[c] * va[c];
                sb += eps[c] * vb[c];
            }
        }
        out.0.push(if w > 0.0 { sa / w } else { f64::NAN });
        out.1.push(if w > 0.0 { sb / w } else { f64::NAN });
    }
    out
}

/// Flow-weighted means of two scalars over the top faces (the outlet).
pub fn outlet_means(gas: &Gas, a: usize, b: usize) -> (f64, f64) {
    let m = gas.mesh();
    let n = m.n();
    let k = n[2] as isize;
    let (va, vb, eps) = (&gas.scalars[a].values, &gas.scalars[b].values, gas.eps());
    let (mut q, mut sa, mut sb) = (0.0, 0.0, 0.0);
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let c = m.idx(i, j, k - 1);
            if m.is_solid(c) {
                continue;
            }
            let f = (eps[c] * gas.u[2][m.idx(i, j, k)]).max(0.0);
            q += f;
            sa += f * va[c];
            sb += f * vb[c];
        }
    }
    if q > 0.0 {
        (sa / q, sb / q)
    } else {
        (f64::NAN, f64::NAN)
    }
}

/// Histogram of `values` over `bins` equal bins of `[0, hi]` (values
/// above `hi` in the last bin).
pub fn histogram(values: &[f64], bins: usize, hi: f64) -> Vec<usize> {
    let mut h = vec![0usize; bins.max(1)];
    if hi <= 0.0 {
        h[0] = values.len();
        return h;
    }
    for &v in values {
        let k = ((v / hi) * bins as f64).floor().max(0.0) as usize;
        h[k.min(bins - 1)] += 1;
    }
    h
}

/// The histograms' upper end: the largest moisture recorded, or the
/// full-cover moisture if nothing is wet yet (the films of a drying bed
/// hold far less than a covering film: bins up to it would put every
/// particle in the first).
pub fn moisture_range(records: &Records, full_cover: f64) -> f64 {
    let hi = records
        .moisture
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .fold(0.0, f64::max);
    if hi > 0.0 { hi } else { full_cover }
}

/// `moisture.csv`: one row per histogram time and bin.
pub fn moisture_csv(records: &Records, bins: usize, full_cover: f64) -> String {
    let hi = moisture_range(records, full_cover);
    let mut s = String::from("time_s,moisture_lo_kg_kg,moisture_hi_kg_kg,particles\n");
    for (t, v) in &records.moisture {
        for (k, c) in histogram(v, bins, hi).iter().enumerate() {
            let w = hi / bins as f64;
            s.push_str(&format!(
                "{t:.4},{:.6e},{:.6e},{c}\n",
                k as f64 * w,
                (k + 1) as f64 * w
            ));
        }
    }
    s
}

/// `humidity_height_time.csv`: one row per record time and layer.
pub fn layers_csv(records: &Records, z: &[f64]) -> String {
    let mut s = String::from("time_s,z_m,humidity_kg_kg,temperature_k\n");
    for (t, y, th) in &records.layers {
        for (k, zk) in z.iter().enumerate() {
            if y[k].is_finite() {
                s.push_str(&format!(
                    "{t:.4},{zk:.5},{:.6e},{:.4}\n",
                    y[k],
                    th[k] + granflow_psychro::film::T_REF
                ));
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_counts_every_value_once() {
        let v = [0.0, 0.05, 0.1, 0.2, 0.5];
        let h = histogram(&v, 4, 0.2);
        assert_eq!(h.iter().sum::<usize>(), v.len());
        assert_eq!(h, vec![1, 1, 1, 2]);
    }
}
