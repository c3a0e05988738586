//! # granflow
//!
//! DEM-CFD simulation of fluidized-bed spray granulators, particle by
//! particle: the integration crate that assembles the physics crates into
//! the granulator, and the `granflow` command line.
//!
//! The data path: a [`scene::Scene`] (a TOML file, parsed and validated) ->
//! an [`apparatus::Apparatus`] (walls, gas mesh, distributor, nozzle, spray
//! zone) -> a [`simulation::Simulation`] (the coupled state; its `step()`
//! lists the stages) -> the [`run`] loop (progress, checkpoints, stop on
//! Ctrl-C or blow-up) -> the [`output`] folder (CSV, PNG, VTK, summary).
//!
//! - [`check`]: what a scene implies, without running it;
//! - [`checkpoint`]: restart files, bit-identical continuation;
//! - [`verify`]: the verification cases (`granflow-verify`'s and the
//!   scene-level ones of [`scene_cases`]);
//! - [`report`]: markdown tables (for the book) from `verify --json` output;
//! - [`heat`]: films, particle temperature and moisture, gas temperature
//!   and humidity (scenes with `[heat]`).
//!
//! # Example
//! The tiny Wurster coater of the tests (300 of the paper's particles):
//! poured, settled with the gas off, then five coupled gas steps; the
//! plate passes its zones' flows, and the gas's volume balance closes.
//! ```
//! use granflow::{Scene, Simulation};
//! let scene = Scene::load(include_str!("../tests/data/tiny_wurster.toml"), "tiny")?;
//! let mut sim = Simulation::new(scene)?;
//! sim.settle(|_, _| {})?;
//! sim.start_gas()?;
//! for _ in 0..5 {
//!     sim.step()?;
//! }
//! let exact: f64 = sim.apparatus.zones.iter().map(|z| z.velocity * z.area).sum();
//! assert!((sim.apparatus.plate_flow() - exact).abs() < 1e-12 * exact);
//! assert!(sim.last.gas.relative_residual().abs() < 1e-6);
//! # Ok::<(), granflow::SceneError>(())
//! ```

#![warn(missing_docs)]

pub mod apparatus;
pub mod check;
pub mod checkpoint;
pub mod error;
pub mod heat;
pub mod output;
pub mod report;
pub mod run;
pub mod scene;
pub mod scene_cases;
pub mod simulation;
pub mod verify;

pub use error::SceneError;
pub use scene::Scene;
pub use simulation::Simulation;

/// The quick Wurster scene, embedded: what `granflow` runs with no
/// arguments.
pub const QUICK_WURSTER: &str = include_str!("../scenes/wurster_quick.toml");

/// Write `bytes` to `path` atomically: to a temporary file beside it, then a
/// rename, so that no reader ever sees a half-written file.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("output path has no file name"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
