//! A gas step and runs of steps: the stability numbers and the CFL
//! sub-steps, the momentum predictor, the pressure projection and the
//! velocity correction, the scalars, and the continuity residual each
//! step must meet.

//! `config.rs` the settings, `stability.rs` the CFL and viscous limits,
//! `momentum.rs` the predictor, `projection.rs` the pressure equation and
//! the correction, `ghosts.rs` the fixed faces and ghost layers,
//! `scalars.rs` the transported scalars and their budgets, `sampling.rs`
//! the gas at points and the balances, `state.rs` the checkpointed state
//! and its restore.
//!
//! The volume-averaged equations for an incompressible gas of density rho
//! and viscosity mu, with the gas fraction eps per cell (Model A):
//!
//! ```text
//! d(eps)/dt + div(eps u) = q
//! d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps mu grad u)
//!                                      + eps rho g - K u + S + rho q u_jet
//! ```
//!
//! with `K` the implicit drag coefficient and `S` the explicit part of the
//! particles' momentum source (per unit volume), `q` a volume source (a jet
//! smaller than a cell). Model B has `-grad p` in place of `-eps grad p`.
//! The viscous term keeps only `div(eps mu grad u)` (the transpose and bulk
//! parts vanish for uniform eps and incompressible flow).
//!
//! Staggered (MAC) arrangement: pressure, eps and scalars at cell centres,
//! each velocity component on the faces normal to it. Advection: conservative
//! fluxes `(eps u)_face u_face` with the van Leer TVD limiter; diffusion:
//! central; forward Euler for both (explicit, so the step is bounded by the
//! CFL and viscous numbers, checked every step). Drag and pressure are
//! implicit: `u_f = (H_f - dt E_f grad p) / (rho eps_f' + dt K_f)` with
//! `E = eps_f'` (A) or 1 (B), and the continuity equation with the new eps
//! gives `div(eps_f' a_f grad p) = div(eps_f' u*) + (eps' - eps)/dt - q`,
//! solved by multigrid-preconditioned CG from the last pressure.

use crate::error::GasError;
use crate::pressure::SolveReport;
use rayon::prelude::*;

use super::*;

impl Gas {
    /// Advance `n` steps; the report of the last. The loop runs on a worker
    /// of the current rayon pool (no hand-over per parallel loop).
    pub fn run(&mut self, n: usize) -> Result<StepReport, GasError> {
        rayon::scope(|_| {
            let mut r = StepReport::default();
            for _ in 0..n {
                r = self.step()?;
            }
            Ok(r)
        })
    }

    /// Advance one step of `dt`, split into sub-steps if the CFL or viscous
    /// number calls for it and `max_substeps` allows. The split is chosen
    /// from the field at the step's start; where the field speeds up within
    /// the step (the inlets, a jet), so that a sub-step finds the CFL number
    /// over its limit at its own start, the rest of the step is split again,
    /// finer, from that point (a step that never meets this takes the same
    /// arithmetic as a split made once).
    pub fn step(&mut self) -> Result<StepReport, GasError> {
        let dt = self.cfg.dt;
        let (cfl, visc) = self.stability_numbers(dt);
        let need = (cfl / self.cfg.max_cfl).max(visc / 0.9);
        let mut k = if need.is_finite() {
            need.ceil().max(1.0)
        } else {
            f64::INFINITY
        };
        let cap = self.cfg.max_substeps;
        let too_many = move |parts: f64| GasError::TimeStep {
            dt,
            why: "sub-steps needed (CFL or viscous number over its limit)",
            value: parts,
            limit: f64::from(cap),
        };
        if k <= 1.0 || self.cfg.max_substeps <= 1 {
            match self.single_step() {
                Ok(mut r) => {
                    r.substeps = 1;
                    self.step += 1;
                    return Ok(r);
                }
                // The inlets, set at the step's start, lifted the CFL
                // number over its limit; the check comes before anything
                // else changes, so the step is split instead.
                Err(GasError::TimeStep {
                    why: CFL_NUMBER,
                    value,
                    ..
                }) if self.cfg.max_substeps > 1 && value.is_finite() => {
                    k = (value / self.cfg.max_cfl).ceil().max(2.0);
                }
                Err(e) => return Err(e),
            }
        }
        if k > f64::from(self.cfg.max_substeps) {
            return Err(too_many(k));
        }
        let max_cfl = self.cfg.max_cfl;
        let [mut e0, mut e1] = std::mem::take(&mut self.split_eps);
        e0.clone_from(&self.eps);
        e1.clone_from(&self.eps_next);
        let mut report = StepReport::default();
        let mut worst = 0.0f64;
        let mut result = Ok(());
        let mut impulse = [0.0; 3];
        // The rest of the step, from the fraction `from` of it, in `parts`
        // equal sub-steps, of which `j` are done; `done` is the fraction
        // reached and `taken` the sub-steps taken.
        let (mut from, mut parts, mut j) = (0.0f64, k as u32, 0u32);
        let (mut done, mut taken) = (0.0f64, 0u32);
        while j < parts {
            j += 1;
            let (t, sub) = if from == 0.0 {
                (f64::from(j) / f64::from(parts), dt / f64::from(parts))
            } else {
                let span = 1.0 - from;
                let t = if j == parts {
                    1.0
                } else {
                    from + span * f64::from(j) / f64::from(parts)
                };
                (t, span * dt / f64::from(parts))
            };
            self.cfg.dt = sub;
            for &c in &self.compact {
                self.eps_next[c] = e0[c] + t * (e1[c] - e0[c]);
            }
            match self.single_step() {
                Ok(r) => {
                    worst = worst.max(r.continuity_residual);
                    report = r;
                    for a in 0..3 {
                        impulse[a] += self.source_impulse[a];
                    }
                    done = t;
                    taken += 1;
                }
                // The field at this sub-step's start is too fast for it
                // (nothing has changed yet): the rest of the step from
                // `done`, in more and shorter parts than were left.
                Err(GasError::TimeStep {
                    why: CFL_NUMBER,
                    value,
                    ..
                }) if value.is_finite() => {
                    let left = f64::from(parts - j + 1);
                    let more = ((1.0 - done) * dt / sub * value / max_cfl)
                        .ceil()
                        .max(left + 1.0);
                    if f64::from(taken) + more > f64::from(self.cfg.max_substeps) {
                        result = Err(too_many(f64::from(taken) + more));
                        break;
                    }
                    (from, parts, j) = (done, more as u32, 0);
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        self.cfg.dt = dt;
        self.split_eps = [e0, e1];
        result?;
        self.source_impulse = impulse;
        self.step += 1;
        report.continuity_residual = worst;
        report.substeps = taken;
        Ok(report)
    }

    fn single_step(&mut self) -> Result<StepReport, GasError> {
        let mut clock = std::time::Instant::now();
        let mut lap = |slot: &mut f64| {
            let now = std::time::Instant::now();
            *slot += (now - clock).as_secs_f64();
            clock = now;
        };
        let eps_in = std::mem::take(&mut self.eps_next);
        self.apply_inlets(&eps_in);
        self.eps_next = eps_in;
        let (cfl, visc) = self.check_time_step()?;
        let mut eps = std::mem::take(&mut self.eps);
        let mut eps_next = std::mem::take(&mut self.eps_next);
        self.fill_cell_ghosts(&mut eps, None);
        self.fill_cell_ghosts(&mut eps_next, None);
        let mut stages = || -> Result<(SolveReport, f64), GasError> {
            self.old_fluxes(&eps);
            lap(&mut self.timing.ghosts);
            self.predict_momentum(&eps, &eps_next);
            lap(&mut self.timing.momentum);
            self.assemble_pressure(&eps, &eps_next);
            lap(&mut self.timing.assembly);
            let report = self.solve_pressure()?;
            lap(&mut self.timing.solve);
            self.timing.pressure_iterations += report.iterations as u64;
            self.correct_velocity();
            let resid = self.continuity_residual(&eps, &eps_next)?;
            lap(&mut self.timing.correction);
            self.transport_scalars(&eps, &eps_next)?;
            Ok((report, resid))
        };
        let outcome = stages();
        if outcome.is_ok() {
            eps.copy_from_slice(&eps_next);
        }
        self.eps = eps;
        self.eps_next = eps_next;
        let (report, resid) = outcome?;
        // Ghosts of the new field, for interpolation between steps.
        for a in 0..3 {
            let mut u = std::mem::take(&mut self.u[a]);
            self.fill_face_ghosts(a, &mut u);
            self.u[a] = u;
        }
        self.time += self.cfg.dt;
        lap(&mut self.timing.scalars);
        Ok(StepReport {
            pressure: report,
            continuity_residual: resid,
            cfl,
            viscous_number: visc,
            substeps: 1,
        })
    }

    /// Stage 1: the velocity ghosts and the volume fluxes `eps_f u` of the
    /// old field.
    pub(super) fn old_fluxes(&mut self, eps: &[f64]) {
        for a in 0..3 {
            let mut u = std::mem::take(&mut self.u[a]);
            self.fill_face_ghosts(a, &mut u);
            self.u[a] = u;
        }
        // Volume fluxes eps_f u of the old field.
        self.volume_fluxes(eps);
    }

    /// The face volume fluxes `eps_f u` of the present velocities with the
    /// cell gas fraction `eps`, into `flux`.
    pub(super) fn volume_fluxes(&mut self, eps: &[f64]) {
        let s = self.mesh.stride();
        for b in 0..3 {
            let (u, e) = (&self.u[b], eps);
            let sb = s[b];
            self.flux[b]
                .par_iter_mut()
                .enumerate()
                .for_each(|(f, out)| {
                    *out = if f >= sb {
                        0.5 * (e[f] + e[f - sb]) * u[f]
                    } else {
                        0.0
                    };
                });
        }
    }

    /// Stage 5: the continuity residual of the corrected field,
    /// `max |d(eps)/dt + div(eps u) - q|` (1/s); a non-finite one is an
    /// error naming the cell.
    fn continuity_residual(&self, eps: &[f64], eps_next: &[f64]) -> Result<f64, GasError> {
        let (dt, s, hm) = (self.cfg.dt, self.mesh.stride(), self.mesh.h());
        let (mesh, u, q) = (&self.mesh, &self.u, &self.volume_source);
        // In parallel: the largest |r| (a maximum, whatever the order) and
        // the first cell (the lowest index) whose residual is not finite.
        let (resid, bad) = self
            .compact
            .par_iter()
            .with_min_len(4096)
            .map(|&c| {
                if mesh.is_solid(c) {
                    return (0.0, None);
                }
                let mut d = 0.0;
                for a in 0..3 {
                    let sa = s[a];
                    let efl = 0.5 * (eps_next[c] + eps_next[c - sa]);
                    let efh = 0.5 * (eps_next[c + sa] + eps_next[c]);
                    d += (efh * u[a][c + sa] - efl * u[a][c]) / hm[a];
                }
                let r = (eps_next[c] - eps[c]) / dt + d - q[c];
                if r.is_finite() {
                    (r.abs(), None)
                } else {
                    (0.0, Some(c))
                }
            })
            .reduce(
                || (0.0f64, None),
                |(ra, ba), (rb, bb)| {
                    let bad = match (ba, bb) {
                        (Some(x), Some(y)) => Some(x.min(y)),
                        (x, y) => x.or(y),
                    };
                    (ra.max(rb), bad)
                },
            );
        if let Some(cell) = bad {
            return Err(GasError::NotFinite {
                step: self.step,
                cell,
            });
        }
        Ok(resid)
    }
}
