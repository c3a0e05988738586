//! Contact geometry and relative motion of a pair, and what a contact keeps
//! between steps.

use nalgebra::Vector3;

/// Where and how fast two bodies touch.
///
/// Convention: `normal` is the unit vector from body b to body a; the
/// overlap `delta > 0` when they touch; `velocity` is the velocity of a's
/// contact point relative to b's; `omega_rel = omega_a - omega_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Unit normal from b to a.
    pub normal: Vector3<f64>,
    /// Overlap (m), positive in contact.
    pub overlap: f64,
    /// Relative velocity of the contact points, a relative to b (m/s).
    pub velocity: Vector3<f64>,
    /// Relative angular velocity `omega_a - omega_b` (rad/s).
    pub omega_rel: Vector3<f64>,
}

/// Position, velocity and angular velocity of a sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereMotion {
    /// Centre (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub omega: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
}

impl ContactKinematics {
    /// Two spheres, touching or not (`overlap <= 0` when apart); `None` only
    /// if their centres coincide (no normal is defined).
    ///
    /// The contact points lie at `x_a - R_a n` and `x_b + R_b n`, so
    /// `v_ab = v_a - v_b - (R_a w_a + R_b w_b) x n`.
    #[inline]
    pub fn sphere_sphere(a: &SphereMotion, b: &SphereMotion) -> Option<Self> {
        let d = a.position - b.position;
        let dist2 = d.norm_squared();
        let rsum = a.radius + b.radius;
        if dist2 == 0.0 {
            return None;
        }
        let dist = dist2.sqrt();
        let normal = d / dist;
        let velocity =
            a.velocity - b.velocity - (a.omega * a.radius + b.omega * b.radius).cross(&normal);
        Some(Self {
            normal,
            overlap: rsum - dist,
            velocity,
            omega_rel: a.omega - b.omega,
        })
    }

    /// A sphere against a wall point: `normal` points from the wall into the
    /// sphere, `overlap = R - distance`, the wall moves at `wall_velocity` and
    /// does not spin.
    #[inline]
    pub fn sphere_wall(
        a: &SphereMotion,
        normal: Vector3<f64>,
        overlap: f64,
        wall_velocity: Vector3<f64>,
    ) -> Self {
        Self {
            normal,
            overlap,
            velocity: a.velocity - wall_velocity - (a.omega * a.radius).cross(&normal),
            omega_rel: a.omega,
        }
    }
}

/// What one contact stores from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactHistory {
    /// Accumulated tangential displacement (m), in the tangent plane.
    pub tangential: Vector3<f64>,
    /// Elastic rolling torque (N m), for the spring-dashpot rolling law.
    pub rolling: Vector3<f64>,
}

impl ContactHistory {
    /// The same contact seen with a and b exchanged: the tangential
    /// displacement (of a relative to b) and the rolling torque (on a) both
    /// change sign.
    ///
    /// ```
    /// # use granflow_contact::ContactHistory;
    /// # use nalgebra::Vector3;
    /// let h = ContactHistory { tangential: Vector3::x(), rolling: Vector3::y() };
    /// assert_eq!(h.swapped().swapped(), h);
    /// assert_eq!(h.swapped().tangential, -Vector3::x());
    /// ```
    pub fn swapped(&self) -> Self {
        Self {
            tangential: -self.tangential,
            rolling: -self.rolling,
        }
    }
}

/// Forces and torques of one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Force on body a (N); body b gets its negative.
    pub force: Vector3<f64>,
    /// Torque on body a about its centre (N m).
    pub torque_a: Vector3<f64>,
    /// Torque on body b about its centre (N m).
    pub torque_b: Vector3<f64>,
    /// Normal force magnitude after the no-attraction clamp (N), >= 0.
    pub normal_force: f64,
    /// Whether the tangential force sits on the Coulomb limit.
    pub sliding: bool,
}
