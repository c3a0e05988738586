//! The momentum predictor, per axis on the staggered faces:
//! `(rho eps1 + dt K) u* = rho eps0 u + dt (-rho div(eps u u) + mu div(eps
//! grad u) + eps0 rho g + S + F_body + rho q u_jet)`, and the coefficient
//! `a_f = dt e / (rho eps1 + dt K)` of the pressure gradient in the
//! correction (`e = eps1` in Model A, 1 in Model B). Advection by the old
//! fluxes with van Leer's limiter; the particles' source shared between
//! the two faces of its cell (all to one where the other is closed).

use rayon::prelude::*;

use super::{Gas, ModelForm, tvd};
use crate::boundary::Boundary;

impl Gas {
    /// Stage 2: the predicted face velocities `u*` and coefficients `a_f`.
    pub(super) fn predict_momentum(&mut self, eps: &[f64], eps_next: &[f64]) {
        let (dt, rho, mu) = (self.cfg.dt, self.cfg.density, self.cfg.viscosity);
        let (h, s) = (self.mesh.h(), self.mesh.stride());
        // The divisions by the spacings as products (one division each,
        // here, in place of one per face and direction).
        let inv_h = h.map(|h| 1.0 / h);
        let inv_h2 = h.map(|h| 1.0 / (h * h));
        // Predictor per axis.
        let model = self.cfg.model;
        let g = self.cfg.gravity;
        let plane = s[2];
        for a in 0..3 {
            let sa = s[a];
            let (u, flux, unknown) = (&self.u[a], &self.flux, &self.unknown[a]);
            let (drag, src, q, jet, bf) = (
                &self.drag,
                &self.source[a],
                &self.volume_source,
                &self.jet_velocity,
                &self.body_force[a],
            );
            let (e0, e1) = (eps, eps_next);
            let (us, af) = (&mut self.ustar[a], &mut self.af[a]);
            // A cell's source goes half to each of its two faces along a, or
            // all to one if the other is closed, so that the faces carry the
            // cells' whole source (momentum conservation with the particles).
            let periodic = self.bc[2 * a] == Boundary::Periodic;
            let share = |other_open: bool| if periodic || other_open { 0.5 } else { 1.0 };
            let vol_dt = self.mesh.cell_volume() * dt;
            let impulse: Vec<f64> = us
                .par_chunks_mut(plane)
                .zip(af.par_chunks_mut(plane))
                .enumerate()
                .map(|(kp, (us, af))| {
                    let mut impulse = 0.0;
                    for o in 0..us.len() {
                        let f = kp * plane + o;
                        if !unknown[f] {
                            us[o] = u[f];
                            af[o] = 0.0;
                            continue;
                        }
                        let cl = f - sa;
                        let ef0 = 0.5 * (e0[f] + e0[cl]);
                        let ef1 = 0.5 * (e1[f] + e1[cl]);
                        let mut conv = 0.0;
                        let mut diff = 0.0;
                        for b in 0..3 {
                            let sb = s[b];
                            let (fhi, flo) = if b == a {
                                (
                                    0.5 * (flux[a][f] + flux[a][f + sa]),
                                    0.5 * (flux[a][f - sa] + flux[a][f]),
                                )
                            } else {
                                (
                                    0.5 * (flux[b][f + sb] + flux[b][cl + sb]),
                                    0.5 * (flux[b][f] + flux[b][cl]),
                                )
                            };
                            let uhi = tvd(u[f - sb], u[f], u[f + sb], u[f + 2 * sb], fhi);
                            let ulo = tvd(u[f - 2 * sb], u[f - sb], u[f], u[f + sb], flo);
                            conv += (fhi * uhi - flo * ulo) * inv_h[b];
                            let (ehi, elo) = if b == a {
                                (e0[f], e0[cl])
                            } else {
                                (
                                    0.25 * (e0[f] + e0[cl] + e0[f + sb] + e0[cl + sb]),
                                    0.25 * (e0[f] + e0[cl] + e0[f - sb] + e0[cl - sb]),
                                )
                            };
                            diff +=
                                (ehi * (u[f + sb] - u[f]) - elo * (u[f] - u[f - sb])) * inv_h2[b];
                        }
                        let sf = share(unknown[f + sa]) * src[f] + share(unknown[cl]) * src[cl];
                        impulse += sf * vol_dt;
                        let fixed = share(unknown[f + sa]) * bf[f] + share(unknown[cl]) * bf[cl];
                        let body = ef0 * rho * g[a]
                            + sf
                            + fixed
                            + 0.5 * rho * (q[f] * jet[f][a] + q[cl] * jet[cl][a]);
                        let kf = 0.5 * (drag[f] + drag[cl]);
                        let hh = rho * ef0 * u[f] + dt * (-rho * conv + mu * diff + body);
                        let inv_aa = 1.0 / (rho * ef1 + dt * kf);
                        us[o] = hh * inv_aa;
                        let e = match model {
                            ModelForm::A => ef1,
                            ModelForm::B => 1.0,
                        };
                        af[o] = dt * e * inv_aa;
                    }
                    impulse
                })
                .collect();
            self.source_impulse[a] = impulse.iter().sum();
        }
        // The periodic copy faces take the predicted face 0.
        let n = self.mesh.n();
        for a in 0..3 {
            if self.bc[2 * a + 1] == Boundary::Periodic {
                for &c in &self.compact {
                    if self.mesh.coords(c)[a] == 0 {
                        let top = c + n[a] * s[a];
                        self.ustar[a][top] = self.ustar[a][c];
                        self.af[a][top] = self.af[a][c];
                    }
                }
            }
        }
    }
}
