//! Times the DEM engine on a dense bed for the LIGGGHTS comparison
//! (`benches/peers/liggghts_bed.sh`): 23 x 23 x 19 = 10,051 of the paper's
//! particles on a simple-cubic lattice of spacing 3 mm (touching) on a plate,
//! Hertz-Mindlin with history, e = 0.8, mu = 0.1, dt = 2e-6 s, skin 0.3 mm.
//! Prints particle-steps per second. Threads: RAYON_NUM_THREADS.
//!
//! `cargo bench --bench dem_bed_timing -- STEPS`

use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_dem::fill::lattice_fill;
use granflow_dem::{Dem, DemConfig, Leaving, Particles};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = std::env::args()
        .filter(|a| a != "--bench")
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(2000);
    let (r, a) = (1.5e-3, 3.0e-3);
    let (nx, nz) = (23usize, 19usize);
    let l = (nx - 1) as f64 * a + 2.0 * r + 1e-9;
    let mut p = Particles::new();
    let n = nx * nx * nz;
    let placed = lattice_fill(
        &mut p,
        &WallSet::new(),
        Vector3::zeros(),
        Vector3::new(l, l, 0.2),
        n,
        r,
        1500.0,
        a - 2.0 * r,
    )?;
    assert_eq!(placed, n);
    let mut walls = WallSet::new();
    walls.push(Wall::primitive(Primitive::Plane {
        point: Vector3::zeros(),
        normal: Vector3::z(),
    })?);
    let cfg = DemConfig {
        dt: 2e-6,
        skin: 3e-4,
        gravity: Vector3::new(0.0, 0.0, -9.81),
        lo: Vector3::new(-0.01, -0.01, -0.01),
        hi: Vector3::new(0.08, 0.08, 0.25),
        material: granflow_contact::paper::material(),
        wall: WallMaterial::Rigid,
        leaving: Leaving::Error,
        sort_every: 20,
        rotation: true,
        max_initial_overlap: 0.05,
    };
    let mut dem = Dem::new(
        p,
        walls,
        ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1))?,
        cfg,
    )?;
    dem.run(100)?;
    let t = std::time::Instant::now();
    dem.run(steps)?;
    let s = t.elapsed().as_secs_f64();
    println!(
        "granflow particles {n} steps {steps} threads {} seconds {s:.3} particle_steps_per_s {:.4e} contacts {} rebuilds {}",
        rayon::current_num_threads(),
        (n * steps) as f64 / s,
        dem.stats().contacts,
        dem.stats().rebuilds
    );
    Ok(())
}
