//! The projection: the pressure equation
//! `div(eps_f a_f grad p) = q - d(eps)/dt - div(eps_f u*)` on the open
//! cells (outlets as Dirichlet links), solved by CG with the multigrid
//! preconditioner, warm-started from the last pressure; then the
//! correction `u = u* - a_f grad p`.

use rayon::prelude::*;

use super::Gas;
use crate::boundary::Boundary;
use crate::error::GasError;
use crate::mesh::GHOST;
use crate::pressure::SolveReport;

impl Gas {
    /// Stage 3: the pressure equation's coefficients and right-hand side,
    /// and the multigrid hierarchy. In parallel over the mesh's z-planes
    /// (the compact cells are the level's, in the same order): each cell's
    /// links, boundary conductance and right-hand side from its own faces,
    /// summed in the same order whatever the thread count.
    pub(super) fn assemble_pressure(&mut self, eps: &[f64], eps_next: &[f64]) {
        let (dt, s) = (self.cfg.dt, self.mesh.stride());
        let hm = self.mesh.h();
        let n = self.mesh.n();
        let plane = n[0] * n[1];
        let (cells, mesh, bc) = (&self.compact, &self.mesh, &self.bc);
        let (ustar, af, volume_source, p) = (&self.ustar, &self.af, &self.volume_source, &self.p);
        let lv = self.solver.fine_mut();
        let [g0, g1, g2] = &mut lv.g;
        g0.par_chunks_mut(plane)
            .zip(g1.par_chunks_mut(plane))
            .zip(g2.par_chunks_mut(plane))
            .zip(lv.g_bc.par_chunks_mut(plane))
            .zip(self.rhs.par_chunks_mut(plane))
            .zip(self.pc.par_chunks_mut(plane))
            .enumerate()
            .for_each(|(kp, (((((l0, l1), l2), lbc), rhs), pc))| {
                let links: [&mut [f64]; 3] = [l0, l1, l2];
                for o in 0..lbc.len() {
                    let c = cells[kp * plane + o];
                    // The compact cells are the interior's in order: the
                    // coordinates from the position, with no division by
                    // the mesh's ghosted dimensions.
                    let x = [(o % n[0]) as isize, (o / n[0]) as isize, kp as isize];
                    debug_assert_eq!(x, mesh.coords(c));
                    let (mut b, mut g_bc, mut g_bc_p) = (0.0, 0.0, 0.0); // G_bc p_out
                    for a in 0..3 {
                        let sa = s[a];
                        let (flo, fhi) = (c, c + sa);
                        let efl = 0.5 * (eps_next[flo] + eps_next[flo - sa]);
                        let efh = 0.5 * (eps_next[fhi] + eps_next[c]);
                        b += (efh * ustar[a][fhi] - efl * ustar[a][flo]) / hm[a];
                        // Link to the + neighbour (the low face of the next cell).
                        let last = x[a] as usize == n[a] - 1;
                        links[a][o] = 0.0;
                        if !last {
                            links[a][o] = efh * af[a][fhi] / (hm[a] * hm[a]);
                        } else {
                            match &bc[2 * a + 1] {
                                Boundary::Periodic => {
                                    // The periodic face is stored at i = 0.
                                    let f0 = c - (n[a] - 1) * sa;
                                    let e0 = 0.5 * (eps_next[f0] + eps_next[c]);
                                    links[a][o] = e0 * af[a][f0] / (hm[a] * hm[a]);
                                }
                                Boundary::Outlet { pressure } => {
                                    let gb = 2.0 * efh * af[a][fhi] / (hm[a] * hm[a]);
                                    g_bc += gb;
                                    g_bc_p += gb * pressure;
                                }
                                _ => {}
                            }
                        }
                        if let (0, Boundary::Outlet { pressure }) = (x[a], &bc[2 * a]) {
                            let gb = 2.0 * efl * af[a][flo] / (hm[a] * hm[a]);
                            g_bc += gb;
                            g_bc_p += gb * pressure;
                        }
                    }
                    lbc[o] = g_bc;
                    rhs[o] = volume_source[c] - (eps_next[c] - eps[c]) / dt - b + g_bc_p;
                    pc[o] = p[c];
                }
            });
        self.solver.rebuild_hierarchy();
    }

    /// Stage 4: solve it; the pressure into the mesh array with its ghosts.
    pub(super) fn solve_pressure(&mut self) -> Result<SolveReport, GasError> {
        let mut pc = std::mem::take(&mut self.pc);
        let report = self.solver.solve(&self.rhs, &mut pc);
        self.pc = pc;
        if !report.converged {
            return Err(GasError::PressureSolve {
                residual: report.relative_residual,
                iterations: report.iterations,
            });
        }
        for (k, &c) in self.compact.iter().enumerate() {
            self.p[c] = self.pc[k];
        }
        let mut p = std::mem::take(&mut self.p);
        self.fill_cell_ghosts(&mut p, None);
        self.p = p;
        Ok(report)
    }

    /// Stage 5: the correction `u = u* - a_f grad p` (outlets at half a
    /// cell), periodic copies.
    pub(super) fn correct_velocity(&mut self) {
        let (s, hm, n) = (self.mesh.stride(), self.mesh.h(), self.mesh.n());
        let cells = &self.compact;
        for a in 0..3 {
            let sa = s[a];
            let ha = hm[a];
            let (us, af, unknown, p) = (&self.ustar[a], &self.af[a], &self.unknown[a], &self.p);
            let bc_lo = &self.bc[2 * a];
            let bc_hi = &self.bc[2 * a + 1];
            let na = n[a] as isize;
            let (dims, g) = (self.mesh.dims(), GHOST as isize);
            // Plane by plane and row by row, so that each face's coordinate
            // along `a` comes from its place (no division per face).
            self.u[a]
                .par_chunks_mut(s[2])
                .enumerate()
                .for_each(|(kp, plane)| {
                    for (jr, row) in plane.chunks_mut(dims[0]).enumerate() {
                        let first = kp * s[2] + jr * dims[0];
                        for (i, u) in row.iter_mut().enumerate() {
                            let f = first + i;
                            if !unknown[f] {
                                *u = us[f];
                                continue;
                            }
                            let ia = [i, jr, kp][a] as isize - g;
                            debug_assert_eq!(ia, self.mesh.coord(f, a));
                            let grad = if ia == 0 {
                                match bc_lo {
                                    Boundary::Outlet { pressure } => (p[f] - pressure) / (0.5 * ha),
                                    _ => (p[f] - p[f - sa]) / ha,
                                }
                            } else if ia == na {
                                match bc_hi {
                                    Boundary::Outlet { pressure } => {
                                        (pressure - p[f - sa]) / (0.5 * ha)
                                    }
                                    _ => (p[f] - p[f - sa]) / ha,
                                }
                            } else {
                                (p[f] - p[f - sa]) / ha
                            };
                            *u = us[f] - af[f] * grad;
                        }
                    }
                });
            // Periodic copy.
            if *bc_hi == Boundary::Periodic {
                let mut u = std::mem::take(&mut self.u[a]);
                for &c in cells {
                    if self.mesh.coords(c)[a] == 0 {
                        u[c + n[a] * sa] = u[c];
                    }
                }
                self.u[a] = u;
            }
        }
    }
}
