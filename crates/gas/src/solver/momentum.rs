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
            // Each job takes a run of whole z-planes in order, so that a
            // face's low interfaces along y and z are the high ones of faces
            // it has computed (kept in `hi_y` and `hi_z`), and along x the
            // one before (`hi_x`, by index: across a row's end too). About
            // four runs a thread balance the load; the run length changes
            // which interfaces are kept, never their values.
            let planes = us.len() / plane;
            let per_job = planes.div_ceil(4 * rayon::current_num_threads()).max(1);
            let [hi_y, hi_z] = &mut self.interface_flux;
            us.par_chunks_mut(per_job * plane)
                .zip(af.par_chunks_mut(per_job * plane))
                .zip(hi_y.par_chunks_mut(per_job * plane))
                .zip(hi_z.par_chunks_mut(per_job * plane))
                .zip(self.plane_impulse.par_chunks_mut(per_job))
                .enumerate()
                .for_each(|(job, ((((us, af), hi_y), hi_z), impulses))| {
                    let first = job * per_job * plane;
                    // The convective flux `F_b = flux_b u_b` through the
                    // interface on the high side of face `f` along `b`. The
                    // low interface of `f` is the high one of `f - s_b`, with
                    // the same arguments in the same order: the same bits.
                    let hi_flux = |f: usize, b: usize| {
                        let sb = s[b];
                        let fhi = if b == a {
                            0.5 * (flux[a][f] + flux[a][f + sa])
                        } else {
                            0.5 * (flux[b][f + sb] + flux[b][f - sa + sb])
                        };
                        fhi * tvd(u[f - sb], u[f], u[f + sb], u[f + 2 * sb], fhi)
                    };
                    for (kp, impulse_out) in impulses.iter_mut().enumerate() {
                        let mut impulse = 0.0;
                        // F_x of the face before, if it was computed.
                        let mut hi_x = None;
                        for o in kp * plane..(kp + 1) * plane {
                            let f = first + o;
                            if !unknown[f] {
                                us[o] = u[f];
                                af[o] = 0.0;
                                hi_x = None;
                                continue;
                            }
                            let cl = f - sa;
                            let ef0 = 0.5 * (e0[f] + e0[cl]);
                            let ef1 = 0.5 * (e1[f] + e1[cl]);
                            let fx = hi_flux(f, 0);
                            let fy = hi_flux(f, 1);
                            let fz = hi_flux(f, 2);
                            let lo_x = match hi_x {
                                Some(v) => v,
                                None => hi_flux(f - s[0], 0),
                            };
                            let lo_y = if o >= s[1] && unknown[f - s[1]] {
                                hi_y[o - s[1]]
                            } else {
                                hi_flux(f - s[1], 1)
                            };
                            let lo_z = if o >= s[2] && unknown[f - s[2]] {
                                hi_z[o - s[2]]
                            } else {
                                hi_flux(f - s[2], 2)
                            };
                            hi_x = Some(fx);
                            hi_y[o] = fy;
                            hi_z[o] = fz;
                            let mut conv = 0.0;
                            let mut diff = 0.0;
                            for (b, (fh, fl)) in
                                [(fx, lo_x), (fy, lo_y), (fz, lo_z)].into_iter().enumerate()
                            {
                                let sb = s[b];
                                conv += (fh - fl) * inv_h[b];
                                let (ehi, elo) = if b == a {
                                    (e0[f], e0[cl])
                                } else {
                                    (
                                        0.25 * (e0[f] + e0[cl] + e0[f + sb] + e0[cl + sb]),
                                        0.25 * (e0[f] + e0[cl] + e0[f - sb] + e0[cl - sb]),
                                    )
                                };
                                diff += (ehi * (u[f + sb] - u[f]) - elo * (u[f] - u[f - sb]))
                                    * inv_h2[b];
                            }
                            let sf = share(unknown[f + sa]) * src[f] + share(unknown[cl]) * src[cl];
                            impulse += sf * vol_dt;
                            let fixed =
                                share(unknown[f + sa]) * bf[f] + share(unknown[cl]) * bf[cl];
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
                        *impulse_out = impulse;
                    }
                });
            self.source_impulse[a] = self.plane_impulse.iter().sum();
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

#[cfg(test)]
mod tests {
    use super::super::tvd;
    use crate::boundary::{Boundary, Side};
    use crate::mesh::Mesh;
    use crate::solver::{Gas, GasConfig};
    use nalgebra::Vector3;
    use proptest::prelude::*;

    /// `u*` of face `f` along `a` computed directly, every interface's
    /// flux evaluated on its own (the predictor before the interfaces were
    /// kept), for the comparison.
    fn direct(g: &Gas, a: usize, f: usize, eps: &[f64], eps_next: &[f64]) -> f64 {
        let (dt, rho, mu) = (g.cfg.dt, g.cfg.density, g.cfg.viscosity);
        let (h, s) = (g.mesh.h(), g.mesh.stride());
        let (inv_h, inv_h2) = (h.map(|h| 1.0 / h), h.map(|h| 1.0 / (h * h)));
        let (u, flux, e0, e1) = (&g.u[a], &g.flux, eps, eps_next);
        let (sa, cl) = (s[a], f - s[a]);
        let (mut conv, mut diff) = (0.0, 0.0);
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
            diff += (ehi * (u[f + sb] - u[f]) - elo * (u[f] - u[f - sb])) * inv_h2[b];
        }
        let unknown = &g.unknown[a];
        let share = |open: bool| if open { 0.5 } else { 1.0 };
        let src = &g.source[a];
        let sf = share(unknown[f + sa]) * src[f] + share(unknown[cl]) * src[cl];
        let ef0 = 0.5 * (e0[f] + e0[cl]);
        let ef1 = 0.5 * (e1[f] + e1[cl]);
        let body = ef0 * rho * g.cfg.gravity[a] + sf;
        let kf = 0.5 * (g.drag[f] + g.drag[cl]);
        let hh = rho * ef0 * u[f] + dt * (-rho * conv + mu * diff + body);
        hh * (1.0 / (rho * ef1 + dt * kf))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// Each interface's convective flux computed once and reused for
        /// the faces on its two sides gives the same bits as computing it
        /// for each face, on random fields, drags, sources and gas
        /// fractions, with blocked cells (faces the predictor skips, so
        /// that a neighbour's interface is computed afresh), on one thread
        /// and on two (other runs of planes per job).
        #[test]
        fn kept_interfaces_are_the_direct_predictor(
            seed in any::<u64>(),
            n in proptest::array::uniform3(3usize..9),
            threads in 1usize..3,
        ) {
            let mut mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.03, 0.04, 0.05), n).unwrap();
            // A blocked ball off the centre.
            mesh.block(|x| (x - Vector3::new(0.01, 0.025, 0.03)).norm() < 0.009);
            let bc = [
                Boundary::wall(),
                Boundary::wall(),
                Boundary::Slip,
                Boundary::wall(),
                Boundary::inlet_uniform(&mesh, Side { axis: 2, high: false }, 0.7),
                Boundary::Outlet { pressure: 0.0 },
            ];
            let mut g = Gas::new(mesh, bc, GasConfig::air_75c(1e-4)).unwrap();
            let mut state = seed | 1;
            let mut next = move || {
                // xorshift64*
                state ^= state >> 12;
                state ^= state << 25;
                state ^= state >> 27;
                (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
            };
            let len = g.mesh.len();
            let eps: Vec<f64> = (0..len).map(|_| 0.4 + 0.6 * next()).collect();
            let eps_next: Vec<f64> = (0..len).map(|_| 0.4 + 0.6 * next()).collect();
            for a in 0..3 {
                for v in g.u[a].iter_mut() {
                    *v = 4.0 * next() - 2.0;
                }
                for v in g.source[a].iter_mut() {
                    *v = 100.0 * next() - 50.0;
                }
            }
            for v in g.drag.iter_mut() {
                *v = 3000.0 * next();
            }
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                g.old_fluxes(&eps);
                g.predict_momentum(&eps, &eps_next);
            });
            let mut checked = 0;
            for a in 0..3 {
                for f in 0..len {
                    if g.unknown[a][f] {
                        let d = direct(&g, a, f, &eps, &eps_next);
                        prop_assert_eq!(g.ustar[a][f].to_bits(), d.to_bits(), "axis {} face {}", a, f);
                        checked += 1;
                    }
                }
            }
            prop_assert!(checked > 0);
        }
    }
}
