//! The gas sampled for the particles and the balances: the velocity at a
//! cell centre and at any point (trilinear in each face grid), the
//! pressure gradient of a cell, the gas volume, the momentum the source
//! put in.

use nalgebra::Vector3;

use super::Gas;
use crate::boundary::Boundary;
use crate::mesh::GHOST;

/// `x.floor()`, bit for bit for every input, without the libm call of the
/// baseline x86-64 target where `x` is positive and below 2^52: there the
/// truncating cast is the floor and exact.
#[inline]
fn floor(x: f64) -> f64 {
    if x > 0.0 && x < 4_503_599_627_370_496.0 {
        (x as i64) as f64
    } else {
        x.floor()
    }
}

impl Gas {
    /// Interstitial gas velocity at a cell centre (average of its faces).
    pub fn cell_velocity(&self, c: usize) -> Vector3<f64> {
        let s = self.mesh.stride();
        Vector3::new(
            0.5 * (self.u[0][c] + self.u[0][c + s[0]]),
            0.5 * (self.u[1][c] + self.u[1][c + s[1]]),
            0.5 * (self.u[2][c] + self.u[2][c + s[2]]),
        )
    }

    /// Gas velocity at a point, trilinear in each component's face grid
    /// (ghost faces give the wall values near walls; beyond the first
    /// ghost layer the nearest values within it).
    pub fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (lo, h, n) = (self.mesh.lo(), self.mesh.h(), self.mesh.n());
        let s = self.mesh.stride();
        let g = GHOST as isize;
        // Per axis the lower corner and the upper corner's weight on the
        // lattice of faces normal to it (`face`, n + 1 of them) and on that
        // of cell centres (`centre`, half a cell in): component `a` is
        // sampled on the face lattice along `a` and the centre lattice
        // along the other two. The lower corner is clamped into the ghost
        // layer, the weight into [0, 1].
        let corner = |xi: f64, top: isize| {
            let f = floor(xi).clamp(-(g - 1) as f64, (top + g - 2) as f64);
            (f as isize, (xi - f).clamp(0.0, 1.0))
        };
        let mut face = [(0isize, 0.0); 3];
        let mut centre = [(0isize, 0.0); 3];
        for b in 0..3 {
            let q = (p[b] - lo[b]) / h[b];
            face[b] = corner(q, n[b] as isize + 1);
            centre[b] = corner(q - 0.5, n[b] as isize);
        }
        let mut out = Vector3::zeros();
        for a in 0..3 {
            let at = |b: usize| if b == a { face[b] } else { centre[b] };
            let (x, y, z) = (at(0), at(1), at(2));
            let base = self.mesh.idx(x.0, y.0, z.0);
            let u = &self.u[a];
            let mut v = 0.0;
            for dz in 0..2 {
                let wz = if dz == 1 { z.1 } else { 1.0 - z.1 };
                for dy in 0..2 {
                    let wy = if dy == 1 { y.1 } else { 1.0 - y.1 };
                    for dx in 0..2 {
                        let wx = if dx == 1 { x.1 } else { 1.0 - x.1 };
                        let w = wx * wy * wz;
                        if w != 0.0 {
                            v += w * u[base + dx + s[1] * dy + s[2] * dz];
                        }
                    }
                }
            }
            out[a] = v;
        }
        out
    }

    /// Pressure gradient at a cell centre: the mean of the face gradients
    /// on its two sides per axis, or the one open face's where the other is
    /// closed (a wall, an inlet, a blocked cell: there the gradient is not
    /// zero, it is the one the open side shows); at an outlet face the
    /// gradient to the outlet pressure half a cell away.
    pub fn pressure_gradient(&self, c: usize) -> Vector3<f64> {
        let s = self.mesh.stride();
        let h = self.mesh.h();
        let n = self.mesh.n();
        let mut g = Vector3::zeros();
        for a in 0..3 {
            // (The cell's coordinate only where an outlet needs it: its
            // integer divisions cost more than the rest.)
            let up = c + s[a];
            let lo = self.unknown[a][c].then(|| match &self.bc[2 * a] {
                Boundary::Outlet { pressure } if self.mesh.coord(c, a) == 0 => {
                    (self.p[c] - pressure) / (0.5 * h[a])
                }
                _ => (self.p[c] - self.p[c - s[a]]) / h[a],
            });
            let hi = self.unknown[a][up].then(|| match &self.bc[2 * a + 1] {
                Boundary::Outlet { pressure } if self.mesh.coord(c, a) as usize == n[a] - 1 => {
                    (pressure - self.p[c]) / (0.5 * h[a])
                }
                _ => (self.p[up] - self.p[c]) / h[a],
            });
            g[a] = match (lo, hi) {
                (Some(l), Some(u)) => 0.5 * (l + u),
                (Some(l), None) => l,
                (None, Some(u)) => u,
                (None, None) => 0.0,
            };
        }
        g
    }

    /// Total gas volume `sum eps V` over the open cells (m3); times the
    /// density, the gas mass.
    pub fn gas_volume(&self) -> f64 {
        let v = self.mesh.cell_volume();
        let parts: Vec<f64> = self
            .compact
            .chunks(self.mesh.n()[0] * self.mesh.n()[1])
            .map(|cs| {
                cs.iter()
                    .filter(|&&c| !self.mesh.is_solid(c))
                    .map(|&c| self.eps[c] * v)
                    .sum()
            })
            .collect();
        parts.iter().sum()
    }

    /// The momentum (N s) the explicit `source` put into the gas in the last
    /// step, per axis, summed over the faces it was applied on (with
    /// sub-steps: summed over them, the whole step's).
    pub fn source_impulse(&self) -> Vector3<f64> {
        Vector3::from(self.source_impulse)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GasConfig, Mesh};
    use proptest::prelude::*;

    /// The trilinear rule written per component and corner, each
    /// coordinate located on its own.
    fn reference(gas: &Gas, p: &Vector3<f64>) -> Vector3<f64> {
        let (lo, h, n) = (gas.mesh.lo(), gas.mesh.h(), gas.mesh.n());
        let g = GHOST as isize;
        let mut out = Vector3::zeros();
        for a in 0..3 {
            let mut i0 = [0isize; 3];
            let mut t = [0.0; 3];
            for b in 0..3 {
                let xi = (p[b] - lo[b]) / h[b] - if b == a { 0.0 } else { 0.5 };
                let top = n[b] as isize + if b == a { 1 } else { 0 };
                let f = xi.floor().clamp(-(g - 1) as f64, (top + g - 2) as f64);
                i0[b] = f as isize;
                t[b] = (xi - f).clamp(0.0, 1.0);
            }
            let mut v = 0.0;
            for dz in 0..2 {
                for dy in 0..2 {
                    for dx in 0..2 {
                        let w = (if dx == 1 { t[0] } else { 1.0 - t[0] })
                            * (if dy == 1 { t[1] } else { 1.0 - t[1] })
                            * (if dz == 1 { t[2] } else { 1.0 - t[2] });
                        if w != 0.0 {
                            v += w * gas.u[a][gas.mesh.idx(i0[0] + dx, i0[1] + dy, i0[2] + dz)];
                        }
                    }
                }
            }
            out[a] = v;
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The cast floor is `f64::floor` bit for bit: any bit pattern
        /// (NaNs, infinities, -0, subnormals) and values near integers and
        /// 2^52.
        #[test]
        fn floor_is_f64_floor(
            bits in proptest::num::u64::ANY,
            near in -1e6..1e6f64, k in -3i64..3,
        ) {
            let big = 4_503_599_627_370_496.0 + k as f64;
            for x in [f64::from_bits(bits), near, near.round(), near.round() - 1e-12, big, -0.0, 0.0] {
                prop_assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "at {:e}", x);
            }
        }

        /// The sampler gives the reference's bits anywhere: inside, on
        /// faces and centres, in the ghost layer and beyond the mesh.
        #[test]
        fn velocity_at_is_the_trilinear_rule(
            x in -0.01..0.04f64, y in -0.01..0.04f64, z in -0.01..0.07f64,
            on_lattice in proptest::bool::ANY, seed in 0u64..1000,
        ) {
            let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.03, 0.03, 0.06), [3, 4, 5]).unwrap();
            let bc = [Boundary::wall(), Boundary::wall(), Boundary::wall(), Boundary::wall(),
                Boundary::wall(), Boundary::Outlet { pressure: 0.0 }];
            let mut gas = Gas::new(mesh, bc, GasConfig::air_75c(1e-4)).unwrap();
            let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
            for u in &mut gas.u {
                for v in u.iter_mut() {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    *v = (state % 2001) as f64 / 1000.0 - 1.0;
                }
            }
            // Points on the lattices (faces, centres: weights 0 and 1)
            // as well as anywhere.
            let snap = |v: f64, h: f64| if on_lattice { (v / (0.5 * h)).round() * 0.5 * h } else { v };
            let p = Vector3::new(snap(x, 0.01), snap(y, 0.0075), snap(z, 0.012));
            let (a, b) = (gas.velocity_at(&p), reference(&gas, &p));
            for k in 0..3 {
                prop_assert_eq!(a[k].to_bits(), b[k].to_bits(), "component {} at {:?}", k, p);
            }
        }
    }
}
