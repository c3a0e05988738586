//! How the deposited suspension is spread over the batch, from a run's
//! `residence.csv` (one row per particle: id, total residence time in the
//! spray zone, passes, suspension deposited): a markdown table of the
//! deposit by number of passes (particles, mean, coefficient of variation),
//! the share of the total held by the most-coated 0.1, 1 and 10 % of the
//! batch, and the correlation of residence time and deposit among the
//! particles that passed once.
//!
//! The coating CV of the batch splits into the spread of the pass count and
//! the spread of what one pass gives: for `N` passes per particle (mean
//! `mu`, variance `var_N`) of independent deposits of CV `cv_1`,
//! `CV^2 = var_N / mu^2 + cv_1^2 / mu`. The table gives both terms, with
//! `cv_1` read from the particles that passed once.
//!
//! `cargo run --release --example deposit_spread -- residence.csv`
//!
//! Takes under a second on 2 cores for a 45,000-particle run.

use std::error::Error;

#[path = "run_files/mod.rs"]
mod run_files;
use run_files::{Residence as Row, mean_cv, read_residence as read};

fn main() -> Result<(), Box<dyn Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: deposit_spread residence.csv")?;
    let rows = read(&path)?;
    let n = rows.len();
    let all: Vec<f64> = rows.iter().map(|r| r.deposit).collect();
    let (m_all, cv_all) = mean_cv(&all);
    println!("| passes | particles | share of the batch | mean deposit (kg) | CV of the deposit |");
    println!("|---:|---:|---:|---:|---:|");
    let most = rows.iter().map(|r| r.passes).max().unwrap_or(0);
    for k in 0..=most {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.passes == k)
            .map(|r| r.deposit)
            .collect();
        if v.is_empty() {
            continue;
        }
        let (m, cv) = mean_cv(&v);
        let cv = if k == 0 && m == 0.0 {
            "-".to_string()
        } else {
            format!("{cv:.2}")
        };
        println!(
            "| {k} | {} | {:.1} % | {m:.3e} | {cv} |",
            v.len(),
            100.0 * v.len() as f64 / n as f64
        );
    }
    println!("| all | {n} | 100 % | {m_all:.3e} | {cv_all:.2} |");
    println!();
    let mut sorted = all.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let total: f64 = sorted.iter().sum();
    let share = |q: f64| {
        let k = ((q * n as f64).round() as usize).max(1);
        sorted[..k].iter().sum::<f64>() / total
    };
    println!(
        "The most-coated 0.1 % of the batch hold {:.1} % of the deposit, 1 % hold {:.1} %, 10 % hold {:.1} %.",
        100.0 * share(0.001),
        100.0 * share(0.01),
        100.0 * share(0.1)
    );
    // Residence against deposit among the particles that passed once.
    let once: Vec<&Row> = rows.iter().filter(|r| r.passes == 1).collect();
    if once.len() > 1 {
        let k = once.len() as f64;
        let (mx, my) = (
            once.iter().map(|r| r.residence).sum::<f64>() / k,
            once.iter().map(|r| r.deposit).sum::<f64>() / k,
        );
        let cov = once
            .iter()
            .map(|r| (r.residence - mx) * (r.deposit - my))
            .sum::<f64>()
            / k;
        let sx = (once.iter().map(|r| (r.residence - mx).powi(2)).sum::<f64>() / k).sqrt();
        let sy = (once.iter().map(|r| (r.deposit - my).powi(2)).sum::<f64>() / k).sqrt();
        println!(
            "Among the particles that passed once, the correlation of residence time and deposit is {:.2}.",
            cov / (sx * sy)
        );
        // The two terms of the batch's CV^2.
        let passes: Vec<f64> = rows.iter().map(|r| r.passes as f64).collect();
        let mu = passes.iter().sum::<f64>() / n as f64;
        let var_n = passes.iter().map(|p| (p - mu).powi(2)).sum::<f64>() / n as f64;
        let cv1 = mean_cv(&once.iter().map(|r| r.deposit).collect::<Vec<_>>()).1;
        println!(
            "Passes per particle: mean {mu:.3}, variance {var_n:.3} (a Poisson count would have {mu:.3}). \
             CV^2 = var_N/mu^2 + cv_1^2/mu = {:.2} + {:.2} = {:.2} (measured {:.2}), with cv_1 = {cv1:.2} from the single passes.",
            var_n / (mu * mu),
            cv1 * cv1 / mu,
            var_n / (mu * mu) + cv1 * cv1 / mu,
            cv_all * cv_all
        );
    }
    Ok(())
}
