//! The Wurster jet along the nozzle's axis, for the injection depth (the
//! paper's "about 45 mm"): per gas cell layer from the nozzle tip to the
//! draft tube's top, the gas's axial velocity on the axis and the mean
//! axial velocity of the particles in the tube's bore (radius below the
//! tube's inner radius, the gap under the tube included), sampled at every
//! time-series row into `jet_axis.csv`.
//!
//! The injection depth is read from the profiles averaged over the
//! statistics window (after `scene.startup`): the height above the tip
//! where the time-averaged gas velocity on the axis has fallen to the
//! particles' time-averaged mean velocity at that height (linear between
//! layer centres). Above it the particles are no longer driven by the
//! jet's excess momentum, only carried by the tube's gas. The particle
//! mean is over the bore's cross-section, so it is lower than what the
//! particles on the axis reach; the depth it gives is an upper bound of
//! the depth a centre-line particle mean would give.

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
    let t = sim.apparatus.tube?;
    let g = sim.gas()?;
    let dz = g.mesh().h()[2];
    let tip = sim.apparatus.nozzle.tip.z;
    let n = ((t.top - tip) / dz).ceil();
    (n >= 1.0).then_some((dz, n as usize))
}

/// The profile now; `None` without a draft tube or gas.
pub fn sample(sim: &Simulation) -> Option<JetSample> {
    let (dz, n) = layers(sim)?;
    let t = sim.apparatus.tube?;
    let g = sim.gas()?;
    let tip = sim.apparatus.nozzle.tip;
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

/// The injection depth (m above the tip) of an averaged profile with layer
/// height `dz`: the first crossing, going up, of the gas velocity down to
/// the particles' (linear between the layer centres); `None` if the gas
/// stays faster or a layer on the way has no particles.
pub fn injection_depth(gas: &[f64], particles: &[f64], dz: f64) -> Option<f64> {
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
    fn depth_is_the_crossing_of_the_two_profiles() {
        let dz = 0.01;
        let z: Vec<f64> = (0..40).map(|k| (k as f64 + 0.5) * dz).collect();
        let gas: Vec<f64> = z.iter().map(|z| 2.0 * dz / z * 10.0).collect();
        let par: Vec<f64> = z.iter().map(|z| z / dz * 10.0).collect();
        let d = injection_depth(&gas, &par, dz).expect("crossing");
        // Exact crossing: 20 dz / z = 10 z / dz, z = sqrt(2) dz. The
        // chord between z = 0.5 and 1.5 dz of the difference (convex in
        // z) crosses zero within a fifth of a layer of it.
        assert!((d - 2f64.sqrt() * dz).abs() < 0.2 * dz, "{d}");
        // The gas never slower: no depth.
        assert_eq!(injection_depth(&[5.0, 4.0], &[1.0, 2.0], dz), None);
        // A layer without particles before the crossing: no depth.
        assert_eq!(injection_depth(&[5.0, 1.0], &[f64::NAN, 2.0], dz), None);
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
