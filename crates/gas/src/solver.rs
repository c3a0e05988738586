//! One gas step: momentum predictor, pressure equation, correction, scalars.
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
use rayon::prelude::*;

use crate::boundary::{Boundary, Side, validate};
use crate::error::{GasError, positive};
use crate::mesh::{GHOST, Mesh};
use crate::pressure::{Level, PressureSolver, SolveReport};

/// The form of the pressure term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModelForm {
    /// `-eps grad p` in the gas momentum equation (the paper's).
    #[default]
    A,
    /// `-grad p` in the gas momentum equation.
    B,
}

/// Settings of the gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasConfig {
    /// Density (kg/m3).
    pub density: f64,
    /// Dynamic viscosity (Pa s).
    pub viscosity: f64,
    /// Gravity (m/s2).
    pub gravity: Vector3<f64>,
    /// Time step (s).
    pub dt: f64,
    /// Model form.
    pub model: ModelForm,
    /// Largest CFL number `dt sum_a |u_a| / h_a` accepted (an error above).
    pub max_cfl: f64,
    /// Relative tolerance of the pressure solve.
    pub pressure_tolerance: f64,
    /// Absolute tolerance of the pressure solve, as an RMS continuity
    /// residual (1/s).
    pub divergence_tolerance: f64,
    /// Sub-steps a step may split into when the CFL or viscous number of
    /// `dt` is beyond its limit (eps interpolated linearly across them);
    /// 1: a checked step, an error beyond the limit.
    pub max_substeps: u32,
}

impl GasConfig {
    /// Air at 75 C (the paper's inlet; incompressible at this density),
    /// no gravity, Model A.
    pub fn air_75c(dt: f64) -> Self {
        Self {
            density: 1.0134,
            viscosity: 2.08e-5,
            gravity: Vector3::zeros(),
            dt,
            model: ModelForm::A,
            max_cfl: 0.8,
            pressure_tolerance: 1e-9,
            divergence_tolerance: 1e-10,
            max_substeps: 1,
        }
    }
}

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
    /// What entered the gas since the scalar was added.
    pub budget: ScalarBudget,
}

/// The cumulative budget of a scalar, in units of `phi m3` (the content
/// `sum eps phi V`): the content changes by `boundary + source + volume`
/// from step to step, to round-off (the face fluxes telescope).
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
    unknown: [Vec<bool>; 3],
    compact: Vec<usize>,
    source_impulse: [f64; 3],
    solver: PressureSolver,
    rhs: Vec<f64>,
    pc: Vec<f64>,
    step: u64,
    time: f64,
    timing: GasTiming,
}

#[inline]
fn van_leer(r: f64) -> f64 {
    (r + r.abs()) / (1.0 + r.abs())
}

/// TVD face value between `m1` and `p1` for a flux of sign `flux`.
#[inline]
fn tvd(m2: f64, m1: f64, p1: f64, p2: f64, flux: f64) -> f64 {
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
    up + 0.5 * van_leer(r) * d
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
        solver.absolute_tolerance = cfg.divergence_tolerance;
        let zeros = || vec![0.0; len];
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
            rhs: vec![0.0; compact.len()],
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

    fn side_bc(&self, axis: usize, high: bool) -> &Boundary {
        &self.bc[2 * axis + usize::from(high)]
    }

    /// Which faces are solved for (the rest are fixed by walls, inlets,
    /// blocked cells, or are the periodic copy).
    fn classify_faces(&mut self) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            let mut unk = vec![false; self.mesh.len()];
            for &c in &self.compact {
                // The face on the low side of c, and for the last cell the
                // high boundary face too.
                let x = self.mesh.coords(c);
                let mut faces = vec![(c, x[a])];
                if x[a] as usize == n[a] - 1 {
                    faces.push((c + s[a], n[a] as isize));
                }
                for (f, ia) in faces {
                    let boundary = ia == 0 || ia == n[a] as isize;
                    let solved = if boundary {
                        match self.side_bc(a, ia != 0) {
                            Boundary::Periodic => ia == 0,
                            Boundary::Outlet { .. } => true,
                            _ => false,
                        }
                    } else {
                        true
                    };
                    let lo = f - s[a];
                    let blocked = (ia > 0 && ia < n[a] as isize
                        || matches!(self.side_bc(a, ia != 0), Boundary::Periodic) && ia == 0)
                        && (self.mesh.is_solid(f) || self.mesh.is_solid(lo));
                    let edge_blocked = (ia == 0 && self.mesh.is_solid(f))
                        || (ia == n[a] as isize && self.mesh.is_solid(lo));
                    let thin = ia > 0 && ia < n[a] as isize && self.mesh.is_closed(a, f);
                    unk[f] = solved && !blocked && !edge_blocked && !thin;
                }
            }
            self.unknown[a] = unk;
        }
        // A periodic face at i = 0 couples to the wrapped cell: blocked if
        // that one is.
        for a in 0..3 {
            if *self.side_bc(a, false) == Boundary::Periodic {
                for &c in &self.compact {
                    let x = self.mesh.coords(c);
                    if x[a] == 0 {
                        let wrapped = c + (n[a] - 1) * s[a];
                        if self.mesh.is_solid(wrapped) {
                            self.unknown[a][c] = false;
                        }
                    }
                }
            }
        }
    }

    /// Set the fixed boundary faces: walls, slip and blocked faces to zero,
    /// inlets to their speed.
    fn apply_fixed_faces(&mut self) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            for &c in &self.compact {
                if !self.unknown[a][c] {
                    self.u[a][c] = 0.0;
                }
                let x = self.mesh.coords(c);
                if x[a] as usize == n[a] - 1 && !self.unknown[a][c + s[a]] {
                    self.u[a][c + s[a]] = 0.0;
                }
            }
        }
        let eps = self.eps_next.clone();
        self.apply_inlets(&eps);
    }

    /// Set the inlet faces to the superficial speed over the gas fraction
    /// of the cell they open on (so that `eps u` at the face is the
    /// prescribed superficial speed).
    fn apply_inlets(&mut self, eps: &[f64]) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            for high in [false, true] {
                if let Boundary::Inlet { velocity } = self.side_bc(a, high).clone() {
                    let side = Side { axis: a, high };
                    let (p, q) = side.others();
                    for jq in 0..n[q] {
                        for jp in 0..n[p] {
                            let mut x = [0isize; 3];
                            x[a] = if high { n[a] as isize } else { 0 };
                            x[p] = jp as isize;
                            x[q] = jq as isize;
                            let f = self.mesh.idx(x[0], x[1], x[2]);
                            let cell = if high { f - s[a] } else { f };
                            let v = velocity[jp + n[p] * jq] / eps[cell];
                            self.u[a][f] = if high { -v } else { v };
                        }
                    }
                }
            }
        }
    }

    /// Fill the ghost layers of the face array of axis `a`.
    fn fill_face_ghosts(&self, a: usize, u: &mut [f64]) {
        let n = self.mesh.n();
        let dims = self.mesh.dims();
        let g = GHOST as isize;
        for b in 0..3 {
            let (p, q) = Side {
                axis: b,
                high: false,
            }
            .others();
            for iq in -g..(dims[q] as isize - g) {
                for ip in -g..(dims[p] as isize - g) {
                    let at = |ib: isize| {
                        let mut x = [0isize; 3];
                        x[b] = ib;
                        x[p] = ip;
                        x[q] = iq;
                        self.mesh.idx(x[0], x[1], x[2])
                    };
                    let nb = n[b] as isize;
                    for high in [false, true] {
                        let bc = self.side_bc(b, high);
                        if b == a {
                            // Normal component: ghosts beyond the boundary face.
                            for m in 1..=g {
                                let (ghost, mirror, face) = if high {
                                    (nb + m, nb - m, nb)
                                } else {
                                    (-m, m, 0)
                                };
                                u[at(ghost)] = match bc {
                                    Boundary::Periodic => {
                                        if high {
                                            u[at(m)]
                                        } else {
                                            u[at(nb - m)]
                                        }
                                    }
                                    Boundary::Wall { .. } | Boundary::Slip => -u[at(mirror)],
                                    _ => u[at(face)],
                                };
                            }
                            if high && *bc == Boundary::Periodic {
                                u[at(nb)] = u[at(0)];
                            }
                        } else {
                            for m in 0..g {
                                let (ghost, mirror) = if high {
                                    (nb + m, nb - 1 - m)
                                } else {
                                    (-1 - m, m)
                                };
                                u[at(ghost)] = match bc {
                                    Boundary::Periodic => {
                                        if high {
                                            u[at(m)]
                                        } else {
                                            u[at(nb - 1 - m)]
                                        }
                                    }
                                    Boundary::Wall { velocity } => {
                                        2.0 * velocity[a] - u[at(mirror)]
                                    }
                                    Boundary::Slip | Boundary::Outlet { .. } => u[at(mirror)],
                                    Boundary::Inlet { .. } => -u[at(mirror)],
                                };
                            }
                        }
                    }
                }
            }
        }
    }

    /// Fill the ghost cells of a cell array: periodic wrap, else the value
    /// `inlet[side]` where given (inlets of a scalar), else zero gradient.
    fn fill_cell_ghosts(&self, v: &mut [f64], inlet: Option<&[f64; 6]>) {
        let n = self.mesh.n();
        let dims = self.mesh.dims();
        let g = GHOST as isize;
        for b in 0..3 {
            let (p, q) = Side {
                axis: b,
                high: false,
            }
            .others();
            for iq in -g..(dims[q] as isize - g) {
                for ip in -g..(dims[p] as isize - g) {
                    let at = |ib: isize| {
                        let mut x = [0isize; 3];
                        x[b] = ib;
                        x[p] = ip;
                        x[q] = iq;
                        self.mesh.idx(x[0], x[1], x[2])
                    };
                    let nb = n[b] as isize;
                    for high in [false, true] {
                        let bc = self.side_bc(b, high);
                        let side = 2 * b + usize::from(high);
                        for m in 0..=g {
                            if !high && m == g {
                                continue;
                            }
                            let (ghost, mirror, wrap) = if high {
                                (nb + m, nb - 1 - m.min(nb - 1), m.min(nb - 1))
                            } else {
                                (-1 - m, m.min(nb - 1), nb - 1 - m.min(nb - 1))
                            };
                            v[at(ghost)] = match (bc, inlet) {
                                (Boundary::Periodic, _) => v[at(wrap)],
                                (Boundary::Inlet { .. }, Some(vals)) => vals[side],
                                _ => v[at(mirror)],
                            };
                        }
                    }
                }
            }
        }
    }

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
        let axes: Vec<usize> = (0..3).filter(|&a| !flat(a)).collect();
        let cfl = self
            .compact
            .par_iter()
            .map(|&c| {
                let s = self.mesh.stride();
                axes.iter()
                    .map(|&a| self.u[a][c].abs().max(self.u[a][c + s[a]].abs()) / h[a])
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
                why: "CFL number",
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
    /// number calls for it and `max_substeps` allows.
    pub fn step(&mut self) -> Result<StepReport, GasError> {
        let dt = self.cfg.dt;
        let (cfl, visc) = self.stability_numbers(dt);
        let need = (cfl / self.cfg.max_cfl).max(visc / 0.9);
        let k = if need.is_finite() {
            need.ceil().max(1.0)
        } else {
            f64::INFINITY
        };
        if k <= 1.0 || self.cfg.max_substeps <= 1 {
            let mut r = self.single_step()?;
            r.substeps = 1;
            self.step += 1;
            return Ok(r);
        }
        if k > f64::from(self.cfg.max_substeps) {
            return Err(GasError::TimeStep {
                dt,
                why: "sub-steps needed (CFL or viscous number over its limit)",
                value: k,
                limit: f64::from(self.cfg.max_substeps),
            });
        }
        let k = k as u32;
        let (e0, e1) = (self.eps.clone(), self.eps_next.clone());
        self.cfg.dt = dt / f64::from(k);
        let mut report = StepReport::default();
        let mut worst = 0.0f64;
        let mut result = Ok(());
        let mut impulse = [0.0; 3];
        for j in 1..=k {
            let t = f64::from(j) / f64::from(k);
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
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        self.cfg.dt = dt;
        result?;
        self.source_impulse = impulse;
        self.step += 1;
        report.continuity_residual = worst;
        report.substeps = k;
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
        let dt = self.cfg.dt;
        let rho = self.cfg.density;
        let mu = self.cfg.viscosity;
        let h = self.mesh.h();
        let s = self.mesh.stride();
        let mut eps = std::mem::take(&mut self.eps);
        let mut eps_next = std::mem::take(&mut self.eps_next);
        self.fill_cell_ghosts(&mut eps, None);
        self.fill_cell_ghosts(&mut eps_next, None);
        for a in 0..3 {
            let mut u = std::mem::take(&mut self.u[a]);
            self.fill_face_ghosts(a, &mut u);
            self.u[a] = u;
        }
        // Volume fluxes eps_f u of the old field.
        for b in 0..3 {
            let (u, e) = (&self.u[b], &eps);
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
        lap(&mut self.timing.ghosts);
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
            let (e0, e1) = (&eps, &eps_next);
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
                            conv += (fhi * uhi - flo * ulo) / h[b];
                            let (ehi, elo) = if b == a {
                                (e0[f], e0[cl])
                            } else {
                                (
                                    0.25 * (e0[f] + e0[cl] + e0[f + sb] + e0[cl + sb]),
                                    0.25 * (e0[f] + e0[cl] + e0[f - sb] + e0[cl - sb]),
                                )
                            };
                            diff += (ehi * (u[f + sb] - u[f]) - elo * (u[f] - u[f - sb]))
                                / (h[b] * h[b]);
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
                        let aa = rho * ef1 + dt * kf;
                        us[o] = hh / aa;
                        let e = match model {
                            ModelForm::A => ef1,
                            ModelForm::B => 1.0,
                        };
                        af[o] = dt * e / aa;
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
        // Pressure equation on the compact cells.
        let hm = self.mesh.h();
        let cells = &self.compact;
        {
            let lv = self.solver.fine_mut();
            for a in 0..3 {
                lv.g[a].iter_mut().for_each(|v| *v = 0.0);
            }
            lv.g_bc.iter_mut().for_each(|v| *v = 0.0);
        }
        let mut g_bc_p = vec![0.0; cells.len()]; // G_bc p_out per cell
        for (k, &c) in cells.iter().enumerate() {
            let x = self.mesh.coords(c);
            let mut b = 0.0;
            for a in 0..3 {
                let sa = s[a];
                let (flo, fhi) = (c, c + sa);
                let efl = 0.5 * (eps_next[flo] + eps_next[flo - sa]);
                let efh = 0.5 * (eps_next[fhi] + eps_next[c]);
                b += (efh * self.ustar[a][fhi] - efl * self.ustar[a][flo]) / hm[a];
                // Link to the + neighbour (the low face of the next cell).
                let last = x[a] as usize == n[a] - 1;
                let lv = self.solver.fine_mut();
                if !last {
                    lv.g[a][k] = efh * self.af[a][fhi] / (hm[a] * hm[a]);
                } else {
                    match &self.bc[2 * a + 1] {
                        Boundary::Periodic => {
                            // The periodic face is stored at i = 0.
                            let f0 = c - (n[a] - 1) * sa;
                            let e0 = 0.5 * (eps_next[f0] + eps_next[c]);
                            lv.g[a][k] = e0 * self.af[a][f0] / (hm[a] * hm[a]);
                        }
                        Boundary::Outlet { pressure } => {
                            let gb = 2.0 * efh * self.af[a][fhi] / (hm[a] * hm[a]);
                            lv.g_bc[k] += gb;
                            g_bc_p[k] += gb * pressure;
                        }
                        _ => {}
                    }
                }
                if let (0, Boundary::Outlet { pressure }) = (x[a], &self.bc[2 * a]) {
                    let gb = 2.0 * efl * self.af[a][flo] / (hm[a] * hm[a]);
                    let lv = self.solver.fine_mut();
                    lv.g_bc[k] += gb;
                    g_bc_p[k] += gb * pressure;
                }
            }
            self.rhs[k] = self.volume_source[c] - (eps_next[c] - eps[c]) / dt - b + g_bc_p[k];
            self.pc[k] = self.p[c];
        }
        lap(&mut self.timing.momentum);
        self.solver.rebuild_hierarchy();
        lap(&mut self.timing.assembly);
        let mut pc = std::mem::take(&mut self.pc);
        let report = self.solver.solve(&self.rhs, &mut pc);
        lap(&mut self.timing.solve);
        self.pc = pc;
        if !report.converged {
            self.eps = eps;
            self.eps_next = eps_next;
            return Err(GasError::PressureSolve {
                residual: report.relative_residual,
                iterations: report.iterations,
            });
        }
        for (k, &c) in cells.iter().enumerate() {
            self.p[c] = self.pc[k];
        }
        let mut p = std::mem::take(&mut self.p);
        self.fill_cell_ghosts(&mut p, None);
        self.p = p;
        // Correction.
        for a in 0..3 {
            let sa = s[a];
            let ha = hm[a];
            let (us, af, unknown, p) = (&self.ustar[a], &self.af[a], &self.unknown[a], &self.p);
            let mesh = &self.mesh;
            let bc_lo = &self.bc[2 * a];
            let bc_hi = &self.bc[2 * a + 1];
            let na = n[a] as isize;
            self.u[a].par_iter_mut().enumerate().for_each(|(f, u)| {
                if !unknown[f] {
                    *u = us[f];
                    return;
                }
                let ia = mesh.coords(f)[a];
                let grad = if ia == 0 {
                    match bc_lo {
                        Boundary::Outlet { pressure } => (p[f] - pressure) / (0.5 * ha),
                        _ => (p[f] - p[f - sa]) / ha,
                    }
                } else if ia == na {
                    match bc_hi {
                        Boundary::Outlet { pressure } => (pressure - p[f - sa]) / (0.5 * ha),
                        _ => (p[f] - p[f - sa]) / ha,
                    }
                } else {
                    (p[f] - p[f - sa]) / ha
                };
                *u = us[f] - af[f] * grad;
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
        // Continuity residual and fluxes of the new field.
        let mut resid = 0.0f64;
        for &c in cells {
            if self.mesh.is_solid(c) {
                continue;
            }
            let mut d = 0.0;
            for a in 0..3 {
                let sa = s[a];
                let efl = 0.5 * (eps_next[c] + eps_next[c - sa]);
                let efh = 0.5 * (eps_next[c + sa] + eps_next[c]);
                d += (efh * self.u[a][c + sa] - efl * self.u[a][c]) / hm[a];
            }
            let r = (eps_next[c] - eps[c]) / dt + d - self.volume_source[c];
            resid = resid.max(r.abs());
            if !r.is_finite() {
                self.eps = eps;
                self.eps_next = eps_next;
                return Err(GasError::NotFinite {
                    step: self.step,
                    cell: c,
                });
            }
        }
        lap(&mut self.timing.correction);
        // Scalars with the new fluxes.
        if !self.scalars.is_empty() {
            for b in 0..3 {
                let (u, e) = (&self.u[b], &eps_next);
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
            let mut scalars = std::mem::take(&mut self.scalars);
            for sc in &mut scalars {
                self.transport(sc, &eps, &eps_next);
            }
            let bad = scalars.iter().find_map(|sc| {
                self.compact
                    .iter()
                    .copied()
                    .find(|&c| !sc.values[c].is_finite())
            });
            self.scalars = scalars;
            if let Some(cell) = bad {
                self.eps = eps;
                self.eps_next = eps_next;
                return Err(GasError::NotFinite {
                    step: self.step,
                    cell,
                });
            }
        }
        eps.copy_from_slice(&eps_next);
        self.eps = eps;
        self.eps_next = eps_next;
        // Ghosts of the new field, for interpolation between steps.
        for a in 0..3 {
            let mut u = std::mem::take(&mut self.u[a]);
            self.fill_face_ghosts(a, &mut u);
            self.u[a] = u;
        }
        self.time += dt;
        lap(&mut self.timing.scalars);
        Ok(StepReport {
            pressure: report,
            continuity_residual: resid,
            cfl,
            viscous_number: visc,
            substeps: 1,
        })
    }

    /// The explicit rate of `eps phi` per cell (compact order): advection
    /// by the new fluxes, diffusion, sources.
    fn scalar_rate(&self, phi: &[f64], sc: &Scalar, eps_next: &[f64]) -> Vec<f64> {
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
    fn boundary_inflow(&self, phi: &[f64], sc: &Scalar, eps_next: &[f64]) -> f64 {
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
    fn source_rates(&self, phi: &[f64], sc: &Scalar) -> (f64, f64) {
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
    fn transport(&self, sc: &mut Scalar, eps: &[f64], eps_next: &[f64]) {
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

    /// Everything of the gas that evolves, to checkpoint it: restored with
    /// [`Gas::restore`] on a gas built the same way, the run continues bit
    /// for bit (the pressure solve is warm-started from `p` alone).
    pub fn state(&self) -> GasState {
        GasState {
            u: self.u.clone(),
            p: self.p.clone(),
            eps: self.eps.clone(),
            eps_next: self.eps_next.clone(),
            scalars: self.scalars.iter().map(|s| s.values.clone()).collect(),
            steps: self.step,
            time: self.time,
        }
    }

    /// Continue from `state` (see [`Gas::state`]); the arrays must have the
    /// mesh's length and the scalars be those of this gas.
    pub fn restore(&mut self, state: GasState) -> Result<(), GasError> {
        let len = self.mesh.len();
        let ok = state.u.iter().all(|u| u.len() == len)
            && state.p.len() == len
            && state.eps.len() == len
            && state.eps_next.len() == len
            && state.scalars.len() == self.scalars.len()
            && state.scalars.iter().all(|s| s.len() == len);
        if !ok {
            return Err(GasError::InvalidParameter {
                name: "state",
                value: state.p.len() as f64,
                expected: "arrays of the mesh's length and one per scalar of this gas",
            });
        }
        self.u = state.u;
        self.p = state.p;
        self.eps = state.eps;
        self.eps_next = state.eps_next;
        for (sc, v) in self.scalars.iter_mut().zip(state.scalars) {
            sc.values = v;
        }
        self.step = state.steps;
        self.time = state.time;
        Ok(())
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
