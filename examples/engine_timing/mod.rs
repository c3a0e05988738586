//! What the engine-timing examples share (`#[path]`-included, so each
//! example stays one file to run): the state hash that says whether two
//! builds or thread counts gave the same state, and the engine's pass
//! split.

#![allow(dead_code)] // each example uses some of them

use granflow_dem::{Dem, DemTiming};

/// FNV-1a over the bits of every position and velocity: equal for two
/// builds (or thread counts) exactly when their states are identical.
pub fn state_hash(dem: &Dem) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for (x, v) in dem.particles.position.iter().zip(&dem.particles.velocity) {
        for c in x.iter().chain(v.iter()) {
            for byte in c.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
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
