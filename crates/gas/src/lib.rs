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

//!
//! # Example
//! A column of the paper's 75 deg C air, 2 cm square (periodic sideways)
//! and 6 cm tall, fed at the paper particles' minimum fluidization velocity
//! (1.12 m/s) from below, with a temperature carried in at 75 deg C into
//! 20 deg C gas: after 20 steps the outlet passes what the inlet brings and
//! the temperature stays within its bounds.
//! ```
//! use granflow_gas::*;
//! use nalgebra::Vector3;
//! let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.02, 0.02, 0.06), [4, 4, 12])?;
//! let inlet = Side { axis: 2, high: false };
//! let bc = [
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::inlet_uniform(&mesh, inlet, 1.12),
//!     Boundary::Outlet { pressure: 0.0 },
//! ];
//! let mut gas = Gas::new(mesh, bc, GasConfig::air_75c(2e-4))?;
//! let t = gas.add_scalar("temperature", 20.0, 2.9e-5, 75.0);
//! gas.run(20)?;
//! let m = gas.mesh();
//! let top = m.n()[2] as isize;
//! let out: f64 = (0..4)
//!     .flat_map(|j| (0..4).map(move |i| (i, j)))
//!     .map(|(i, j)| gas.u[2][m.idx(i, j, top)] * m.h().x * m.h().y)
//!     .sum();
//! assert!((out - 1.12 * 0.02 * 0.02).abs() < 1e-9);
//! let v = &gas.scalars[t].values;
//! assert!(gas.cells().iter().all(|&c| v[c] >= 20.0 - 1e-9 && v[c] <= 75.0 + 1e-9));
//! # Ok::<(), GasError>(())
//! ```
#![warn(missing_docs)]

pub mod boundary;
mod coarse;
pub mod error;
pub mod mesh;
pub mod pressure;
pub mod solver;

pub use boundary::{Boundary, Side};
pub use error::GasError;
pub use mesh::Mesh;
pub use pressure::{Coarsening, Preconditioner, PressureSolver, SolveReport};
pub use solver::{
    Gas, GasConfig, GasState, GasTiming, ModelForm, Scalar, ScalarBudget, StepReport,
};
