//! Elastic materials, spherical particles and walls.

use crate::error::{ContactError, positive};

/// An isotropic linear-elastic material.
///
/// # Examples
/// The paper's gamma-Al2O3 granules: G = 1e8 Pa, nu = 0.25, so E = 2 G (1 + nu) = 2.5e8 Pa.
/// ```
/// use granflow_contact::Material;
/// let m = Material::from_shear_modulus(1.0e8, 0.25).unwrap();
/// assert!((m.youngs_modulus() - 2.5e8).abs() < 1e-6);
/// assert!((m.shear_modulus() - 1.0e8).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    youngs_modulus: f64,
    poisson_ratio: f64,
}

fn check_poisson(nu: f64) -> Result<f64, ContactError> {
    if nu.is_finite() && nu > -1.0 && nu < 0.5 {
        Ok(nu)
    } else {
        Err(ContactError::InvalidParameter {
            name: "poisson_ratio",
            value: nu,
            expected: "in (-1, 0.5)",
        })
    }
}

impl Material {
    /// A material from Young's modulus `E` (Pa) and Poisson's ratio `nu`.
    pub fn new(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self, ContactError> {
        Ok(Self {
            youngs_modulus: positive("youngs_modulus", youngs_modulus)?,
            poisson_ratio: check_poisson(poisson_ratio)?,
        })
    }

    /// A material from the shear modulus `G` (Pa) and Poisson's ratio, with
    /// `E = 2 G (1 + nu)`.
    pub fn from_shear_modulus(
        shear_modulus: f64,
        poisson_ratio: f64,
    ) -> Result<Self, ContactError> {
        let g = positive("shear_modulus", shear_modulus)?;
        let nu = check_poisson(poisson_ratio)?;
        Self::new(2.0 * g * (1.0 + nu), nu)
    }

    /// Young's modulus E (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// Poisson's ratio.
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }

    /// Shear modulus G = E / (2 (1 + nu)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Normal compliance of one body, (1 - nu^2) / E (1/Pa).
    pub(crate) fn normal_compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }

    /// Tangential compliance of one body, (2 - nu) / G = 2 (2 - nu)(1 + nu) / E (1/Pa).
    pub(crate) fn tangential_compliance(&self) -> f64 {
        (2.0 - self.poisson_ratio) / self.shear_modulus()
    }
}

/// A solid sphere: radius (m), density (kg/m3) and material.
///
/// # Examples
/// ```
/// use granflow_contact::{Material, Sphere};
/// let m = Material::from_shear_modulus(1.0e8, 0.25).unwrap();
/// let p = Sphere::new(1.5e-3, 1500.0, m).unwrap();
/// assert!((p.mass() - 2.1206e-5).abs() < 1e-9); // paper-parameters.toml: mass_each
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    radius: f64,
    density: f64,
    material: Material,
}

impl Sphere {
    /// A sphere of `radius` (m) and `density` (kg/m3).
    pub fn new(radius: f64, density: f64, material: Material) -> Result<Self, ContactError> {
        Ok(Self {
            radius: positive("radius", radius)?,
            density: positive("density", density)?,
            material,
        })
    }

    /// Radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Density (kg/m3).
    pub fn density(&self) -> f64 {
        self.density
    }

    /// The material.
    pub fn material(&self) -> Material {
        self.material
    }

    /// Mass 4/3 pi R^3 rho (kg).
    pub fn mass(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3) * self.density
    }

    /// Moment of inertia of a solid sphere about its centre, 2/5 m R^2 (kg m2).
    pub fn moment_of_inertia(&self) -> f64 {
        0.4 * self.mass() * self.radius * self.radius
    }
}

/// What a particle hits when it hits a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallMaterial {
    /// A wall that does not deform: only the particle's compliance counts,
    /// `E* = E / (1 - nu^2)` (Chung & Ooi 2011, "rigid plane").
    Rigid,
    /// An elastic wall of the given material (infinite mass and radius).
    Elastic(Material),
}
