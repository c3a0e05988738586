//! The coupling chapter's plot: the fluidization curve (bed pressure drop
//! over weight per area against superficial velocity) of the
//! `fluidization-curve` case, read from `granflow verify --json` lines on
//! standard input, with Ergun's fixed-bed line at the bed's porosity and
//! Wen-Yu's u_mf marked; a PNG (temporary file, then rename).
//!
//! `granflow verify fluidization-curve --json | cargo run --release --example fluidization_plot -- OUT.png`
//!
//! Takes under a second on 2 cores for the plot; the `granflow verify`
//! it reads prints its own cost per case.

use granflow_drag::correlations::{
    Suspension, ergun_pressure_gradient, minimum_fluidization_wen_yu,
};
use plotters::prelude::*;
use std::io::Read;

const FONT: &[u8] = include_bytes!("../book/fonts/DejaVuSans.ttf");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "fluidization.png".into()),
    );
    let tmp = out.with_extension("tmp.png");
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text)?;
    let mut curve = Vec::new();
    let mut porosity = 0.45;
    for line in text.lines().filter(|l| l.starts_with('{')) {
        let v: serde_json::Value = serde_json::from_str(line)?;
        if v["case"] != "fluidization-curve" {
            continue;
        }
        if let Some(c) = v["params"]["curve_u_dp_over_weight"].as_str() {
            curve = c
                .split_whitespace()
                .filter_map(|p| {
                    let (u, y) = p.split_once(':')?;
                    Some((u.parse::<f64>().ok()?, y.parse::<f64>().ok()?))
                })
                .collect();
            porosity = v["params"]["bed_porosity"].as_f64().unwrap_or(porosity);
        }
    }
    if curve.is_empty() {
        return Err("no fluidization-curve line on standard input".into());
    }
    let s = Suspension {
        diameter: 3e-3,
        particle_density: 1500.0,
        gas_density: 1.0134,
        viscosity: 2.08e-5,
        gravity: 9.81,
    };
    let umf = minimum_fluidization_wen_yu(&s)?;
    // Ergun's line in units of the weight per area: the bed height cancels
    // (weight/area = (1 - eps)(rho_p - rho_g) g H).
    let w_per_h = (1.0 - porosity) * (1500.0 - 1.0134) * 9.81;
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot load the embedded font")?;
    {
        let root = BitMapBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "fluidization curve: 2,000 of the paper's particles, air 75 C",
                ("sans-serif", 22),
            )
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0f64..3.0f64, 0.0f64..1.6f64)?;
        chart
            .configure_mesh()
            .x_desc("superficial velocity (m/s)")
            .y_desc("bed pressure drop / (weight / area)")
            .label_style(("sans-serif", 16))
            .draw()?;
        let ergun: Vec<(f64, f64)> = (0..=60)
            .map(|k| k as f64 * 0.05)
            .map(|u| (u, ergun_pressure_gradient(&s, porosity, u) / w_per_h))
            .filter(|p| p.1 <= 1.6)
            .collect();
        chart
            .draw_series(LineSeries::new(ergun, BLUE.stroke_width(2)))?
            .label(format!("Ergun at eps = {porosity:.3}"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 1.0), (3.0, 1.0)],
                BLACK.stroke_width(1),
            ))?
            .label("bed weight")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
        chart
            .draw_series(LineSeries::new(
                vec![(umf, 0.0), (umf, 1.6)],
                GREEN.stroke_width(2),
            ))?
            .label(format!("u_mf Wen-Yu = {umf:.2} m/s"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN.stroke_width(2)));
        chart
            .draw_series(LineSeries::new(curve.clone(), RED.stroke_width(2)))?
            .label("granflow DEM-CFD")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
        chart.draw_series(curve.iter().map(|p| Circle::new(*p, 4, RED.filled())))?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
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
