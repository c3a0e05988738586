//! The coarse-graining chapter's RTD figure: the residence-time
//! distributions of runs of one apparatus at several `k` (their `rtd.csv`,
//! which counts the wetted only) on one plot, each as the fraction of its
//! wetted particles per millisecond of residence (parcels and particles
//! alike: a parcel is `k^3` particles); written as a PNG (temporary file,
//! then rename).
//!
//! `cargo run --release --example coarse_rtd_plot -- OUT.png TITLE LABEL A_rtd.csv [LABEL B_rtd.csv ...]`
//!
//! Takes under a second on 2 cores.

use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../book/fonts/DejaVuSans.ttf");

/// (bin centre in ms, fraction of the wetted per ms).
fn density(path: &str) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("bin_low"))
        .map(|l| l.split(',').map(|x| x.trim().parse::<f64>()).collect())
        .collect::<Result<_, _>>()?;
    let total: f64 = rows.iter().map(|r| r[2]).sum();
    if rows.is_empty() || total <= 0.0 {
        return Err(format!("{path}: no bins").into());
    }
    Ok(rows
        .iter()
        .map(|r| (500.0 * (r[0] + r[1]), r[2] / total / (1e3 * (r[1] - r[0]))))
        .collect())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 || !args.len().is_multiple_of(2) {
        return Err("give OUT.png TITLE and LABEL CSV pairs".into());
    }
    let out = std::path::PathBuf::from(&args[0]);
    let tmp = out.with_extension("tmp.png");
    let series = args[2..]
        .chunks(2)
        .map(|p| Ok((p[0].clone(), density(&p[1])?)))
        .collect::<Result<Vec<_>, Box<dyn std::error::Error>>>()?;
    let x_max = 100.0;
    let y_max = series
        .iter()
        .flat_map(|s| s.1.iter().filter(|p| p.0 <= x_max).map(|p| p.1))
        .fold(0.0, f64::max)
        * 1.1;
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot load the embedded font")?;
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(args[1].as_str(), ("sans-serif", 24))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
        chart
            .configure_mesh()
            .x_desc("total residence time in the spray zone (ms)")
            .y_desc("fraction of the wetted particles per ms")
            .label_style(("sans-serif", 16))
            .draw()?;
        for (i, (name, pts)) in series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied().filter(|p| p.0 <= x_max),
                    color.stroke_width(2),
                ))?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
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
    Ok(())
}
