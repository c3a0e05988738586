//! Redraw a run's spray-study plots from the files in its output folder
//! (`timeseries.csv`, `residence.csv`, `cycle_times.csv`,
//! `pass_durations.csv`, `jet_axis.csv`, `scene.resolved.toml`), with this
//! build's plotting: `coating_cv.png`, `passes.png` and, for a Wurster,
//! `jet_axis.png`, written as `PREFIX_coating_cv.png` and so on. For the
//! book's copies of runs made by an earlier build, and for runs whose
//! plots were switched off.
//!
//! `cargo run --release --example spray_study_plots -- RUN_DIR PREFIX`
//!
//! Takes about a second on 2 cores for the quick Wurster's folder.

use std::path::Path;

use granflow::Scene;
use granflow::apparatus::Apparatus;
use granflow::output::series::Observation;
use granflow::output::{jet, study, study_plots};

fn column(text: &str, k: usize) -> Vec<f64> {
    text.lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(k)?.trim().parse().ok())
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [dir, prefix] = args.as_slice() else {
        return Err("give RUN_DIR PREFIX".into());
    };
    let dir = Path::new(dir);
    let read = |f: &str| std::fs::read_to_string(dir.join(f));
    let scene = Scene::load(&read("scene.resolved.toml")?, "scene.resolved.toml")?;
    let name = &scene.scene.name;
    let startup = scene.scene.startup;
    let rows: Vec<Observation> = read("timeseries.csv")?
        .lines()
        .skip(1)
        .filter_map(Observation::parse)
        .collect();
    let out = |what: &str| format!("{prefix}_{what}.png");
    study_plots::coating_cv_png(
        Path::new(&out("coating_cv")),
        &format!("{name}: coating CV (suspension per particle)"),
        &study::coating_cv_curve(&rows, startup),
    )?;
    let passes: Vec<u32> = column(&read("residence.csv")?, 2)
        .iter()
        .map(|&p| p as u32)
        .collect();
    let cycles = read("cycle_times.csv")?;
    let pick = |source: &str| -> Vec<f64> {
        cycles
            .lines()
            .skip(1)
            .filter_map(|l| {
                let (s, v) = l.split_once(',')?;
                (s == source).then(|| v.trim().parse().ok())?
            })
            .collect()
    };
    let apparatus = Apparatus::build(&scene)?;
    let tube = pick("tube");
    study_plots::passes_png(
        Path::new(&out("passes")),
        name,
        apparatus.tube().map(|_| tube.as_slice()),
        &pick("spray"),
        &column(&read("pass_durations.csv")?, 0),
        &study::passes_histogram(&passes),
    )?;
    if let (Some(t), Some(n), Ok(text)) =
        (apparatus.tube(), apparatus.nozzle(), read("jet_axis.csv"))
    {
        // Layer centres at (k + 1/2) dz: the first row's height is dz / 2.
        let dz = 2.0 * column(&text, 1).first().ok_or("empty jet_axis.csv")?;
        let samples = jet::parse(&text);
        let (gas, par) = jet::average(&samples, startup).ok_or("no jet samples")?;
        let from = jet::background_from(t.bottom, t.top, n.tip.z, dz);
        let d = jet::decay(&gas, dz, from);
        study_plots::jet_png(
            Path::new(&out("jet_axis")),
            &format!("{name}: the jet on the nozzle axis, mean after {startup:.2} s"),
            dz,
            &gas,
            &par,
            d,
        )?;
        println!("{d:?}");
    }
    Ok(())
}
