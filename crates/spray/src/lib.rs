//! # granflow-spray
//!
//! The spray of a fluidized-bed granulator, on positions, radii and times
//! given to it (no other granflow crate):
//!
//! - [`SprayZone`]: a cone from the nozzle tip (the paper's), a hollow cone
//!   or a cylinder; membership by centre or by overlap; cross-sections;
//! - [`ResidenceTracker`]: each particle's time in the zone, its passes,
//!   their durations and the cycle times, sampled every k steps;
//! - [`LevelDeposition`]: the paper's level model (Eq. 6-7) with overspray,
//!   the clamp of over-full levels and refusing particles, and exact
//!   bookkeeping;
//! - [`stats`]: residence-time distribution with the unwetted fraction, pass
//!   and cycle histograms, the coefficient of variation of deposited mass.
//!
//! ## Conventions
//! SI units; the zone's axis points from the nozzle into the spray; `s` is
//! the distance from the tip along it. Masses are suspension (water and
//! solids); splitting them is the film model's business
//! (`granflow-psychro`).

//!
//! # Example
//! The paper's spray cone (20 deg half-angle, 0.15 m long) pointing down from
//! a tip 0.2 m above the plate; one particle falls through its axis at
//! 2 m/s and its residence is the time its centre spends inside.
//! ```
//! use granflow_spray::*;
//! use nalgebra::Vector3;
//! let zone = SprayZone::new(
//!     Vector3::new(0.0, 0.0, 0.2),
//!     -Vector3::z(),
//!     Shape::Cone { half_angle: 0.3491, length: 0.15 },
//! )?;
//! let mut tracker = ResidenceTracker::new(1, Membership::Centre, 1)?;
//! let dt = 1e-4;
//! for k in 0..1000 {
//!     let z = 0.21 - 2.0 * dt * k as f64;
//!     tracker.record(&zone, k as f64 * dt, dt, &[Vector3::new(0.0, 0.0, z)], &[1.5e-3])?;
//! }
//! // 0.15 m at 2 m/s: 75 ms, to one sample.
//! assert!((tracker.total_times()[0] - 0.075).abs() <= 1.5 * dt);
//! # Ok::<(), SprayError>(())
//! ```
#![warn(missing_docs)]

pub mod error;
pub mod levels;
pub mod residence;
pub mod stats;
pub mod zone;

pub use error::SprayError;
pub use levels::{DepositSummary, LevelDeposition, Levels, Refusal};
pub use residence::{ResidenceTracker, TrackerState};
pub use zone::{Membership, Shape, SprayZone};
