//! # granflow-contact
//!
//! Contact laws for one pair of DEM bodies (sphere-sphere or sphere-wall),
//! as pure functions and small types, with no particle storage: add this
//! crate alone to get contact forces with the numbers shown.
//!
//! - [`PairProperties`]: effective radius, mass, Young's and shear modulus;
//! - [`Hertz`] and [`LinearSpring`] normal laws;
//! - viscous damping from the restitution coefficient ([`damping`]): the
//!   Tsuji/LIGGGHTS mapping and a corrected mapping for the no-attraction
//!   clamp ([`DampingMapping::NoAttraction`]);
//! - [`MindlinNoSlip`] (Mindlin-Deresiewicz no-slip, Tsuji 1992) and
//!   [`LinearTangential`] springs with history, Coulomb friction;
//! - rolling resistance: [`ConstantTorque`] and [`Epsd`] (Ai et al. 2011);
//! - [`ContactModel`]: sub-models composed at run time, evaluated by a
//!   monomorphised [`Kernel`] via [`ContactModel::dispatch`];
//! - [`rayleigh_time_step`] and [`hertz_impact`] estimates;
//! - [`impact`]: a two-body velocity-Verlet harness;
//! - [`wet`]: liquid bridges: the capillary force (Willett et al. 2000),
//!   rupture (Lian et al. 1993), lubrication (Adams and Perchard 1985,
//!   Goldman, Cox and Brenner 1967) and the bridge's liquid;
//! - [`bond`]: solid bridges, the neck a dried bridge leaves, as a
//!   parallel bond (Potyondy and Cundall 2004) without moments.
//!
//! ## Conventions
//! SI units, f64. The contact normal `n` points from body b to body a; the
//! force returned acts on a (b gets its negative). The overlap `delta > 0` in
//! contact. The normal force is never attractive (clamped at zero).
//!
//! ## Sources
//! Hertz (1882); Johnson, *Contact Mechanics* (1985); Mindlin & Deresiewicz,
//! J. Appl. Mech. 20 (1953) 327; Tsuji, Tanaka & Ishida, Powder Technol. 71
//! (1992) 239; Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269;
//! Chung & Ooi, Granular Matter 13 (2011) 643 (the verification suite).

//!
//! # Example
//! Two of the paper's particles (3 mm, 1500 kg/m3, G = 1e8 Pa, nu = 0.25)
//! meeting at 1 m/s and at 11 m/s: the Rayleigh step 1.99e-5 s, Hertz's
//! contact time 6.96e-5 s and, at 11 m/s, an overlap of 0.161 mm, 5.4 % of
//! the diameter (`paper-parameters.toml`).
//! ```
//! use granflow_contact::*;
//! let m = Material::from_shear_modulus(1e8, 0.25)?;
//! let s = Sphere::new(1.5e-3, 1500.0, m)?;
//! assert!((rayleigh_time_step(&s) - 1.99e-5).abs() < 0.01e-5);
//! let pair = PairProperties::particle_particle(&s, &s);
//! assert!((hertz_impact(&pair, 1.0)?.duration - 6.96e-5).abs() < 0.01e-5);
//! assert!((hertz_impact(&pair, 11.0)?.max_overlap - 1.61e-4).abs() < 0.01e-4);
//! # Ok::<(), ContactError>(())
//! ```
#![warn(missing_docs)]

pub mod bond;
pub mod damping;
pub mod error;
pub mod impact;
pub mod kinematics;
pub mod material;
pub mod model;
pub mod normal;
pub mod pair;
pub mod paper;
pub mod rolling;
pub mod tangential;
pub mod timestep;
pub mod wet;

pub use damping::{DampingMapping, achieved_restitution, beta, damping_coefficient};
pub use error::ContactError;
pub use kinematics::{ContactForce, ContactHistory, ContactKinematics, SphereMotion};
pub use material::{Material, Sphere, WallMaterial};
pub use model::{
    ContactModel, ContactSpec, DampingQuadrature, Kernel, KernelVisitor, NormalModel, RollingModel,
    TangentialModel,
};
pub use normal::{Hertz, LinearSpring, NormalElastic, NormalLaw, NormalShape};
pub use pair::PairProperties;
pub use rolling::{ConstantTorque, Epsd, NoRolling, RollingInput, RollingLaw};
pub use tangential::{Frictionless, LinearTangential, MindlinNoSlip, TangentialLaw};
pub use timestep::{HertzImpact, hertz_impact, rayleigh_time_step};
