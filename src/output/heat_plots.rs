//! The heat run's plots: the particle moisture distribution at the
//! histogram times (as the seed paper's Fig. 7) and the gas humidity
//! against height and time (as its Fig. 8, a heat map).

use std::path::Path;

use plotters::prelude::*;

use super::plot::{font, legend};

/// Lines of particle counts against moisture content, one per time.
pub fn moisture_png(
    path: &Path,
    title: &str,
    hi: f64,
    curves: &[(f64, Vec<usize>)],
) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let top = curves
            .iter()
            .flat_map(|c| c.1.iter().copied())
            .max()
            .unwrap_or(1)
            .max(1) as f64
            * 1.1;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..hi * 100.0, 0.0..top)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("moisture content (% of dry mass)")
            .y_desc("number of particles")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (t, h)) in curves.iter().enumerate() {
            let w = hi * 100.0 / h.len() as f64;
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    h.iter()
                        .enumerate()
                        .map(|(b, &c)| ((b as f64 + 0.5) * w, c as f64)),
                    colour.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(format!("{t} s"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        legend(&mut chart)?;
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}

/// A heat map of `values[t][layer]` against time (x) and height (y).
pub fn height_time_png(
    path: &Path,
    title: &str,
    label: &str,
    times: &[f64],
    z: &[f64],
    values: &[Vec<f64>],
) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let t_max = times.last().copied().unwrap_or(1.0).max(1e-6);
        let dz = if z.len() > 1 { z[1] - z[0] } else { 1.0 };
        let z_max = z.last().copied().unwrap_or(1.0) + 0.5 * dz;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{title} ({label}: {lo:.4} blue to {hi:.4} red)"),
                ("sans-serif", 20),
            )
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_max, 0.0..z_max)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("height (m)")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, row) in values.iter().enumerate() {
            let t0 = if k == 0 { 0.0 } else { times[k - 1] };
            let t1 = times[k];
            chart
                .draw_series(row.iter().enumerate().filter(|(_, v)| v.is_finite()).map(
                    |(j, &v)| {
                        let f = ((v - lo) / span).clamp(0.0, 1.0);
                        let c = HSLColor(0.66 * (1.0 - f), 0.9, 0.5);
                        Rectangle::new([(t0, z[j] - 0.5 * dz), (t1, z[j] + 0.5 * dz)], c.filled())
                    },
                ))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}
