//! The explicit step's limits: the CFL number `dt sum_a max|u_a| / h_a`
//! (the unsplit advection's, over the axes that are not flat) and the
//! viscous number `dt nu sum_a 2 / h_a^2` (nu the largest of the kinematic
//! viscosity and the scalars' diffusivities), the largest stable step, and
//! the check of the configured step against them.

use rayon::prelude::*;

use super::{CFL_NUMBER, Gas};
use crate::boundary::Boundary;
use crate::error::GasError;

/// The fewest cells a parallel job of the CFL pass takes.
const CFL_RUN: usize = 4096;

impl Gas {
    /// The CFL and viscous numbers of the present field at step `dt`.
    pub fn stability_numbers(&self, dt: f64) -> (f64, f64) {
        let h = self.mesh.h();
        // An axis of one cell with slip or periodic sides carries no
        // gradient: it does not limit the step.
        let n = self.mesh.n();
        let flat = |a: usize| {
            n[a] == 1
                && matches!(self.bc[2 * a], Boundary::Slip | Boundary::Periodic)
                && matches!(self.bc[2 * a + 1], Boundary::Slip | Boundary::Periodic)
        };
        // The axes that limit the step, on the stack (no allocation per
        // step).
        let mut limiting = [0usize; 3];
        let mut count = 0;
        for a in (0..3).filter(|&a| !flat(a)) {
            limiting[count] = a;
            count += 1;
        }
        let axes = &limiting[..count];
        // Each cell's face speeds times `1 / h` (a product, not a
        // quotient: three divisions a cell were most of this pass, which
        // runs twice a gas step; the number differs from the quotient's by
        // an ulp or so, and only decides the sub-steps and the error), in
        // jobs of whole runs of cells (the largest is the same in any
        // order).
        let inv_h = h.map(|v| 1.0 / v);
        let s = self.mesh.stride();
        let cfl = self
            .compact
            .par_iter()
            .with_min_len(CFL_RUN)
            .map(|&c| {
                axes.iter()
                    .map(|&a| self.u[a][c].abs().max(self.u[a][c + s[a]].abs()) * inv_h[a])
                    .sum::<f64>()
            })
            .reduce(|| 0.0, f64::max)
            * dt;
        // The fastest diffusion: momentum or a scalar.
        let nu = self
            .scalars
            .iter()
            .map(|s| s.diffusivity)
            .fold(self.cfg.viscosity / self.cfg.density, f64::max);
        let visc = dt
            * nu
            * (0..3)
                .filter(|&a| !flat(a))
                .map(|a| 2.0 / (h[a] * h[a]))
                .sum::<f64>();
        (cfl, visc)
    }

    /// The largest step the present field allows (CFL at `max_cfl`, viscous
    /// number at 0.9).
    pub fn stable_dt(&self) -> f64 {
        let (c, v) = self.stability_numbers(1.0);
        let a = if c > 0.0 {
            self.cfg.max_cfl / c
        } else {
            f64::INFINITY
        };
        let b = if v > 0.0 { 0.9 / v } else { f64::INFINITY };
        a.min(b)
    }

    /// Check the step against the CFL and viscous limits.
    pub fn check_time_step(&self) -> Result<(f64, f64), GasError> {
        let dt = self.cfg.dt;
        let (cfl, visc) = self.stability_numbers(dt);
        if cfl.is_nan() || cfl > self.cfg.max_cfl {
            return Err(GasError::TimeStep {
                dt,
                why: CFL_NUMBER,
                value: cfl,
                limit: self.cfg.max_cfl,
            });
        }
        if visc.is_nan() || visc > 0.9 {
            return Err(GasError::TimeStep {
                dt,
                why: "viscous number dt nu sum 2/h^2",
                value: visc,
                limit: 0.9,
            });
        }
        Ok((cfl, visc))
    }
}
