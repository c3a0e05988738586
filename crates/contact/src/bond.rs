//! Solid bridges: the bond a liquid bridge leaves between two particles
//! when its liquid dries and its dissolved or suspended solids stay as a
//! neck, as a parallel bond after Potyondy and Cundall (2004) without its
//! bending and twisting moments (a simpler stated model: a neck of
//! dried binder is weakest in tension and shear).
//!
//! - The neck: the solids of volume `V_s` fill the gap around the contact
//!   of two touching spheres out to the radius `a` where the gap's volume
//!   `pi a^4 / (4 R*)` (the gap `x^2 / (2 R*)` at the distance `x` from
//!   the axis, `R*` the reduced radius, `r_a` for a wall) holds them:
//!   `a = (4 R* V_s / pi)^(1/4)` (the pendular ring of small filling
//!   angle, Pietsch and Rumpf 1967), at most the smaller radius.
//! - The bond is an elastic beam of the neck's cross-section `A = pi a^2`
//!   and the length `L = r_a + r_b` (Potyondy and Cundall's stiffness per
//!   area `E / L`): the normal force `-E A / L (d - d_0) n` on `a` from
//!   the centre distance `d_0` at which it formed (tension and
//!   compression alike, in parallel with the contact), the tangential
//!   force `-G A / L xi` from the tangential displacement `xi` of the
//!   contact points since then (kept in the tangent plane), `G = E / (2
//!   (1 + nu))`; each damped at the ratio `zeta` of its critical damping
//!   `2 sqrt(k m*)`.
//! - It breaks, for good, where the tensile stress `F_n / A` reaches the
//!   tensile strength or the shear stress `|F_t| / A` the shear strength.
//!
//! ## Sources
//! Potyondy & Cundall, Int. J. Rock Mech. Min. Sci. 41 (2004) 1329-1364;
//! Pietsch & Rumpf, Chem. Ing. Tech. 39 (1967) 885-893.
//!
//! # Example
//! Two of the paper's particles (3 mm) bonded by the solids of a bridge
//! of 1 % of a particle's volume of a suspension of 30 % solids by volume
//! (4.2e-11 m3): the neck is 0.449 mm in radius (a filling angle of 0.3
//! rad: the edge of the small-angle estimate), its section 0.632 mm2;
//! with a dried sugar of E = 1 GPa and a tensile strength of 1 MPa it
//! holds 0.632 N in tension (3,040 times the particle's weight) and
//! stretches `sigma L / E` = 3.0 um before it breaks.
//! ```
//! use granflow_contact::bond::{self, BondMaterial};
//! let sugar = BondMaterial::new(1e9, 0.25, 1e6, 1e6, 0.3)?;
//! let v = 0.3 * 0.01 * 4.0 / 3.0 * std::f64::consts::PI * 1.5e-3f64.powi(3);
//! let a = bond::neck_radius(v, 1.5e-3, Some(1.5e-3));
//! assert!((a - 4.49e-4).abs() < 0.01e-4);
//! let area = std::f64::consts::PI * a * a;
//! assert!((sugar.tensile_strength * area - 0.632).abs() < 0.001);
//! let k = sugar.youngs_modulus * area / 3e-3;
//! assert!((sugar.tensile_strength * area / k - 3.0e-6).abs() < 0.01e-6);
//! # Ok::<(), granflow_contact::ContactError>(())
//! ```

use nalgebra::Vector3;

use crate::error::{ContactError, checked};
use crate::kinematics::ContactKinematics;

/// The solid of the bonds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondMaterial {
    /// Young's modulus `E` of the dried binder (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio `nu` (the shear modulus `E / (2 (1 + nu))`).
    pub poisson_ratio: f64,
    /// Tensile strength (Pa).
    pub tensile_strength: f64,
    /// Shear strength (Pa).
    pub shear_strength: f64,
    /// The damping's fraction of critical, normal and tangential.
    pub damping_ratio: f64,
}

impl BondMaterial {
    /// A bond material, refused by name outside the ranges: modulus in
    /// (0, 1e12] Pa, Poisson's ratio in (-1, 0.5), strengths in (0,
    /// 1e10] Pa, damping ratio in [0, 1].
    pub fn new(
        youngs_modulus: f64,
        poisson_ratio: f64,
        tensile_strength: f64,
        shear_strength: f64,
        damping_ratio: f64,
    ) -> Result<Self, ContactError> {
        Ok(Self {
            youngs_modulus: checked(
                "youngs_modulus",
                youngs_modulus,
                youngs_modulus > 0.0 && youngs_modulus <= 1e12,
                "in (0, 1e12] Pa",
            )?,
            poisson_ratio: checked(
                "poisson_ratio",
                poisson_ratio,
                poisson_ratio > -1.0 && poisson_ratio < 0.5,
                "in (-1, 0.5)",
            )?,
            tensile_strength: checked(
                "tensile_strength",
                tensile_strength,
                tensile_strength > 0.0 && tensile_strength <= 1e10,
                "in (0, 1e10] Pa",
            )?,
            shear_strength: checked(
                "shear_strength",
                shear_strength,
                shear_strength > 0.0 && shear_strength <= 1e10,
                "in (0, 1e10] Pa",
            )?,
            damping_ratio: checked(
                "damping_ratio",
                damping_ratio,
                (0.0..=1.0).contains(&damping_ratio),
                "in [0, 1]",
            )?,
        })
    }

    /// The shear modulus (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// The neck radius (m) of solids of volume `solid_volume` (m3) around
/// the contact of spheres of radii `r_a` and `r_b` (`None`: a wall):
/// `(4 R* V_s / pi)^(1/4)`, at most the smaller radius.
pub fn neck_radius(solid_volume: f64, r_a: f64, r_b: Option<f64>) -> f64 {
    let reduced = match r_b {
        Some(r_b) => r_a * r_b / (r_a + r_b),
        None => r_a,
    };
    let a = (4.0 * reduced * solid_volume.max(0.0) / std::f64::consts::PI).powf(0.25);
    a.min(r_b.map_or(r_a, |r_b| r_a.min(r_b)))
}

/// One bond's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bond {
    /// The neck radius `a` (m); zero for a broken bond (it acts no more).
    pub radius: f64,
    /// The centre distance at which it formed (m).
    pub rest: f64,
    /// The contact points' tangential displacement since then (m).
    pub shear: Vector3<f64>,
}

impl Bond {
    /// A bond of solids of volume `solid_volume` between spheres of radii
    /// `r_a`, `r_b`, formed at the centre distance `distance`.
    pub fn new(solid_volume: f64, r_a: f64, r_b: f64, distance: f64) -> Self {
        Self {
            radius: neck_radius(solid_volume, r_a, Some(r_b)),
            rest: distance,
            shear: Vector3::zeros(),
        }
    }

    /// Whether it still holds.
    pub fn holds(&self) -> bool {
        self.radius > 0.0
    }
}

/// A bond's force on `a` and torques on `a` and `b`, and whether it broke
/// in this evaluation (then all are zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BondForce {
    /// Force on `a` (N).
    pub force: Vector3<f64>,
    /// Torque on `a` (N m).
    pub torque_a: Vector3<f64>,
    /// Torque on `b` (N m).
    pub torque_b: Vector3<f64>,
    /// It broke.
    pub broke: bool,
}

/// The bond's forces at the kinematics `kin` of the pair (radii `radii`,
/// reduced mass `m_eff`), its tangential displacement advanced by `dt`;
/// a bond whose stress reaches a strength breaks (its radius set to
/// zero) and gives nothing.
pub fn evaluate(
    mat: &BondMaterial,
    bond: &mut Bond,
    kin: &ContactKinematics,
    [r_a, r_b]: [f64; 2],
    m_eff: f64,
    dt: f64,
) -> BondForce {
    if !bond.holds() {
        return BondForce::default();
    }
    let n = kin.normal;
    let area = std::f64::consts::PI * bond.radius * bond.radius;
    let length = r_a + r_b;
    let (k_n, k_t) = (
        mat.youngs_modulus * area / length,
        mat.shear_modulus() * area / length,
    );
    let stretch = (r_a + r_b - kin.overlap) - bond.rest;
    let v_n = kin.velocity.dot(&n);
    let v_t = kin.velocity - n * v_n;
    // The displacement kept in the present tangent plane, then advanced.
    let xi = bond.shear - n * n.dot(&bond.shear) + v_t * dt;
    let damp = |k: f64| 2.0 * mat.damping_ratio * (k * m_eff).sqrt();
    // Along n on a: the spring's pull back to the rest distance, the
    // damping against the normal motion.
    let f_n = -k_n * stretch - damp(k_n) * v_n;
    let f_t = -xi * k_t - v_t * damp(k_t);
    // The stresses of the springs (the damping is not the solid's).
    let tension = k_n * stretch / area;
    let shear = k_t * xi.norm() / area;
    if tension >= mat.tensile_strength || shear >= mat.shear_strength {
        *bond = Bond::default();
        return BondForce {
            broke: true,
            ..BondForce::default()
        };
    }
    bond.shear = xi;
    let nxf = n.cross(&f_t);
    BondForce {
        force: n * f_n + f_t,
        torque_a: -nxf * r_a,
        torque_b: -nxf * r_b,
        broke: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sugar(zeta: f64) -> BondMaterial {
        BondMaterial::new(1e9, 0.25, 1e6, 1e6, zeta).unwrap()
    }

    fn kin(gap: f64, v_n: f64, v_t: f64) -> ContactKinematics {
        ContactKinematics {
            normal: Vector3::z(),
            overlap: -gap,
            velocity: Vector3::new(v_t, 0.0, v_n),
            omega_rel: Vector3::zeros(),
        }
    }

    #[test]
    fn bad_materials_are_refused_by_name() {
        for (e, name) in [
            (
                BondMaterial::new(0.0, 0.25, 1e6, 1e6, 0.3),
                "youngs_modulus",
            ),
            (BondMaterial::new(1e9, 0.5, 1e6, 1e6, 0.3), "poisson_ratio"),
            (
                BondMaterial::new(1e9, 0.25, -1.0, 1e6, 0.3),
                "tensile_strength",
            ),
            (
                BondMaterial::new(1e9, 0.25, 1e6, f64::NAN, 0.3),
                "shear_strength",
            ),
            (BondMaterial::new(1e9, 0.25, 1e6, 1e6, 1.5), "damping_ratio"),
        ] {
            assert!(e.unwrap_err().to_string().contains(name));
        }
    }

    proptest! {
        /// The neck holds the solids: `pi a^4 / (4 R*)` is the volume
        /// given (to rounding), for equal and unequal spheres and walls.
        #[test]
        fn the_neck_holds_the_solids(
            v in 1e-15f64..1e-10, ra in 5e-4f64..2e-3, rb in 5e-4f64..2e-3, wall: bool,
        ) {
            let (rb, reduced) = if wall { (None, ra) } else { (Some(rb), ra * rb / (ra + rb)) };
            let a = neck_radius(v, ra, rb);
            prop_assume!(a < ra.min(rb.unwrap_or(ra)));
            let back = std::f64::consts::PI * a.powi(4) / (4.0 * reduced);
            prop_assert!((back - v).abs() <= 1e-14 * v);
        }

        /// Stretched along the normal at rest, the bond pulls back with
        /// `E A / L` times the stretch, and breaks exactly where the
        /// tensile stress reaches the strength.
        #[test]
        fn tension_is_elastic_up_to_the_strength(stretch in 0.0f64..1e-6) {
            let mat = sugar(0.3);
            let (r, v) = (1.5e-3, 4.2e-11);
            let mut bond = Bond::new(v, r, r, 2.0 * r);
            let area = std::f64::consts::PI * bond.radius.powi(2);
            let k = mat.youngs_modulus * area / (2.0 * r);
            let f = evaluate(&mat, &mut bond, &kin(stretch, 0.0, 0.0), [r, r], 1e-5, 1e-6);
            if k * stretch / area >= mat.tensile_strength {
                prop_assert!(f.broke && !bond.holds() && f.force == Vector3::zeros());
            } else {
                prop_assert!(!f.broke && bond.holds());
                // The stretch is a difference of distances of 3 mm: its
                // rounding is 1e-18 m at most (two of 4.3e-19).
                prop_assert!((f.force.z + k * stretch).abs() <= k * (1e-18 + 1e-14 * stretch));
            }
        }

        /// No energy is created: two equal spheres bonded and set moving
        /// apart and sideways, stepped by velocity Verlet (the engine's
        /// scheme, the velocity of the step's end predicted) through
        /// 2,000 steps, never hold more energy (kinetic plus the bond's
        /// elastic) than they started with, beyond the scheme's
        /// second-order error (1e-3 of it at 100 steps a period).
        #[test]
        fn a_bond_creates_no_energy(
            v_n in -0.05f64..0.05, v_t in -0.05f64..0.05, zeta in 0.0f64..1.0,
        ) {
            let mat = sugar(zeta);
            let (r, m) = (1.5e-3, 2.12e-5);
            let m_eff = 0.5 * m;
            let mut bond = Bond::new(4.2e-11, r, r, 2.0 * r);
            let area = std::f64::consts::PI * bond.radius.powi(2);
            let (k_n, k_t) = (
                mat.youngs_modulus * area / (2.0 * r),
                mat.shear_modulus() * area / (2.0 * r),
            );
            // One relative coordinate: gap (normal) and slide (tangential).
            let dt = 2.0 * std::f64::consts::PI * (m_eff / k_n).sqrt() / 100.0;
            let (mut x, mut v) = (Vector3::zeros(), Vector3::new(v_t, 0.0, v_n));
            // The tangential spring's own displacement for its energy.
            let energy = |x: &Vector3<f64>, v: &Vector3<f64>, xi: &Vector3<f64>| {
                0.5 * m_eff * v.norm_squared() + 0.5 * k_n * x.z * x.z + 0.5 * k_t * xi.norm_squared()
            };
            let e0 = energy(&x, &v, &bond.shear);
            let mut f = Vector3::zeros();
            for _ in 0..2000 {
                v += f * (0.5 * dt / m_eff);
                x += v * dt;
                let vp = v + f * (0.5 * dt / m_eff);
                let b = evaluate(&mat, &mut bond, &kin(x.z, vp.z, vp.x), [r, r], m_eff, dt);
                prop_assume!(!b.broke);
                f = b.force;
                v += f * (0.5 * dt / m_eff);
                prop_assert!(energy(&x, &v, &bond.shear) <= e0 * (1.0 + 1e-3) + 1e-18);
            }
        }
    }
}
