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
//!   count;
//! - [`fill`]: seeded random and lattice filling.
//!
//! Not yet: memory re-sorting of particles by cell, removal of particles
//! leaving the domain (an error now).

pub mod engine;
pub mod error;
pub mod fill;
pub mod grid;
pub mod particles;

pub use engine::{Dem, DemConfig, Stats};
pub use error::DemError;
pub use particles::{FieldId, Particles};
