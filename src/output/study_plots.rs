//! The spray study's plots: the coating CV against time (log-log, with
//! the `t^-1/2` of independent passes for reference), the cycle-time,
//! per-pass and passes-per-particle distributions, and the jet on the
//! nozzle axis with the injection depth.

use std::path::Path;

use granflow_spray::stats::Histogram;
use plotters::prelude::*;

use super::plot::{font, legend};

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The coating CV against the statistics time, log-log, with a `t^-1/2`
/// line through the last point.
pub fn coating_cv_png(path: &Path, title: &str, curve: &[(f64, f64)]) -> Result<(), String> {
    font()?;
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .copied()
        .filter(|(t, c)| *t > 0.0 && *c > 0.0 && c.is_finite())
        .collect();
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (t0, t1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        let (c0, c1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
        let (t0, t1) = if pts.is_empty() {
            (1e-2, 1.0)
        } else {
            (t0, t1.max(t0 * 1.01))
        };
        let (c0, c1) = if pts.is_empty() {
            (0.1, 10.0)
        } else {
            (c0 * 0.8, c1 * 1.25)
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d((t0..t1).log_scale(), (c0..c1).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time since the statistics start (s)")
            .y_desc("CV of the suspension per particle")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), RED.stroke_width(2)))
            .map_err(err)?
            .label("granflow")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        if let Some(&(tl, cl)) = pts.last() {
            let line: Vec<(f64, f64)> = (0..=40)
                .map(|k| {
                    let t = t0 * (t1 / t0).powf(f64::from(k) / 40.0);
                    (t, cl * (tl / t).sqrt())
                })
                .filter(|p| p.1 >= c0 && p.1 <= c1)
                .collect();
            chart
                .draw_series(LineSeries::new(line, BLACK.stroke_width(1)))
                .map_err(err)?
                .label("t^-1/2 through the last point")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
        legend(&mut chart)?;
        root.present().map_err(err)?;
    }
    std::fs::rename(&tmp, path).map_err(err)
}

/// Bars of a histogram of `values` scaled by `unit` into `area`.
fn histogram(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    values: &[f64],
    unit: f64,
    x_desc: &str,
) -> Result<(), String> {
    let bins = 40usize;
    let hi = values.iter().copied().fold(0.0f64, f64::max) * unit;
    let hi = if hi > 0.0 { hi * (1.0 + 1e-9) } else { 1.0 };
    // The spray crate's histogram: the top edge lies just above the
    // largest value, so every value falls in a bin.
    let mut h = Histogram::new(0.0, hi, bins).map_err(err)?;
    values.iter().for_each(|v| h.add(v * unit));
    let (w, counts) = (h.width(), h.counts());
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..hi, 0.0..top)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("count")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x0 = k as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, c as f64)], BLUE.mix(0.7).filled())
        }))
        .map_err(err)?;
    Ok(())
}

/// Panels of the cycle times (the draft tube's for a Wurster, `None`
/// without a tube; the spray zone's), the residence per pass and the
/// passes per particle.
pub fn passes_png(
    path: &Path,
    title: &str,
    tube_cycles: Option<&[f64]>,
    spray_cycles: &[f64],
    pass_durations: &[f64],
    passes: &[u64],
) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let size = if tube_cycles.is_some() {
            (1000, 800)
        } else {
            (1400, 450)
        };
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
        let panels = if tube_cycles.is_some() {
            root.split_evenly((2, 2))
        } else {
            root.split_evenly((1, 3))
        };
        let mut k = 0;
        if let Some(c) = tube_cycles {
            histogram(
                &panels[0],
                c,
                1.0,
                "time between entries into the draft tube (s)",
            )?;
            k = 1;
        }
        histogram(
            &panels[k],
            spray_cycles,
            1.0,
            "time between entries into the spray zone (s)",
        )?;
        histogram(
            &panels[k + 1],
            pass_durations,
            1e3,
            "residence per pass in the spray zone (ms)",
        )?;
        let top = passes.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
        let n = passes.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&panels[k + 2])
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5..n - 0.5, 0.0..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("passes through the spray zone")
            .y_desc("particles")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(passes.iter().enumerate().map(|(k, &c)| {
                let x = k as f64;
                Rectangle::new(
                    [(x - 0.4, 0.0), (x + 0.4, c as f64)],
                    BLUE.mix(0.7).filled(),
                )
            }))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    std::fs::rename(&tmp, path).map_err(err)
}

/// The gas's axial velocity on the axis and the particles' mean against
/// the height above the nozzle tip, the tube's background and the
/// injection depth marked.
pub fn jet_png(
    path: &Path,
    title: &str,
    dz: f64,
    gas: &[f64],
    particles: &[f64],
    decay: Option<super::jet::Decay>,
) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let finite = gas
            .iter()
            .chain(particles)
            .copied()
            .filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let h = gas.len() as f64 * dz * 1e3;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..h.max(1e-3), lo * 1.05..(hi * 1.05).max(lo + 1e-6))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("height above the nozzle tip (mm)")
            .y_desc("axial velocity (m/s)")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        let z = |k: usize| (k as f64 + 0.5) * dz * 1e3;
        chart
            .draw_series(LineSeries::new(
                gas.iter().enumerate().map(|(k, &v)| (z(k), v)),
                RED.stroke_width(2),
            ))
            .map_err(err)?
            .label("gas on the axis")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .draw_series(LineSeries::new(
                particles
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(k, &v)| (z(k), v)),
                BLUE.stroke_width(2),
            ))
            .map_err(err)?
            .label("particles in the bore (mean)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        if let Some(d) = decay {
            chart
                .draw_series(LineSeries::new(
                    [(0.0, d.background), (h, d.background)],
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(err)?
                .label(format!("tube's gas on the axis {:.2} m/s", d.background))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
            if let Some(z) = d.injection_depth {
                let z = z * 1e3;
                chart
                    .draw_series(LineSeries::new(
                        [(z, lo * 1.05), (z, hi * 1.05)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(err)?
                    .label(format!("injection depth {z:.1} mm (excess down to 10 %)"))
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            }
        }
        legend(&mut chart)?;
        root.present().map_err(err)?;
    }
    std::fs::rename(&tmp, path).map_err(err)
}
