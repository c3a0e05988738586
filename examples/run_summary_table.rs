//! The book's table of runs: a markdown table from `summary.json` files of
//! `granflow run` (one column per file), the numbers as the runs wrote
//! them.
//!
//! `cargo run --release --example run_summary_table -- A.summary.json [B.summary.json ...]`
//!
//! Takes well under a second on 2 cores.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        return Err("give summary.json files".into());
    }
    let runs: Vec<serde_json::Value> = files
        .iter()
        .map(|f| Ok(serde_json::from_str(&std::fs::read_to_string(f)?)?))
        .collect::<Result<_, Box<dyn std::error::Error>>>()?;
    let rows: [(&str, &str, f64); 31] = [
        ("particles", "particles", 1.0),
        ("settling (s simulated)", "settle_time_s", 1.0),
        ("coupled time (s)", "coupled_time_s", 1.0),
        ("statistics time (s)", "statistics_time_s", 1.0),
        (
            "mean pressure drop / (weight / area)",
            "mean_dp_over_weight",
            1.0,
        ),
        (
            "mean bed height, 95th percentile (m)",
            "mean_bed_height_m",
            1.0,
        ),
        (
            "mean particle v_z in the tube (m/s)",
            "mean_tube_vz_m_s",
            1.0,
        ),
        (
            "mean particle v_z in the annulus (m/s)",
            "mean_annulus_vz_m_s",
            1.0,
        ),
        ("solids flux up the tube (kg/s)", "mean_tube_flux_kg_s", 1.0),
        (
            "fraction of the batch in the tube",
            "mean_fraction_in_tube",
            1.0,
        ),
        ("tube cycles recorded", "tube_cycles", 1.0),
        (
            "mean / median tube cycle time (s)",
            "mean_tube_cycle_s",
            1.0,
        ),
        ("unwetted fraction", "unwetted_fraction", 1.0),
        (
            "largest fraction of time in the zone",
            "max_fraction_of_time",
            1.0,
        ),
        ("RTD peaks (ms)", "rtd_peaks_s", 1e3),
        ("mean residence of the wetted (ms)", "mean_residence_s", 1e3),
        ("mean pass duration (ms)", "mean_pass_duration_s", 1e3),
        ("residence-time CV", "residence_cv", 1.0),
        ("coating CV", "coating_cv", 1.0),
        ("liquid sprayed (kg)", "liquid_sprayed_kg", 1.0),
        ("liquid imbalance (kg)", "liquid_imbalance_kg", 1.0),
        (
            "largest gas volume balance residual",
            "max_gas_balance_residual",
            1.0,
        ),
        ("heat: evaporated (kg)", "/heat/evaporated_kg", 1.0),
        (
            "heat: liquid on the particles (kg)",
            "/heat/liquid_on_particles_kg",
            1.0,
        ),
        (
            "heat: last evaporation rate (kg/s)",
            "/heat/last_evaporation_kg_s",
            1.0,
        ),
        (
            "heat: outlet temperature (K)",
            "/heat/outlet_temperature_k",
            1.0,
        ),
        ("heat: outlet humidity (g/kg)", "/heat/outlet_humidity", 1e3),
        (
            "heat: worst water balance residual",
            "/heat/max_water_residual",
            1.0,
        ),
        (
            "heat: worst energy balance residual",
            "/heat/max_energy_residual",
            1.0,
        ),
        ("particle-steps per second", "particle_steps_per_s", 1.0),
        ("wall time (s)", "wall_s", 1.0),
    ];
    print!("| quantity |");
    for r in &runs {
        print!(" {} |", r["scene"].as_str().unwrap_or("?"));
    }
    println!();
    print!("|---|");
    for _ in &runs {
        print!("---:|");
    }
    println!();
    let fmt = |v: &serde_json::Value, scale: f64| -> String {
        match v {
            serde_json::Value::Number(n) => {
                let x = n.as_f64().unwrap_or(f64::NAN) * scale;
                if x == x.round() && x.abs() < 1e7 {
                    format!("{x:.0}")
                } else if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 1e-3) {
                    format!("{x:.3e}")
                } else {
                    format!("{x:.4}")
                }
            }
            serde_json::Value::Array(a) => a
                .iter()
                .filter_map(|x| x.as_f64())
                .map(|x| format!("{:.1}", x * scale))
                .collect::<Vec<_>>()
                .join(", "),
            _ => "-".into(),
        }
    };
    for (label, key, scale) in rows {
        print!("| {label} |");
        for r in &runs {
            let cell = if key == "mean_tube_cycle_s" && r.get(key).is_some() {
                format!(
                    "{} / {}",
                    fmt(&r[key], 1.0),
                    fmt(&r["median_tube_cycle_s"], 1.0)
                )
            } else {
                let v = if key.starts_with('/') {
                    r.pointer(key)
                } else {
                    r.get(key)
                };
                v.map_or("-".into(), |v| fmt(v, scale))
            };
            print!(" {cell} |");
        }
        println!();
    }
    println!();
    println!("Stage wall times (s):");
    println!();
    print!("| stage |");
    for r in &runs {
        print!(" {} |", r["scene"].as_str().unwrap_or("?"));
    }
    println!();
    print!("|---|");
    for _ in &runs {
        print!("---:|");
    }
    println!();
    for stage in [
        "gas at particles",
        "gas forces",
        "dem",
        "spray zone",
        "deposition",
        "sources to gas",
        "gas",
    ] {
        print!("| {stage} |");
        for r in &runs {
            print!(" {} |", fmt(&r["stage_wall_s"][stage], 1.0));
        }
        println!();
    }
    Ok(())
}
