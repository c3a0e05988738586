//! A fingerprint of a DEM state that does not depend on how the particles
//! are laid out: FNV-1a (64 bits) over each particle's id, position,
//! velocity, angular velocity, force and torque, in id order, then over
//! each contact history that is not zero, by the pair's ids (lower
//! first, the history as the lower id's particle sees it). One engine and
//! any number of ranks give the same hash exactly when they hold the same
//! bits.

use granflow_contact::ContactHistory;
use granflow_dem::Dem;
use nalgebra::Vector3;

/// One particle's part of the hash.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleBits {
    /// Its id.
    pub id: u64,
    /// Position, velocity, angular velocity, force, torque.
    pub state: [Vector3<f64>; 5],
}

/// The hash of the particles (any order) and the non-zero pair histories
/// (`(lower id, higher id, history seen from the lower)`, any order).
pub fn state_hash(
    mut particles: Vec<ParticleBits>,
    mut pairs: Vec<(u64, u64, ContactHistory)>,
) -> u64 {
    particles.sort_by_key(|p| p.id);
    pairs.sort_by_key(|p| (p.0, p.1));
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.u64(particles.len() as u64);
    for p in &particles {
        h.u64(p.id);
        for v in &p.state {
            h.v3(v);
        }
    }
    for (a, b, c) in &pairs {
        h.u64(*a);
        h.u64(*b);
        h.v3(&c.tangential);
        h.v3(&c.rolling);
    }
    h.0
}

/// The non-zero histories of `dem`'s pairs for which `keep(i, j)` (memory
/// indices) holds, by ids, lower first.
pub fn pair_bits(
    dem: &Dem,
    keep: impl Fn(usize, usize) -> bool,
) -> Vec<(u64, u64, ContactHistory)> {
    let id = &dem.particles.id;
    dem.pairs()
        .iter()
        .zip(dem.histories())
        .filter(|(_, h)| **h != ContactHistory::default())
        .filter(|&(&(i, j), _)| keep(i as usize, j as usize))
        .map(|(&(i, j), h)| {
            let (a, b) = (id[i as usize], id[j as usize]);
            if a < b {
                (a, b, *h)
            } else {
                (b, a, h.swapped())
            }
        })
        .collect()
}

/// Particle `i` of `dem`'s part of the hash.
pub fn particle_bits(dem: &Dem, i: usize) -> ParticleBits {
    let p = &dem.particles;
    ParticleBits {
        id: p.id[i],
        state: [
            p.position[i],
            p.velocity[i],
            p.omega[i],
            p.force[i],
            p.torque[i],
        ],
    }
}

/// The hash of one engine's whole state.
pub fn dem_hash(dem: &Dem) -> u64 {
    let particles = (0..dem.particles.len())
        .map(|i| particle_bits(dem, i))
        .collect();
    state_hash(particles, pair_bits(dem, |_, _| true))
}

/// FNV-1a, 64 bits, from its offset basis.
struct Fnv(u64);

impl Fnv {
    fn u64(&mut self, v: u64) {
        for b in v.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn v3(&mut self, v: &Vector3<f64>) {
        for k in 0..3 {
            self.u64(v[k].to_bits());
        }
    }
}
