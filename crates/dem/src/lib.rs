//! # granflow-dem
//!
//! A DEM engine for spheres on `granflow-contact` (the contact laws) and
//! `granflow-walls` (the geometry):
//!
//! - [`Particles`]: structure of arrays, with extra columns other crates
//!   attach;
//! - [`Dem`]: velocity Verlet with rotation, gravity and per-particle
//!   external force and torque; a linked-cell Verlet list rebuilt when a
//!   particle has moved half the skin; contact history kept per pair and
//!   per (wall, feature) across rebuilds; forces computed in parallel and
//!   summed in a fixed order, so results are bit-identical for any thread
//!   count; particles re-sorted in memory by cell every few rebuilds
//!   (histories follow them), and removed with a count on leaving the
//!   domain if [`Leaving::Remove`] is chosen (an error otherwise);
//! - [`fill`]: seeded random and lattice filling;
//! - [`impact`]: one `granflow-contact` impact set-up run through the
//!   engine, for the contact-law verification.

pub mod engine;
pub mod error;
pub mod fill;
pub mod grid;
pub mod impact;
pub mod particles;

pub use engine::{Dem, DemConfig, DemState, DemTiming, Leaving, Stats, WallHist};
pub use error::DemError;
pub use particles::{FieldId, Particles};
