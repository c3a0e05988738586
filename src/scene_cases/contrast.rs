//! `spray-apparatus-contrast`: the paper's qualitative result on the quick
//! scenes, every CI run. Both quick scenes (6,000 particles, the paper's
//! apparatus scaled laterally) are restored from checkpoints at their
//! statistics start (0.5 s: the Wurster circulating, the top-spray bed
//! bubbling; `tests/data/contrast/`, made by `granflow run` of the shipped
//! scenes, see `tests/data/contrast/README.md`) and run on through a
//! window of spray-zone statistics here, with the engine under test.
//!
//! The Wurster's jet carries each particle through the zone at the tube's
//! speed, so its residence per pass is regular; in the top-spray bed the
//! particles are thrown into the cone's end by bubbles and wander in and
//! out of it, so its passes spread widely (the paper's Figs. 5 and 6).
//!
//! What a 0.1 s window can and cannot show: the spread of the residence
//! per pass and of the residence of the wetted particles, yes (hundreds of
//! passes); the unwetted fraction, no: in 0.1 s it is set by how fast
//! particles reach the zone (both quick scenes leave about 95 % unwetted
//! in the window), not by how evenly the apparatus wets over many cycles,
//! so it is reported as a parameter and not bounded.
//!
//! The checkpoints hold no statistics (they are taken at the statistics
//! start): everything compared is computed in the window.

use std::path::PathBuf;
use std::time::Instant;

use granflow_spray::stats::coefficient_of_variation;
use granflow_verify::{Options, Quantity};

use super::{TOP_SPRAY_QUICK, WURSTER_QUICK, failed};
use crate::checkpoint;
use crate::scene::Scene;

const CASE: &str = "spray-apparatus-contrast";

/// Statistics window after the restart (s): 0.1 s gives the Wurster
/// about 110 completed passes and the top-spray about 290, and costs
/// about a minute per scene on 2 cores.
const WINDOW: f64 = 0.1;

/// The spray-zone statistics of one scene's window.
#[derive(Debug, Clone, Copy)]
pub struct Window {
    /// Completed passes.
    pub passes: usize,
    /// CV of the residence per pass.
    pub pass_cv: f64,
    /// Median residence per pass (s).
    pub pass_median: f64,
    /// Particles wetted in the window.
    pub wetted: usize,
    /// CV of the residence time over the wetted particles.
    pub wetted_cv: f64,
    /// Particles.
    pub particles: usize,
    /// Wall time of the window (s).
    pub wall_s: f64,
}

/// Where the checkpoints are: beside the crate's sources.
fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/contrast")
        .join(file)
}

/// Restore `ckpt` into the scene of `text` and run `window` seconds. A
/// checkpoint written for another scene is refused (the first differing
/// key named): the start-up state would not be the scene's.
pub fn window(text: &str, name: &str, ckpt: &str, window: f64) -> Result<Window, String> {
    let t = Instant::now();
    let scene = Scene::load(text, name).map_err(|e| e.to_string())?;
    let mut sim = checkpoint::read(&data(ckpt), scene)
        .map_err(|e| format!("{e}; make it again (tests/data/contrast/README.md)"))?;
    let start = sim.time;
    let interval = sim.scene.interval() as f64 * sim.scene.scene.dem_dt;
    if (start - sim.scene.scene.startup).abs() > 0.5 * interval {
        return Err(format!(
            "{ckpt}: at t = {start} s, not at the statistics start {} s",
            sim.scene.scene.startup
        ));
    }
    while sim.time < start + window - 0.5 * interval {
        sim.step().map_err(|e| e.to_string())?;
    }
    let s = sim.spray.as_ref().ok_or("no spray zone")?;
    let tr = &s.tracker;
    let passes = tr.pass_durations();
    let wet: Vec<f64> = tr
        .total_times()
        .iter()
        .copied()
        .filter(|x| *x > 0.0)
        .collect();
    Ok(Window {
        passes: passes.len(),
        pass_cv: coefficient_of_variation(passes),
        pass_median: crate::output::study::quantile(passes, 0.5),
        wetted: wet.len(),
        wetted_cv: coefficient_of_variation(&wet),
        particles: tr.len(),
        wall_s: t.elapsed().as_secs_f64(),
    })
}

pub(super) fn run(_: &Options) -> Vec<Quantity> {
    let t = Instant::now();
    let w = window(
        WURSTER_QUICK,
        "wurster-quick",
        "wurster_quick-0.5.ckpt",
        WINDOW,
    );
    let s = window(
        TOP_SPRAY_QUICK,
        "top-spray-quick",
        "top_spray_quick-0.5.ckpt",
        WINDOW,
    );
    let (w, s) = match (w, s) {
        (Ok(w), Ok(s)) => (w, s),
        (Err(e), _) => return failed(CASE, "wurster-quick", e),
        (_, Err(e)) => return failed(CASE, "top-spray-quick", e),
    };
    let wall = t.elapsed().as_secs_f64();
    let params = |q: Quantity| {
        q.param("window_s", WINDOW)
            .param("wurster_passes", w.passes)
            .param("top_spray_passes", s.passes)
            .param("wurster_wetted", w.wetted)
            .param("top_spray_wetted", s.wetted)
            .param("particles", w.particles)
            .param(
                "wurster_unwetted_fraction",
                1.0 - w.wetted as f64 / w.particles as f64,
            )
            .param(
                "top_spray_unwetted_fraction",
                1.0 - s.wetted as f64 / s.particles as f64,
            )
            .param("wurster_wall_s", w.wall_s)
            .param("top_spray_wall_s", s.wall_s)
    };
    vec![
        params(Quantity::absolute(
            CASE,
            "pass-time CV, Wurster over top-spray",
            0.0,
            w.pass_cv / s.pass_cv,
            PASS_RATIO,
            wall,
        ))
        .param("wurster_pass_cv", w.pass_cv)
        .param("top_spray_pass_cv", s.pass_cv)
        .param("wurster_median_pass_s", w.pass_median)
        .param("top_spray_median_pass_s", s.pass_median),
        params(Quantity::absolute(
            CASE,
            "residence CV of the wetted, Wurster over top-spray",
            0.0,
            w.wetted_cv / s.wetted_cv,
            WETTED_RATIO,
            wall,
        ))
        .param("wurster_wetted_cv", w.wetted_cv)
        .param("top_spray_wetted_cv", s.wetted_cv),
    ]
}

/// The bound on the Wurster's pass-time CV over the top-spray's. Measured
/// 0.43 / 0.75 = 0.57 (from the checkpoints in `tests/data/contrast/`;
/// 0.46 / 0.74 = 0.62 from checkpoints made at a tolerance of 1e-8). The standard error of a CV from n
/// samples is about `CV sqrt((1 + 2 CV^2) / 2n)`: 0.031 for the Wurster's
/// 128 passes and 0.041 for the top-spray's 357, so the ratio is 0.57 +-
/// 0.05; 0.8 sits 4.5 standard errors above it (a change of the engine
/// that perturbs the trajectories without changing the physics stays
/// below it; the earlier checkpoints' 0.62 is within 1 of the present
/// ratio), and a ratio of 1 (no contrast) 8 standard errors.
const PASS_RATIO: f64 = 0.8;
/// The bound on the Wurster's wetted-residence CV over the top-spray's.
/// Measured 0.59 / 0.73 = 0.81 +- 0.07 (225 and 354 wetted particles, the
/// same standard error; 0.83 from the earlier checkpoints): narrower, but
/// by less than the passes, since in a window of 0.1 s a wetted
/// particle's residence is mostly one pass cut by the window's ends. The
/// bound is no contrast at all, 1.0, 3.0 standard errors above the
/// measured ratio.
const WETTED_RATIO: f64 = 1.0;
