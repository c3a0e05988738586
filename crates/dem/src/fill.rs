//! Seeded, reproducible filling: non-overlapping random insertion and
//! lattice filling of a box, clear of the walls.

use granflow_walls::{Touch, WallSet};
use nalgebra::Vector3;

use crate::error::DemError;
use crate::particles::Particles;

/// A small deterministic generator (xorshift64*).
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// Seeded (0 is mapped to a fixed non-zero state).
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }
}

fn clear_of_walls(walls: &WallSet, x: &Vector3<f64>, r: f64) -> bool {
    let mut ts: Vec<Touch> = Vec::new();
    walls.walls().iter().all(|w| {
        // A mesh's distances are unsigned: a point outside an STL vessel
        // (behind it) is as clear of its surface as one inside. The solid
        // side says which (an analytic wall's negative distance already
        // does).
        if w.solid_at(x) {
            return false;
        }
        ts.clear();
        w.touches(x, r, &mut ts);
        ts.iter().all(|t| t.distance >= r)
    })
}

/// Insert `n` spheres with radii drawn by `radius(rng)` and `density` at
/// random, without overlap (gap `gap` m), in the box `[lo, hi]` and clear of
/// `walls`, appending to `particles`. Reproducible for a seed.
#[allow(clippy::too_many_arguments)]
pub fn random_fill(
    particles: &mut Particles,
    walls: &WallSet,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    n: usize,
    mut radius: impl FnMut(&mut Rng) -> f64,
    density: f64,
    gap: f64,
    seed: u64,
) -> Result<(), DemError> {
    let mut rng = Rng::new(seed);
    let start = particles.len();
    let mut attempts = 0usize;
    let max_attempts = 1000 * n.max(1);
    // A hash grid of the placed spheres for the overlap test.
    let rmax_guess = radius(&mut rng.clone()).max(1e-9);
    let cell = 4.0 * rmax_guess + gap;
    let key = |x: &Vector3<f64>| [0, 1, 2].map(|k| ((x[k] - lo[k]) / cell).floor() as i64);
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> =
        std::collections::HashMap::new();
    for i in 0..start {
        grid.entry(key(&particles.position[i])).or_default().push(i);
    }
    while particles.len() - start < n {
        attempts += 1;
        if attempts > max_attempts {
            return Err(DemError::Filling {
                placed: particles.len() - start,
                requested: n,
                attempts,
            });
        }
        let r = radius(&mut rng);
        let x = Vector3::new(
            rng.range(lo.x + r, hi.x - r),
            rng.range(lo.y + r, hi.y - r),
            rng.range(lo.z + r, hi.z - r),
        );
        let c = key(&x);
        let mut free = true;
        'search: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        for &j in list {
                            if (particles.position[j] - x).norm() < r + particles.radius[j] + gap {
                                free = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        if free && clear_of_walls(walls, &x, r + gap) {
            let i = particles.push(x, r, density)?;
            grid.entry(c).or_default().push(i);
        }
    }
    Ok(())
}

/// Fill the box `[lo, hi]` with a simple cubic lattice of spacing `2 r + gap`,
/// clear of `walls`, up to `n` spheres; returns how many were placed.
#[allow(clippy::too_many_arguments)]
pub fn lattice_fill(
    particles: &mut Particles,
    walls: &WallSet,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    n: usize,
    r: f64,
    density: f64,
    gap: f64,
) -> Result<usize, DemError> {
    let a = 2.0 * r + gap;
    let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) - 2.0 * r) / a).floor().max(-1.0) as i64 + 1);
    let mut placed = 0;
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                if placed == n {
                    return Ok(placed);
                }
                let x = lo + Vector3::new(r + i as f64 * a, r + j as f64 * a, r + k as f64 * a);
                if clear_of_walls(walls, &x, r + 0.5 * gap) {
                    particles.push(x, r, density)?;
                    placed += 1;
                }
            }
        }
    }
    Ok(placed)
}
