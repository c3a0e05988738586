//! `agglomerates.csv`: the agglomerate size distribution at each
//! time-series row of a scene with a binder. The agglomerates are the
//! connected sets of bonds (`granflow-dem`'s `Dem::agglomerates`), each
//! sized by the diameter of a sphere of its primaries' volume; the classes
//! double in volume from the smallest primary (`d_0 2^(k/3)` to `d_0
//! 2^((k+1)/3)`), so that a class of equal primaries holds one count of
//! them up to its second (k = 0: singles; 1: pairs; 2: three and four
//! ...). One row per time and non-empty class: its bounds, its number
//! of agglomerates and their number and mass (volume) fractions.

use crate::simulation::{Simulation, agglomerate_diameters};

/// The CSV header.
pub const HEADER: &str = "time_s,class,d_low_m,d_high_m,number,number_fraction,mass_fraction";

/// The rows of the distribution now (none without a binder).
pub fn rows(sim: &Simulation) -> Vec<String> {
    let dem = sim.dem();
    if dem.wetting().is_none() {
        return Vec::new();
    }
    let d = agglomerate_diameters(dem);
    let d0 = dem
        .particles
        .radius
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min)
        * 2.0;
    if d.is_empty() || !d0.is_finite() {
        return Vec::new();
    }
    // The class of a diameter: the volume ratio's base-2 logarithm, a
    // hair (1e-9) below so that a whole number of primaries lands in its
    // own class despite rounding.
    let class = |x: f64| (3.0 * (x / d0).log2() + 1e-9).floor().max(0.0) as usize;
    let k_max = d.iter().map(|&x| class(x)).max().unwrap_or(0);
    let mut number = vec![0usize; k_max + 1];
    let mut volume = vec![0.0f64; k_max + 1];
    for &x in &d {
        let k = class(x);
        number[k] += 1;
        volume[k] += x * x * x;
    }
    let (n_all, v_all) = (d.len() as f64, volume.iter().sum::<f64>());
    (0..=k_max)
        .filter(|&k| number[k] > 0)
        .map(|k| {
            let lo = d0 * 2f64.powf(k as f64 / 3.0);
            let hi = d0 * 2f64.powf((k + 1) as f64 / 3.0);
            format!(
                "{:.6},{k},{lo:.6e},{hi:.6e},{},{:.6e},{:.6e}",
                sim.time,
                number[k],
                number[k] as f64 / n_all,
                volume[k] / v_all
            )
        })
        .collect()
}

/// The time of a row (its first column).
pub fn time_of(row: &str) -> Option<f64> {
    row.split(',').next()?.trim().parse().ok()
}
