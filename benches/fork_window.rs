//! What a sensitivity variant does over a window of a developed run: the
//! statistics of the window alone, from the output folders of a run at the
//! window's start and at its end (`granflow run VARIANT --restart CKPT
//! --fork --duration T`), as one markdown column per variant.
//!
//! A full-scale run's totals (RTD, coating CV) need the whole 5 s; what
//! sets them is per pass: how long a pass lasts (the RTD's first peak is
//! the single passes' mode), how much one pass deposits and how evenly, how
//! many passes there are a second, how fast the particles cross the zone.
//! A fork of a few tenths of a second from the developed state measures
//! those, against the base's own window from the same state; two
//! consecutive base windows give the window-to-window scatter that a
//! difference must exceed.
//!
//! The window: the passes in `pass_durations.csv` past the start folder's
//! count (the list is appended as passes end and restored by a restart),
//! the per-particle differences of `residence.csv`, and the `timeseries.csv`
//! rows after the start's coupled time.
//!
//! `cargo bench --bench fork_window -- LABEL START_DIR END_DIR [LABEL START_DIR END_DIR ...]`

use granflow::output::study::quantile;
use granflow_spray::stats::Histogram;
use serde_json::Value;
use std::error::Error;

#[path = "../examples/run_files/mod.rs"]
mod run_files;
use run_files::{column, mean_cv, read_residence, read_table};

/// The window's numbers, formatted.
struct Column {
    label: String,
    rows: Vec<(&'static str, String)>,
}

fn summary(dir: &str) -> Result<Value, Box<dyn Error>> {
    let p = format!("{dir}/summary.json");
    Ok(serde_json::from_str(
        &std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?,
    )?)
}

fn pass_durations(dir: &str) -> Result<Vec<f64>, Box<dyn Error>> {
    let p = format!("{dir}/pass_durations.csv");
    let (_, rows) = read_table(&p)?;
    Ok(rows.into_iter().map(|r| r[0]).collect())
}

fn window(label: &str, start: &str, end: &str) -> Result<Column, Box<dyn Error>> {
    let (s0, s1) = (summary(start)?, summary(end)?);
    let t = |v: &Value, k: &str| -> Result<f64, Box<dyn Error>> {
        v.get(k)
            .and_then(Value::as_f64)
            .ok_or_else(|| format!("summary.json lacks {k}").into())
    };
    let (t0, t1) = (t(&s0, "coupled_time_s")?, t(&s1, "coupled_time_s")?);
    let span = t1 - t0;
    if span <= 0.0 {
        return Err(format!("{label}: the end ({t1} s) is not after the start ({t0} s)").into());
    }
    // Passes that ended within the window.
    let (p0, p1) = (pass_durations(start)?, pass_durations(end)?);
    if p1.len() < p0.len() || p1[..p0.len()] != p0[..] {
        return Err(format!(
            "{label}: {end}'s passes do not continue {start}'s (not a fork of that state?)"
        )
        .into());
    }
    let passes = &p1[p0.len()..];
    let mut h = Histogram::new(0.0, 0.1, 100)?; // 1 ms bins
    passes.iter().for_each(|d| h.add(*d));
    let mode = h
        .prominent_peaks(3, 3.0)
        .into_iter()
        .max_by_key(|x| h.counts()[(x / h.width()) as usize]);
    // Per particle: what the window added.
    let (r0, r1) = (
        read_residence(&format!("{start}/residence.csv"))?,
        read_residence(&format!("{end}/residence.csv"))?,
    );
    if r0.len() != r1.len() {
        return Err(format!(
            "{label}: {} particles at the start, {} at the end",
            r0.len(),
            r1.len()
        )
        .into());
    }
    let once: Vec<f64> = r0
        .iter()
        .zip(&r1)
        .filter(|(a, b)| b.passes == a.passes + 1)
        .map(|(a, b)| b.deposit - a.deposit)
        .collect();
    let (dep_mean, dep_cv) = mean_cv(&once);
    let reached = r0
        .iter()
        .zip(&r1)
        .filter(|(a, b)| b.passes > a.passes)
        .count();
    // The time series over the window.
    let tp = format!("{end}/timeseries.csv");
    let (head, rows) = read_table(&tp)?;
    let (ct, cs, ci, cf, cit) = (
        column(&head, "time_s", &tp)?,
        column(&head, "spray_zone_speed_m_s", &tp)?,
        column(&head, "in_spray_zone", &tp)?,
        column(&head, "tube_flux_kg_s", &tp)?,
        column(&head, "pressure_iterations", &tp)?,
    );
    let w: Vec<&Vec<f64>> = rows.iter().filter(|r| r[ct] > t0 + 1e-9).collect();
    if w.is_empty() {
        return Err(format!("{tp}: no row after {t0} s").into());
    }
    let mean = |c: usize| w.iter().map(|r| r[c]).sum::<f64>() / w.len() as f64;
    // The liquid books, from the totals at both ends.
    let dl = |k: &str| -> Result<f64, Box<dyn Error>> { Ok(t(&s1, k)? - t(&s0, k)?) };
    let sprayed = dl("liquid_sprayed_kg")?;
    let deposited = dl("liquid_deposited_kg")?;
    let overspray = dl("liquid_overspray_kg")?;
    let wall = t(&s1, "wall_s")?;
    // The stage timers are the run's own, kept by its checkpoints: their
    // difference is the window's stepping without the restore and setup.
    let stages = |v: &Value| -> f64 {
        v.get("stage_wall_s")
            .and_then(Value::as_object)
            .map_or(0.0, |o| o.values().filter_map(Value::as_f64).sum())
    };
    let stepping = stages(&s1) - stages(&s0);
    let steps_per_s = t(&s1, "particle_steps_per_s")?;
    let changed = match s1.get("forked_with").and_then(Value::as_array) {
        Some(a) if !a.is_empty() => a
            .iter()
            .filter_map(Value::as_str)
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", "),
        _ => "none".into(),
    };
    let ms = |x: f64| format!("{:.1}", x * 1e3);
    Ok(Column {
        label: label.to_string(),
        rows: vec![
            ("changed keys", changed),
            ("window (s)", format!("{t0:.4}-{t1:.4}")),
            ("passes ended in the window", format!("{}", passes.len())),
            (
                "passes a second",
                format!("{:.0}", passes.len() as f64 / span),
            ),
            ("particles that passed once or more", format!("{reached}")),
            (
                "residence per pass, 10/50/90 % (ms)",
                format!(
                    "{} / {} / {}",
                    ms(quantile(passes, 0.1)),
                    ms(quantile(passes, 0.5)),
                    ms(quantile(passes, 0.9))
                ),
            ),
            (
                "most frequent pass, 1 ms bins (ms)",
                mode.map_or("none".into(), ms),
            ),
            (
                "deposit of a single pass, mean (1e-9 kg)",
                format!("{:.2}", dep_mean * 1e9),
            ),
            ("deposit of a single pass, CV", format!("{dep_cv:.2}")),
            (
                "mean speed in the spray zone (m/s)",
                format!("{:.2}", mean(cs)),
            ),
            ("particles in the zone, mean", format!("{:.0}", mean(ci))),
            ("solids flux up the tube (kg/s)", format!("{:.3}", mean(cf))),
            (
                "overspray share of the window's spray",
                format!("{:.1} %", 100.0 * overspray / sprayed),
            ),
            (
                "deposit + overspray - spray (share)",
                format!("{:.1e}", (deposited + overspray - sprayed) / sprayed),
            ),
            ("CG iterations per gas step", format!("{:.1}", mean(cit))),
            (
                "stepping wall time per simulated second (s)",
                format!("{:.0}", stepping / span),
            ),
            (
                "the process's wall time, setup included (s)",
                format!("{wall:.0}"),
            ),
            ("particle-steps per second", format!("{steps_per_s:.3e}")),
        ],
    })
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args()
        .filter(|a| a != "--bench")
        .skip(1)
        .collect();
    if args.is_empty() || !args.len().is_multiple_of(3) {
        return Err("give LABEL START_DIR END_DIR triples".into());
    }
    let cols = args
        .chunks(3)
        .map(|c| window(&c[0], &c[1], &c[2]))
        .collect::<Result<Vec<_>, _>>()?;
    print!("| |");
    cols.iter().for_each(|c| print!(" {} |", c.label));
    println!();
    print!("|---|");
    cols.iter().for_each(|_| print!("---|"));
    println!();
    for (k, (name, _)) in cols[0].rows.iter().enumerate() {
        print!("| {name} |");
        cols.iter().for_each(|c| print!(" {} |", c.rows[k].1));
        println!();
    }
    Ok(())
}
