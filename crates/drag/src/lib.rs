//! # granflow-drag
//!
//! Gas-particle momentum exchange for CFD-DEM, in one stated convention with
//! conversions to the others, usable alone.
//!
//! ## The convention
//! `beta` (kg/(m3 s)) is the momentum exchange coefficient **per unit
//! mixture volume** multiplying the **interstitial** slip `u_g - v_p` (MFIX's
//! Model A `F_gs`). The drag on particle `i` of volume `V_i` is
//! `V_i beta / (1 - eps) (u_g - v_i)` (the seed paper's Eq. 1); each law
//! computes `k = beta / (1 - eps)` directly, which stays finite as eps -> 1.
//! Reynolds numbers: `Re = rho_g d |u - v| / mu` (interstitial, no eps);
//! `Re_s = eps Re` (superficial), which Wen-Yu, Di Felice, Beetstra and
//! Tenneti use and Koch-Hill halves. The pressure-gradient force
//! `-V_i grad p` is separate ([`force::pressure_gradient`]); Model A/B and
//! the conversions to MFIX, OpenFOAM and CFDEM are in [`convention`].
//!
//! ## Laws
//! [`DragLaw`]: Ergun, Wen-Yu, Gidaspow (the paper's), Huilin-Gidaspow,
//! Di Felice, Beetstra-van der Hoef-Kuipers, Tenneti-Garg-Subramaniam,
//! Koch-Hill; [`SingleSphere`]: Schiller-Naumann (capped) and Brown-Lawler.
//! Each states its source and validity; below its gas-fraction range a law is
//! clamped or refused ([`BelowValidity`]), never silently extrapolated.
//!
//! ## Correlations
//! [`correlations`]: u_mf from a law and from Wen-Yu, terminal velocity,
//! Ergun's packed-bed pressure gradient.

//!
//! # Example
//! The paper's particle (3 mm, 1500 kg/m3) in air at 75 deg C
//! (1.0139 kg/m3, 2.065e-5 Pa s): Wen-Yu's minimum fluidization velocity
//! 1.12 m/s and the single sphere's terminal velocity 11.5 m/s
//! (`paper-parameters.toml`).
//! ```
//! use granflow_drag::correlations::*;
//! use granflow_drag::SingleSphere;
//! let s = Suspension {
//!     diameter: 3e-3,
//!     particle_density: 1500.0,
//!     gas_density: 1.0139,
//!     viscosity: 2.0654e-5,
//!     gravity: 9.81,
//! };
//! assert!((minimum_fluidization_wen_yu(&s)? - 1.12).abs() < 0.01);
//! assert!((terminal_velocity(SingleSphere::SchillerNaumann, &s)? - 11.5).abs() < 0.05);
//! # Ok::<(), granflow_drag::DragError>(())
//! ```
#![warn(missing_docs)]

pub mod convention;
pub mod correlations;
pub mod error;
pub mod force;
pub mod laws;
pub mod model;
pub mod single;

pub use convention::Convention;
pub use error::DragError;
pub use laws::{DragLaw, Slip};
pub use model::{BelowValidity, DragModel};
pub use single::SingleSphere;
