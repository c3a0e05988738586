//! Tangential springs: Mindlin-Deresiewicz no-slip (Tsuji) and linear, with
//! the tangential-displacement history kept in the current tangent plane.

use nalgebra::Vector3;

use crate::pair::PairProperties;

/// A tangential spring law: stiffness as a function of overlap.
pub trait TangentialLaw: Copy + Send + Sync {
    /// Tangential stiffness `S_t` (N/m) at overlap `delta > 0`; 0 for a
    /// frictionless contact.
    fn stiffness(&self, pair: &PairProperties, delta: f64) -> f64;
    /// Whether this law produces any tangential force.
    const ACTIVE: bool = true;
}

/// Mindlin & Deresiewicz (1953) in the no-slip limit, as proposed by Tsuji,
/// Tanaka & Ishida (1992): `S_t = 8 G* sqrt(R* delta)`.
///
/// # Examples
/// Two of the paper's particles at 1 um overlap: `8 * 2.857e7 * sqrt(0.75e-9)`:
/// ```
/// use granflow_contact::{MindlinNoSlip, Material, PairProperties, Sphere, TangentialLaw};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// assert!((MindlinNoSlip.stiffness(&pair, 1.0e-6) - 6259.6).abs() < 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MindlinNoSlip;

impl TangentialLaw for MindlinNoSlip {
    #[inline(always)]
    fn stiffness(&self, pair: &PairProperties, delta: f64) -> f64 {
        8.0 * pair.g_eff * (pair.r_eff * delta).sqrt()
    }
}

/// A linear tangential spring of constant stiffness `k_t` (N/m), the partner
/// of the linear normal spring (Cundall & Strack 1979).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearTangential {
    /// k_t (N/m).
    pub stiffness: f64,
}

impl TangentialLaw for LinearTangential {
    #[inline(always)]
    fn stiffness(&self, _pair: &PairProperties, _delta: f64) -> f64 {
        self.stiffness
    }
}

/// No tangential force at all.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Frictionless;

impl TangentialLaw for Frictionless {
    #[inline(always)]
    fn stiffness(&self, _pair: &PairProperties, _delta: f64) -> f64 {
        0.0
    }
    const ACTIVE: bool = false;
}

/// Rotate a stored tangential vector into the plane normal to `n` (unit),
/// keeping its length: project out the normal part, then rescale
/// (the LIGGGHTS `shearupdate` convention). A vector along `n` (no tangent
/// part left) is dropped.
///
/// # Examples
/// ```
/// use granflow_contact::tangential::rotate_into_plane;
/// use nalgebra::Vector3;
/// let r = rotate_into_plane(Vector3::new(1.0, 0.0, 1.0), &Vector3::z());
/// assert!((r - Vector3::new(2.0_f64.sqrt(), 0.0, 0.0)).norm() < 1e-15);
/// ```
#[inline(always)]
pub fn rotate_into_plane(v: Vector3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
    let old2 = v.norm_squared();
    if old2 == 0.0 {
        return v;
    }
    let p = v - n * n.dot(&v);
    let new2 = p.norm_squared();
    if new2 <= old2 * 1e-24 {
        Vector3::zeros()
    } else {
        p * (old2 / new2).sqrt()
    }
}
