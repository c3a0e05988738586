//! Normal elastic laws: Hertz and the linear spring.

use crate::pair::PairProperties;

/// The result of a normal elastic law at one overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalElastic {
    /// Elastic (repulsive) force magnitude (N).
    pub force: f64,
    /// Tangent stiffness `dF/d delta` (N/m), which sets the damping and the
    /// rolling stiffness.
    pub stiffness: f64,
}

/// The shape of a normal law, which fixes how a damping coefficient maps to
/// a coefficient of restitution (see [`crate::damping`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NormalShape {
    /// `F ~ delta^(3/2)`, damping `~ delta^(1/4)`.
    Hertz,
    /// `F ~ delta`, constant damping.
    Linear,
}

/// A normal elastic law: force and tangent stiffness as functions of overlap.
pub trait NormalLaw: Copy + Send + Sync {
    /// Force and tangent stiffness at overlap `delta > 0` (m).
    fn elastic(&self, pair: &PairProperties, delta: f64) -> NormalElastic;
    /// The law's shape, for the restitution mapping.
    fn shape(&self) -> NormalShape;
    /// `integral_0^delta sqrt(S_n(u)) du`, the primitive of the damping law
    /// `gamma_n = c_d sqrt(m* S_n)` (without `c_d sqrt(m*)`), used to average
    /// the damping force exactly over a step (see [`crate::model::DampingQuadrature`]).
    fn damping_primitive(&self, pair: &PairProperties, delta: f64) -> f64;
}

/// Hertz's law for elastic spheres (Hertz 1882; Johnson 1985, Eq. 4.23):
/// `F_n = (4/3) E* sqrt(R*) delta^(3/2)`, tangent stiffness
/// `S_n = 2 E* sqrt(R* delta)` (so `F_n = (2/3) S_n delta`).
///
/// # Examples
/// Two of the paper's particles at 1 um overlap:
/// ```
/// use granflow_contact::{Hertz, Material, NormalLaw, PairProperties, Sphere};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// let n = Hertz.elastic(&pair, 1.0e-6);
/// // k_n = 4/3 * 1.3333e8 * sqrt(0.75e-3) = 4.867e6 N/m^1.5; F = k_n * 1e-9
/// assert!((n.force - 4.8686e-3).abs() < 1e-7);
/// assert!((n.stiffness - 7.303e3).abs() < 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hertz;

impl NormalLaw for Hertz {
    #[inline(always)]
    fn elastic(&self, pair: &PairProperties, delta: f64) -> NormalElastic {
        let stiffness = 2.0 * pair.e_eff * (pair.r_eff * delta).sqrt();
        NormalElastic {
            force: (2.0 / 3.0) * stiffness * delta,
            stiffness,
        }
    }
    fn shape(&self) -> NormalShape {
        NormalShape::Hertz
    }
    /// `sqrt(2 E*) R*^(1/4) (4/5) delta^(5/4)`.
    #[inline(always)]
    fn damping_primitive(&self, pair: &PairProperties, delta: f64) -> f64 {
        let q = (pair.r_eff * delta).sqrt().sqrt(); // (R* delta)^(1/4)
        0.8 * (2.0 * pair.e_eff).sqrt() * q * delta
    }
}

/// The linear spring `F_n = k_n delta` (Cundall & Strack 1979), with `k_n`
/// given in N/m.
///
/// # Examples
/// ```
/// use granflow_contact::{LinearSpring, Material, NormalLaw, PairProperties, Sphere};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// let n = LinearSpring { stiffness: 1.0e4 }.elastic(&pair, 2.0e-6);
/// assert_eq!(n.force, 2.0e-2);
/// assert_eq!(n.stiffness, 1.0e4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpring {
    /// Spring constant k_n (N/m).
    pub stiffness: f64,
}

impl NormalLaw for LinearSpring {
    #[inline(always)]
    fn elastic(&self, _pair: &PairProperties, delta: f64) -> NormalElastic {
        NormalElastic {
            force: self.stiffness * delta,
            stiffness: self.stiffness,
        }
    }
    fn shape(&self) -> NormalShape {
        NormalShape::Linear
    }
    /// `sqrt(k_n) delta`.
    #[inline(always)]
    fn damping_primitive(&self, _pair: &PairProperties, delta: f64) -> f64 {
        self.stiffness.sqrt() * delta
    }
}
