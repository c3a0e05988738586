//! The Wurster jet along the nozzle's axis, for the injection depth (the
//! paper's "about 45 mm"): per gas cell layer from the nozzle tip to the
//! draft tube's top, the gas's axial velocity on the axis and the mean
//! axial velocity of the particles in the tube's bore (radius below the
//! tube's inner radius, the gap under the tube included), sampled at every
//! time-series row into `jet_axis.csv`.
//!
//! The injection depth is read from the profiles averaged over the
//! statistics window (after `scene.startup`). The definition the issue
//! proposed, the height where the gas on the axis has slowed to the
//! particles' mean velocity, has no answer in these scenes: the tube
//! carries the plate's inner-zone air at about 10 m/s on its whole length
//! and the particles, whose terminal velocity is 11.5 m/s, rise at
//! 0.3-1.2 m/s through it, so the two never meet inside the tube (the
//! crossing is still computed and reported where it exists). What the
//! paper's "momentum of the jet is quickly transferred" describes is the
//! jet's *excess* over the tube's flow dying out, so granflow reports:
//!
//! - the background `u_b`: the mean axial gas velocity on the axis over
//!   the layers in the tube's upper half, where the jet has merged;
//! - the peak excess `e_max = max (u - u_b)` and its height;
//! - the **injection depth**: the first height above the peak where the
//!   excess has fallen to 10 % of `e_max` (linear between layer centres),
//!   and the half-decay height (50 %), both measured from the tip.

use std::fmt::Write as _;

use nalgebra::Vector3;

use crate::simulation::Simulation;

/// One sample of the jet profile.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JetSample {
    /// Coupled time (s).
    pub time: f64,
    /// Axial gas velocity on the axis at each layer centre (m/s).
    pub gas: Vec<f64>,
    /// Sum of the particles' axial velocities per layer (m/s).
    pub vz_sum: Vec<f64>,
    /// Particles per layer.
    pub count: Vec<u32>,
}

/// Layer height and the number of layers from the tip to the tube's top:
/// the gas mesh's cell height, so a layer is one layer of cells.
pub fn layers(sim: &Simulation) -> Option<(f64, usize)> {
    let t = sim.apparatus.tube()?;
    let g = sim.gas()?;
    let dz = g.mesh().h()[2];
    let tip = sim.apparatus.nozzle()?.tip.z;
    let n = ((t.top - tip) / dz).ceil();
    (n >= 1.0).then_some((dz, n as usize))
}

/// The profile now; `None` without a draft tube or gas.
pub fn sample(sim: &Simulation) -> Option<JetSample> {
    let (dz, n) = layers(sim)?;
    let t = sim.apparatus.tube()?.clone();
    let g = sim.gas()?;
    let tip = sim.apparatus.nozzle()?.tip;
    let gas = (0..n)
        .map(|k| {
            g.velocity_at(&Vector3::new(tip.x, tip.y, tip.z + (k as f64 + 0.5) * dz))
                .z
        })
        .collect();
    let mut vz_sum = vec![0.0; n];
    let mut count = vec![0u32; n];
    let p = &sim.dem().particles;
    let r2 = t.inner * t.inner;
    for (x, v) in p.position.iter().zip(&p.velocity) {
        let (dx, dy) = (x.x - tip.x, x.y - tip.y);
        let s = (x.z - tip.z) / dz;
        if dx * dx + dy * dy < r2 && s >= 0.0 && (s as usize) < n {
            vz_sum[s as usize] += v.z;
            count[s as usize] += 1;
        }
    }
    Some(JetSample {
        time: sim.time,
        gas,
        vz_sum,
        count,
    })
}

/// The CSV header of `jet_axis.csv`.
pub const HEADER: &str = "time_s,height_above_tip_m,gas_uz_axis_m_s,particle_vz_m_s,particles";

/// The rows of `samples` (one per layer; the particle mean NaN in an
/// empty layer).
pub fn csv(samples: &[JetSample], dz: f64) -> String {
    let mut s = String::from(HEADER);
    s.push('\n');
    for j in samples {
        for k in 0..j.gas.len() {
            let mean = if j.count[k] > 0 {
                j.vz_sum[k] / f64::from(j.count[k])
            } else {
                f64::NAN
            };
            let _ = writeln!(
                s,
                "{:.6},{:.6},{},{},{}",
                j.time,
                (k as f64 + 0.5) * dz,
                j.gas[k],
                mean,
                j.count[k]
            );
        }
    }
    s
}

/// The samples of a `jet_axis.csv` (a restart into the same folder keeps
/// those before it); lines of another layout are skipped.
pub fn parse(text: &str) -> Vec<JetSample> {
    let mut out: Vec<JetSample> = Vec::new();
    for line in text.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        if v.len() != 5 {
            continue;
        }
        let (Ok(time), Ok(gas), Ok(mean), Ok(count)) = (
            v[0].parse::<f64>(),
            v[2].parse::<f64>(),
            v[3].parse::<f64>(),
            v[4].parse::<u32>(),
        ) else {
            continue;
        };
        if out.last().is_none_or(|j| (j.time - time).abs() > 1e-9) {
            out.push(JetSample {
                time,
                ..Default::default()
            });
        }
        let j = out.last_mut().expect("pushed");
        j.gas.push(gas);
        j.vz_sum.push(if count > 0 {
            mean * f64::from(count)
        } else {
            0.0
        });
        j.count.push(count);
    }
    out
}

/// The time-averaged profile of the samples at or after `from` (s): per
/// layer the mean gas velocity on the axis and the particles' mean
/// velocity (NaN where no particle was seen); `None` without samples.
pub fn average(samples: &[JetSample], from: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let used: Vec<&JetSample> = samples.iter().filter(|j| j.time >= from - 1e-9).collect();
    let n = used.first()?.gas.len();
    if used.iter().any(|j| j.gas.len() != n) {
        return None;
    }
    let gas = (0..n)
        .map(|k| used.iter().map(|j| j.gas[k]).sum::<f64>() / used.len() as f64)
        .collect();
    let particles = (0..n)
        .map(|k| {
            let c: u64 = used.iter().map(|j| u64::from(j.count[k])).sum();
            if c == 0 {
                f64::NAN
            } else {
                used.iter().map(|j| j.vz_sum[k]).sum::<f64>() / c as f64
            }
        })
        .collect();
    Some((gas, particles))
}

/// The jet's decay of an averaged profile (heights above the tip, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decay {
    /// The tube's axial gas velocity on the axis away from the jet (m/s).
    pub background: f64,
    /// The jet's largest excess over it (m/s).
    pub peak_excess: f64,
    /// Where that is (m).
    pub peak_height: f64,
    /// The excess down to half the peak (m).
    pub half_decay: Option<f64>,
    /// The excess down to a tenth of the peak: the injection depth (m).
    pub injection_depth: Option<f64>,
}

/// The first layer of the tube's upper half, where the jet has merged
/// (the background of [`decay`]): layers of height `dz` from the tip at
/// height `tip` (m), the tube's rims at `bottom` and `top`.
pub fn background_from(bottom: f64, top: f64, tip: f64, dz: f64) -> usize {
    ((0.5 * (bottom + top) - tip) / dz).ceil().max(0.0) as usize
}

/// The first height above layer `from` where `values` fall to `level`
/// (linear between layer centres of height `dz`).
fn falls_to(values: &[f64], from: usize, level: f64, dz: f64) -> Option<f64> {
    let z = |k: usize| (k as f64 + 0.5) * dz;
    (from + 1..values.len()).find_map(|k| {
        let (a, b) = (values[k - 1], values[k]);
        (b <= level).then(|| z(k - 1) + dz * (a - level) / (a - b))
    })
}

/// The decay of the averaged gas profile `gas` (layers of height `dz`
/// from the tip) against the background of the layers from
/// `background_from` on; `None` if there are no such layers or the jet
/// has no excess over it.
pub fn decay(gas: &[f64], dz: f64, background_from: usize) -> Option<Decay> {
    let upper = gas.get(background_from..).filter(|u| !u.is_empty())?;
    let background = upper.iter().sum::<f64>() / upper.len() as f64;
    let excess: Vec<f64> = gas.iter().map(|u| u - background).collect();
    let (k, &peak) = excess
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if peak <= 0.0 {
        return None;
    }
    Some(Decay {
        background,
        peak_excess: peak,
        peak_height: (k as f64 + 0.5) * dz,
        half_decay: falls_to(&excess, k, 0.5 * peak, dz),
        injection_depth: falls_to(&excess, k, 0.1 * peak, dz),
    })
}

/// The first crossing, going up, of the gas velocity down to the
/// particles' (m above the tip, linear between the layer centres); `None`
/// if the gas stays faster or a layer on the way has no particles.
pub fn crossing(gas: &[f64], particles: &[f64], dz: f64) -> Option<f64> {
    let mut prev: Option<(f64, f64)> = None;
    for (k, (g, p)) in gas.iter().zip(particles).enumerate() {
        if p.is_nan() {
            return None;
        }
        let z = (k as f64 + 0.5) * dz;
        let d = g - p;
        if d <= 0.0 {
            return Some(match prev {
                // The gas already slower at the first layer: its centre.
                None => z,
                Some((z0, d0)) => z0 + (z - z0) * d0 / (d0 - d),
            });
        }
        prev = Some((z, d));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A jet decaying as 1/z against particles accelerating linearly:
    /// the crossing where 2/z = z, at sqrt 2 (in layer units), reached
    /// by the linear interpolation to within its error on that grid.
    #[test]
    fn crossing_of_the_two_profiles() {
        let dz = 0.01;
        let z: Vec<f64> = (0..40).map(|k| (k as f64 + 0.5) * dz).collect();
        let gas: Vec<f64> = z.iter().map(|z| 2.0 * dz / z * 10.0).collect();
        let par: Vec<f64> = z.iter().map(|z| z / dz * 10.0).collect();
        let d = crossing(&gas, &par, dz).expect("crossing");
        // Exact crossing: 20 dz / z = 10 z / dz, z = sqrt(2) dz. The
        // chord between z = 0.5 and 1.5 dz of the difference (convex in
        // z) crosses zero within a fifth of a layer of it.
        assert!((d - 2f64.sqrt() * dz).abs() < 0.2 * dz, "{d}");
        // The gas never slower: no depth.
        assert_eq!(crossing(&[5.0, 4.0], &[1.0, 2.0], dz), None);
        // A layer without particles before the crossing: no depth.
        assert_eq!(crossing(&[5.0, 1.0], &[f64::NAN, 2.0], dz), None);
    }

    /// An exponential excess `e0 exp(-(z - z0) / l)` over a uniform
    /// background: the background recovered, the half-decay at
    /// `z0 + l ln 2` and the depth at `z0 + l ln 10`, to within the linear
    /// interpolation's error on layers of `l / 10` (the chord of a convex
    /// curve, at most `dz^2 / (8 l)` in height terms times the slope
    /// ratio: below a twentieth of a layer here).
    #[test]
    fn decay_of_an_exponential_jet() {
        let (dz, l, z0, e0, ub) = (0.001, 0.01, 0.0205, 3.0, 9.6);
        let gas: Vec<f64> = (0..200)
            .map(|k| {
                let z = (k as f64 + 0.5) * dz;
                // Rising to the peak over the first layers, then decaying.
                let e = if z < z0 {
                    e0 * z / z0
                } else {
                    e0 * (-(z - z0) / l).exp()
                };
                ub + e
            })
            .collect();
        let d = decay(&gas, dz, 100).expect("a jet");
        // The upper layers (from 0.1 m, eight decay lengths on) still
        // hold the tail of the excess, at most e0 e^-8 = 1e-3 m/s: the
        // background is high by its mean there, about 1e-4.
        assert!((d.background - ub).abs() < 2e-4, "{d:?}");
        assert!((d.peak_height - z0).abs() < 1e-12 && (d.peak_excess - e0).abs() < 2e-4);
        let half = d.half_decay.expect("half");
        let depth = d.injection_depth.expect("depth");
        assert!((half - (z0 + l * 2f64.ln())).abs() < 0.05 * dz, "{half}");
        assert!((depth - (z0 + l * 10f64.ln())).abs() < 0.05 * dz, "{depth}");
        // No excess over the background: no jet.
        assert_eq!(decay(&[1.0; 10], dz, 5), None);
        assert_eq!(decay(&gas, dz, 200), None);
    }

    #[test]
    fn samples_read_back_and_average() {
        let a = JetSample {
            time: 0.5,
            gas: vec![10.0, 4.0],
            vz_sum: vec![3.0, 0.0],
            count: vec![2, 0],
        };
        let b = JetSample {
            time: 0.6,
            gas: vec![8.0, 2.0],
            vz_sum: vec![2.5, 6.0],
            count: vec![1, 3],
        };
        let text = csv(&[a.clone(), b.clone()], 0.005);
        let back = parse(&text);
        assert_eq!(back.len(), 2);
        assert_eq!(back[1], b);
        assert_eq!(back[0].count, a.count);
        let (g, p) = average(&back, 0.0).expect("samples");
        assert_eq!(g, vec![9.0, 3.0]);
        // Weighted by count: (3 + 2.5) / 3 and 6 / 3.
        assert!((p[0] - 5.5 / 3.0).abs() < 1e-15 && p[1] == 2.0);
        // After 0.55 s only the second.
        assert_eq!(average(&back, 0.55).expect("one").0, vec![8.0, 2.0]);
    }
}
