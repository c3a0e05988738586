//! Effective properties of a contacting pair (R*, m*, E*, G*).
//!
//! Conventions (Johnson 1985, *Contact Mechanics*, ch. 4 and 7; the same as
//! LIGGGHTS `pair gran` and EDEM's Hertz-Mindlin):
//!
//! - `1/R* = 1/R_a + 1/R_b`, a wall has infinite radius: `R* = R_a`;
//! - `1/m* = 1/m_a + 1/m_b`, a wall has infinite mass: `m* = m_a`;
//! - `1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b`;
//! - `1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b`.

use crate::material::{Sphere, WallMaterial};

/// Effective properties of a pair, and what the torques need of each body.
///
/// # Examples
/// Two of the paper's particles (d = 3 mm, 1500 kg/m3, G = 1e8 Pa, nu = 0.25):
/// ```
/// use granflow_contact::{Material, PairProperties, Sphere};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// assert!((pair.r_eff - 0.75e-3).abs() < 1e-15);
/// assert!((pair.e_eff - 1.3333e8).abs() < 1e4);       // E/(2(1-nu^2))
/// assert!((pair.g_eff - 2.857e7).abs() < 1e4);        // G/(2(2-nu))
/// assert!((pair.m_eff - 1.0603e-5).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairProperties {
    /// Effective radius R* (m).
    pub r_eff: f64,
    /// Effective mass m* (kg).
    pub m_eff: f64,
    /// Effective Young's modulus E* (Pa).
    pub e_eff: f64,
    /// Effective shear modulus G* (Pa).
    pub g_eff: f64,
    /// Lever arm of body a: its radius (m).
    pub radius_a: f64,
    /// Lever arm of body b: its radius (m); 0 for a wall.
    pub radius_b: f64,
    /// Effective rolling inertia `1/I_r = 1/(I_a + m_a R_a^2) + 1/(I_b + m_b R_b^2)`
    /// (kg m2), used by the rolling-resistance damper (Ai et al. 2011, Eq. 12).
    pub i_roll: f64,
}

impl PairProperties {
    /// Two spheres.
    pub fn particle_particle(a: &Sphere, b: &Sphere) -> Self {
        let (ma, mb) = (a.mass(), b.mass());
        let (ra, rb) = (a.radius(), b.radius());
        let ia = a.moment_of_inertia() + ma * ra * ra;
        let ib = b.moment_of_inertia() + mb * rb * rb;
        Self {
            r_eff: ra * rb / (ra + rb),
            m_eff: ma * mb / (ma + mb),
            e_eff: 1.0 / (a.material().normal_compliance() + b.material().normal_compliance()),
            g_eff: 1.0
                / (a.material().tangential_compliance() + b.material().tangential_compliance()),
            radius_a: ra,
            radius_b: rb,
            i_roll: ia * ib / (ia + ib),
        }
    }

    /// A sphere against a wall of infinite mass and radius.
    pub fn particle_wall(a: &Sphere, wall: &WallMaterial) -> Self {
        let (cn, ct) = match wall {
            WallMaterial::Rigid => (0.0, 0.0),
            WallMaterial::Elastic(m) => (m.normal_compliance(), m.tangential_compliance()),
        };
        let ma = a.mass();
        let ra = a.radius();
        Self {
            r_eff: ra,
            m_eff: ma,
            e_eff: 1.0 / (a.material().normal_compliance() + cn),
            g_eff: 1.0 / (a.material().tangential_compliance() + ct),
            radius_a: ra,
            radius_b: 0.0,
            i_roll: a.moment_of_inertia() + ma * ra * ra,
        }
    }
}
