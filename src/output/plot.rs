//! PNG plots of a run (plotters, with an embedded font: no system font
//! library): the residence-time distribution as the paper's Figs. 5 and 6
//! (number of particles against total residence time in the spray zone),
//! and the time series.

use std::path::Path;

use plotters::prelude::*;

use super::series::Observation;

const FONT: &[u8] = include_bytes!("../../book/fonts/DejaVuSans.ttf");

pub(crate) fn font() -> Result<(), String> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot load the embedded font".to_string())
}

/// The legend box of a chart with labelled series, in the plots' style.
pub(crate) fn legend<'a, DB, CT>(chart: &mut ChartContext<'a, DB, CT>) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())
}

/// Bars of `counts` over bins of `width` starting at 0 (times in s, shown
/// in ms), with the unwetted count noted; written to `path` through a
/// temporary file.
pub fn rtd_png(
    path: &Path,
    title: &str,
    width: f64,
    counts: &[u64],
    unwetted: usize,
    total: usize,
) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
        let x_max = (width * counts.len() as f64 * 1e3).max(1e-3);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max, 0.0..top)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("total residence time in the spray zone (ms)")
            .y_desc("number of particles")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &c)| {
                let x0 = k as f64 * width * 1e3;
                Rectangle::new(
                    [(x0, 0.0), (x0 + width * 1e3, c as f64)],
                    BLUE.mix(0.7).filled(),
                )
            }))
            .map_err(|e| e.to_string())?;
        let note = format!(
            "{unwetted} of {total} particles ({:.1} %) never in the zone",
            100.0 * unwetted as f64 / total.max(1) as f64
        );
        root.draw(&Text::new(note, (400, 60), ("sans-serif", 16)))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}

/// Four panels over time: pressure drop over weight, bed height, particles
/// in the spray zone and in the tube, tube solids flux.
pub fn series_png(path: &Path, title: &str, rows: &[Observation]) -> Result<(), String> {
    font()?;
    let tmp = path.with_extension("tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (1000, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let panels = root.split_evenly((2, 2));
        let t_max = rows.last().map_or(1.0, |r| r.time).max(1e-6);
        type Pick = fn(&Observation) -> f64;
        let specs: [(&str, Pick); 4] = [
            ("pressure drop / (weight / area)", |r| r.dp_over_weight),
            ("bed height (m)", |r| r.bed_height),
            ("particles in the spray zone", |r| r.in_spray_zone as f64),
            ("solids flux up the tube (kg/s)", |r| r.tube_flux),
        ];
        for (area, (label, pick)) in panels.iter().zip(specs) {
            let ys: Vec<f64> = rows.iter().map(pick).collect();
            let lo = ys.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
            let hi = ys
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .max(lo + 1e-9);
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..t_max, lo..hi * 1.05)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc(label)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(LineSeries::new(
                    rows.iter().zip(&ys).map(|(r, y)| (r.time, *y)),
                    RED.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}
