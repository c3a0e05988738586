//! A contact model composed of independently chosen sub-models (normal,
//! damping, tangential, rolling), like LAMMPS `pair granular`: chosen at run
//! time ([`ContactModel`]), evaluated by a monomorphised [`Kernel`] in hot
//! loops ([`ContactModel::dispatch`]).

use nalgebra::Vector3;

use crate::damping::{DampingMapping, damping_coefficient};
use crate::error::{ContactError, non_negative, positive};
use crate::kinematics::{ContactForce, ContactHistory, ContactKinematics};
use crate::normal::{Hertz, LinearSpring, NormalLaw};
use crate::pair::PairProperties;
use crate::rolling::{ConstantTorque, Epsd, NoRolling, RollingInput, RollingLaw};
use crate::tangential::{
    Frictionless, LinearTangential, MindlinNoSlip, TangentialLaw, rotate_into_plane,
};

/// Normal elastic sub-model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalModel {
    /// Hertz, `F = 4/3 E* sqrt(R*) delta^1.5`.
    Hertz,
    /// Linear spring of stiffness `k_n` (N/m).
    Linear {
        /// k_n (N/m).
        stiffness: f64,
    },
}

/// Tangential sub-model (with Coulomb friction `mu`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TangentialModel {
    /// No tangential force.
    Frictionless,
    /// Mindlin-Deresiewicz no-slip spring `8 G* sqrt(R* delta)` (Tsuji 1992).
    MindlinNoSlip,
    /// Linear spring `k_t` (N/m).
    Linear {
        /// k_t (N/m).
        stiffness: f64,
    },
}

/// Rolling-resistance sub-model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RollingModel {
    /// None.
    None,
    /// Constant directional torque `mu_r R* F_n`.
    ConstantTorque {
        /// mu_r.
        coefficient: f64,
    },
    /// Elastic-plastic spring-dashpot (Ai et al. 2011).
    Epsd {
        /// mu_r.
        coefficient: f64,
        /// Damping ratio of the rolling dashpot.
        damping_ratio: f64,
    },
}

/// Everything that defines a contact model, before validation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSpec {
    /// Normal elastic law.
    pub normal: NormalModel,
    /// Tangential law.
    pub tangential: TangentialModel,
    /// Rolling resistance.
    pub rolling: RollingModel,
    /// Normal coefficient of restitution e in (0, 1].
    pub restitution: f64,
    /// How e maps to the damping coefficient.
    pub mapping: DampingMapping,
    /// Coulomb friction coefficient mu >= 0.
    pub friction: f64,
    /// Whether the tangential spring is damped with the normal coefficient
    /// (`gamma_t = c_d sqrt(m* S_t)`, as LIGGGHTS does).
    pub tangential_damping: bool,
    /// How the normal damping force is sampled in a time step.
    pub damping_quadrature: DampingQuadrature,
}

/// How the normal damping force of a step is computed.
///
/// The Hertz damper `gamma_n ~ delta^(1/4)` has an infinite slope at the
/// start of contact, and a force sampled at one instant misjudges the
/// impulse of the step in which contact begins by `O(dt^(5/4))`, which
/// depends on where in the step the contact begins. But
/// `gamma_n(delta) d(delta)/dt = d Phi(delta)/dt` with
/// `Phi = c_d sqrt(m*) integral_0^delta sqrt(S_n(u)) du`, so the damping impulse
/// over the interval `[t - dt/2, t + dt/2]` a kick-drift-kick step assigns to
/// the force at `t` is exactly `Phi(delta_+) - Phi(delta_-)`, with
/// `delta_+- = max(0, delta +- dt/2 d(delta)/dt)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DampingQuadrature {
    /// `F_d = gamma_n(delta) d(delta)/dt` at the sampled instant (LIGGGHTS).
    Pointwise,
    /// `F_d = (Phi(delta_+) - Phi(delta_-)) / dt`, the step average
    /// (granflow's default; equal to `Pointwise` to `O(dt^2)` away from the
    /// start of contact).
    #[default]
    StepAveraged,
}

impl ContactSpec {
    /// Hertz normal, Mindlin no-slip tangential with damping, Coulomb
    /// friction, no rolling resistance, the no-attraction damping mapping:
    /// the paper's model.
    pub fn hertz_mindlin(restitution: f64, friction: f64) -> Self {
        Self {
            normal: NormalModel::Hertz,
            tangential: TangentialModel::MindlinNoSlip,
            rolling: RollingModel::None,
            restitution,
            mapping: DampingMapping::NoAttraction,
            friction,
            tangential_damping: true,
            damping_quadrature: DampingQuadrature::StepAveraged,
        }
    }
}

/// A validated contact model with its damping coefficient computed.
///
/// # Examples
/// The paper's model (e = 0.8, mu = 0.1) on two of its particles, 1 um overlap,
/// approaching at 1 m/s:
/// ```
/// use granflow_contact::*;
/// use nalgebra::Vector3;
/// let mut spec = ContactSpec::hertz_mindlin(0.8, 0.1);
/// spec.damping_quadrature = DampingQuadrature::Pointwise; // the textbook formula
/// let model = ContactModel::new(spec).unwrap();
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// let kin = ContactKinematics {
///     normal: Vector3::z(), overlap: 1.0e-6,
///     velocity: Vector3::new(0.0, 0.0, -1.0), omega_rel: Vector3::zeros(),
/// };
/// let mut history = ContactHistory::default();
/// let f = model.evaluate(&pair, &kin, &mut history, 2.0e-6);
/// // elastic 4.87e-3 N plus damping c_d sqrt(m* S_n) * 1 m/s
/// let gamma = model.damping_coefficient() * (pair.m_eff * 7303.0_f64).sqrt();
/// assert!((f.normal_force - (4.8686e-3 + gamma)).abs() < 1e-5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    spec: ContactSpec,
    damping: f64,
}

impl ContactModel {
    /// Validate `spec` and compute the damping coefficient.
    pub fn new(spec: ContactSpec) -> Result<Self, ContactError> {
        if let NormalModel::Linear { stiffness } = spec.normal {
            positive("normal.stiffness", stiffness)?;
        }
        if let TangentialModel::Linear { stiffness } = spec.tangential {
            positive("tangential.stiffness", stiffness)?;
        }
        match spec.rolling {
            RollingModel::None => {}
            RollingModel::ConstantTorque { coefficient } => {
                non_negative("rolling.coefficient", coefficient)?;
            }
            RollingModel::Epsd {
                coefficient,
                damping_ratio,
            } => {
                non_negative("rolling.coefficient", coefficient)?;
                non_negative("rolling.damping_ratio", damping_ratio)?;
            }
        }
        non_negative("friction", spec.friction)?;
        let shape = match spec.normal {
            NormalModel::Hertz => Hertz.shape(),
            NormalModel::Linear { stiffness } => LinearSpring { stiffness }.shape(),
        };
        let damping = damping_coefficient(shape, spec.restitution, spec.mapping)?;
        Ok(Self { spec, damping })
    }

    /// The specification it was built from.
    pub fn spec(&self) -> &ContactSpec {
        &self.spec
    }

    /// The dimensionless damping coefficient `c_d` of
    /// `gamma_n = c_d sqrt(m* S_n)`.
    pub fn damping_coefficient(&self) -> f64 {
        self.damping
    }

    /// Call `visitor` with the monomorphised kernel of this model: a hot loop
    /// written inside [`KernelVisitor::visit`] pays no per-contact dispatch.
    pub fn dispatch<V: KernelVisitor>(&self, visitor: V) -> V::Output {
        let (c, mu, td) = (
            self.damping,
            self.spec.friction,
            (self.spec.tangential_damping, self.spec.damping_quadrature),
        );
        macro_rules! with_rolling {
            ($n:expr, $t:expr) => {
                match self.spec.rolling {
                    RollingModel::None => visitor.visit(&Kernel::new($n, $t, NoRolling, c, mu, td)),
                    RollingModel::ConstantTorque { coefficient } => visitor.visit(&Kernel::new(
                        $n,
                        $t,
                        ConstantTorque { coefficient },
                        c,
                        mu,
                        td,
                    )),
                    RollingModel::Epsd {
                        coefficient,
                        damping_ratio,
                    } => visitor.visit(&Kernel::new(
                        $n,
                        $t,
                        Epsd {
                            coefficient,
                            damping_ratio,
                        },
                        c,
                        mu,
                        td,
                    )),
                }
            };
        }
        macro_rules! with_tangential {
            ($n:expr) => {
                match self.spec.tangential {
                    TangentialModel::Frictionless => with_rolling!($n, Frictionless),
                    TangentialModel::MindlinNoSlip => with_rolling!($n, MindlinNoSlip),
                    TangentialModel::Linear { stiffness } => {
                        with_rolling!($n, LinearTangential { stiffness })
                    }
                }
            };
        }
        match self.spec.normal {
            NormalModel::Hertz => with_tangential!(Hertz),
            NormalModel::Linear { stiffness } => with_tangential!(LinearSpring { stiffness }),
        }
    }

    /// Force and torques of one contact (dispatching on the sub-models each
    /// call; use [`ContactModel::dispatch`] in hot loops).
    pub fn evaluate(
        &self,
        pair: &PairProperties,
        kin: &ContactKinematics,
        history: &mut ContactHistory,
        dt: f64,
    ) -> ContactForce {
        struct Once<'a> {
            pair: &'a PairProperties,
            kin: &'a ContactKinematics,
            history: &'a mut ContactHistory,
            dt: f64,
        }
        impl KernelVisitor for Once<'_> {
            type Output = ContactForce;
            fn visit<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(
                self,
                k: &Kernel<N, T, R>,
            ) -> ContactForce {
                k.evaluate(self.pair, self.kin, self.history, self.dt)
            }
        }
        self.dispatch(Once {
            pair,
            kin,
            history,
            dt,
        })
    }
}

/// Receives the monomorphised kernel of a [`ContactModel`].
pub trait KernelVisitor {
    /// What the visit returns.
    type Output;
    /// Called once with the concrete kernel.
    fn visit<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(
        self,
        kernel: &Kernel<N, T, R>,
    ) -> Self::Output;
}

/// One concrete combination of sub-models.
#[derive(Debug, Clone, Copy)]
pub struct Kernel<N, T, R> {
    normal: N,
    tangential: T,
    rolling: R,
    damping: f64,
    friction: f64,
    tangential_damping: bool,
    quadrature: DampingQuadrature,
}

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> Kernel<N, T, R> {
    /// A kernel from its parts; `damping` is `c_d`; `options` are
    /// (tangential damping on, damping quadrature).
    pub fn new(
        normal: N,
        tangential: T,
        rolling: R,
        damping: f64,
        friction: f64,
        options: (bool, DampingQuadrature),
    ) -> Self {
        Self {
            normal,
            tangential,
            rolling,
            damping,
            friction,
            tangential_damping: options.0,
            quadrature: options.1,
        }
    }

    /// The damping impulse of a contact that begins within the next half
    /// step (`delta <= 0 < delta + dt/2 d(delta)/dt`), with the step-averaged
    /// quadrature; zero otherwise.
    #[inline(always)]
    fn onset(
        &self,
        pair: &PairProperties,
        kin: &ContactKinematics,
        delta: f64,
        vn: f64,
        dt: f64,
    ) -> ContactForce {
        let ahead = delta - 0.5 * dt * vn;
        if self.quadrature != DampingQuadrature::StepAveraged
            || self.damping == 0.0
            || dt.is_nan()
            || dt <= 0.0
            || ahead.is_nan()
            || ahead <= 0.0
        {
            return ContactForce::default();
        }
        let normal_force =
            self.damping * pair.m_eff.sqrt() * self.normal.damping_primitive(pair, ahead) / dt;
        ContactForce {
            force: kin.normal * normal_force,
            normal_force,
            ..ContactForce::default()
        }
    }

    /// Force and torques of one contact, updating its history.
    ///
    /// Call it also for pairs a little apart (`delta <= 0`): with the
    /// step-averaged damping quadrature a pair that will touch within the next
    /// half step gets the damping impulse of that part of the step (the
    /// neighbour search's skin must cover `dt/2 |v_n|`).
    ///
    /// 1. Normal: `F_n = max(0, F_el(delta) + gamma_n d(delta)/dt)`,
    ///    `gamma_n = c_d sqrt(m* S_n)`, the damping sampled as
    ///    [`DampingQuadrature`] says; the clamp forbids attraction.
    /// 2. Tangential: the stored displacement is rotated into the current
    ///    tangent plane (length kept), incremented by `v_t dt`; the trial force
    ///    `-S_t xi - gamma_t v_t` is capped at `mu F_n`; when capped the history
    ///    is turned along `-F_t` with length `min(|xi|, mu F_n / S_t)`: the
    ///    spring carries the Coulomb force when it alone exceeds it, and is
    ///    never stretched by the reset (which would create energy).
    /// 3. Torques: `-R_a n x F_t` on a, `-R_b n x F_t` on b, plus the rolling
    ///    torque (on a; its negative on b).
    ///
    /// Without overlap the force is zero and the history is cleared.
    #[inline(always)]
    pub fn evaluate(
        &self,
        pair: &PairProperties,
        kin: &ContactKinematics,
        history: &mut ContactHistory,
        dt: f64,
    ) -> ContactForce {
        let delta = kin.overlap;
        let n = &kin.normal;
        let vn = kin.velocity.dot(n); // > 0 when separating
        if delta <= 0.0 || delta.is_nan() {
            *history = ContactHistory::default();
            return self.onset(pair, kin, delta, vn, dt);
        }
        let el = self.normal.elastic(pair, delta);
        let damping_force = if self.damping == 0.0 {
            0.0
        } else {
            match self.quadrature {
                DampingQuadrature::StepAveraged if dt > 0.0 => {
                    let h = 0.5 * dt * vn; // delta changes by -h over half a step
                    let up = self.normal.damping_primitive(pair, (delta - h).max(0.0));
                    let down = self.normal.damping_primitive(pair, (delta + h).max(0.0));
                    self.damping * pair.m_eff.sqrt() * (up - down) / dt
                }
                _ => -self.damping * (pair.m_eff * el.stiffness).sqrt() * vn,
            }
        };
        let normal_force = (el.force + damping_force).max(0.0);
        let mut out = ContactForce {
            force: n * normal_force,
            normal_force,
            ..ContactForce::default()
        };
        if T::ACTIVE {
            let vt = kin.velocity - n * vn;
            let mut xi = rotate_into_plane(history.tangential, n) + vt * dt;
            let kt = self.tangential.stiffness(pair, delta);
            let gamma_t = if self.tangential_damping {
                self.damping * (pair.m_eff * kt).sqrt()
            } else {
                0.0
            };
            let mut ft = -(xi * kt) - vt * gamma_t;
            let limit = self.friction * normal_force;
            let ft2 = ft.norm_squared();
            if ft2 > limit * limit {
                ft *= limit / ft2.sqrt();
                // The spring is set to carry the Coulomb force, but never
                // stretched by the reset: where the trial force was over the
                // limit only through its damping part, the spring keeps its
                // length (setting it to the limit would turn damping into
                // stored elastic energy, released later: an energy gain
                // the property tests caught).
                if kt > 0.0 {
                    let len = (limit / kt).min(xi.norm());
                    xi = if limit > 0.0 {
                        -ft * (len / limit)
                    } else {
                        Vector3::zeros()
                    };
                } else {
                    xi = Vector3::zeros();
                }
                out.sliding = true;
            }
            history.tangential = xi;
            out.force += ft;
            let nxf = n.cross(&ft);
            out.torque_a = -nxf * pair.radius_a;
            out.torque_b = -nxf * pair.radius_b;
        }
        if R::ACTIVE {
            let input = RollingInput {
                pair,
                normal: n,
                omega_rel: &kin.omega_rel,
                normal_force,
                normal_stiffness: el.stiffness,
                dt,
            };
            let m = self.rolling.torque(&input, &mut history.rolling);
            out.torque_a += m;
            out.torque_b -= m;
        }
        out
    }
}
