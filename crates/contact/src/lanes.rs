//! The paper's contact model over [`LANES`] sphere-sphere contacts at
//! once, in structure-of-arrays lanes that the compiler turns into vector
//! instructions (two lanes an instruction on x86-64's baseline SSE2, four
//! with AVX2 where the caller's function enables it).
//!
//! Hertz normal, Mindlin no-slip tangential (Tsuji 1992) with or without
//! its damping, either damping quadrature, Coulomb friction, no rolling
//! resistance: [`Kernel::evaluate`](crate::Kernel::evaluate) of that
//! combination for touching spheres (overlap > 0), with the same
//! operations in the same order, so the same bits (the property test
//! below compares them on every branch: stuck and sliding, the tilt
//! series and the rescale of the history, no history). A lane whose
//! spheres do not touch (or whose centres coincide, or whose input is not
//! finite) is marked not [`LaneForces::touching`] and holds no result:
//! evaluate it with the scalar kernel, which also gives the onset impulse
//! of a contact about to begin.
//!
//! Conventions as [`ContactKinematics::sphere_sphere`](crate::ContactKinematics::sphere_sphere)
//! and [`PairProperties`](crate::PairProperties): a is the first sphere,
//! the normal points from b to a.

use crate::model::{ContactModel, DampingQuadrature, NormalModel, RollingModel, TangentialModel};

/// Contacts per batch.
pub const LANES: usize = 4;

/// One value per lane.
pub type Lane = [f64; LANES];

/// A vector per lane, by component.
pub type Lane3 = [Lane; 3];

/// The inputs of [`LANES`] sphere-sphere contacts, gathered per lane.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SpherePairLanes {
    /// `x_a - x_b` (m).
    pub offset: Lane3,
    /// `v_a - v_b` (m/s).
    pub velocity: Lane3,
    /// `w_a R_a + w_b R_b` (m/s).
    pub spin: Lane3,
    /// `R_a`, `R_b` (m).
    pub radius: [Lane; 2],
    /// `m_a`, `m_b` (kg).
    pub mass: [Lane; 2],
    /// The stored tangential displacement (m), the history's `tangential`.
    pub history: Lane3,
}

/// The results of [`HertzMindlinLanes::evaluate`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaneForces {
    /// Whether the lane's spheres touch: only those lanes hold a result.
    pub touching: [bool; LANES],
    /// Force on a (N).
    pub force: Lane3,
    /// Torque on a (N m).
    pub torque_a: Lane3,
    /// Torque on b (N m).
    pub torque_b: Lane3,
    /// The normal force (N), >= 0.
    pub normal_force: Lane,
    /// The new tangential displacement (m), for the history.
    pub history: Lane3,
}

/// The paper's combination of sub-models, for [`LANES`] contacts at once
/// (see the module's documentation).
///
/// # Examples
/// Two of the paper's particles (d 3 mm, 1500 kg/m3, G 1e8 Pa, nu 0.25)
/// 1 um into each other, as the scalar kernel gives them:
/// ```
/// use granflow_contact::*;
/// use granflow_contact::lanes::*;
/// let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
/// let lanes = model.lanes().unwrap();
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// let mut c = SpherePairLanes::default();
/// for l in 0..LANES {
///     c.offset[2][l] = 3.0e-3 - 1.0e-6;
///     c.radius = [[1.5e-3; LANES]; 2];
///     c.mass = [[p.mass(); LANES]; 2];
/// }
/// let out = lanes.evaluate(&c, pair.e_eff, pair.g_eff, 2.0e-6);
/// assert!(out.touching.iter().all(|&t| t));
/// // the elastic force 4/3 E* sqrt(R*) delta^1.5 = 4.87e-3 N, at rest
/// assert!((out.normal_force[0] - 4.8686e-3).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlinLanes {
    damping: f64,
    friction: f64,
    tangential_damping: bool,
    quadrature: DampingQuadrature,
}

impl ContactModel {
    /// The lane kernel of this model, where it is the paper's combination
    /// (Hertz, Mindlin no-slip, no rolling resistance); `None` otherwise.
    pub fn lanes(&self) -> Option<HertzMindlinLanes> {
        let s = self.spec();
        (s.normal == NormalModel::Hertz
            && s.tangential == TangentialModel::MindlinNoSlip
            && s.rolling == RollingModel::None)
            .then_some(HertzMindlinLanes {
                damping: self.damping_coefficient(),
                friction: s.friction,
                tangential_damping: s.tangential_damping,
                quadrature: s.damping_quadrature,
            })
    }
}

/// `f(l)` for each lane.
#[inline(always)]
fn each(f: impl Fn(usize) -> f64) -> Lane {
    // (A plain loop: `std::array::from_fn` was not vectorized.)
    let mut a = [0.0; LANES];
    for (l, x) in a.iter_mut().enumerate() {
        *x = f(l);
    }
    a
}

/// `f(k, l)` for each component and lane.
#[inline(always)]
fn each3(f: impl Fn(usize, usize) -> f64) -> Lane3 {
    [each(|l| f(0, l)), each(|l| f(1, l)), each(|l| f(2, l))]
}

/// `f(l)` for each lane, a flag.
#[inline(always)]
fn each_flag(f: impl Fn(usize) -> bool) -> [bool; LANES] {
    let mut a = [false; LANES];
    for (l, x) in a.iter_mut().enumerate() {
        *x = f(l);
    }
    a
}

/// The dot product per lane, summed as nalgebra sums it (from +0, in
/// component order).
#[inline(always)]
fn dot(a: &Lane3, b: &Lane3) -> Lane {
    each(|l| 0.0 + a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l])
}

/// The cross product per lane.
#[inline(always)]
fn cross(a: &Lane3, b: &Lane3) -> Lane3 {
    [
        each(|l| a[1][l] * b[2][l] - a[2][l] * b[1][l]),
        each(|l| a[2][l] * b[0][l] - a[0][l] * b[2][l]),
        each(|l| a[0][l] * b[1][l] - a[1][l] * b[0][l]),
    ]
}

impl HertzMindlinLanes {
    /// The contacts `c` of spheres of effective moduli `e_eff` (E*) and
    /// `g_eff` (G*), over the step `dt`: per touching lane, what
    /// [`Kernel::evaluate`](crate::Kernel::evaluate) gives (force, torques,
    /// normal force, the new history), bit for bit.
    #[inline(always)]
    pub fn evaluate(&self, c: &SpherePairLanes, e_eff: f64, g_eff: f64, dt: f64) -> LaneForces {
        let [ra, rb] = &c.radius;
        let [ma, mb] = &c.mass;
        // Kinematics (`ContactKinematics::sphere_sphere`).
        let d = &c.offset;
        let dist2 = dot(d, d);
        let dist = each(|l| dist2[l].sqrt());
        let n = each3(|k, l| d[k][l] / dist[l]);
        let delta = each(|l| (ra[l] + rb[l]) - dist[l]);
        let sxn = cross(&c.spin, &n);
        let v = each3(|k, l| c.velocity[k][l] - sxn[k][l]);
        // Pair properties (`PairProperties` as the engine builds them).
        let r_eff = each(|l| ra[l] * rb[l] / (ra[l] + rb[l]));
        let m_eff = each(|l| ma[l] * mb[l] / (ma[l] + mb[l]));
        let touching = each_flag(|l| dist2[l] != 0.0 && delta[l] > 0.0);
        // Normal: Hertz, damped.
        let vn = dot(&v, &n);
        let root = each(|l| (r_eff[l] * delta[l]).sqrt());
        let sn = each(|l| 2.0 * e_eff * root[l]);
        let elastic = each(|l| (2.0 / 3.0) * sn[l] * delta[l]);
        let cd = self.damping;
        let damping: Lane = if cd == 0.0 {
            [0.0; LANES]
        } else if self.quadrature == DampingQuadrature::StepAveraged && dt > 0.0 {
            let s2e = (2.0 * e_eff).sqrt();
            // `Hertz::damping_primitive`.
            let prim = |r: f64, x: f64| 0.8 * s2e * (r * x).sqrt().sqrt() * x;
            each(|l| {
                let h = 0.5 * dt * vn[l];
                let up = prim(r_eff[l], (delta[l] - h).max(0.0));
                let down = prim(r_eff[l], (delta[l] + h).max(0.0));
                cd * m_eff[l].sqrt() * (up - down) / dt
            })
        } else {
            each(|l| -cd * (m_eff[l] * sn[l]).sqrt() * vn[l])
        };
        let normal_force = each(|l| (elastic[l] + damping[l]).max(0.0));
        // Tangential: the history turned into the tangent plane
        // (`rotate_into_plane`), stepped, capped by Coulomb.
        let vt = each3(|k, l| v[k][l] - n[k][l] * vn[l]);
        let h = &c.history;
        let old2 = dot(h, h);
        let inv_old2 = each(|l| 1.0 / old2[l]);
        let cn = dot(&n, h);
        let p = each3(|k, l| h[k][l] - n[k][l] * cn[l]);
        let s = each(|l| cn[l] * cn[l] * inv_old2[l]);
        let series = each(|l| 1.0 + s[l] * (0.5 + s[l] * (0.375 + s[l] * 0.3125)));
        let new2 = dot(&p, &p);
        let rescale = each(|l| (old2[l] / new2[l]).sqrt());
        let turned = each3(|k, l| {
            if old2[l] == 0.0 {
                h[k][l]
            } else if s[l] <= crate::tangential::SERIES_TILT {
                p[k][l] * series[l]
            } else if new2[l] <= old2[l] * 1e-24 {
                0.0
            } else {
                p[k][l] * rescale[l]
            }
        });
        let xi = each3(|k, l| turned[k][l] + vt[k][l] * dt);
        let kt = each(|l| 8.0 * g_eff * root[l]);
        let gamma_t = if self.tangential_damping {
            each(|l| cd * (m_eff[l] * kt[l]).sqrt())
        } else {
            [0.0; LANES]
        };
        let trial = each3(|k, l| -(xi[k][l] * kt[l]) - vt[k][l] * gamma_t[l]);
        let limit = each(|l| self.friction * normal_force[l]);
        let ft2 = dot(&trial, &trial);
        let sliding = each_flag(|l| ft2[l] > limit[l] * limit[l]);
        let cap = each(|l| limit[l] / ft2[l].sqrt());
        let ft = each3(|k, l| {
            if sliding[l] {
                trial[k][l] * cap[l]
            } else {
                trial[k][l]
            }
        });
        // The spring on the limit, never stretched (as the kernel).
        let xi2 = dot(&xi, &xi);
        let xi_len = each(|l| xi2[l].sqrt());
        let len = each(|l| (limit[l] / kt[l]).min(xi_len[l]));
        let along = each(|l| len[l] / limit[l]);
        let history = each3(|k, l| {
            if !sliding[l] {
                xi[k][l]
            } else if kt[l] > 0.0 && limit[l] > 0.0 {
                -ft[k][l] * along[l]
            } else {
                0.0
            }
        });
        let force = each3(|k, l| n[k][l] * normal_force[l] + ft[k][l]);
        let nxf = cross(&n, &ft);
        LaneForces {
            touching,
            force,
            torque_a: each3(|k, l| -nxf[k][l] * ra[l]),
            torque_b: each3(|k, l| -nxf[k][l] * rb[l]),
            normal_force,
            history,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        ContactHistory, ContactKinematics, ContactSpec, Kernel, KernelVisitor, NormalLaw,
        PairProperties, RollingLaw, SphereMotion, TangentialLaw,
    };
    use nalgebra::Vector3;
    use proptest::prelude::*;

    /// The scalar kernel of a model, on one contact.
    struct Scalar<'a> {
        pair: &'a PairProperties,
        kin: &'a ContactKinematics,
        hist: &'a mut ContactHistory,
        dt: f64,
    }
    impl KernelVisitor for Scalar<'_> {
        type Output = crate::ContactForce;
        fn visit<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(
            self,
            k: &Kernel<N, T, R>,
        ) -> crate::ContactForce {
            k.evaluate(self.pair, self.kin, self.hist, self.dt)
        }
    }

    fn v3(a: [f64; 3]) -> Vector3<f64> {
        Vector3::new(a[0], a[1], a[2])
    }

    /// One contact: offset direction and overlap, velocities, spins,
    /// radii, masses, a history of any length and tilt.
    #[allow(clippy::type_complexity)]
    fn contact() -> impl Strategy<
        Value = (
            [f64; 3],
            f64,
            [f64; 3],
            [f64; 3],
            [f64; 3],
            [f64; 3],
            (f64, f64),
            (f64, f64),
            [f64; 3],
            u8,
        ),
    > {
        let unit = [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0];
        (
            unit.clone(),
            -2e-5f64..2e-4,
            [-12.0f64..12.0, -12.0f64..12.0, -12.0f64..12.0],
            [-12.0f64..12.0, -12.0f64..12.0, -12.0f64..12.0],
            [-3e3f64..3e3, -3e3f64..3e3, -3e3f64..3e3],
            [-3e3f64..3e3, -3e3f64..3e3, -3e3f64..3e3],
            (5e-4f64..2e-3, 5e-4f64..2e-3),
            (1e-6f64..1e-4, 1e-6f64..1e-4),
            [-3e-5f64..3e-5, -3e-5f64..3e-5, -3e-5f64..3e-5],
            0u8..4,
        )
    }

    /// The models the test draws from (built once: the restitution's
    /// mapping is solved per model): restitution 0.5 to 1, friction 0 to
    /// 0.5, both quadratures, with and without tangential damping.
    fn models() -> &'static [ContactModel] {
        static MODELS: std::sync::OnceLock<Vec<ContactModel>> = std::sync::OnceLock::new();
        MODELS.get_or_init(|| {
            let mut all = Vec::new();
            for e in [0.5, 0.8, 0.95, 1.0] {
                for mu in [0.0, 0.1, 0.5] {
                    for step_averaged in [false, true] {
                        for tangential_damping in [false, true] {
                            let mut spec = ContactSpec::hertz_mindlin(e, mu);
                            spec.tangential_damping = tangential_damping;
                            if !step_averaged {
                                spec.damping_quadrature = DampingQuadrature::Pointwise;
                            }
                            all.push(ContactModel::new(spec).unwrap());
                        }
                    }
                }
            }
            all
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        /// Every touching lane gives the scalar kernel's bits (force,
        /// torques, normal force, history); the lanes not touching are
        /// those the scalar kernel finds apart; for both quadratures, with
        /// and without tangential damping, from no friction to much
        /// ([`models`]). The
        /// history is drawn along the normal (the rescale and its zero
        /// case), a little off the tangent plane (the series) or anywhere,
        /// or empty.
        #[test]
        fn lanes_match_the_scalar_kernel(
            cs in proptest::collection::vec(contact(), LANES),
            which in 0usize..48,
            dt in prop_oneof![Just(2e-6), 1e-7f64..5e-6],
        ) {
            let model = models()[which];
            let lanes = model.lanes().unwrap();
            let (e_eff, g_eff) = (1.33e8, 2.86e7);
            let mut c = SpherePairLanes::default();
            let mut scalar = Vec::new();
            for (l, &(dir, overlap, va, vb, wa, wb, (ra, rb), (ma, mb), hv, kind)) in cs.iter().enumerate() {
                let dir = v3(dir);
                let dir = if dir.norm() > 1e-3 { dir.normalize() } else { Vector3::z() };
                let xa = dir * (ra + rb - overlap);
                let hist = match kind {
                    0 => Vector3::zeros(),
                    // Along the normal: the rescale's zero.
                    1 => dir * hv[0],
                    // Nearly in the tangent plane: the series.
                    2 => {
                        let t = dir.cross(&Vector3::new(0.3, -0.7, 0.2)).normalize();
                        t * hv[0] + dir * (hv[1] * 1e-3)
                    }
                    _ => v3(hv),
                };
                let a = SphereMotion { position: xa, velocity: v3(va), omega: v3(wa), radius: ra };
                let b = SphereMotion { position: Vector3::zeros(), velocity: v3(vb), omega: v3(wb), radius: rb };
                for k in 0..3 {
                    c.offset[k][l] = (a.position - b.position)[k];
                    c.velocity[k][l] = (a.velocity - b.velocity)[k];
                    c.spin[k][l] = (a.omega * a.radius + b.omega * b.radius)[k];
                    c.history[k][l] = hist[k];
                }
                c.radius[0][l] = ra;
                c.radius[1][l] = rb;
                c.mass[0][l] = ma;
                c.mass[1][l] = mb;
                let kin = ContactKinematics::sphere_sphere(&a, &b).unwrap();
                let pair = PairProperties {
                    r_eff: ra * rb / (ra + rb),
                    m_eff: ma * mb / (ma + mb),
                    e_eff, g_eff,
                    radius_a: ra, radius_b: rb,
                    i_roll: 0.0,
                };
                let mut h = ContactHistory { tangential: hist, rolling: Vector3::zeros() };
                let f = model.dispatch(Scalar { pair: &pair, kin: &kin, hist: &mut h, dt });
                scalar.push((kin.overlap > 0.0, f, h));
            }
            let out = lanes.evaluate(&c, e_eff, g_eff, dt);
            for (l, (touches, f, h)) in scalar.iter().enumerate() {
                prop_assert_eq!(out.touching[l], *touches);
                if !touches {
                    continue;
                }
                for k in 0..3 {
                    prop_assert_eq!(out.force[k][l].to_bits(), f.force[k].to_bits());
                    prop_assert_eq!(out.torque_a[k][l].to_bits(), f.torque_a[k].to_bits());
                    prop_assert_eq!(out.torque_b[k][l].to_bits(), f.torque_b[k].to_bits());
                    prop_assert_eq!(out.history[k][l].to_bits(), h.tangential[k].to_bits());
                }
                prop_assert_eq!(out.normal_force[l].to_bits(), f.normal_force.to_bits());
            }
        }
    }

    /// Only the paper's combination has lanes.
    #[test]
    fn other_models_have_no_lanes() {
        let mut spec = ContactSpec::hertz_mindlin(0.8, 0.1);
        assert!(ContactModel::new(spec).unwrap().lanes().is_some());
        spec.rolling = RollingModel::ConstantTorque { coefficient: 0.1 };
        assert!(ContactModel::new(spec).unwrap().lanes().is_none());
        spec.rolling = RollingModel::None;
        spec.normal = NormalModel::Linear { stiffness: 1e4 };
        assert!(ContactModel::new(spec).unwrap().lanes().is_none());
    }
}
