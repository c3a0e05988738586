//! The state hash: one number for the physical state of a run (its time,
//! every particle and the gas), written to `summary.json` so that two runs
//! can be compared for the same bits without their checkpoints.
//!
//! What it covers and what it leaves out: the particles in the order of
//! their ids (the engine reorders its arrays by space, so the memory order
//! is not part of the state), with their position, velocity, angular
//! velocity, radius, mass and every extra column (films, deposits), the
//! columns in the order of their names; the gas's face velocities,
//! pressure, gas fraction and scalars. The pair list and the contact
//! histories are left out: they are a function of the particles' past that
//! the particles' next steps carry, and their order is the engine's. The
//! timers are left out, being wall time. The hash is FNV-1a over the
//! values' bits, little-endian.

use super::bytes::{Writer, fnv1a};
use crate::simulation::Simulation;

/// The state hash of `sim` (see the module's doc).
pub fn state_hash(sim: &Simulation) -> u64 {
    let mut w = Writer::default();
    w.f64(sim.time);
    let p = &sim.dem().particles;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_unstable_by_key(|&i| p.id[i]);
    let mut names: Vec<(String, usize)> = p
        .field_names()
        .iter()
        .enumerate()
        .map(|(k, n)| (n.clone(), k))
        .collect();
    names.sort();
    let mut q = p.clone();
    let columns: Vec<Vec<f64>> = names
        .iter()
        .map(|(n, _)| {
            let id = q.field(n);
            q.values(id).to_vec()
        })
        .collect();
    w.len(p.len());
    for &i in &order {
        w.u64(p.id[i]);
        w.vec3(&p.position[i]);
        w.vec3(&p.velocity[i]);
        w.vec3(&p.omega[i]);
        w.f64(p.radius[i]);
        w.f64(p.mass[i]);
        for c in &columns {
            w.f64(c[i]);
        }
    }
    if let Some(g) = sim.gas() {
        let s = g.state();
        for a in 0..3 {
            w.f64s(&s.u[a]);
        }
        w.f64s(&s.p);
        w.f64s(&s.eps);
        for x in &s.scalars {
            w.f64s(x);
        }
    }
    fnv1a(&w.bytes)
}

/// The state hash as the summary writes it: 16 hexadecimal digits (a
/// `u64` does not fit a JSON number exactly).
pub fn state_hash_hex(sim: &Simulation) -> String {
    format!("{:016x}", state_hash(sim))
}
