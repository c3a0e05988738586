//! The spray study's numbers of a run beyond the residence-time
//! distribution (what a coater is judged by): the coating CV against time
//! and its decay exponent, the distributions of the cycle time, of the
//! residence per pass and of the passes per particle, the particles'
//! speed in the spray zone and the Wurster jet's injection depth
//! ([`super::jet`]); their summary entries and plots.

use serde_json::{Map, Value, json};

use super::series::Observation;
use super::{jet, study_plots};
use crate::error::SceneError;
use crate::simulation::Simulation;

/// The `q` quantile (0..1) of `v` by the nearest rank; 0 when empty.
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = ((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[k]
}

/// The exponent `a` of `cv ~ t^a` by least squares in logs over the points
/// with `t > 0` and a finite positive CV; `None` with fewer than three.
pub fn decay_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(t, c)| *t > 0.0 && c.is_finite() && *c > 0.0)
        .map(|(t, c)| (t.ln(), c.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Particles with 0, 1, 2, ... completed passes.
pub fn passes_histogram(passes: &[u32]) -> Vec<u64> {
    let top = passes.iter().copied().max().unwrap_or(0) as usize;
    let mut h = vec![0u64; top + 1];
    passes.iter().for_each(|&p| h[p as usize] += 1);
    h
}

/// The coating CV against the statistics time `t - startup` of the rows
/// in the statistics window with a recorded CV.
pub fn coating_cv_curve(rows: &[Observation], startup: f64) -> Vec<(f64, f64)> {
    rows.iter()
        .filter(|r| r.time > startup + 1e-9 && r.coating_cv.is_finite())
        .map(|r| (r.time - startup, r.coating_cv))
        .collect()
}

/// Insert the study's summary entries and draw its plots.
pub fn finish(
    sim: &Simulation,
    rows: &[Observation],
    jets: &[jet::JetSample],
    dir: &std::path::Path,
    summary: &mut Map<String, Value>,
) -> Result<(), SceneError> {
    let startup = sim.scene.scene.startup;
    let plots = sim.scene.output.plots;
    let io = |file: &'static str| {
        move |message| SceneError::Io {
            file: file.into(),
            message,
        }
    };
    let Some(s) = &sim.spray else {
        return Ok(());
    };
    let stats_time = sim.time - startup;
    if stats_time <= 0.0 {
        return Ok(());
    }
    let speeds: Vec<f64> = rows
        .iter()
        .filter(|r| r.time >= startup - 1e-9 && r.zone_speed > 0.0)
        .map(|r| r.zone_speed)
        .collect();
    if !speeds.is_empty() {
        summary.insert(
            "mean_spray_zone_speed_m_s".into(),
            json!(speeds.iter().sum::<f64>() / speeds.len() as f64),
        );
    }
    let curve = coating_cv_curve(rows, startup);
    // The decay is fitted over the second half of the window: in the first
    // passes the CV is set by how many particles have been wetted at all,
    // not by the spread of the wetted ones' coats.
    let late: Vec<(f64, f64)> = curve
        .iter()
        .copied()
        .filter(|(t, _)| *t >= 0.5 * stats_time)
        .collect();
    summary.insert("coating_cv_exponent".into(), json!(decay_exponent(&late)));
    let tr = &s.tracker;
    let passes = passes_histogram(tr.passes());
    summary.insert("passes_histogram".into(), json!(passes));
    let q = |v: &[f64]| json!([quantile(v, 0.1), quantile(v, 0.5), quantile(v, 0.9)]);
    summary.insert("pass_duration_p10_p50_p90_s".into(), q(tr.pass_durations()));
    let tube_cycles = sim.tube_trackers.first().map(|t| t.cycle_times());
    if let Some(c) = tube_cycles {
        summary.insert("tube_cycle_p10_p50_p90_s".into(), q(c));
    }
    if let (Some((dz, _)), Some((gas, par)), Some(t), Some(n)) = (
        jet::layers(sim),
        jet::average(jets, startup),
        sim.apparatus.tube(),
        sim.apparatus.nozzle(),
    ) {
        let from = jet::background_from(t.bottom, t.top, n.tip.z, dz);
        let d = jet::decay(&gas, dz, from);
        summary.insert(
            "injection_depth_m".into(),
            json!(d.and_then(|d| d.injection_depth)),
        );
        summary.insert(
            "jet_half_decay_m".into(),
            json!(d.and_then(|d| d.half_decay)),
        );
        summary.insert("jet_background_m_s".into(), json!(d.map(|d| d.background)));
        summary.insert(
            "jet_peak_excess_m_s".into(),
            json!(d.map(|d| d.peak_excess)),
        );
        summary.insert(
            "jet_gas_particle_crossing_m".into(),
            json!(jet::crossing(&gas, &par, dz)),
        );
        if plots {
            study_plots::jet_png(
                &dir.join("jet_axis.png"),
                &format!(
                    "{}: the jet on the nozzle axis, mean after {startup:.2} s",
                    sim.scene.scene.name
                ),
                dz,
                &gas,
                &par,
                d,
            )
            .map_err(io("jet_axis.png"))?;
        }
    }
    if plots {
        study_plots::coating_cv_png(
            &dir.join("coating_cv.png"),
            &format!(
                "{}: coating CV (suspension per particle)",
                sim.scene.scene.name
            ),
            &curve,
        )
        .map_err(io("coating_cv.png"))?;
        study_plots::passes_png(
            &dir.join("passes.png"),
            &sim.scene.scene.name,
            tube_cycles,
            tr.cycle_times(),
            tr.pass_durations(),
            &passes,
        )
        .map_err(io("passes.png"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_exponent_and_passes() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.1), 1.0);
        assert_eq!(quantile(&v, 0.5), 5.0);
        assert_eq!(quantile(&v, 0.9), 9.0);
        assert_eq!(quantile(&[], 0.5), 0.0);
        // cv = 3 t^-1/2 exactly: the fit returns -1/2 to round-off.
        let pts: Vec<(f64, f64)> = (1..20)
            .map(|k| {
                let t = 0.1 * f64::from(k);
                (t, 3.0 / t.sqrt())
            })
            .collect();
        let a = decay_exponent(&pts).expect("points");
        assert!((a + 0.5).abs() < 1e-12, "{a}");
        assert_eq!(decay_exponent(&pts[..2]), None);
        assert_eq!(passes_histogram(&[0, 2, 2, 1, 0, 0]), vec![3, 1, 2]);
    }
}
