//! The numbers of a heat and mass transfer run, read from its output
//! folder, as the markdown tables the heat chapter includes as printed:
//! the run's cost and stage split, the outlet and the particles at chosen
//! times, the moisture histograms' statistics, the humidity and
//! temperature against height at the last row, the balances, and the
//! constant-density projection's error from the outlet state.
//!
//! `cargo run --release --example heat_run_report -- RUN_DIR [TIMES...]`
//! (TIMES in s of the run, default 1 2 5 10 15 20 25 30; those past the
//! last row are left out).
//!
//! Takes under a second on 2 cores.

use std::collections::BTreeMap;
use std::path::Path;

use granflow::Scene;

type Error = Box<dyn std::error::Error>;

#[path = "run_files/mod.rs"]
mod run_files;

/// A CSV file of numbers with a header row (`run_files::read_table`): its
/// columns by name.
struct Table {
    path: String,
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &Path) -> Result<Self, Error> {
        let path = path.display().to_string();
        let (names, rows) = run_files::read_table(&path)?;
        Ok(Self { path, names, rows })
    }

    /// The index of column `name` (`run_files::column`: the error names
    /// the file).
    fn col(&self, name: &str) -> Result<usize, Error> {
        run_files::column(&self.names, name, &self.path)
    }

    /// The row whose first column (the time) is nearest `t`.
    fn at(&self, t: f64) -> &[f64] {
        self.rows
            .iter()
            .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }
}

/// Moist air's volume per kg of dry air at fixed pressure goes as
/// `T (1 + 1.607858 Y)` (ideal gas; 1.607858 = M_air / M_water).
fn moist_volume(t: f64, y: f64) -> f64 {
    t * (1.0 + 1.607858 * y)
}

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().collect();
    let dir = Path::new(args.get(1).ok_or("give RUN_DIR")?);
    let times: Vec<f64> = if args.len() > 2 {
        args[2..]
            .iter()
            .map(|a| a.parse::<f64>())
            .collect::<Result<_, _>>()?
    } else {
        vec![1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]
    };
    let scene = Scene::from_file(&dir.join("scene.resolved.toml"))?;
    let summary_path = dir.join("summary.json");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&summary_path)
            .map_err(|e| format!("{}: {e}", summary_path.display()))?,
    )?;
    let series = Table::read(&dir.join("heat_series.csv"))?;
    let last = series.rows.last().ok_or("heat_series.csv has no rows")?;
    let t_end = last[0];
    let (t_in, y_in) = (scene.gas.temperature, scene.heat.humidity);

    println!(
        "Run `{}` ({} particles), read from its output folder at t = {t_end:.3} s.\n",
        scene.scene.name, scene.particles.count
    );

    // Cost and stage split.
    let stages = summary["stage_wall_s"]
        .as_object()
        .ok_or("no stage_wall_s")?;
    let total: f64 = stages.values().filter_map(|v| v.as_f64()).sum();
    println!("| stage | wall s | share |\n|---|---:|---:|");
    let mut sorted: Vec<(&String, f64)> = stages
        .iter()
        .filter_map(|(k, v)| v.as_f64().map(|s| (k, s)))
        .collect();
    sorted.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (k, s) in sorted {
        println!("| {k} | {s:.0} | {:.1} % |", 100.0 * s / total);
    }
    println!(
        "| all stages | {total:.0} | {:.0} s per simulated s; {:.2e} particle-steps/s |\n",
        total / t_end,
        summary["particle_steps_per_s"].as_f64().unwrap_or(f64::NAN)
    );

    // The outlet and the particles over time.
    let c = |n: &str| series.col(n);
    let (ct, cy, ce, cl, cm, cp) = (
        c("outlet_temperature_k")?,
        c("outlet_humidity_kg_kg")?,
        c("evaporation_kg_s")?,
        c("liquid_on_particles_kg")?,
        c("mean_moisture_kg_kg")?,
        c("mean_particle_temperature_k")?,
    );
    println!(
        "| t (s) | outlet T (°C) | outlet Y (kg/kg) | evaporation (kg/s) | liquid on the particles (mg) | mean moisture (kg/kg) | mean particle T (°C) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    let mut shown: Vec<f64> = times
        .iter()
        .copied()
        .filter(|&t| t <= t_end + 1e-9)
        .collect();
    if shown.last().is_none_or(|&t| t < t_end - 1e-9) {
        shown.push(t_end);
    }
    for &t in &shown {
        let r = series.at(t);
        println!(
            "| {:.2} | {:.2} | {:.5} | {:.3e} | {:.3} | {:.3e} | {:.2} |",
            r[0],
            r[ct] - 273.15,
            r[cy],
            r[ce],
            1e6 * r[cl],
            r[cm],
            r[cp] - 273.15
        );
    }
    println!();

    // Moisture histograms: statistics from the bin centres.
    let hist = Table::read(&dir.join("moisture.csv"))?;
    let mut by_time: BTreeMap<u64, Vec<&Vec<f64>>> = BTreeMap::new();
    for r in &hist.rows {
        by_time.entry(r[0].to_bits()).or_default().push(r);
    }
    if !by_time.is_empty() {
        println!(
            "| moisture at t (s) | mean (kg/kg) | standard deviation | CV | largest bin's top (kg/kg) | particles in the lowest bin |"
        );
        println!("|---:|---:|---:|---:|---:|---:|");
        let mut keys: Vec<_> = by_time.keys().copied().collect();
        keys.sort_by(|a, b| f64::from_bits(*a).total_cmp(&f64::from_bits(*b)));
        for k in keys {
            let rows = &by_time[&k];
            let n: f64 = rows.iter().map(|r| r[3]).sum();
            let mid = |r: &Vec<f64>| 0.5 * (r[1] + r[2]);
            let mean = rows.iter().map(|r| mid(r) * r[3]).sum::<f64>() / n;
            let var = rows
                .iter()
                .map(|r| (mid(r) - mean).powi(2) * r[3])
                .sum::<f64>()
                / n;
            let top = rows
                .iter()
                .filter(|r| r[3] > 0.0)
                .map(|r| r[2])
                .fold(0.0, f64::max);
            println!(
                "| {:.1} | {mean:.3e} | {:.3e} | {:.3} | {top:.3e} | {:.0} |",
                f64::from_bits(k),
                var.sqrt(),
                var.sqrt() / mean,
                rows[0][3]
            );
        }
        println!();
    }

    // Humidity and temperature against height at the last row.
    let profile = Table::read(&dir.join("humidity_height_time.csv"))?;
    let (pz, py, pt) = (
        profile.col("z_m")?,
        profile.col("humidity_kg_kg")?,
        profile.col("temperature_k")?,
    );
    let t_last = profile.rows.iter().map(|r| r[0]).fold(f64::MIN, f64::max);
    let layers: Vec<&Vec<f64>> = profile.rows.iter().filter(|r| r[0] == t_last).collect();
    // Every layer of the lowest 16 (the bed), then about 8 more above.
    let every = layers.len().saturating_sub(16).div_ceil(8).max(1);
    println!("| height z (m) at t = {t_last:.2} s | Y (kg/kg) | T (°C) |\n|---:|---:|---:|");
    for (k, r) in layers.iter().enumerate() {
        if k < 16 || (k - 16) % every == every - 1 || k + 1 == layers.len() {
            println!("| {:.4} | {:.5} | {:.2} |", r[pz], r[py], r[pt] - 273.15);
        }
    }
    println!();

    // Balances.
    let (cw, cen) = (c("water_balance_residual")?, c("energy_balance_residual")?);
    let worst = |col: usize| {
        series
            .rows
            .iter()
            .max_by(|a, b| a[col].abs().total_cmp(&b[col].abs()))
            .map_or((f64::NAN, f64::NAN), |r| (r[col], r[0]))
    };
    let (ww, wwt) = worst(cw);
    let (we, wet) = worst(cen);
    // The liquid's change over the last 5 s (or what there is) against the
    // water deposited in it: how far the films are from equilibrium.
    let before = series.at(t_end - 5.0);
    let liquid_rate = (last[cl] - before[cl]) / (t_end - before[0]).max(1e-300);
    println!("| balance | value |\n|---|---:|");
    println!("| water residual, worst row (of the contents) | {ww:.2e} at {wwt:.4} s |");
    println!("| water residual, last row | {:.2e} |", last[cw]);
    println!("| energy residual, worst row | {we:.2e} at {wet:.4} s |");
    println!("| energy residual, last row | {:.2e} |", last[cen]);
    for (label, key) in [
        ("suspension sprayed (kg)", "liquid_sprayed_kg"),
        ("deposited (kg)", "liquid_deposited_kg"),
        ("overspray (kg)", "liquid_overspray_kg"),
    ] {
        println!(
            "| {label} | {:.4e} |",
            summary[key].as_f64().unwrap_or(f64::NAN)
        );
    }
    println!(
        "| liquid on the particles' change over the last {:.1} s (kg/s) | {liquid_rate:.3e} |",
        t_end - before[0]
    );
    println!("| evaporation at the last row (kg/s) | {:.3e} |", last[ce]);
    // The constant-density projection passes the inlet's volume flow to
    // the outlet; the ideal gas would leave with T (1 + 1.608 Y) of it.
    println!(
        "| outlet volume flow of the ideal gas over the projection's, minus 1 | {:.2} % |\n",
        100.0 * (moist_volume(last[ct], last[cy]) / moist_volume(t_in, y_in) - 1.0)
    );
    Ok(())
}
