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

pub mod error;
pub mod levels;
pub mod residence;
pub mod stats;
pub mod zone;

pub use error::SprayError;
pub use levels::{DepositSummary, LevelDeposition, Levels, Refusal};
pub use residence::{ResidenceTracker, TrackerState};
pub use zone::{Membership, Shape, SprayZone};
