//! What the walls cost in the apparatus: a Wurster bed from a checkpoint
//! stepped with the gas off for `STEPS` DEM steps with its analytic walls,
//! then with the same chamber as one triangle mesh (plate, cone, cylinder,
//! lid, draft tube and nozzle body revolved with `AROUND` segments and
//! 10 mm pieces along the profile), in one run: the engine's time split and
//! the walls' share of the step.
//!
//! `cargo bench --bench wall_share -- SCENE|- CHECKPOINT [STEPS] [AROUND] [WARMUP]`
//!
//! SCENE is a scene file, or `-` for the scene the checkpoint carries.

#[path = "engine_timing/mod.rs"]
mod engine_timing;

use std::path::Path;

use granflow::checkpoint;
use granflow_dem::{Dem, DemState};
use granflow_walls::tessellate::revolve;
use granflow_walls::{Geometry, MeshWall, Wall, WallSet};

fn run(
    label: &str,
    dem: &mut Dem,
    warmup: usize,
    steps: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    dem.run(warmup)?;
    let before = dem.timing();
    let (r0, s0) = (dem.stats().rebuilds, dem.stats().sorts);
    let t = std::time::Instant::now();
    dem.run(steps)?;
    let wall = t.elapsed().as_secs_f64();
    let after = dem.timing();
    let d = |a: f64, b: f64| 1e3 * (a - b) / steps as f64;
    let total = 1e3 * wall / steps as f64;
    let walls = d(after.walls, before.walls);
    println!(
        "{label:<34} {total:>7.3} ms/step: integrate {:.3}, lists {:.3}, pairs {:.3}, walls {walls:.3} ({:.1} %), sum {:.3}; {} wall contacts, {} list builds, {} re-sorts; {} particles with {} wall and {} triangle candidates; {} pairs, {} touching; state {:016x}",
        d(after.integrate, before.integrate),
        d(after.lists, before.lists),
        d(after.pairs, before.pairs),
        100.0 * walls / total,
        d(after.sum, before.sum),
        dem.stats().wall_contacts,
        dem.stats().rebuilds - r0,
        dem.stats().sorts - s0,
        dem.stats().wall_particles,
        dem.stats().wall_candidates,
        dem.stats().triangle_candidates,
        dem.stats().pairs,
        dem.stats().contacts,
        engine_timing::state_hash(dem)
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let usage = "usage: SCENE|- CHECKPOINT [STEPS] [AROUND]";
    let ckpt = args.get(2).ok_or(usage)?;
    let scene = engine_timing::scene_for(args.get(1).ok_or(usage)?, ckpt)?;
    let steps: usize = args.get(3).map_or(Ok(500), |s| s.parse())?;
    let around: usize = args.get(4).map_or(Ok(256), |s| s.parse())?;
    // Steps before the timing: a bed switched onto facets (inside the true
    // surface by up to the sagitta, 11 um at 256 segments on 0.15 m) is
    // pushed off them first; the timing starts once that has died out.
    let warmup: usize = args.get(5).map_or(Ok(2000), |s| s.parse())?;
    let sim = checkpoint::read(Path::new(ckpt), scene.clone())?;
    let state: DemState = sim.dem().state();
    let model = granflow::simulation::contact_model(&scene)?;
    let cfg = granflow::simulation::dem_config(&scene, &sim.apparatus)?;
    println!(
        "{} particles, {} analytic walls",
        state.particles.len(),
        sim.apparatus.walls.walls().len()
    );
    let mut analytic = Dem::from_state(state.clone(), sim.apparatus.walls.clone(), model, cfg)?;
    run("analytic walls", &mut analytic, warmup, steps)?;
    // The same chamber as one mesh.
    let a = &scene.apparatus;
    let top = scene.chamber_top();
    let r0 = 0.5 * a.chamber[0][1];
    let mut profiles: Vec<Vec<(f64, f64)>> = vec![
        vec![(0.0, 0.0), (0.0, r0)],
        a.chamber.iter().map(|p| (p[0], 0.5 * p[1])).collect(),
        vec![
            (top, 0.5 * a.chamber.last().map_or(0.0, |p| p[1])),
            (top, 0.0),
        ],
    ];
    if let Some(t) = &a.draft_tube {
        let (ri, ro) = (
            0.5 * t.inner_diameter,
            0.5 * t.inner_diameter + t.wall_thickness,
        );
        profiles.push(vec![
            (t.gap, ri),
            (t.gap + t.length, ri),
            (t.gap + t.length, ro),
            (t.gap, ro),
            (t.gap, ri),
        ]);
    }
    if let Some(n) = a.nozzle.as_ref().filter(|n| n.body_diameter > 0.0) {
        let rb = 0.5 * n.body_diameter;
        profiles.push(vec![(0.0, rb), (n.tip_height, rb), (n.tip_height, 0.0)]);
    }
    let mut soup = granflow_walls::stl::TriangleSoup::default();
    for pr in &profiles {
        let s = revolve(pr, around, 0.01)?;
        let base = soup.vertices.len() as u32;
        soup.vertices.extend(s.vertices);
        soup.triangles
            .extend(s.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let mesh = MeshWall::new("wurster chamber", &soup, false)?;
    println!("mesh: {} triangles", mesh.len());
    let mut walls = WallSet::new();
    walls.push(Wall::fixed(Geometry::Mesh(Box::new(mesh))));
    let mut s2 = state;
    s2.wall_histories.iter_mut().for_each(|h| h.clear());
    let mut meshed = Dem::from_state(s2, walls, model, cfg)?;
    run(
        "the chamber as one triangle mesh",
        &mut meshed,
        warmup,
        steps,
    )?;
    Ok(())
}
