//! `granflow check SCENE`: what a scene implies, without running it: the
//! contact time scales and the time step's margin, the fluidization
//! velocities, the apparatus's flows, the mesh, the memory it needs and a
//! wall-time range from timed probes: of the scene's own checkpointed
//! state where one is given (a fluidized bed, as the run steps it), else
//! of the poured batch. One function per thing it derives.
//!
//! (Over 600 lines: the coarse-grained parcels' limits and warnings, with
//! their unit tests, are to move to a `check/coarse.rs` of their own, a
//! split not yet made.)

mod binder;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use granflow_contact::{HertzImpact, PairProperties, Sphere, hertz_impact, rayleigh_time_step};
use granflow_drag::SingleSphere;
use granflow_drag::correlations::{Suspension, minimum_fluidization_wen_yu, terminal_velocity};

use crate::apparatus::{self, Apparatus};
use crate::error::SceneError;
use crate::scene::{Scene, ZoneShapeKey, ZoneSpec};
use crate::simulation::Simulation;

/// The impact speed the contact time is quoted at (m/s): the gas speed in
/// a Wurster tube, the paper's stiffest case.
pub const IMPACT_SPEED: f64 = 11.0;

/// Bytes a run needs per particle (arrays, pair list of ~8 neighbours
/// within the skin with 104 bytes each, wall histories, the coupling's
/// weights) and per gas cell (about 45 arrays of f64 with ghosts, the
/// multigrid hierarchy): measured orders, rounded up.
const BYTES_PER_PARTICLE: f64 = 2_000.0;
const BYTES_PER_CELL: f64 = 600.0;

/// Physical memory of this machine (bytes), from /proc/meminfo.
fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Rounds of the timed probe: the estimate is printed as the range over
/// them (this machine is shared; one round is no estimate).
pub const PROBE_ROUNDS: usize = 3;

/// Mach number of the nozzle's exit above which `check` warns that the
/// jet's incompressible momentum source stands in for a compressible jet
/// (the usual limit of incompressible flow; above Mach 1 the scene is
/// refused).
pub const MACH_WARNING: f64 = 0.3;

/// The derived values of `scene` as text; with `probe`, timed rounds of a
/// few DEM and gas steps estimate the wall time, on the state of
/// `checkpoint` where one is given (a run's checkpoint of this scene),
/// else on the poured batch. A scene that needs more memory than the
/// machine has is an error.
pub fn check(scene: &Scene, probe: bool, checkpoint: Option<&Path>) -> Result<String, SceneError> {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "scene {} ({}), {} particles, batch {:.4} kg",
        scene.scene.name,
        scene.scene.kind.name(),
        scene.particles.count,
        scene.batch_mass()
    );
    if scene.coarse_grain() != 1.0 {
        coarse_grain_section(scene, &mut o);
    }
    let scales = ContactScales::of(scene)?;
    contact_section(scene, &scales, &mut o);
    time_step_table(scene, &scales, &mut o)?;
    let app = Apparatus::build(scene)?;
    gas_section(scene, &app, &mut o)?;
    if scene.heat.enabled {
        heat_section(scene, &mut o);
    }
    binder::binder_section(scene, &mut o)?;
    mesh_section(scene, &app, &mut o);
    memory_section(scene, &app, &mut o)?;
    let steps = (scene.scene.startup + scene.scene.duration) / scene.scene.dem_dt;
    let _ = writeln!(
        o,
        "run: {:.3e} DEM steps, {:.3e} gas steps, {:.3e} particle-steps",
        steps,
        steps / scene.interval() as f64,
        steps * scene.parcel_count() as f64
    );
    if probe {
        match checkpoint {
            Some(path) => probe_checkpoint(scene, path, &mut o)?,
            None => probe_poured(scene, &mut o)?,
        }
    }
    Ok(o)
}

/// The parcels of a coarse-grained scene: how many, their size, the
/// largest `k` the cells and gaps allow, and a warning for each part (a
/// tube's bore, its gap) fewer than 5 parcels across.
fn coarse_grain_section(scene: &Scene, o: &mut String) {
    let k = scene.coarse_grain();
    let d = scene.max_diameter();
    let (k_max, what) = scene.coarse_grain_limit();
    let _ = writeln!(
        o,
        "coarse grain: k = {k}, each parcel {:.4} m standing for {:.3} particles: {} parcels for the {} real particles; at most k = {k_max:.3} (bound by {what})",
        d,
        scene.parcel_multiplicity(),
        scene.parcel_count(),
        scene.particles.count,
    );
    let mut across = Vec::new();
    for t in &scene.parts().tubes {
        across.push((format!("{} {:?}'s bore", t.key, t.name), t.inner_diameter));
        across.push((format!("{} {:?}'s gap", t.key, t.name), t.gap));
    }
    for (what, width) in across {
        let n = width / d;
        if n < 5.0 {
            let _ = writeln!(
                o,
                "  warning: {what} is {n:.2} parcels across ({width:.4} m), fewer than 5: the parcels resolve it coarsely"
            );
        }
    }
    for z in &scene.parts().zones {
        let (share, widest) = zone_share_under(z, 5.0 * d);
        if share > 0.0 {
            let _ = writeln!(
                o,
                "  warning: {} {:?} is fewer than 5 parcels across over {:.0} % of its length (at most {:.2} parcels across): which parcels it holds, and for how long, is resolved by a few parcels",
                z.key,
                z.name,
                100.0 * share,
                widest / d,
            );
        }
    }
}

/// The share of a zone's length over which it is narrower than `width`
/// (a cone's or cylinder's diameter, a hollow cone's sheet measured
/// across the axis on one side), and its greatest width.
fn zone_share_under(z: &ZoneSpec, width: f64) -> (f64, f64) {
    // width(s) = s * slope for the cones, constant for the cylinder
    let slope = match z.shape {
        ZoneShapeKey::Cone => 2.0 * (0.5 * z.angle).tan(),
        ZoneShapeKey::Bicone => (0.5 * z.angle).tan() - (0.5 * z.inner_angle).tan(),
        ZoneShapeKey::Cylinder => {
            let w = 2.0 * z.radius;
            return (if w < width { 1.0 } else { 0.0 }, w);
        }
    };
    let widest = slope * z.length;
    ((width / widest).min(1.0), widest)
}

/// The smallest particle of the scene as a contact sphere.
fn smallest_sphere(scene: &Scene) -> Result<Sphere, SceneError> {
    let m = &scene.material;
    let material = granflow_contact::Material::from_shear_modulus(m.shear_modulus, m.poisson_ratio)
        .map_err(|e| SceneError::physics("material", e))?;
    let dmin = scene
        .sizes()
        .iter()
        .map(|s| s[0])
        .fold(f64::INFINITY, f64::min);
    Sphere::new(0.5 * dmin, scene.particles.density, material)
        .map_err(|e| SceneError::physics("particles", e))
}

/// The smallest particle's contact time scales, which the contact lines
/// and the time-step table share.
struct ContactScales {
    small: Sphere,
    /// The Rayleigh step (s).
    ray: f64,
    /// The Hertz contact of two at [`IMPACT_SPEED`].
    hz: HertzImpact,
}

impl ContactScales {
    fn of(scene: &Scene) -> Result<Self, SceneError> {
        let small = smallest_sphere(scene)?;
        let pair = PairProperties::particle_particle(&small, &small);
        Ok(Self {
            small,
            ray: rayleigh_time_step(&small),
            hz: hertz_impact(&pair, IMPACT_SPEED).map_err(|e| SceneError::physics("contact", e))?,
        })
    }
}

/// The Rayleigh step and the Hertz contact at [`IMPACT_SPEED`].
fn contact_section(scene: &Scene, c: &ContactScales, o: &mut String) {
    let (small, ray, hz) = (&c.small, c.ray, &c.hz);
    let dt = scene.scene.dem_dt;
    let _ = writeln!(o, "contact:");
    let _ = writeln!(
        o,
        "  Rayleigh step            {ray:.4e} s (dem_dt = {dt:.3e} s is {:.1} % of it; the limit is 30 %)",
        100.0 * dt / ray
    );
    let _ = writeln!(
        o,
        "  Hertz contact at {IMPACT_SPEED} m/s  {:.4e} s ({:.1} DEM steps), overlap {:.3e} m ({:.2} % of d)",
        hz.duration,
        hz.duration / dt,
        hz.max_overlap,
        100.0 * hz.max_overlap / (2.0 * small.radius())
    );
}

/// The restitution achieved at four DEM steps, through the contact
/// harness (worst of four contact phases at 1 and 11 m/s).
fn time_step_table(scene: &Scene, c: &ContactScales, o: &mut String) -> Result<(), SceneError> {
    let m = &scene.material;
    let (small, ray, hz) = (c.small, c.ray, &c.hz);
    let _ = writeln!(
        o,
        "  time step choice (the paper's particles: restitution achieved in a pair impact through the contact harness, worst of four contact phases, against the requested {}):",
        m.restitution
    );
    let _ = writeln!(
        o,
        "  {:>9} {:>15} {:>15} {:>15} {:>13}",
        "dt (s)", "e error 1 m/s", "e error 11 m/s", "steps/contact", "run steps"
    );
    let model = crate::simulation::contact_model(scene)?;
    for dt_k in [2e-6, 3e-6, 4e-6, 5e-6] {
        let mut worst = [0.0f64; 2];
        for (k, v) in [1.0, IMPACT_SPEED].into_iter().enumerate() {
            for phase in [0.0, 0.25, 0.5, 0.75] {
                let setup = granflow_contact::impact::ImpactSetup {
                    a: small,
                    b: granflow_contact::impact::Target::Sphere(small),
                    velocity_a: nalgebra::Vector3::new(0.0, 0.0, -v),
                    omega_a: nalgebra::Vector3::zeros(),
                    velocity_b: nalgebra::Vector3::zeros(),
                    omega_b: nalgebra::Vector3::zeros(),
                    dt: dt_k,
                    phase,
                    scheme: granflow_contact::impact::Scheme::Predicted,
                };
                let e = granflow_contact::impact::simulate_impact(&model, &setup)
                    .map_err(|e| SceneError::physics("contact", e))?
                    .restitution;
                worst[k] = worst[k].max((e - m.restitution).abs() / m.restitution);
            }
        }
        let steps = (scene.scene.startup + scene.scene.duration) / dt_k;
        let _ = writeln!(
            o,
            "  {dt_k:>9.1e} {:>14.3} % {:>14.3} % {:>15.1} {:>13.3e}{}",
            100.0 * worst[0],
            100.0 * worst[1],
            hz.duration / dt_k,
            steps,
            if dt_k > 0.3 * ray {
                "  (above 0.3 Rayleigh: refused)"
            } else {
                ""
            }
        );
    }
    Ok(())
}

/// The gas, its fluidization velocities, the plate zones and the nozzle
/// (with a warning above [`MACH_WARNING`]).
fn gas_section(scene: &Scene, app: &Apparatus, o: &mut String) -> Result<(), SceneError> {
    let rho = app.gas_density;
    let mu = apparatus::gas_viscosity(scene)?;
    let s = Suspension {
        // The real particles' (a parcel's drag is k^3 times one's).
        diameter: scene.max_diameter() / scene.coarse_grain(),
        particle_density: scene.particles.density,
        gas_density: rho,
        viscosity: mu,
        gravity: 9.81,
    };
    let umf = minimum_fluidization_wen_yu(&s).map_err(|e| SceneError::physics("drag", e))?;
    let ut = terminal_velocity(SingleSphere::SchillerNaumann, &s)
        .map_err(|e| SceneError::physics("drag", e))?;
    let _ = writeln!(
        o,
        "gas: air at {:.2} K, {:.0} Pa: density {rho:.4} kg/m3, viscosity {mu:.4e} Pa s",
        scene.gas.temperature, scene.gas.pressure
    );
    let _ = writeln!(
        o,
        "  u_mf (Wen-Yu)            {umf:.3} m/s; terminal velocity (Schiller-Naumann) {ut:.2} m/s"
    );
    for (k, z) in app.zones.iter().enumerate() {
        let _ = writeln!(
            o,
            "  plate zone {k}: {}, {:.2} m/s = {:.2} u_mf, {:.5} m3/s ({:.1} m3/h), faces {:.5} m2 for {:.5} m2, porosity {}",
            z.label,
            z.velocity,
            z.velocity / umf,
            z.flow,
            z.flow * 3600.0,
            z.face_area,
            z.area,
            z.porosity
        );
    }
    let _ = writeln!(
        o,
        "  plate flow               {:.5} m3/s ({:.1} m3/h)",
        app.plate_flow(),
        app.plate_flow() * 3600.0
    );
    for n in &app.nozzles {
        let mach = n.exit_velocity / scene.nozzle_sound_speed();
        let _ = writeln!(
            o,
            "  nozzle {:?}: tip ({:.4}, {:.4}, {:.4}) m along ({:.3}, {:.3}, {:.3}), {:.3e} m3/s ({:.2} m3/h) at {:.1} m/s (Mach {mach:.2}), thrust {:.4} N over {} cells, suspension {:.3e} kg/s",
            n.name,
            n.tip.x,
            n.tip.y,
            n.tip.z,
            n.axis.x,
            n.axis.y,
            n.axis.z,
            n.flow,
            n.flow * 3600.0,
            n.exit_velocity,
            n.thrust,
            n.momentum_cells.len(),
            n.suspension_rate
        );
        if mach > MACH_WARNING {
            let _ = writeln!(
                o,
                "  warning: the nozzle {:?}'s exit is at Mach {mach:.2} (above {MACH_WARNING}): the jet enters as an incompressible momentum source ({:.4} N), which stands in for a compressible jet; its expansion near the tip is not modelled",
                n.name, n.thrust
            );
        }
    }
    for z in &app.spray_zones {
        let _ = writeln!(
            o,
            "  zone {:?}: {:?} from nozzle {:?}, {}",
            z.name,
            z.zone.shape(),
            app.nozzles[z.nozzle].name,
            if z.deposit {
                format!("deposits on {} levels", z.levels)
            } else {
                "probe (residence only)".into()
            }
        );
    }
    Ok(())
}

/// Heat and mass transfer: inlet, film, suspension, exchange interval and
/// walls.
fn heat_section(scene: &Scene, o: &mut String) {
    let hs = &scene.heat;
    let tau = scene.gas_relaxation_time();
    let _ = writeln!(
        o,
        "heat: inlet air {:.2} K, Y {:.4} kg/kg; film {:.1e} m, suspension {:.2e} kg/s at {:.2} K ({:.0} % solids); {:?}; exchange every {} gas step(s) = {:.2e} s, {:.2} of the gas's relaxation time in a packed bed ({tau:.3e} s; above 1 is refused)",
        scene.gas.temperature,
        hs.humidity,
        hs.film_thickness,
        scene.spray.suspension_rate,
        hs.suspension_temperature,
        100.0 * hs.solids_fraction,
        hs.correlation,
        hs.exchange_every,
        hs.exchange_every as f64 * scene.scene.gas_dt,
        hs.exchange_every as f64 * scene.scene.gas_dt / tau
    );
    let walls = if hs.wall_coefficient > 0.0 {
        format!(
            "{} W/(m2 K) to {:.2} K",
            hs.wall_coefficient,
            hs.wall_temperature.unwrap_or(scene.gas.temperature)
        )
    } else {
        "adiabatic".to_string()
    };
    let _ = writeln!(o, "  walls {walls}");
}

/// The gas mesh and the draft tube's cells.
fn mesh_section(scene: &Scene, app: &Apparatus, o: &mut String) {
    let d = scene.max_diameter();
    let mesh = &app.mesh;
    let n = mesh.n();
    let h = mesh.h();
    let _ = writeln!(
        o,
        "mesh: {} x {} x {} = {} cells of {:.4} x {:.4} x {:.4} m ({:.2}, {:.2}, {:.2} d); {} blocked, {} open, {} faces closed by thin walls",
        n[0],
        n[1],
        n[2],
        mesh.cells(),
        h.x,
        h.y,
        h.z,
        h.x / d,
        h.y / d,
        h.z / d,
        app.blocked_cells,
        mesh.open_cells(),
        app.closed_faces
    );
    for t in &app.tubes {
        let _ = writeln!(
            o,
            "draft tube {:?}: axis at ({:.4}, {:.4}) m, bore {:.4} m, rims at {:.4} and {:.4} m; {:.1} cells across the bore",
            t.name,
            t.centre.0,
            t.centre.1,
            2.0 * t.inner,
            t.bottom,
            t.top,
            2.0 * t.inner / h.x
        );
    }
}

/// The memory the run needs, refused above 80 % of this machine's.
fn memory_section(scene: &Scene, app: &Apparatus, o: &mut String) -> Result<(), SceneError> {
    let bytes =
        scene.parcel_count() as f64 * BYTES_PER_PARTICLE + app.mesh.cells() as f64 * BYTES_PER_CELL;
    let have = machine_memory();
    let _ = writeln!(
        o,
        "memory: about {:.2} GB{}",
        bytes / 1e9,
        have.map_or(String::new(), |h| format!(
            " of this machine's {:.1} GB",
            h / 1e9
        ))
    );
    if let Some(h) = have
        && bytes > 0.8 * h
    {
        return Err(SceneError::value(
            "particles.count",
            scene.particles.count,
            format!(
                "the scene needs about {:.1} GB, more than 80 % of this machine's {:.1} GB",
                bytes / 1e9,
                h / 1e9
            ),
        ));
    }
    Ok(())
}

/// Seconds as `S s (H h)`.
fn wall(s: f64) -> String {
    format!("{s:.0} s ({:.2} h)", s / 3600.0)
}

/// The walls in the probe: the STL triangles, the per-particle candidate
/// lists (4 bytes an entry), and the wall kernel's share of the rounds.
fn walls_line(sim: &Simulation, shares: &[f64], of: &str, o: &mut String) {
    let st = sim.dem().stats();
    let (s0, s1) = span(shares);
    let _ = writeln!(
        o,
        "walls: {} walls, {} STL triangles; candidate lists {:.2} MB ({} particle-wall, {} particle-triangle entries); the wall kernel {:.1} to {:.1} % {of}",
        sim.apparatus.walls.walls().len(),
        sim.apparatus.triangles,
        4.0 * (st.wall_candidates + st.triangle_candidates + st.wall_particles) as f64 / 1e6,
        st.wall_candidates,
        st.triangle_candidates,
        100.0 * s0,
        100.0 * s1
    );
}

/// The lowest and highest of `v`.
fn span(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// The probe of the poured, loose batch (no checkpoint given): per round,
/// 200 DEM steps and three coupled gas steps; the run's wall time from
/// each round's rates, as the range over the rounds.
fn probe_poured(scene: &Scene, o: &mut String) -> Result<(), SceneError> {
    let dt = scene.scene.dem_dt;
    let steps = (scene.scene.startup + scene.scene.duration) / dt;
    let mut sim = Simulation::new(scene.clone())?;
    let (k, g) = (200usize, 3usize);
    let mut dem_rates = Vec::new();
    let mut estimates = Vec::new();
    if scene.gas.enabled {
        // The gas starts once, after the first round's DEM steps; each
        // round then times its DEM steps within the coupled state.
        sim.engine
            .dem_mut()
            .run(k)
            .map_err(|e| SceneError::physics("dem", e))?;
        sim.start_gas()?;
    }
    let mut shares = Vec::new();
    for _ in 0..PROBE_ROUNDS {
        let w0 = sim.dem().timing().walls;
        let t = Instant::now();
        sim.engine
            .dem_mut()
            .run(k)
            .map_err(|e| SceneError::physics("dem", e))?;
        let dem_per_step = t.elapsed().as_secs_f64() / k as f64;
        shares.push((sim.dem().timing().walls - w0) / (dem_per_step * k as f64));
        let gas_per_step = if scene.gas.enabled {
            let t = Instant::now();
            for _ in 0..g {
                sim.step()?;
            }
            let per_interval = t.elapsed().as_secs_f64() / g as f64;
            (per_interval - scene.interval() as f64 * dem_per_step).max(0.0)
        } else {
            0.0
        };
        dem_rates.push(scene.parcel_count() as f64 / dem_per_step);
        estimates.push(steps * dem_per_step + steps / scene.interval() as f64 * gas_per_step);
    }
    let (r0, r1) = span(&dem_rates);
    let (e0, e1) = span(&estimates);
    walls_line(&sim, &shares, "of the DEM steps", o);
    let _ = writeln!(
        o,
        "probe of the poured, loose batch ({PROBE_ROUNDS} rounds): {r0:.3e} to {r1:.3e} particle-steps/s in the DEM; a settled or fluidized bed steps at another rate (`granflow check SCENE --restart CHECKPOINT` probes a run's own state)"
    );
    let _ = writeln!(
        o,
        "estimated wall time: {} to {}, without the settling",
        wall(e0),
        wall(e1)
    );
    Ok(())
}

/// The probe of a checkpoint of the scene (or of a variant of it, as
/// `granflow run --fork` takes one): per round, coupled gas intervals
/// stepped as the run steps them, from the checkpoint's state;
/// the whole run's and the rest's wall time as the range over the rounds.
fn probe_checkpoint(scene: &Scene, path: &Path, o: &mut String) -> Result<(), SceneError> {
    // As a fork: the scene may change the keys a variant may (its pressure
    // solve's settings, the DEM step, the drag), and the probe steps the
    // checkpoint's state with the scene's own.
    let (mut sim, forked) = crate::checkpoint::read_fork(path, scene.clone())?;
    if !forked.is_empty() {
        let _ = writeln!(
            o,
            "the checkpoint's state stepped with this scene's {}",
            forked.join("; ")
        );
    }
    let from = sim.time;
    sim.start_gas()?;
    let intervals = (scene.scene.startup + scene.scene.duration) / scene.scene.gas_dt;
    let left = ((scene.scene.startup + scene.scene.duration - from) / scene.scene.gas_dt).max(0.0);
    // One interval not timed (the restore's first list builds, the gas's
    // first solve from the stored pressure), then rounds of about 2e7
    // particle-steps (4 intervals of the full Wurster), at least 2.
    sim.step()?;
    let g =
        (2e7 / (scene.parcel_count() as f64 * scene.interval() as f64)).clamp(2.0, 50.0) as usize;
    let (mut per, mut rates, mut shares) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..PROBE_ROUNDS {
        let s0 = sim.particle_steps();
        let w0 = sim.dem().timing().walls;
        let t = Instant::now();
        for _ in 0..g {
            sim.step()?;
        }
        let w = t.elapsed().as_secs_f64();
        per.push(w / g as f64);
        rates.push((sim.particle_steps() - s0) / w);
        shares.push((sim.dem().timing().walls - w0) / w);
    }
    walls_line(&sim, &shares, "of the coupled steps", o);
    let (p0, p1) = span(&per);
    let (r0, r1) = span(&rates);
    let _ = writeln!(
        o,
        "probe of {} at t = {from:.4} s ({} state; {PROBE_ROUNDS} rounds of {g} gas steps): {r0:.3e} to {r1:.3e} particle-steps/s, {:.3} to {:.3} s per gas step with the DEM",
        path.display(),
        if sim.coupled() {
            "a coupled"
        } else {
            "a settled"
        },
        p0,
        p1
    );
    let _ = writeln!(
        o,
        "estimated wall time: {} to {} for the whole run, without the settling; {} to {} from the checkpoint's time",
        wall(p0 * intervals),
        wall(p1 * intervals),
        wall(p0 * left),
        wall(p1 * left)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zone(shape: ZoneShapeKey, angle: f64, inner_angle: f64, radius: f64) -> ZoneSpec {
        ZoneSpec {
            key: "zone".into(),
            name: "z".into(),
            nozzle: 0,
            shape,
            angle,
            inner_angle,
            radius,
            length: 0.05,
            deposit: true,
            levels: 10,
        }
    }

    #[test]
    fn zone_width_share_is_the_cones_geometry() {
        // The paper's cone (40 deg, 50 mm) and parcels of 6 mm: 5 parcels
        // (30 mm) across at s = 0.03 / (2 tan 20 deg) = 41.21 mm of 50, its
        // mouth 36.40 mm wide; exact geometry, so to round-off.
        let (share, widest) = zone_share_under(
            &zone(ZoneShapeKey::Cone, 40f64.to_radians(), 0.0, 0.0),
            0.03,
        );
        assert!((widest - 0.1 * 20f64.to_radians().tan()).abs() < 1e-15);
        assert!((share - 0.03 / widest).abs() < 1e-15 && (share - 0.8243).abs() < 1e-4);
        // A hollow cone's sheet between 30 and 40 deg (half-angles 15 and
        // 20): s (tan 20 - tan 15) = 0.05 * 0.09602 = 4.80 mm at its mouth,
        // all of it under 30 mm.
        let (share, widest) = zone_share_under(
            &zone(
                ZoneShapeKey::Bicone,
                40f64.to_radians(),
                30f64.to_radians(),
                0.0,
            ),
            0.03,
        );
        assert_eq!(share, 1.0);
        assert!(
            (widest - 0.05 * (20f64.to_radians().tan() - 15f64.to_radians().tan())).abs() < 1e-15
        );
        // A cylinder is all under or all over.
        assert_eq!(
            zone_share_under(&zone(ZoneShapeKey::Cylinder, 0.0, 0.0, 0.01), 0.03),
            (1.0, 0.02)
        );
        assert_eq!(
            zone_share_under(&zone(ZoneShapeKey::Cylinder, 0.0, 0.0, 0.02), 0.03),
            (0.0, 0.04)
        );
    }
}
