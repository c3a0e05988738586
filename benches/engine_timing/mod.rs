//! What the timing examples share (`#[path]`-included, so each example
//! stays one file to run): the state hashes that say whether two builds or
//! thread counts gave the same state, the engine's pass split, and the
//! thread pool a timed run steps in.

#![allow(dead_code)] // each example uses some of them

use granflow_dem::{Dem, DemTiming};
use granflow_gas::Gas;

/// FNV-1a over the bits of `values`, in order (little-endian bytes).
pub fn bits_hash<'a>(values: impl IntoIterator<Item = &'a f64>) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for byte in v.to_bits().to_le_bytes() {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// FNV-1a over the bits of every position and velocity: equal for two
/// builds (or thread counts) exactly when their states are identical.
pub fn state_hash(dem: &Dem) -> u64 {
    let p = &dem.particles;
    bits_hash(
        p.position
            .iter()
            .zip(&p.velocity)
            .flat_map(|(x, v)| x.iter().chain(v.iter())),
    )
}

/// FNV-1a over the bits of the gas's face velocities and pressure: two
/// builds that print one hash stepped the same bits.
pub fn gas_state_hash(gas: &Gas) -> u64 {
    bits_hash(gas.u.iter().flatten().chain(&gas.p))
}

/// The scene of a harness's SCENE and CHECKPOINT arguments: the file, or
/// with `-` the scene the checkpoint carries (as `granflow run --restart
/// CKPT` continues it).
pub fn scene_for(scene: &str, checkpoint: &str) -> Result<granflow::Scene, granflow::SceneError> {
    if scene == "-" {
        granflow::checkpoint::stored_scene(std::path::Path::new(checkpoint))
    } else {
        granflow::Scene::from_file(std::path::Path::new(scene))
    }
}

/// Run `timed_main` inside a thread pool, as `granflow run` steps a scene:
/// the parallel passes are then started from a worker of the pool, not
/// injected into it from outside, which costs more per pass.
pub fn in_pool(
    timed_main: impl FnOnce() -> Result<(), Box<dyn std::error::Error>> + Send,
) -> Result<(), Box<dyn std::error::Error>> {
    rayon::ThreadPoolBuilder::new()
        .build()?
        .install(|| timed_main().map_err(|e| e.to_string()))?;
    Ok(())
}

/// The engine's time by pass between two readings of its timers, in ms
/// per step: `integrate A lists B pairs C walls D sum E`.
pub fn pass_split(before: &DemTiming, after: &DemTiming, steps: usize) -> String {
    let d = |a: f64, b: f64| 1e3 * (a - b) / steps as f64;
    format!(
        "integrate {:.3} lists {:.3} pairs {:.3} walls {:.3} sum {:.3}",
        d(after.integrate, before.integrate),
        d(after.lists, before.lists),
        d(after.pairs, before.pairs),
        d(after.walls, before.walls),
        d(after.sum, before.sum),
    )
}
