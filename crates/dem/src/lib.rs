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
//!   count (the pairs' outputs gathered per particle, or, where few pairs
//!   act, only those that do added serially: the same bits, see
//!   [`ForceSum`]); particles re-sorted in memory by cell every few rebuilds
//!   (histories follow them), and removed with a count on leaving the
//!   domain if [`Leaving::Remove`] is chosen (an error otherwise);
//! - [`fill`]: seeded random and lattice filling;
//! - [`impact`]: one `granflow-contact` impact set-up run through the
//!   engine, for the contact-law verification.

//!
//! # Example
//! The paper's particle (3 mm, 1500 kg/m3, G = 1e8 Pa, e = 0.8, mu = 0.1)
//! dropped from 5 mm onto a rigid plate comes to rest on it, its overlap
//! the static Hertz overlap under its weight (well below a micrometre).
//! ```
//! use granflow_contact::{ContactModel, ContactSpec, Material};
//! use granflow_dem::*;
//! use granflow_walls::{Primitive, Wall, WallSet};
//! use nalgebra::Vector3;
//! let material = Material::from_shear_modulus(1e8, 0.25)?;
//! let mut cfg = DemConfig::new(2e-6, 3e-4, Vector3::repeat(-0.01), Vector3::repeat(0.02), material);
//! cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
//! let mut walls = WallSet::new();
//! walls.push(Wall::primitive(Primitive::Plane { point: Vector3::zeros(), normal: Vector3::z() })?);
//! let mut p = Particles::new();
//! p.push(Vector3::new(0.0, 0.0, 6.5e-3), 1.5e-3, 1500.0)?;
//! let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1))?;
//! let mut dem = Dem::new(p, walls, model, cfg)?;
//! dem.run(250_000)?; // 0.5 s
//! let z = dem.particles.position[0].z;
//! assert!((z - 1.5e-3).abs() < 1e-6 && dem.particles.velocity[0].norm() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod engine;
pub mod error;
pub mod fill;
pub mod grid;
pub mod impact;
pub mod particles;

pub use engine::{
    Dem, DemConfig, DemState, DemTiming, FILM_FIELD, ForceSum, Leaving, PairLiquid, Solidify,
    Stats, WallBridge, WallHist, WetStats, Wetting,
};
pub use error::DemError;
pub use particles::{FieldId, Particles};
