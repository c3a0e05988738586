//! The book's sensitivity table: one column per run (`LABEL
//! summary.json` pairs; the variants forked from one checkpoint with
//! `granflow run --fork`), the spray-study numbers as the runs wrote them,
//! with each run's changed keys and wall time.
//!
//! `cargo run --release --example sensitivity_table -- LABEL A.summary.json [LABEL B.summary.json ...]`
//!
//! Takes well under a second on 2 cores.

use serde_json::Value;

type Reader = fn(&Value) -> Option<String>;

fn f(v: &Value, key: &str) -> Option<f64> {
    v.get(key)?.as_f64()
}

fn rows() -> Vec<(&'static str, Reader)> {
    vec![
        ("changed keys", |v| {
            Some(match v.get("forked_with").and_then(|x| x.as_array()) {
                Some(a) => a
                    .iter()
                    .filter_map(|x| x.as_str())
                    .map(|s| format!("`{s}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                None => "none recorded (a run from the pour)".into(),
            })
        }),
        ("first RTD peak (ms)", |v| {
            let p = v.get("rtd_peaks_s")?.as_array()?;
            Some(match p.first().and_then(|x| x.as_f64()) {
                Some(x) => format!("{:.1}", x * 1e3),
                None => "none".into(),
            })
        }),
        ("median residence per pass (ms)", |v| {
            let q = v.get("pass_duration_p10_p50_p90_s")?.as_array()?;
            Some(format!("{:.1}", q[1].as_f64()? * 1e3))
        }),
        ("mean speed in the spray zone (m/s)", |v| {
            Some(format!("{:.2}", f(v, "mean_spray_zone_speed_m_s")?))
        }),
        ("mean particle v_z in the tube (m/s)", |v| {
            Some(format!("{:.2}", f(v, "mean_tube_vz_m_s")?))
        }),
        ("injection depth (mm)", |v| {
            Some(match v.get("injection_depth_m")?.as_f64() {
                Some(d) => format!("{:.1}", d * 1e3),
                None => "none".into(),
            })
        }),
        ("jet's peak excess over the tube's gas (m/s)", |v| {
            Some(format!("{:.2}", f(v, "jet_peak_excess_m_s")?))
        }),
        ("unwetted fraction", |v| {
            Some(format!("{:.1} %", f(v, "unwetted_fraction")? * 1e2))
        }),
        ("residence CV (all particles)", |v| {
            Some(format!("{:.2}", f(v, "residence_cv")?))
        }),
        ("coating CV at the end", |v| {
            Some(format!("{:.2}", f(v, "coating_cv")?))
        }),
        ("statistics time (s)", |v| {
            Some(format!("{:.2}", f(v, "statistics_time_s")?))
        }),
        ("wall time (h)", |v| {
            Some(format!("{:.2}", f(v, "wall_s")? / 3600.0))
        }),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || !args.len().is_multiple_of(2) {
        return Err("give LABEL summary.json pairs".into());
    }
    let mut cols = Vec::new();
    for c in args.chunks(2) {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&c[1])?)?;
        cols.push((c[0].clone(), v));
    }
    print!("| |");
    for (label, _) in &cols {
        print!(" {label} |");
    }
    println!();
    print!("|---|");
    for _ in &cols {
        print!("---|");
    }
    println!();
    for (name, read) in rows() {
        print!("| {name} |");
        for (_, v) in &cols {
            print!(" {} |", read(v).unwrap_or_else(|| "not recorded".into()));
        }
        println!();
    }
    Ok(())
}
