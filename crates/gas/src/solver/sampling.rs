//! The gas sampled for the particles and the balances: the velocity at a
//! cell centre and at any point (trilinear in each face grid), the
//! pressure gradient of a cell, the gas volume, the momentum the source
//! put in.

use nalgebra::Vector3;

use super::Gas;
use crate::boundary::Boundary;
use crate::mesh::GHOST;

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
    /// (ghost faces give the wall values near walls); zero outside the mesh.
    pub fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (lo, h, n) = (self.mesh.lo(), self.mesh.h(), self.mesh.n());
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
            let u = &self.u[a];
            let mut v = 0.0;
            for dz in 0..2 {
                for dy in 0..2 {
                    for dx in 0..2 {
                        let w = (if dx == 1 { t[0] } else { 1.0 - t[0] })
                            * (if dy == 1 { t[1] } else { 1.0 - t[1] })
                            * (if dz == 1 { t[2] } else { 1.0 - t[2] });
                        if w != 0.0 {
                            v += w * u[self.mesh.idx(i0[0] + dx, i0[1] + dy, i0[2] + dz)];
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
        let x = self.mesh.coords(c);
        let mut g = Vector3::zeros();
        for a in 0..3 {
            let up = c + s[a];
            let lo = self.unknown[a][c].then(|| match (&self.bc[2 * a], x[a]) {
                (Boundary::Outlet { pressure }, 0) => (self.p[c] - pressure) / (0.5 * h[a]),
                _ => (self.p[c] - self.p[c - s[a]]) / h[a],
            });
            let hi = self.unknown[a][up].then(|| match &self.bc[2 * a + 1] {
                Boundary::Outlet { pressure } if x[a] as usize == n[a] - 1 => {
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
