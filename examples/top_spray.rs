//! The top-spray granulator built through the library API: the scene
//! file loaded, the batch settled, the coupled run stepped by hand, the
//! bed's pressure drop over its weight and its height every 0.05 s, and
//! the residence-time distribution in the spray zone at the end.
//!
//! `cargo run --release --example top_spray -- [SCENE] [SECONDS]`
//! (default: `scenes/top_spray_quick.toml`, 0.2 s after the settling)
//!
//! Takes about 4 minutes on 2 cores with the defaults: the pour and settle
//! of 6,000 particles, then 0.2 s coupled.

use granflow::output::series;
use granflow::{Scene, Simulation};
use granflow_spray::stats::residence_distribution;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("scenes/top_spray_quick.toml", |s| s.as_str());
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.2);
    let mut scene = Scene::from_file(std::path::Path::new(path))?;
    scene.scene.startup = 0.0;
    let mut sim = Simulation::new(scene)?;
    sim.settle(|_, _| {})?;
    sim.start_gas()?;
    println!(
        "{:>6} {:>14} {:>11} {:>8}",
        "t_s", "dp_over_weight", "bed_top_m", "in_zone"
    );
    while sim.time < seconds - 1e-9 {
        for _ in 0..((0.05 / sim.scene.scene.gas_dt).round() as usize) {
            sim.step()?;
        }
        let o = series::observe(&sim, 0.0, 0.0);
        println!(
            "{:>6.3} {:>14.3} {:>11.4} {:>8}",
            o.time, o.dp_over_weight, o.bed_height, o.in_spray_zone
        );
    }
    if let Some(s) = &sim.spray {
        let rtd = residence_distribution(s.tracker.total_times(), sim.time, 20)?;
        println!(
            "unwetted {:.1} %, most-wetted particle in the zone {:.2} % of the time",
            100.0 * rtd.unwetted_fraction,
            100.0 * rtd.max_fraction_of_time
        );
    }
    Ok(())
}
