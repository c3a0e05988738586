//! The outputs of scenes with several zones or tubes: `zones.csv` (the
//! residence-time distribution of the spray zones' union and of every
//! probe, each over its own statistics time), `rtd_zones.png` (them on one
//! figure), and each zone's and tube's numbers in `summary.json` (`zones`,
//! `tubes`).

use std::fmt::Write;
use std::path::Path;

use granflow_spray::ResidenceTracker;
use granflow_spray::stats::residence_distribution;
use plotters::prelude::*;
use serde_json::{Map, Value, json};

use super::study::quantile;
use crate::error::SceneError;
use crate::simulation::Simulation;

fn mean_of(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// One zone's residence numbers.
fn zone_entry(name: &str, deposit: bool, t: &ResidenceTracker, stats_time: f64) -> Value {
    let times = t.total_times();
    let wet: Vec<f64> = times.iter().copied().filter(|x| *x > 0.0).collect();
    let q = |v: &[f64]| json!([quantile(v, 0.1), quantile(v, 0.5), quantile(v, 0.9)]);
    let passes: f64 = t.passes().iter().map(|&p| f64::from(p)).sum();
    json!({
        "name": name,
        "deposit": deposit,
        "unwetted_fraction": 1.0 - wet.len() as f64 / times.len().max(1) as f64,
        "mean_residence_s": mean_of(&wet),
        "mean_fraction_of_time": mean_of(times) / stats_time.max(f64::MIN_POSITIVE),
        "mean_passes": passes / times.len().max(1) as f64,
        "pass_duration_p10_p50_p90_s": q(t.pass_durations()),
        "cycle_p10_p50_p90_s": q(t.cycle_times()),
    })
}

/// Write `zones.csv` and `rtd_zones.png`, and add `zones` and `tubes` to
/// the summary, for a scene with probes or more than one tube (nothing
/// for the paper's two scenes: their files stay as they are).
pub fn finish(
    sim: &Simulation,
    dir: &Path,
    stats_time: f64,
    cycles: &mut String,
    summary: &mut Map<String, Value>,
) -> Result<(), SceneError> {
    for (t, tube) in sim.tube_trackers.iter().zip(&sim.apparatus.tubes).skip(1) {
        for v in t.cycle_times() {
            let _ = writeln!(cycles, "tube:{},{v:.6}", tube.name);
        }
    }
    if sim.tube_trackers.len() > 1 {
        let tubes: Vec<Value> = sim
            .tube_trackers
            .iter()
            .zip(&sim.apparatus.tubes)
            .map(|(t, tube)| {
                let through = t.total_times().iter().filter(|&&x| x > 0.0).count();
                json!({
                    "name": tube.name,
                    "centre_m": [tube.centre.0, tube.centre.1],
                    "entries": t.cycle_times().len() + through,
                    "median_cycle_s": quantile(t.cycle_times(), 0.5),
                    "fraction_through_tube": through as f64 / t.total_times().len().max(1) as f64,
                })
            })
            .collect();
        summary.insert("tubes".into(), Value::Array(tubes));
    }
    if sim.probes.is_empty() || stats_time <= 0.0 {
        return Ok(());
    }
    // Each zone over its own statistics: the spray zones' from the
    // start-up, a probe's from its start (a restart may add probes).
    let mut zones: Vec<(String, bool, &ResidenceTracker, f64)> = Vec::new();
    if let Some(s) = &sim.spray {
        zones.push(("spray zones".into(), true, &s.tracker, stats_time));
    }
    for p in &sim.probes {
        let t = sim.time - p.start;
        if t > 0.0 {
            zones.push((p.name.clone(), false, &p.tracker, t));
        }
    }
    let bins = sim.scene.output.rtd_bins;
    let mut csv = String::from(
        "# residence-time distributions, each over its zone's statistics time\nzone,statistics_s,bin_low_s,bin_high_s,particles\n",
    );
    let mut curves = Vec::new();
    let mut entries = Vec::new();
    for (name, deposit, t, time) in &zones {
        let rtd = residence_distribution(t.total_times(), *time, bins)
            .map_err(|e| SceneError::physics("residence distribution", e))?;
        let h = &rtd.histogram;
        for (k, c) in h.counts().iter().enumerate() {
            let lo = h.centre(k) - 0.5 * h.width();
            let _ = writeln!(csv, "{name},{time:.4},{lo:.6},{:.6},{c}", lo + h.width());
        }
        curves.push((name.clone(), h.width(), h.counts().to_vec()));
        let mut e = zone_entry(name, *deposit, t, *time);
        e["statistics_s"] = json!(time);
        entries.push(e);
    }
    super::write_file(dir, "zones.csv", csv.as_bytes())?;
    summary.insert("zones".into(), Value::Array(entries));
    if sim.scene.output.plots {
        rtd_lines_png(
            &dir.join("rtd_zones.png"),
            &format!("{}: residence time in each zone", sim.scene.scene.name),
            &curves,
        )
        .map_err(|e| SceneError::Io {
            file: "rtd_zones.png".into(),
            message: e,
        })?;
    }
    Ok(())
}

/// The zones' distributions as lines (number of particles against total
/// residence time, ms), one colour each; through a temporary file.
pub fn rtd_lines_png(
    path: &Path,
    title: &str,
    curves: &[(String, f64, Vec<u64>)],
) -> Result<(), String> {
    super::plot::font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        // The first bin holds the unwetted particles: the lines start at
        // the second, so that the scale shows the wetted ones.
        let top = curves
            .iter()
            .flat_map(|c| c.2.iter().skip(1).copied())
            .max()
            .unwrap_or(1)
            .max(1) as f64
            * 1.1;
        let x_max = curves
            .iter()
            .map(|c| c.1 * c.2.len() as f64 * 1e3)
            .fold(1e-3, f64::max);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max, 0.0..top)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("total residence time in the zone (ms)")
            .y_desc("particles per bin (the unwetted bin left out)")
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (name, w, counts)) in curves.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let pts: Vec<(f64, f64)> = counts
                .iter()
                .enumerate()
                .skip(1)
                .map(|(j, &c)| ((j as f64 + 0.5) * w * 1e3, c as f64))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
        }
        super::plot::legend(&mut chart)?;
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}
