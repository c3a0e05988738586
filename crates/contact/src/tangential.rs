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
/// The rescale is `sqrt(|v|^2 / |p|^2) = 1 / sqrt(1 - s)` with
/// `s = (n . v)^2 / |v|^2`, the squared sine of the tilt since the last
/// step. A contact's normal turns by `|v_t| dt / d` per step (7e-3 rad in an
/// 11 m/s graze of the paper's particles, so `s < 5e-5`), and for
/// `s <= 1e-4` the factor is the series `1 + s/2 + 3 s^2/8 + 5 s^3/16`,
/// whose first omitted term, `35 s^4 / 128 <= 2.8e-17`, is below the
/// rounding of the result (1.1e-16). The series replaces a division and a
/// square root that wait on the normal: the contact kernel's time is the
/// latency of such chains (a profile's samples pile up behind its square
/// roots and divisions), and this one took about a tenth off the kernel
/// (the `contact_force` bench). `1 / |v|^2` does not wait on the normal
/// and is computed alongside. Larger tilts take the exact quotient.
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
    let inv_old2 = 1.0 / old2;
    let c = n.dot(&v);
    let p = v - n * c;
    let s = c * c * inv_old2;
    if s <= SERIES_TILT {
        return p * (1.0 + s * (0.5 + s * (0.375 + s * 0.3125)));
    }
    let new2 = p.norm_squared();
    if new2 <= old2 * 1e-24 {
        Vector3::zeros()
    } else {
        p * (old2 / new2).sqrt()
    }
}

/// The largest squared tilt sine for which [`rotate_into_plane`] rescales
/// by its series (see there).
const SERIES_TILT: f64 = 1e-4;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The rescale by the exact quotient, for comparison.
    fn exact(v: Vector3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
        let old2 = v.norm_squared();
        let p = v - n * n.dot(&v);
        let new2 = p.norm_squared();
        if new2 <= old2 * 1e-24 {
            Vector3::zeros()
        } else {
            p * (old2 / new2).sqrt()
        }
    }

    proptest! {
        /// Against the exact quotient, at tilts up to and beyond the
        /// series' range: the same vector to a few roundings (the
        /// projection's own rounding, 1e-16 of |v| per component, and the
        /// series' truncation, below 2.8e-17, together stay under 1e-15),
        /// and the length kept.
        #[test]
        fn the_series_rescale_is_the_exact_one(
            (vx, vy, vz) in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
            (nx, ny, nz) in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
            tilt in prop_oneof![0.0f64..1e-2, 0.0f64..2e-2, 0.0f64..1.0],
            scale in prop_oneof![Just(1.0f64), Just(1e-9), Just(1e-4)],
        ) {
            let n0 = Vector3::new(nx, ny, nz);
            prop_assume!(n0.norm() > 1e-3);
            let n0 = n0.normalize();
            // A vector in the plane of n0, tilted out of it by `tilt` rad.
            let t = Vector3::new(vx, vy, vz) - n0 * n0.dot(&Vector3::new(vx, vy, vz));
            prop_assume!(t.norm() > 1e-3);
            let v = (t.normalize() * tilt.cos() + n0 * tilt.sin()) * scale;
            let a = rotate_into_plane(v, &n0);
            let b = exact(v, &n0);
            prop_assert!((a - b).norm() <= 1e-15 * scale, "{a:?} against {b:?}");
            prop_assert!((a.norm() - v.norm()).abs() <= 1e-15 * scale);
            prop_assert!(a.dot(&n0).abs() <= 1e-15 * scale);
        }
    }
}
