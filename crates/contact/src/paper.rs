//! The seed paper's particle and material (its Table 1,
//! `../shared/reference/paper-parameters.toml`), for tests, examples and
//! users who start from the paper's case: gamma-Al2O3 granules of 3 mm,
//! 1500 kg/m3, G = 1e8 Pa, nu = 0.25, e = 0.8, mu = 0.1.
//!
//! # Example
//! ```
//! use granflow_contact::{paper, rayleigh_time_step};
//! let s = paper::sphere();
//! assert!((rayleigh_time_step(&s) - 1.99e-5).abs() < 0.01e-5);
//! ```

use crate::material::{Material, Sphere};
use crate::model::ContactSpec;

/// Particle diameter (m).
pub const DIAMETER: f64 = 3.0e-3;
/// Particle radius (m).
pub const RADIUS: f64 = 1.5e-3;
/// Particle density (kg/m3).
pub const DENSITY: f64 = 1500.0;
/// Shear modulus (Pa).
pub const SHEAR_MODULUS: f64 = 1.0e8;
/// Poisson's ratio.
pub const POISSON_RATIO: f64 = 0.25;
/// Normal coefficient of restitution (Antonyuk et al.).
pub const RESTITUTION: f64 = 0.8;
/// Static friction coefficient.
pub const FRICTION: f64 = 0.1;
/// Heat capacity (J/(kg K)).
pub const HEAT_CAPACITY: f64 = 900.0;

/// The material.
pub fn material() -> Material {
    Material::from_shear_modulus(SHEAR_MODULUS, POISSON_RATIO)
        .expect("the paper's material is valid")
}

/// One particle.
pub fn sphere() -> Sphere {
    Sphere::new(RADIUS, DENSITY, material()).expect("the paper's particle is valid")
}

/// Hertz-Mindlin with the paper's restitution and friction.
pub fn contact_spec() -> ContactSpec {
    ContactSpec::hertz_mindlin(RESTITUTION, FRICTION)
}
