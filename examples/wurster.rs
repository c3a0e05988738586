//! The Wurster coater built through the library API, for users who embed
//! granflow: the paper's scene file (or any other) loaded, shortened, its
//! apparatus built, the batch poured and settled, and the coupled run
//! stepped by hand with the circulation read off every 0.05 s.
//!
//! `cargo run --release --example wurster -- [SCENE] [SECONDS]`
//! (default: `scenes/wurster_quick.toml`, 0.2 s after the settling)
//!
//! Takes about 4 minutes on 2 cores with the defaults: the pour and settle
//! of 6,000 particles, then 0.2 s coupled.

use granflow::output::series;
use granflow::{Scene, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("scenes/wurster_quick.toml", |s| s.as_str());
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.2);
    let scene = Scene::from_file(std::path::Path::new(path))?;
    let mut sim = Simulation::new(scene)?;
    let t = sim.settle(|_, _| {})?;
    println!(
        "{} particles settled in {t:.3} s",
        sim.dem().particles.len()
    );
    sim.start_gas()?;
    println!(
        "{:>6} {:>8} {:>9} {:>11} {:>11}",
        "t_s", "in_tube", "tube_vz", "annulus_vz", "flux_kg_s"
    );
    while sim.time < seconds - 1e-9 {
        for _ in 0..((0.05 / sim.scene.scene.gas_dt).round() as usize) {
            sim.step()?;
        }
        let o = series::observe(&sim, 0.0, 0.0);
        println!(
            "{:>6.3} {:>8} {:>9.3} {:>11.3} {:>11.4}",
            o.time, o.in_tube, o.tube_vz, o.annulus_vz, o.tube_flux
        );
    }
    for (stage, s) in sim.timers.list() {
        println!("{stage:>18}: {s:.2} s");
    }
    Ok(())
}
