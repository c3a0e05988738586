//! A bubbling fluidized bed: `N` of the paper's particles (10,000 by
//! default) poured into a 0.108 x 0.108 m box and fluidized with air at
//! 75 C at 2.5 u_mf (Wen-Yu: 2.8 m/s), Gidaspow drag, Model A, divided void
//! fraction, cells of 2 diameters, DEM step 4e-6 s, gas step 2e-4 s (by default), for
//! `SECONDS` of simulated time (2 by default). Prints the bed height, the
//! pressure drop over the weight every 0.1 s, and at the end the time split
//! between DEM, coupling and gas.
//!
//! `cargo run --release --example bubbling_bed -- [N] [SECONDS] [frozen|every-step] [PTOL] [INTERVAL]`
//! (how often the drag law is evaluated, frozen by default as in the
//! scenes; the pressure solve's relative
//! tolerance, 1e-6 by default as in the scenes, its absolute one a tenth
//! of it in 1/s; DEM steps per gas step, 50 by default: the gas step
//! 2e-4 s).
//! The end also gives the gas step's split by stage and its mean CG
//! iterations and sub-steps, and a hash of the gas's velocities and
//! pressure (the same hash from two builds means the same bits).
//!
//! `-- 10000 0.3` takes 95 s on 2 cores (about 55 s of pour and settle,
//! 40 s of stepping); the default 2 s, about 5 minutes.

#[path = "../benches/engine_timing/mod.rs"]
mod engine_timing;

use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_coupling::{Coupling, CouplingConfig, VoidFraction};
use granflow_dem::fill::random_fill;
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_drag::correlations::{Suspension, minimum_fluidization_wen_yu};
use granflow_drag::{DragLaw, DragModel};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, ModelForm, Side};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let drag_update = match args.get(3).map(|s| s.as_str()) {
        Some("every-step") => granflow_coupling::DragUpdate::EveryStep,
        None | Some("frozen") => granflow_coupling::DragUpdate::Frozen,
        Some(other) => {
            return Err(format!("drag update {other:?}: expected every-step or frozen").into());
        }
    };
    let ptol: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1e-6);
    let (r, rho_p) = (1.5e-3, 1500.0);
    let (w, l, h) = (0.108, 0.3, 0.006);
    let mut walls = WallSet::new();
    for (point, normal) in [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::new(0.0, 0.0, l), -Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(w, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, w, 0.0), -Vector3::y()),
    ] {
        walls.push(Wall::primitive(Primitive::Plane { point, normal })?);
    }
    let vp = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let fill_h = (n as f64 * vp / (0.25 * w * w)).max(0.02);
    let mut p = Particles::new();
    random_fill(
        &mut p,
        &walls,
        Vector3::repeat(r),
        Vector3::new(w - r, w - r, fill_h.min(l - 0.01)),
        n,
        |_| r,
        rho_p,
        1e-4,
        23,
    )?;
    let dem_dt = 4e-6;
    let interval: usize = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(50);
    if interval == 0 {
        return Err("INTERVAL (DEM steps per gas step) must be at least 1, not 0".into());
    }
    let mut dcfg = DemConfig::new(
        dem_dt,
        3e-4,
        Vector3::repeat(-1e-3),
        Vector3::new(w, w, l) + Vector3::repeat(1e-3),
        granflow_contact::paper::material(),
    );
    dcfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    dcfg.wall = WallMaterial::Rigid;
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1))?;
    let mut dem = Dem::new(p, walls, model, dcfg)?;
    println!("pouring {n} particles ...");
    dem.run((((2.0 * fill_h / 9.81).sqrt() + 0.08) / dem_dt) as usize)?;
    let mut gcfg = GasConfig::air_75c(dem_dt * interval as f64);
    gcfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    gcfg.max_substeps = 4;
    gcfg.pressure_tolerance = ptol;
    gcfg.divergence_tolerance = 0.1 * ptol;
    let s = Suspension {
        diameter: 2.0 * r,
        particle_density: rho_p,
        gas_density: gcfg.density,
        viscosity: gcfg.viscosity,
        gravity: 9.81,
    };
    let u = 2.5 * minimum_fluidization_wen_yu(&s)?;
    let nc = (w / h).round() as usize;
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(w, w, l),
        [nc, nc, (l / h) as usize],
    )?;
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::inlet_uniform(
            &mesh,
            Side {
                axis: 2,
                high: false,
            },
            u,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let gas = Gas::new(mesh, bc, gcfg)?;
    let cfg = CouplingConfig {
        drag: DragModel::new(DragLaw::Gidaspow),
        model: ModelForm::A,
        void_fraction: VoidFraction::Divided,
        eps_min: 0.3,
        interval,
        drag_update,
        implicit_drag: false,
        coarse_grain: 1.0,
        void_fraction_spread: 1.0,
    };
    let mut c = Coupling::new(dem, gas, cfg)?;
    let weight = n as f64 * vp * (rho_p - gcfg.density) * 9.81 / (w * w);
    println!(
        "fluidizing at {u:.3} m/s (2.5 u_mf Wen-Yu), {} gas cells",
        c.gas.cells().len()
    );
    println!(
        "{:>6} {:>10} {:>14} {:>9}",
        "t_s", "bed_top_m", "dp_over_weight", "clamped"
    );
    let per_report = (0.1 / gcfg.dt).round() as usize;
    let reports = (seconds / 0.1).round() as usize;
    let wall = std::time::Instant::now();
    let (mut iterations, mut substeps, mut gas_steps) = (0usize, 0u64, 0u64);
    for k in 1..=reports {
        // On a worker of the pool, as `Coupling::run` does.
        let last = rayon::scope(|_| -> Result<_, granflow_coupling::CouplingError> {
            let mut last = None;
            for _ in 0..per_report {
                let r = c.step()?;
                iterations += r.gas.pressure.iterations;
                substeps += u64::from(r.gas.substeps);
                gas_steps += 1;
                last = Some(r);
            }
            Ok(last.expect("ran"))
        })?;
        let m = c.gas.mesh();
        let mut p0 = 0.0;
        for j in 0..nc as isize {
            for i in 0..nc as isize {
                p0 += 1.5 * c.gas.p[m.idx(i, j, 0)] - 0.5 * c.gas.p[m.idx(i, j, 1)];
            }
        }
        let dp = p0 / (nc * nc) as f64 - gcfg.density * 9.81 * l;
        let mut z: Vec<f64> = c.dem.particles.position.iter().map(|x| x.z).collect();
        z.sort_by(f64::total_cmp);
        let top = z[(0.95 * z.len() as f64) as usize];
        println!(
            "{:>6.2} {:>10.4} {:>14.3} {:>9.2e}",
            k as f64 * 0.1,
            top,
            dp / weight,
            last.clamped_volume
        );
    }
    let t = c.timing();
    let total = wall.elapsed().as_secs_f64();
    println!(
        "time split: DEM {:.1} s, coupling {:.1} s ({:.1} % of DEM; freezing the gas {:.1} s, eps {:.1} s), gas {:.1} s; total {total:.1} s for {seconds} s simulated ({:.3e} particle-steps/s)",
        t.dem_s,
        t.coupling_s,
        100.0 * t.coupling_s / t.dem_s,
        t.freeze_s,
        t.void_fraction_s,
        t.gas_s,
        n as f64 * seconds / dem_dt / total
    );
    let g = c.gas.timing();
    let ms = 1e3 / gas_steps as f64;
    println!(
        "gas per step: {:.2} ms (ghosts {:.2}, momentum {:.2}, assembly {:.2}, solve {:.2}, correction {:.2}, scalars {:.2}); {:.1} CG iterations per step (its last sub-step), {:.2} sub-steps per step",
        t.gas_s * ms,
        g.ghosts * ms,
        g.momentum * ms,
        g.assembly * ms,
        g.solve * ms,
        g.correction * ms,
        g.scalars * ms,
        iterations as f64 / gas_steps as f64,
        substeps as f64 / gas_steps as f64
    );
    // FNV-1a of the gas's velocities and pressure at the end: two builds
    // that print the same hash stepped the same bits.
    let hash = engine_timing::gas_state_hash(&c.gas);
    println!("gas state hash {hash:016x}");
    Ok(())
}
