//! Rolling resistance: none, constant directional torque, and the
//! elastic-plastic spring-dashpot of Ai, Chen, Rotter & Ooi (2011).

use nalgebra::Vector3;

use crate::pair::PairProperties;
use crate::tangential::rotate_into_plane;

/// Inputs of a rolling law at one contact.
#[derive(Debug, Clone, Copy)]
pub struct RollingInput<'a> {
    /// The pair.
    pub pair: &'a PairProperties,
    /// Unit normal from b to a.
    pub normal: &'a Vector3<f64>,
    /// Relative angular velocity `omega_a - omega_b` (rad/s).
    pub omega_rel: &'a Vector3<f64>,
    /// Total normal force (N), >= 0.
    pub normal_force: f64,
    /// Normal tangent stiffness `S_n` (N/m).
    pub normal_stiffness: f64,
    /// Time step (s).
    pub dt: f64,
}

/// A rolling-resistance law: the torque on body a (body b gets its negative).
pub trait RollingLaw: Copy + Send + Sync {
    /// Torque on a; `history` is the stored elastic rolling torque.
    fn torque(&self, input: &RollingInput<'_>, history: &mut Vector3<f64>) -> Vector3<f64>;
    /// Whether this law produces any torque.
    const ACTIVE: bool = true;
}

/// No rolling resistance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoRolling;

impl RollingLaw for NoRolling {
    #[inline(always)]
    fn torque(&self, _input: &RollingInput<'_>, _history: &mut Vector3<f64>) -> Vector3<f64> {
        Vector3::zeros()
    }
    const ACTIVE: bool = false;
}

/// Constant directional torque (Ai et al. 2011, model A; Zhou et al. 1999):
/// `M_r = -mu_r R* F_n w_r / |w_r|`, with `w_r` the relative angular velocity
/// in the tangent plane. Zero when `w_r = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantTorque {
    /// Rolling friction coefficient mu_r (dimensionless).
    pub coefficient: f64,
}

/// Tangent-plane part of the relative angular velocity (the rolling part).
#[inline(always)]
fn rolling_part(w: &Vector3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
    w - n * n.dot(w)
}

impl RollingLaw for ConstantTorque {
    #[inline(always)]
    fn torque(&self, i: &RollingInput<'_>, _history: &mut Vector3<f64>) -> Vector3<f64> {
        let wr = rolling_part(i.omega_rel, i.normal);
        let m = wr.norm();
        if m == 0.0 {
            return Vector3::zeros();
        }
        wr * (-self.coefficient * i.pair.r_eff * i.normal_force / m)
    }
}

/// Elastic-plastic spring-dashpot (Ai, Chen, Rotter & Ooi, Powder Technol.
/// 206 (2011) 269, model C): spring `k_r = 2.25 S_n mu_r^2 R*^2`, limit
/// `|M_k| <= mu_r R* F_n`, damper `eta_r = 2 zeta sqrt(I_r k_r)` active only
/// while the spring is below its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Epsd {
    /// Rolling friction coefficient mu_r.
    pub coefficient: f64,
    /// Damping ratio zeta of the rolling dashpot (0.3 recommended by Ai et al.).
    pub damping_ratio: f64,
}

impl RollingLaw for Epsd {
    #[inline(always)]
    fn torque(&self, i: &RollingInput<'_>, history: &mut Vector3<f64>) -> Vector3<f64> {
        let wr = rolling_part(i.omega_rel, i.normal);
        let r = i.pair.r_eff;
        let kr = 2.25 * i.normal_stiffness * (self.coefficient * r).powi(2);
        let limit = self.coefficient * r * i.normal_force;
        let mut mk = rotate_into_plane(*history, i.normal) - wr * (kr * i.dt);
        let mag = mk.norm();
        if mag > limit {
            mk *= limit / mag;
            *history = mk;
            mk
        } else {
            *history = mk;
            let eta = 2.0 * self.damping_ratio * (i.pair.i_roll * kr).sqrt();
            mk - wr * eta
        }
    }
}
