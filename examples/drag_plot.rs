//! The drag chapter's plot: beta against eps for every law at the annulus
//! (4 m/s) and draft-tube (11 m/s) slip of the paper's particles in 75 deg C
//! air, written as a PNG (temporary file, then rename).
//!
//! `cargo run --release --example drag_plot -- book/src/generated/drag_beta.png`
//!
//! Takes well under a second on 2 cores.

use granflow_drag::{DragLaw, Slip};
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../book/fonts/DejaVuSans.ttf");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "drag_beta.png".to_string());
    let out = std::path::PathBuf::from(out);
    let tmp = out.with_extension("tmp.png");
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot load the embedded font")?;
    {
        let root = BitMapBackend::new(&tmp, (1400, 560)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 2));
        for (panel, slip) in panels.iter().zip([4.0, 11.0]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("d = 3 mm, 1500 kg/m3, air 75 C, slip {slip} m/s"),
                    ("sans-serif", 22),
                )
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(75)
                .build_cartesian_2d(0.35f64..1.0f64, (1.0f64..1.0e5f64).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("gas fraction eps")
                .y_desc("beta (kg m-3 s-1)")
                .label_style(("sans-serif", 16))
                .draw()?;
            for (i, law) in DragLaw::ALL.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                let pts: Vec<(f64, f64)> = (0..=650)
                    .map(|k| 0.35 + 0.649 * k as f64 / 650.0)
                    .filter(|e| *e >= law.eps_min())
                    .map(|eps| {
                        let s = Slip {
                            eps,
                            slip,
                            diameter: 3e-3,
                            density: 1.0139,
                            viscosity: 2.0656e-5,
                        };
                        (eps, law.beta(&s))
                    })
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
                    .label(law.name())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
    }
    std::fs::rename(&tmp, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}
