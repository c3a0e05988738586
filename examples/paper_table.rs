//! The book's table against the paper's spray study: for pairs of runs
//! (a Wurster and a top-spray `summary.json` of `granflow run`, under a
//! label), the numbers the paper reports (Figs. 5 and 6 and its text)
//! beside granflow's, read from the summaries as the runs wrote them.
//!
//! `cargo run --release --example paper_table -- LABEL WURSTER.summary.json TOP_SPRAY.summary.json [LABEL W T ...]`
//!
//! A summary given as `-` is a run not made yet: its cells read "not run".
//!
//! Takes well under a second on 2 cores.

use serde_json::Value;

/// One row: the quantity, the paper's value as text, and how to read
/// granflow's from a (Wurster, top-spray) pair of summaries.
type Reader = fn(&Value, &Value) -> Option<String>;

/// Which runs a row reads: a run not made yet gives "not run" there.
#[derive(Clone, Copy)]
enum Side {
    Wurster,
    TopSpray,
    /// Both, "Wurster / top-spray" (see `both`).
    Both,
}

fn f(v: &Value, key: &str) -> Option<f64> {
    v.get(key)?.as_f64()
}

fn ms(x: f64) -> String {
    format!("{:.1}", x * 1e3)
}

fn pct(x: f64) -> String {
    format!("{:.1} %", x * 1e2)
}

/// A run's wall time (s): its process's, or for a run continued from
/// checkpoints, the sum of its stage timers, which the checkpoints carry
/// from one restart to the next (the larger of the two).
fn wall(v: &Value) -> Option<f64> {
    let stages: f64 = v
        .get("stage_wall_s")
        .and_then(Value::as_object)
        .map_or(0.0, |m| m.values().filter_map(Value::as_f64).sum());
    Some(f(v, "wall_s")?.max(stages))
}

/// "Wurster / top-spray" from one reader applied to each summary; a run
/// not made yet reads "not run".
fn both(w: &Value, t: &Value, one: impl Fn(&Value) -> Option<String>) -> Option<String> {
    let side = |v: &Value| {
        if v.is_null() {
            Some("not run".to_string())
        } else {
            one(v)
        }
    };
    Some(format!("{} / {}", side(w)?, side(t)?))
}

fn rows() -> Vec<(&'static str, &'static str, Side, Reader)> {
    vec![
        (
            "Wurster: first peak of the RTD (ms)",
            "22",
            Side::Wurster,
            |w, _| {
                let p = w.get("rtd_peaks_s")?.as_array()?;
                Some(match p.first().and_then(Value::as_f64) {
                    Some(x) => ms(x),
                    None => "none above 2 % of the particles".into(),
                })
            },
        ),
        (
            "Wurster: further peaks (ms)",
            "multiples of 22",
            Side::Wurster,
            |w, _| {
                let p = w.get("rtd_peaks_s")?.as_array()?;
                let rest: Vec<String> = p
                    .iter()
                    .skip(1)
                    .filter_map(|x| x.as_f64())
                    .map(ms)
                    .collect();
                Some(if rest.is_empty() {
                    "none above 2 % of the particles".into()
                } else {
                    rest.join(", ")
                })
            },
        ),
        (
            "Wurster: median residence per pass (ms)",
            "22 (one pass)",
            Side::Wurster,
            |w, _| {
                Some(ms(
                    w.get("pass_duration_p10_p50_p90_s")?.as_array()?[1].as_f64()?
                ))
            },
        ),
        (
            "Wurster: mean particle speed in the spray zone (m/s)",
            "about 2 (45 mm / 22 ms)",
            Side::Wurster,
            |w, _| Some(format!("{:.2}", f(w, "mean_spray_zone_speed_m_s")?)),
        ),
        (
            "Wurster: injection depth (mm)",
            "about 45",
            Side::Wurster,
            |w, _| {
                Some(match w.get("injection_depth_m")?.as_f64() {
                    Some(d) => format!("{:.1}", d * 1e3),
                    None => "no crossing".into(),
                })
            },
        ),
        (
            "Wurster: unwetted fraction",
            "not stated",
            Side::Wurster,
            |w, _| Some(pct(f(w, "unwetted_fraction")?)),
        ),
        (
            "top-spray: unwetted fraction",
            "about 30 %",
            Side::TopSpray,
            |_, t| Some(pct(f(t, "unwetted_fraction")?)),
        ),
        (
            "top-spray: largest fraction of the time in the zone",
            "about 5 %",
            Side::TopSpray,
            |_, t| Some(pct(f(t, "max_fraction_of_time")?)),
        ),
        (
            "residence-time CV (all particles), Wurster / top-spray",
            "narrow / wide",
            Side::Both,
            |w, t| both(w, t, |v| Some(format!("{:.2}", f(v, "residence_cv")?))),
        ),
        (
            "coating CV at the end, Wurster / top-spray",
            "not reported",
            Side::Both,
            |w, t| both(w, t, |v| Some(format!("{:.2}", f(v, "coating_cv")?))),
        ),
        (
            "overspray share of the suspension, Wurster / top-spray",
            "not reported",
            Side::Both,
            |w, t| {
                both(w, t, |v| {
                    Some(pct(
                        f(v, "liquid_overspray_kg")? / f(v, "liquid_sprayed_kg")?
                    ))
                })
            },
        ),
        (
            "Wurster: time between tube entries, 10/50/90 % (s)",
            "order 1-10 s in lab coaters (PEPT)",
            Side::Wurster,
            |w, _| {
                let q = w.get("tube_cycle_p10_p50_p90_s")?.as_array()?;
                let v: Vec<String> = q
                    .iter()
                    .filter_map(|x| x.as_f64())
                    .map(|x| format!("{x:.2}"))
                    .collect();
                Some(v.join(" / "))
            },
        ),
        (
            "statistics time (s), Wurster / top-spray",
            "5 / 5",
            Side::Both,
            |w, t| both(w, t, |v| Some(format!("{:.2}", f(v, "statistics_time_s")?))),
        ),
        ("particles", "45,000", Side::Both, |w, t| {
            both(w, t, |v| Some(format!("{}", f(v, "particles")?)))
        }),
        (
            "wall time (h), Wurster / top-spray",
            "",
            Side::Both,
            |w, t| both(w, t, |v| Some(format!("{:.2}", wall(v)? / 3600.0))),
        ),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || !args.len().is_multiple_of(3) {
        return Err(
            "give LABEL WURSTER.summary.json TOP_SPRAY.summary.json, one triple per column".into(),
        );
    }
    let read = |p: &str| -> Result<Value, Box<dyn std::error::Error>> {
        if p == "-" {
            return Ok(Value::Null);
        }
        Ok(serde_json::from_str(&std::fs::read_to_string(p)?)?)
    };
    let mut cols = Vec::new();
    for c in args.chunks(3) {
        cols.push((c[0].clone(), read(&c[1])?, read(&c[2])?));
    }
    print!("| quantity | paper |");
    for (label, _, _) in &cols {
        print!(" {label} |");
    }
    println!();
    print!("|---|---|");
    for _ in &cols {
        print!("---|");
    }
    println!();
    for (name, paper, side, read) in rows() {
        print!("| {name} | {paper} |");
        for (_, w, t) in &cols {
            let absent = match side {
                Side::Wurster => w.is_null(),
                Side::TopSpray => t.is_null(),
                Side::Both => w.is_null() && t.is_null(),
            };
            let cell = if absent {
                "not run".into()
            } else {
                read(w, t).unwrap_or_else(|| "not recorded".into())
            };
            print!(" {cell} |");
        }
        println!();
    }
    Ok(())
}
