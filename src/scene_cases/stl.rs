//! `stl-apparatus-matches-analytic`: the quick Wurster as analytic walls
//! and as STL meshes (`scenes/wurster_stl_quick.toml`, the same geometry
//! revolved by `granflow stl`) are one apparatus:
//!
//! - the gas cells the meshes block are those the analytic walls block,
//!   but for cells on the walls' surface, each within one cell layer of a
//!   cell the other form blocks alike (the count more than a layer off: 0);
//! - particles shot at 11 m/s in all directions at the chamber's and the
//!   tube's meshes stay inside the vessel and out of the tube's wall (the
//!   leaks: 0);
//! - from one circulating state (the quick Wurster's checkpoint at its
//!   statistics start, `tests/data/contrast/`), restored into both forms
//!   with the wall-contact histories cleared in both, a window of the
//!   coupled run gives the same tube solids flux, bed height and median
//!   pass time through the spray zone: each difference within three
//!   standard deviations of the difference of two independent window
//!   means, `3 s / sqrt(2)`, where `s` is the standard deviation of the
//!   analytic run's four sub-window means (the mean of four sub-windows
//!   has `s / 2`, the difference of two such means `s / sqrt(2)`). The
//!   two runs part chaotically within milliseconds, so their windows are
//!   two samples of one flow; a wrong wall (a tube missing, a leak, a
//!   vessel the wrong size) moves the flux by far more.

use std::path::PathBuf;
use std::time::Instant;

use granflow_dem::{Dem, Particles};
use granflow_verify::{Options, Quantity};
use nalgebra::Vector3;

use super::{WURSTER_QUICK, failed};
use crate::apparatus::Apparatus;
use crate::checkpoint;
use crate::output::series::observe;
use crate::scene::Scene;
use crate::simulation::{Simulation, contact_model, dem_config};

const CASE: &str = "stl-apparatus-matches-analytic";
const STL_QUICK: &str = include_str!("../../scenes/wurster_stl_quick.toml");

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

fn stl_scene() -> Result<Scene, String> {
    let mut s =
        Scene::parse(STL_QUICK, "scenes/wurster_stl_quick.toml").map_err(|e| e.to_string())?;
    s.base_dir = Some(scenes_dir());
    s.validate().map_err(|e| e.to_string())?;
    Ok(s)
}

/// Cells blocked by one form and not the other, and of those the ones with
/// no neighbour in the plane (8 around) blocked alike in the other form.
fn blocked_cells(a: &Apparatus, b: &Apparatus) -> (usize, usize) {
    let (ma, mb) = (&a.mesh, &b.mesh);
    let (mut differ, mut far) = (0, 0);
    for c in ma.interior_cells() {
        if ma.is_solid(c) == mb.is_solid(c) {
            continue;
        }
        differ += 1;
        let x = ma.coords(c);
        let n = ma.n();
        let near = (-1..=1).any(|dx: isize| {
            (-1..=1).any(|dy: isize| {
                let (i, j) = (x[0] + dx, x[1] + dy);
                i >= 0
                    && j >= 0
                    && (i as usize) < n[0]
                    && (j as usize) < n[1]
                    && mb.is_solid(mb.idx(i, j, x[2])) == ma.is_solid(c)
            })
        });
        if !near {
            far += 1;
        }
    }
    (differ, far)
}

/// Particles shot at 11 m/s at the walls of `app` (in the annulus and in
/// the tube's bore, random directions, no gravity, no gas) for `time`
/// seconds: how many end outside the vessel, below the plate, above the
/// lid or inside the tube's wall, of how many, and the wall impacts.
fn leaks(scene: &Scene, app: &Apparatus, n: usize, time: f64) -> Result<(usize, usize), String> {
    let e = |e: granflow_dem::DemError| e.to_string();
    let d = scene.max_diameter();
    let t = app.tube().ok_or("no tube")?.clone();
    let mut p = Particles::new();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut rand = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut tries = 0;
    while p.len() < n && tries < 100 * n {
        tries += 1;
        let z = 0.03 + 0.15 * rand();
        let a = std::f64::consts::TAU * rand();
        let bore = rand() < 0.3;
        let r = if bore {
            (t.inner - d) * rand().sqrt()
        } else {
            let (lo, hi) = (t.outer + d, scene.chamber_radius(z) - d);
            lo + (hi - lo) * rand()
        };
        let x = Vector3::new(r * a.cos(), r * a.sin(), z);
        if p.position.iter().any(|q| (q - x).norm() < 2.0 * d) {
            continue;
        }
        p.push(x, 0.5 * d, scene.particles.density)
            .map_err(|e| e.to_string())?;
        let (u, w) = (2.0 * rand() - 1.0, std::f64::consts::TAU * rand());
        let s = (1.0 - u * u).sqrt();
        let k = p.len() - 1;
        p.velocity[k] = 11.0 * Vector3::new(s * w.cos(), s * w.sin(), u);
    }
    let mut cfg = dem_config(scene, app).map_err(|e| e.to_string())?;
    cfg.gravity = Vector3::zeros();
    let model = contact_model(scene).map_err(|e| e.to_string())?;
    let mut dem = Dem::new(p, app.walls.clone(), model, cfg).map_err(e)?;
    let steps = (time / scene.scene.dem_dt).round() as usize;
    dem.run(steps).map_err(e)?;
    let top = scene.chamber_top();
    let out = dem
        .particles
        .position
        .iter()
        .filter(|x| {
            let rho = x.x.hypot(x.y);
            let in_wall = x.z > t.bottom && x.z < t.top && rho > t.inner && rho < t.outer;
            x.z < 0.0 || x.z > top || rho > scene.chamber_radius(x.z) || in_wall
        })
        .count();
    Ok((out, dem.particles.len()))
}

/// Means of a window and the standard deviation of its four sub-window
/// means, for the tube flux, the bed height and the median pass.
struct Window {
    flux: (f64, f64),
    bed: (f64, f64),
    pass: (f64, f64),
    passes: usize,
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

fn window(sim: &mut Simulation, length: f64, subs: usize) -> Result<Window, String> {
    let interval = sim.scene.interval() as f64 * sim.scene.scene.dem_dt;
    let start = sim.time;
    let (mut flux, mut bed, mut pass) = (Vec::new(), Vec::new(), Vec::new());
    let mut done = 0;
    for k in 1..=subs {
        let end = start + length * k as f64 / subs as f64;
        let (mut f, mut b, mut count) = (0.0, 0.0, 0usize);
        while sim.time < end - 0.5 * interval {
            sim.step().map_err(|e| e.to_string())?;
            let o = observe(sim, 0.0, 0.0);
            f += o.tube_flux;
            b += o.bed_height;
            count += 1;
        }
        flux.push(f / count.max(1) as f64);
        bed.push(b / count.max(1) as f64);
        let s = sim.spray.as_ref().ok_or("no spray zone")?;
        let durations = s.tracker.pass_durations();
        pass.push(crate::output::study::quantile(&durations[done..], 0.5));
        done = durations.len();
    }
    let durations = &sim.spray.as_ref().ok_or("no spray zone")?.tracker;
    let all = durations.pass_durations();
    Ok(Window {
        flux: (mean_sd(&flux).0, mean_sd(&flux).1),
        bed: (mean_sd(&bed).0, mean_sd(&bed).1),
        pass: (crate::output::study::quantile(all, 0.5), mean_sd(&pass).1),
        passes: all.len(),
    })
}

pub(super) fn run(o: &Options) -> Vec<Quantity> {
    let t0 = Instant::now();
    let analytic_scene = match Scene::load(WURSTER_QUICK, "scenes/wurster_quick.toml") {
        Ok(s) => s,
        Err(e) => return failed(CASE, "wurster-quick", e.to_string()),
    };
    let stl = match stl_scene() {
        Ok(s) => s,
        Err(e) => return failed(CASE, "wurster-stl-quick", e),
    };
    let (app_a, app_s) = match (Apparatus::build(&analytic_scene), Apparatus::build(&stl)) {
        (Ok(a), Ok(s)) => (a, s),
        (Err(e), _) | (_, Err(e)) => return failed(CASE, "apparatus", e.to_string()),
    };
    let geometry_s = t0.elapsed().as_secs_f64();
    let (differ, far) = blocked_cells(&app_s, &app_a);
    let mut out = vec![
        Quantity::absolute(
            CASE,
            "gas cells blocked more than a cell layer off the analytic walls' (STL)",
            0.0,
            far as f64,
            0.0,
            geometry_s,
        )
        .param("cells_differing", differ)
        .param("cells", app_a.mesh.cells())
        .param("triangles", app_s.triangles),
    ];
    // Leaks: the meshes' and, as the control, the analytic walls'.
    let (n, time) = if o.quick { (150, 0.004) } else { (600, 0.01) };
    let t = Instant::now();
    match (
        leaks(&stl, &app_s, n, time),
        leaks(&analytic_scene, &app_a, n, time),
    ) {
        (Ok((ls, ns)), Ok((la, _))) => out.push(
            Quantity::absolute(
                CASE,
                "particles out of the STL vessel or in the tube's wall after 11 m/s shots",
                0.0,
                ls as f64,
                0.0,
                t.elapsed().as_secs_f64(),
            )
            .param("particles", ns)
            .param("time_s", time)
            .param("analytic_walls_leaks", la),
        ),
        (Err(e), _) | (_, Err(e)) => return failed(CASE, "11 m/s shots", e),
    }
    // One state, both forms, one window each.
    let length = if o.quick { 0.06 } else { 0.2 };
    let t = Instant::now();
    let ckpt = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/contrast/wurster_quick-0.5.ckpt");
    let base = match checkpoint::read(&ckpt, analytic_scene.clone()) {
        Ok(s) => s,
        Err(e) => return failed(CASE, "restoring the quick Wurster", e.to_string()),
    };
    let forms = (base.transplant(analytic_scene), base.transplant(stl));
    let (mut a, mut s) = match forms {
        (Ok(a), Ok(s)) => (a, s),
        (Err(e), _) | (_, Err(e)) => return failed(CASE, "transplant", e.to_string()),
    };
    let (wa, ws) = match (window(&mut a, length, 4), window(&mut s, length, 4)) {
        (Ok(x), Ok(y)) => (x, y),
        (Err(e), _) | (_, Err(e)) => return failed(CASE, "window", e),
    };
    let wall = t.elapsed().as_secs_f64();
    let tol = |sd: f64| 3.0 * sd / std::f64::consts::SQRT_2;
    for (name, x, y) in [
        ("tube solids flux (kg/s)", wa.flux, ws.flux),
        (
            "bed height (m, 95th percentile of the centres)",
            wa.bed,
            ws.bed,
        ),
        (
            "median pass time through the spray zone (s)",
            wa.pass,
            ws.pass,
        ),
    ] {
        out.push(
            Quantity::absolute(
                CASE,
                format!("STL against analytic: {name}"),
                x.0,
                y.0,
                tol(x.1),
                wall,
            )
            .param("window_s", length)
            .param("sub_window_sd", x.1)
            .param("analytic_passes", wa.passes)
            .param("stl_passes", ws.passes),
        );
    }
    out
}
