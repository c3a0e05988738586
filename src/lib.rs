//! # granflow
//!
//! DEM-CFD simulation of fluidized-bed spray granulators, particle by
//! particle: the integration crate that assembles the physics crates
//! (`granflow-contact` so far) and the `granflow` command line.
//!
//! - [`verify`]: the verification cases behind `granflow verify`, each
//!   quantity with its reference, error, tolerance and cost.

pub mod verify;
