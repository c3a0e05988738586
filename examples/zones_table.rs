//! The book's tables of a scene's tubes and zones: markdown from the
//! `tubes` and `zones` entries of `granflow run` summaries (one table of
//! each per file that has them), the numbers as the runs wrote them.
//!
//! `cargo run --release --example zones_table -- LABEL A.summary.json [LABEL B.summary.json ...]`
//!
//! Takes well under a second on 2 cores.

use serde_json::Value;

fn f(v: &Value, digits: usize) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{x:.digits$}"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || !args.len().is_multiple_of(2) {
        return Err("give LABEL FILE pairs".into());
    }
    for pair in args.chunks(2) {
        let s: Value = serde_json::from_str(&std::fs::read_to_string(&pair[1])?)?;
        println!(
            "**{}** ({} particles; {} s of statistics after {} s of start-up):\n",
            pair[0],
            s["particles"],
            f(&s["statistics_time_s"], 3),
            f(
                &Value::from(
                    s["coupled_time_s"].as_f64().unwrap_or(0.0)
                        - s["statistics_time_s"].as_f64().unwrap_or(0.0)
                ),
                3
            ),
        );
        if let Some(tubes) = s["tubes"].as_array() {
            println!(
                "| tube | axis at (m) | entries | median cycle (s) | fraction of the batch through it |"
            );
            println!("|---|---|---|---|---|");
            for t in tubes {
                println!(
                    "| {} | ({}, {}) | {} | {} | {} |",
                    t["name"].as_str().unwrap_or("?"),
                    f(&t["centre_m"][0], 4),
                    f(&t["centre_m"][1], 4),
                    t["entries"],
                    f(&t["median_cycle_s"], 3),
                    f(&t["fraction_through_tube"], 3),
                );
            }
            println!();
        }
        if let Some(zones) = s["zones"].as_array() {
            println!(
                "| zone | deposits | statistics (s) | unwetted fraction | mean residence of the wetted (s) | mean share of time in it | mean passes | pass duration p10 / p50 / p90 (ms) |"
            );
            println!("|---|---|---|---|---|---|---|---|");
            for z in zones {
                let p = &z["pass_duration_p10_p50_p90_s"];
                let ms = |k: usize| {
                    p[k].as_f64()
                        .map_or("-".into(), |x| format!("{:.1}", 1e3 * x))
                };
                println!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} / {} / {} |",
                    z["name"].as_str().unwrap_or("?"),
                    if z["deposit"].as_bool() == Some(true) {
                        "yes"
                    } else {
                        "no (probe)"
                    },
                    f(&z["statistics_s"], 3),
                    f(&z["unwetted_fraction"], 3),
                    f(&z["mean_residence_s"], 4),
                    f(&z["mean_fraction_of_time"], 5),
                    f(&z["mean_passes"], 3),
                    ms(0),
                    ms(1),
                    ms(2),
                );
            }
            println!();
        }
    }
    Ok(())
}
