//! The gas chapter's plot: error against cost (wall seconds) of the
//! `poiseuille` and `scalar-advection-diffusion` sweeps, from the JSON lines
//! of `granflow verify poiseuille scalar-advection-diffusion --sweep --json`
//! on standard input, written as a PNG (temporary file, then rename).
//!
//! `granflow verify poiseuille scalar-advection-diffusion --sweep --json | cargo run --release --example gas_sweep_plot -- OUT.png`
//!
//! Takes under a second on 2 cores for the plot; the `granflow verify`
//! it reads prints its own cost per case.

use plotters::prelude::*;
use std::io::Read;

const FONT: &[u8] = include_bytes!("../book/fonts/DejaVuSans.ttf");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "gas_sweep.png".to_string()),
    );
    let tmp = out.with_extension("tmp.png");
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text)?;
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for line in text.lines().filter(|l| l.starts_with('{')) {
        let v: serde_json::Value = serde_json::from_str(line)?;
        let q = v["quantity"].as_str().unwrap_or("");
        if !q.starts_with("max_error") {
            continue;
        }
        let case = v["case"].as_str().unwrap_or("").to_string();
        let (cost, err) = (
            v["wall_s"].as_f64().unwrap_or(f64::NAN),
            v["value"].as_f64().unwrap_or(f64::NAN),
        );
        match series.iter_mut().find(|s| s.0 == case) {
            Some(s) => s.1.push((cost.max(1e-4), err)),
            None => series.push((case, vec![(cost.max(1e-4), err)])),
        }
    }
    if series.is_empty() {
        return Err("no sweep lines on standard input".into());
    }
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot load the embedded font")?;
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("granflow-gas: error against cost", ("sans-serif", 24))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(
                (1e-4f64..100.0f64).log_scale(),
                (1e-6f64..1.0f64).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("wall time of the run (s)")
            .y_desc("max error (of u_max / of the peak)")
            .label_style(("sans-serif", 16))
            .draw()?;
        for (i, (name, pts)) in series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled())))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    std::fs::rename(&tmp, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}
