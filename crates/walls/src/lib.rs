//! # granflow-walls
//!
//! Wall geometry for DEM on `parry3d-f64`: what a granulator is made of, as
//! exact analytic shapes, plus STL triangle meshes for CAD parts.
//!
//! - [`Primitive`]: plane (half-space), thin disk and annulus, cylinder and
//!   cone-frustum shells seen from inside or outside, and a tube of finite
//!   wall thickness with square or rounded rims (the Wurster draft tube);
//! - [`MeshWall`]: a parry `TriMesh` (its BVH is the broad phase) with exact
//!   closest points and one contact per touched surface point, loaded from
//!   binary or ASCII STL ([`stl`]);
//! - [`Wall`]: a shape with a pose and a rigid motion (contact velocities
//!   include it) and a role for the gas; [`WallSet`]: the contacts of a
//!   sphere with every wall, each with its touched feature for tangential
//!   history;
//! - [`raster`]: solid fraction of gas cells and open fraction of their faces.
//!
//! ## Conventions
//! SI units, `nalgebra::Vector3<f64>` in the API (parry's types stay inside).
//! A touch's distance is signed: negative behind a one-sided wall or inside
//! a solid one; its normal points from the wall to the sphere centre.

//!
//! # Example
//! The paper's particle (radius 1.5 mm) 1 mm above a plate and inside a
//! 0.1 m cylinder: one contact, with the plate, 0.5 mm deep, its normal up.
//! ```
//! use granflow_walls::*;
//! use nalgebra::Vector3;
//! let mut walls = WallSet::new();
//! walls.push(Wall::primitive(Primitive::Plane { point: Vector3::zeros(), normal: Vector3::z() })?);
//! let mut out = Vec::new();
//! walls.contacts(&Vector3::new(0.0, 0.0, 1e-3), 1.5e-3, &mut out);
//! assert_eq!(out.len(), 1);
//! let (wall, c) = &out[0];
//! assert_eq!(*wall, 0);
//! assert!((c.overlap - 0.5e-3).abs() < 1e-12 && (c.normal - Vector3::z()).norm() < 1e-12);
//! # Ok::<(), WallError>(())
//! ```
#![warn(missing_docs)]

pub mod error;
mod meridian;
pub mod mesh;
pub mod primitives;
pub mod raster;
pub mod stl;
pub mod tessellate;
pub mod wall;

pub use error::WallError;
pub use mesh::{MeshSolid, MeshWall};
pub use primitives::{End, Frame, Primitive, Rim, Side, Touch};
pub use wall::{GasRole, Geometry, Wall, WallContact, WallSet};
