//! Transported cell scalars (temperature, vapour content):
//! `d(eps phi)/dt + div(eps u phi) = div(eps D grad phi) + s + q phi_jet`,
//! van Leer TVD fluxes on the new face fluxes, two-stage SSP Runge-Kutta,
//! and the budget of each step (what came through the sides, the sources
//! and the jets), which closes the content `sum eps phi V` to round-off.

use rayon::prelude::*;

use super::{Gas, Scalar, ScalarBudget, tvd};
use crate::boundary::Side;
use crate::error::GasError;

impl Gas {
    /// Stage 6: every scalar one step with the new fluxes; a non-finite
    /// value is an error naming the cell.
    pub(super) fn transport_scalars(
        &mut self,
        eps: &[f64],
        eps_next: &[f64],
    ) -> Result<(), GasError> {
        if !self.scalars.is_empty() {
            self.volume_fluxes(eps_next);
            let mut scalars = std::mem::take(&mut self.scalars);
            for sc in &mut scalars {
                self.transport(sc, eps, eps_next);
            }
            let bad = scalars.iter().find_map(|sc| {
                self.compact
                    .iter()
                    .copied()
                    .find(|&c| !sc.values[c].is_finite())
            });
            self.scalars = scalars;
            if let Some(cell) = bad {
                return Err(GasError::NotFinite {
                    step: self.step,
                    cell,
                });
            }
        }
        Ok(())
    }

    /// The explicit rate of `eps phi` per cell (compact order): advection
    /// by the new fluxes, diffusion, sources.
    pub(super) fn scalar_rate(&self, phi: &[f64], sc: &Scalar, eps_next: &[f64]) -> Vec<f64> {
        let h = self.mesh.h();
        let s = self.mesh.stride();
        let d = sc.diffusivity;
        let flux = &self.flux;
        let mesh = &self.mesh;
        let src = &sc.source;
        let q = &self.volume_source;
        self.compact
            .par_iter()
            .map(|&c| {
                if mesh.is_solid(c) {
                    return 0.0;
                }
                let mut div = 0.0;
                let mut lap = 0.0;
                for a in 0..3 {
                    let sa = s[a];
                    let (fl, fh) = (c, c + sa);
                    let vh = tvd(
                        phi[c - sa],
                        phi[c],
                        phi[c + sa],
                        phi[c + 2 * sa],
                        flux[a][fh],
                    );
                    let vl = tvd(
                        phi[c - 2 * sa],
                        phi[c - sa],
                        phi[c],
                        phi[c + sa],
                        flux[a][fl],
                    );
                    div += (flux[a][fh] * vh - flux[a][fl] * vl) / h[a];
                    let eh = if mesh.is_solid(c + sa) || mesh.is_closed(a, c + sa) {
                        0.0
                    } else {
                        0.5 * (eps_next[c] + eps_next[c + sa])
                    };
                    let el = if mesh.is_solid(c - sa) || mesh.is_closed(a, c) {
                        0.0
                    } else {
                        0.5 * (eps_next[c] + eps_next[c - sa])
                    };
                    lap +=
                        (eh * (phi[c + sa] - phi[c]) - el * (phi[c] - phi[c - sa])) / (h[a] * h[a]);
                }
                -div + d * lap + src[c] + q[c] * sc.volume_value.unwrap_or(phi[c])
            })
            .collect()
    }

    /// The net inflow rate of a scalar through the mesh's sides (units of
    /// `phi m3/s`): the terms of [`Gas::scalar_rate`] on the faces that
    /// lie on a side, each as it enters that rate.
    pub(super) fn boundary_inflow(&self, phi: &[f64], sc: &Scalar, eps_next: &[f64]) -> f64 {
        let mesh = &self.mesh;
        let (h, s, n) = (mesh.h(), mesh.stride(), mesh.n());
        let d = sc.diffusivity;
        let v = mesh.cell_volume();
        let flux = &self.flux;
        let mut total = 0.0;
        for a in 0..3 {
            let sa = s[a];
            let (p, q) = Side {
                axis: a,
                high: false,
            }
            .others();
            for high in [false, true] {
                for iq in 0..n[q] as isize {
                    for ip in 0..n[p] as isize {
                        let mut x = [0isize; 3];
                        x[a] = if high { n[a] as isize - 1 } else { 0 };
                        x[p] = ip;
                        x[q] = iq;
                        let c = mesh.idx(x[0], x[1], x[2]);
                        if mesh.is_solid(c) {
                            continue;
                        }
                        if high {
                            let fh = c + sa;
                            let vh = tvd(
                                phi[c - sa],
                                phi[c],
                                phi[c + sa],
                                phi[c + 2 * sa],
                                flux[a][fh],
                            );
                            let eh = if mesh.is_solid(c + sa) || mesh.is_closed(a, c + sa) {
                                0.0
                            } else {
                                0.5 * (eps_next[c] + eps_next[c + sa])
                            };
                            total += (-flux[a][fh] * vh / h[a]
                                + d * eh * (phi[c + sa] - phi[c]) / (h[a] * h[a]))
                                * v;
                        } else {
                            let fl = c;
                            let vl = tvd(
                                phi[c - 2 * sa],
                                phi[c - sa],
                                phi[c],
                                phi[c + sa],
                                flux[a][fl],
                            );
                            let el = if mesh.is_solid(c - sa) || mesh.is_closed(a, c) {
                                0.0
                            } else {
                                0.5 * (eps_next[c] + eps_next[c - sa])
                            };
                            total += (flux[a][fl] * vl / h[a]
                                - d * el * (phi[c] - phi[c - sa]) / (h[a] * h[a]))
                                * v;
                        }
                    }
                }
            }
        }
        total
    }

    /// The rates of a scalar's sources `s` and of its volume sources at
    /// `phi` (units of `phi m3/s`).
    pub(super) fn source_rates(&self, phi: &[f64], sc: &Scalar) -> (f64, f64) {
        let v = self.mesh.cell_volume();
        let (mut s, mut q) = (0.0, 0.0);
        for &c in &self.compact {
            if self.mesh.is_solid(c) {
                continue;
            }
            s += sc.source[c];
            q += self.volume_source[c] * sc.volume_value.unwrap_or(phi[c]);
        }
        (s * v, q * v)
    }

    /// One step of a scalar by the two-stage strong-stability-preserving
    /// Runge-Kutta scheme (Heun; Shu & Osher 1988) on `eps phi`: second
    /// order in time, and bounded wherever one forward-Euler stage is. A
    /// uniform scalar stays uniform when eps changes: both stages see the
    /// same continuity equation.
    pub(super) fn transport(&self, sc: &mut Scalar, eps: &[f64], eps_next: &[f64]) {
        let dt = self.cfg.dt;
        let mut phi = std::mem::take(&mut sc.values);
        self.fill_cell_ghosts(&mut phi, Some(&sc.inlet));
        let r0 = self.scalar_rate(&phi, sc, eps_next);
        let mut q1 = vec![0.0; self.compact.len()];
        let mut phi1 = phi.clone();
        for (k, &c) in self.compact.iter().enumerate() {
            if self.mesh.is_solid(c) {
                continue;
            }
            q1[k] = eps[c] * phi[c] + dt * r0[k];
            phi1[c] = q1[k] / eps_next[c];
        }
        self.fill_cell_ghosts(&mut phi1, Some(&sc.inlet));
        let r1 = self.scalar_rate(&phi1, sc, eps_next);
        // The budget of the step: the mean of the two stages' rates.
        let b =
            self.boundary_inflow(&phi, sc, eps_next) + self.boundary_inflow(&phi1, sc, eps_next);
        let (s0, q0) = self.source_rates(&phi, sc);
        let (s1, q1v) = self.source_rates(&phi1, sc);
        sc.budget.boundary += 0.5 * dt * b;
        sc.budget.source += 0.5 * dt * (s0 + s1);
        sc.budget.volume += 0.5 * dt * (q0 + q1v);
        for (k, &c) in self.compact.iter().enumerate() {
            if self.mesh.is_solid(c) {
                continue;
            }
            let q2 = q1[k] + dt * r1[k];
            phi[c] = 0.5 * (eps[c] * phi[c] + q2) / eps_next[c];
        }
        sc.values = phi;
    }

    /// Add a scalar; its index.
    pub fn add_scalar(&mut self, name: &str, initial: f64, diffusivity: f64, inlet: f64) -> usize {
        self.scalars.push(Scalar {
            name: name.to_string(),
            values: vec![initial; self.mesh.len()],
            diffusivity,
            inlet: [inlet; 6],
            source: vec![0.0; self.mesh.len()],
            volume_value: None,
            budget: ScalarBudget::default(),
        });
        self.scalars.len() - 1
    }

    /// The content `sum eps phi V` of scalar `k` over the open cells
    /// (units of `phi m3`).
    pub fn scalar_content(&self, k: usize) -> f64 {
        let v = self.mesh.cell_volume();
        let phi = &self.scalars[k].values;
        self.compact
            .iter()
            .filter(|&&c| !self.mesh.is_solid(c))
            .map(|&c| self.eps[c] * phi[c])
            .sum::<f64>()
            * v
    }
}
