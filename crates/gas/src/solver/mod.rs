//! One gas step: momentum predictor, pressure equation, correction, scalars.
//!
//! Files: this one holds the state and the step as its list of stages;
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

use nalgebra::Vector3;

use crate::boundary::{Boundary, Side, validate};
use crate::error::{GasError, positive};
use crate::mesh::Mesh;
use crate::pressure::{Level, PressureSolver, SolveReport};

/// What a [`GasError::TimeStep`] of the CFL check names: the step tells it
/// from the others, to split a step whose field sped up.
const CFL_NUMBER: &str = "CFL number";

mod config;
mod ghosts;
mod momentum;
mod projection;
mod sampling;
mod scalars;
mod stability;
mod state;
mod stepping;

pub use config::{GasConfig, ModelForm};

/// A transported cell scalar (temperature, vapour content): the equation
/// `d(eps phi)/dt + div(eps u phi) = div(eps D grad phi) + s`.
#[derive(Debug, Clone)]
pub struct Scalar {
    /// Name.
    pub name: String,
    /// Cell values (mesh array).
    pub values: Vec<f64>,
    /// Diffusivity D (m2/s).
    pub diffusivity: f64,
    /// The value carried in at each inlet side (by [`Side::index`]).
    pub inlet: [f64; 6],
    /// Source `s` per unit volume (units of phi per second), mesh array.
    pub source: Vec<f64>,
    /// The value the volume sources (jets, [`Gas::add_jet`]) carry in;
    /// `None`: the local value (a uniform scalar stays uniform).
    pub volume_value: Option<f64>,
    /// What entered the gas since the scalar was added (or since its owner
    /// last cleared it).
    pub budget: ScalarBudget,
}

/// The cumulative budget of a scalar, in units of `phi m3` (the content
/// `sum eps phi V`): the content changes by `boundary + source + volume`
/// from step to step, to round-off (the face fluxes telescope). It sums
/// from the scalar's creation (a restored gas starts it at zero) until its
/// owner clears it: a reader that takes it after every step and clears it
/// gets each step's own budget, with no digits lost to a growing sum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ScalarBudget {
    /// Net inflow through the mesh's sides, advection and diffusion.
    pub boundary: f64,
    /// The sources `s`: `sum s V dt`.
    pub source: f64,
    /// Carried in by the volume sources.
    pub volume: f64,
}

/// Wall time of the gas step by part (s), summed over the steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GasTiming {
    /// Ghost layers and the old field's fluxes.
    pub ghosts: f64,
    /// Momentum predictor (advection, viscous term, sources, drag).
    pub momentum: f64,
    /// Pressure equation: coefficients and the multigrid hierarchy.
    pub assembly: f64,
    /// Pressure solve (preconditioned CG).
    pub solve: f64,
    /// Velocity correction and the continuity residual.
    pub correction: f64,
    /// Scalars and the new field's ghosts.
    pub scalars: f64,
    /// CG iterations of the pressure solves (a count, not seconds).
    pub pressure_iterations: u64,
}

/// The evolving state of a [`Gas`] (see [`Gas::state`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GasState {
    /// Face velocities per axis (mesh arrays, ghosts included).
    pub u: [Vec<f64>; 3],
    /// Pressure (mesh array).
    pub p: Vec<f64>,
    /// Gas fraction of the present step.
    pub eps: Vec<f64>,
    /// Gas fraction the next step ends with.
    pub eps_next: Vec<f64>,
    /// Values of each scalar, in the order they were added.
    pub scalars: Vec<Vec<f64>>,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// The pressure solve.
    pub pressure: SolveReport,
    /// Largest continuity residual `|d(eps)/dt + div(eps u) - q|` (1/s).
    pub continuity_residual: f64,
    /// CFL number of the step.
    pub cfl: f64,
    /// Viscous number `dt nu sum_a 2 / h_a^2`, with nu the largest of the
    /// kinematic viscosity and the scalars' diffusivities.
    pub viscous_number: f64,
    /// Sub-steps taken.
    pub substeps: u32,
}

/// The gas solver.
pub struct Gas {
    mesh: Mesh,
    bc: [Boundary; 6],
    cfg: GasConfig,
    /// Interstitial gas velocity on the faces, per axis (mesh arrays; the
    /// face on the low side of a cell has its index) (m/s).
    pub u: [Vec<f64>; 3],
    /// Pressure (Pa), cell array.
    pub p: Vec<f64>,
    eps: Vec<f64>,
    eps_next: Vec<f64>,
    /// Implicit drag coefficient K per cell (kg/m3/s): the particles' force
    /// on the gas is `-K u + source`.
    pub drag: Vec<f64>,
    /// Explicit momentum source per cell (N/m3), per axis.
    pub source: [Vec<f64>; 3],
    /// A fixed body force per cell (N/m3), per axis: momentum put in that
    /// is not the particles' (the momentum of a nozzle jet spread over the
    /// cells it reaches). Not counted in [`Gas::source_impulse`].
    pub body_force: [Vec<f64>; 3],
    /// Volume source per cell (1/s) and the velocity it enters with.
    pub volume_source: Vec<f64>,
    /// Velocity of the volume source per cell (m/s).
    pub jet_velocity: Vec<Vector3<f64>>,
    /// Scalars.
    pub scalars: Vec<Scalar>,
    ustar: [Vec<f64>; 3],
    af: [Vec<f64>; 3],
    flux: [Vec<f64>; 3],
    /// The momentum predictor's convective fluxes through the high
    /// interfaces along y and z of each face (scratch, kept).
    interface_flux: [Vec<f64>; 2],
    /// The particles' impulse per z-plane in the predictor (scratch, kept).
    plane_impulse: Vec<f64>,
    unknown: [Vec<bool>; 3],
    compact: Vec<usize>,
    source_impulse: [f64; 3],
    solver: PressureSolver,
    rhs: Vec<f64>,
    /// The gas fraction at a split step's start and end (kept, not
    /// allocated per step).
    split_eps: [Vec<f64>; 2],
    pc: Vec<f64>,
    step: u64,
    time: f64,
    timing: GasTiming,
}

/// TVD face value between `m1` and `p1` for a flux of sign `flux`, with
/// van Leer's limiter `psi(r) = (r + |r|) / (1 + |r|)` on the slope ratio
/// `r = (up - far) / (down - up)`: `up + psi(r) (down - up) / 2`. With
/// `e = up - far` and `d = down - up` that is `up + e d / (e + d)` where
/// `e d > 0` (the harmonic mean of the two slopes, halved) and `up`
/// elsewhere, one division in place of two (the property test
/// `tvd_is_van_leer` holds it to the limiter's form to round-off).
#[inline]
fn tvd(m2: f64, m1: f64, p1: f64, p2: f64, flux: f64) -> f64 {
    let (far, up, down) = if flux >= 0.0 {
        (m2, m1, p1)
    } else {
        (p2, p1, m1)
    };
    let (e, d) = (up - far, down - up);
    let ed = e * d;
    if ed > 0.0 { up + ed / (e + d) } else { up }
}

impl Gas {
    /// A gas at rest, eps = 1, zero pressure, on `mesh` with conditions `bc`
    /// (order of [`Side::ALL`]).
    pub fn new(mesh: Mesh, bc: [Boundary; 6], cfg: GasConfig) -> Result<Self, GasError> {
        positive("density", cfg.density)?;
        positive("viscosity", cfg.viscosity)?;
        positive("dt", cfg.dt)?;
        positive("max_cfl", cfg.max_cfl)?;
        positive("pressure_tolerance", cfg.pressure_tolerance)?;
        if !cfg.gravity.iter().all(|g| g.is_finite()) {
            return Err(GasError::InvalidParameter {
                name: "gravity",
                value: cfg.gravity.norm(),
                expected: "finite",
            });
        }
        if !(cfg.pressure_relaxation > 0.0 && cfg.pressure_relaxation < 2.0) {
            return Err(GasError::InvalidParameter {
                name: "pressure_relaxation",
                value: cfg.pressure_relaxation,
                expected: "in (0, 2)",
            });
        }
        validate(&mesh, &bc)?;
        let len = mesh.len();
        let n = mesh.n();
        let compact: Vec<usize> = mesh.interior_cells().collect();
        let periodic = [0, 1, 2].map(|a| bc[2 * a] == Boundary::Periodic);
        let mut level = Level::new(n, periodic);
        for (k, &c) in compact.iter().enumerate() {
            level.active[k] = !mesh.is_solid(c);
        }
        let mut solver = PressureSolver::new(level);
        solver.tolerance = cfg.pressure_tolerance;
        solver.relaxation = cfg.pressure_relaxation;
        solver.coarsening = cfg.pressure_coarsening;
        solver.absolute_tolerance = cfg.divergence_tolerance;
        let zeros = || vec![0.0; len];
        let planes = mesh.dims()[2];
        let mut gas = Self {
            unknown: [vec![false; len], vec![false; len], vec![false; len]],
            mesh,
            bc,
            cfg,
            u: [zeros(), zeros(), zeros()],
            p: zeros(),
            eps: vec![1.0; len],
            eps_next: vec![1.0; len],
            drag: zeros(),
            source: [zeros(), zeros(), zeros()],
            body_force: [zeros(), zeros(), zeros()],
            volume_source: zeros(),
            jet_velocity: vec![Vector3::zeros(); len],
            scalars: Vec::new(),
            ustar: [zeros(), zeros(), zeros()],
            af: [zeros(), zeros(), zeros()],
            flux: [zeros(), zeros(), zeros()],
            interface_flux: [zeros(), zeros()],
            plane_impulse: vec![0.0; planes],
            rhs: vec![0.0; compact.len()],
            split_eps: [Vec::new(), Vec::new()],
            pc: vec![0.0; compact.len()],
            compact,
            source_impulse: [0.0; 3],
            solver,
            step: 0,
            time: 0.0,
            timing: GasTiming::default(),
        };
        gas.classify_faces();
        gas.apply_fixed_faces();
        Ok(gas)
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The configuration.
    pub fn config(&self) -> &GasConfig {
        &self.cfg
    }

    /// Change the time step (checked at the next step).
    pub fn set_dt(&mut self, dt: f64) -> Result<(), GasError> {
        self.cfg.dt = positive("dt", dt)?;
        Ok(())
    }

    /// The boundary conditions.
    pub fn boundaries(&self) -> &[Boundary; 6] {
        &self.bc
    }

    /// Replace the condition on one side (an inlet's speeds ramped, say);
    /// checked as at construction, and refused if it changes which sides
    /// are periodic.
    pub fn set_boundary(&mut self, side: Side, b: Boundary) -> Result<(), GasError> {
        let mut bc = self.bc.clone();
        let was_periodic = bc[side.index()] == Boundary::Periodic;
        if was_periodic != (b == Boundary::Periodic) {
            return Err(GasError::Boundary {
                side: side.name(),
                why: "a side cannot become or stop being periodic during a run".into(),
            });
        }
        bc[side.index()] = b;
        validate(&self.mesh, &bc)?;
        self.bc = bc;
        self.classify_faces();
        self.apply_fixed_faces();
        Ok(())
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The gas fraction of the present step (mesh array).
    pub fn eps(&self) -> &[f64] {
        &self.eps
    }

    /// Set the gas fraction the next step ends with (mesh array, interior
    /// cells used); the step's continuity equation carries `d(eps)/dt`.
    pub fn set_eps_next(&mut self, eps: &[f64]) -> Result<(), GasError> {
        if eps.len() != self.mesh.len() {
            return Err(GasError::InvalidParameter {
                name: "eps length",
                value: eps.len() as f64,
                expected: "the mesh array length",
            });
        }
        for &c in &self.compact {
            let e = eps[c];
            if !(e > 0.0 && e <= 1.0) {
                return Err(GasError::InvalidParameter {
                    name: "eps",
                    value: e,
                    expected: "in (0, 1]",
                });
            }
            self.eps_next[c] = e;
        }
        Ok(())
    }

    /// Set the present gas fraction too (an initial condition).
    pub fn set_eps(&mut self, eps: &[f64]) -> Result<(), GasError> {
        self.set_eps_next(eps)?;
        self.eps.copy_from_slice(&self.eps_next);
        Ok(())
    }

    /// A jet smaller than a cell: `flow` (m3/s) entering with `velocity`
    /// over the open cells whose centres lie within `radius` of `point`
    /// (at least the cell holding it), as a volume and momentum source.
    pub fn add_jet(
        &mut self,
        point: &Vector3<f64>,
        radius: f64,
        flow: f64,
        velocity: Vector3<f64>,
    ) -> Result<usize, GasError> {
        let home = self.mesh.cell_at(point).ok_or(GasError::InvalidParameter {
            name: "jet point",
            value: point.norm(),
            expected: "inside the mesh",
        })?;
        if self.mesh.is_solid(home) {
            return Err(GasError::InvalidParameter {
                name: "jet point",
                value: point.norm(),
                expected: "in an open cell",
            });
        }
        let mut cells: Vec<usize> = self
            .compact
            .iter()
            .copied()
            .filter(|&c| {
                !self.mesh.is_solid(c)
                    && (self.mesh.centre(self.mesh.coords(c)) - point).norm() <= radius
            })
            .collect();
        if cells.is_empty() {
            cells.push(home);
        }
        let q = flow / (cells.len() as f64 * self.mesh.cell_volume());
        for &c in &cells {
            self.volume_source[c] += q;
            self.jet_velocity[c] = velocity;
        }
        Ok(cells.len())
    }

    /// Wall time spent so far, by part of the step.
    pub fn timing(&self) -> GasTiming {
        self.timing
    }

    /// The pressure solver (to pick the preconditioner, read its depth).
    pub fn pressure_solver_mut(&mut self) -> &mut PressureSolver {
        &mut self.solver
    }

    /// The array indices of the interior cells, in k, j, i order.
    pub fn cells(&self) -> &[usize] {
        &self.compact
    }
}

#[cfg(test)]
mod tests {
    use super::tvd;
    use proptest::prelude::*;

    /// The face value by the limiter's own form.
    fn by_limiter(m2: f64, m1: f64, p1: f64, p2: f64, flux: f64) -> f64 {
        let (far, up, down) = if flux >= 0.0 {
            (m2, m1, p1)
        } else {
            (p2, p1, m1)
        };
        let d = down - up;
        if d == 0.0 {
            return up;
        }
        let r = (up - far) / d;
        up + 0.5 * (r + r.abs()) / (1.0 + r.abs()) * d
    }

    proptest! {
        /// The one-division form is van Leer's limiter: equal to a few
        /// ulps of the values' scale (4e-15 of the largest magnitude: the
        /// two forms round differently, each by a few operations), for
        /// values of any sign and spread, equal ones included.
        #[test]
        fn tvd_is_van_leer(
            v in proptest::array::uniform4(prop_oneof![-10.0f64..10.0, Just(0.0), Just(1.0)]),
            flux in -1.0f64..1.0,
        ) {
            let [m2, m1, p1, p2] = v;
            let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let (a, b) = (tvd(m2, m1, p1, p2, flux), by_limiter(m2, m1, p1, p2, flux));
            prop_assert!((a - b).abs() <= 4e-15 * scale.max(1e-300), "{} against {}", a, b);
        }
    }
}
