//! # granflow-gas
//!
//! A finite-volume solver of the volume-averaged Navier-Stokes equations of
//! an incompressible gas on a staggered Cartesian mesh, for the gas of a
//! fluidized bed:
//!
//! - [`Mesh`]: uniform spacing per axis, cells blocked by walls
//!   (stair-step, through `granflow-walls`);
//! - [`Boundary`]: no-slip (moving) walls, slip, periodic, velocity inlets
//!   with a profile per face (a distributor plate of two segments), pressure
//!   outlets; jets smaller than a cell as volume and momentum sources;
//! - [`Gas`]: the projection step (see [`solver`]) with eps per cell and its
//!   time derivative in the continuity equation, Model A or B, the particles'
//!   drag split into an implicit coefficient and an explicit source, van Leer
//!   TVD advection, CFL and viscous checks;
//! - [`pressure`]: the variable-coefficient pressure equation solved by CG
//!   with a geometric multigrid preconditioner, warm-started;
//! - scalars (temperature, vapour) transported conservatively and bounded.
//!
//! Conventions: SI units, f64; arrays are mesh arrays with ghost layers
//! ([`mesh::GHOST`]), indexed by [`Mesh::idx`]; velocities are interstitial.
//! Results are bit-identical for any thread count (reductions in fixed
//! order).
//!
//! Sources: the paper's Eq. 2-3 (volume-averaged continuity and momentum,
//! Model A); Harlow & Welch (1965) for the staggered mesh; Chorin (1968) for
//! the projection; van Leer (1974) for the limiter; Ghia, Ghia & Shin (1982)
//! and Ergun (1952) for the verification.

// Loops over the three axes index several per-axis arrays at once (strides,
// spacings, face arrays); an iterator over one of them would hide that.
#![allow(clippy::needless_range_loop)]

pub mod boundary;
pub mod error;
pub mod mesh;
pub mod pressure;
pub mod solver;

pub use boundary::{Boundary, Side};
pub use error::GasError;
pub use mesh::Mesh;
pub use pressure::{Preconditioner, PressureSolver, SolveReport};
pub use solver::{
    Gas, GasConfig, GasState, GasTiming, ModelForm, Scalar, ScalarBudget, StepReport,
};
