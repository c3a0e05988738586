//! A two-body impact driven by velocity Verlet: the harness that verifies the
//! laws (Hertz closed forms, restitution, Chung & Ooi 2011) and that lets a
//! user check a material pair before a scene runs.
//!
//! The scheme is the one of LIGGGHTS' `fix nve/sphere`: half kick, drift,
//! forces from the new positions and the half-step velocities, half kick.
//! Body b sits at the origin (or is the wall plane `z = 0`); body a starts
//! above it on the z axis, with a gap such that contact begins a fraction
//! `phase` of a step after the start: the quantities measured must not
//! depend on where in a step a contact begins.

use nalgebra::Vector3;

use crate::error::ContactError;
use crate::kinematics::{ContactHistory, ContactKinematics, SphereMotion};
use crate::material::{Sphere, WallMaterial};
use crate::model::ContactModel;
use crate::pair::PairProperties;

/// What body a hits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Another sphere, free to move.
    Sphere(Sphere),
    /// The plane `z = 0`, fixed.
    Wall(WallMaterial),
}

/// Initial conditions of an impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactSetup {
    /// The moving sphere.
    pub a: Sphere,
    /// What it hits.
    pub b: Target,
    /// Velocity of a (m/s); its z component must bring a towards b.
    pub velocity_a: Vector3<f64>,
    /// Angular velocity of a (rad/s).
    pub omega_a: Vector3<f64>,
    /// Velocity of b (m/s), ignored for a wall.
    pub velocity_b: Vector3<f64>,
    /// Angular velocity of b (rad/s), ignored for a wall.
    pub omega_b: Vector3<f64>,
    /// Time step (s).
    pub dt: f64,
    /// Where in the first step contact begins, in [0, 1).
    pub phase: f64,
    /// Which velocities the contact force sees.
    pub scheme: Scheme,
}

impl ImpactSetup {
    /// Sphere `a` meeting a wall head-on at `speed` (m/s), no spin, contact
    /// at the start of a step, the predicted-velocity scheme.
    ///
    /// # Examples
    /// The paper's particle onto a rigid plate at 1 m/s, 200 steps per
    /// Hertz contact: the restitution the model promises.
    /// ```
    /// use granflow_contact::impact::{ImpactSetup, simulate_impact};
    /// use granflow_contact::{ContactModel, WallMaterial, hertz_impact, paper, PairProperties};
    /// let s = paper::sphere();
    /// let tc = hertz_impact(&PairProperties::particle_wall(&s, &WallMaterial::Rigid), 1.0).unwrap().duration;
    /// let model = ContactModel::new(paper::contact_spec()).unwrap();
    /// let out = simulate_impact(&model, &ImpactSetup::on_wall(s, WallMaterial::Rigid, 1.0, tc / 200.0)).unwrap();
    /// assert!((out.restitution - paper::RESTITUTION).abs() < 2e-3);
    /// ```
    pub fn on_wall(a: Sphere, wall: WallMaterial, speed: f64, dt: f64) -> Self {
        Self::head_on(a, Target::Wall(wall), speed, dt)
    }

    /// Sphere `a` meeting sphere `b` (at rest) head-on at `speed` (m/s), as
    /// [`ImpactSetup::on_wall`].
    pub fn pair(a: Sphere, b: Sphere, speed: f64, dt: f64) -> Self {
        Self::head_on(a, Target::Sphere(b), speed, dt)
    }

    fn head_on(a: Sphere, b: Target, speed: f64, dt: f64) -> Self {
        Self {
            a,
            b,
            velocity_a: Vector3::new(0.0, 0.0, -speed),
            omega_a: Vector3::zeros(),
            velocity_b: Vector3::zeros(),
            omega_b: Vector3::zeros(),
            dt,
            phase: 0.0,
            scheme: Scheme::Predicted,
        }
    }
}

/// The velocity a velocity-Verlet step hands to velocity-dependent forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// The half-step velocity `v(n + 1/2)`, as LIGGGHTS does: first order in
    /// the damping, so the achieved restitution depends on the step.
    HalfStep,
    /// The full-step velocity predicted with the last force,
    /// `v(n + 1/2) + dt/2 F(n)/m` (Groot & Warren 1997): second order.
    #[default]
    Predicted,
}

/// What an impact produced.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactOutcome {
    /// Duration of geometric overlap (s), start exact, end interpolated.
    pub duration: f64,
    /// Largest overlap (m), parabolic interpolation around the largest sample.
    pub max_overlap: f64,
    /// Largest normal force (N), parabolic interpolation likewise.
    pub peak_force: f64,
    /// Normal restitution `-v'_n / v_n` of the relative velocity of centres.
    pub restitution: f64,
    /// Final velocity of a.
    pub velocity_a: Vector3<f64>,
    /// Final angular velocity of a.
    pub omega_a: Vector3<f64>,
    /// Final velocity of b (zero for a wall).
    pub velocity_b: Vector3<f64>,
    /// Final angular velocity of b (zero for a wall).
    pub omega_b: Vector3<f64>,
    /// Kinetic energy, translational and rotational, before (J).
    pub energy_before: f64,
    /// Kinetic energy after (J).
    pub energy_after: f64,
    /// Steps with overlap (each a force evaluation).
    pub contact_steps: usize,
    /// Normal force at each contact step (N).
    pub force_history: Vec<f64>,
    /// Overlap at each contact step (m).
    pub overlap_history: Vec<f64>,
}

struct Body {
    m: SphereMotion,
    inv_mass: f64,
    inv_inertia: f64,
}

impl Body {
    fn energy(&self) -> f64 {
        if self.inv_mass == 0.0 {
            return 0.0;
        }
        0.5 * self.m.velocity.norm_squared() / self.inv_mass
            + 0.5 * self.m.omega.norm_squared() / self.inv_inertia
    }
    fn kick(&mut self, f: &Vector3<f64>, t: &Vector3<f64>, h: f64) {
        self.m.velocity += f * (h * self.inv_mass);
        self.m.omega += t * (h * self.inv_inertia);
    }
}

fn vertex(y0: f64, y1: f64, y2: f64) -> f64 {
    let d = y2 - 2.0 * y1 + y0;
    if d < 0.0 {
        y1 - (y2 - y0).powi(2) / (8.0 * d)
    } else {
        y1
    }
}

/// The largest of `samples`, refined by the vertex of the parabola through
/// it and its two neighbours (the sample itself at either end).
pub fn peak(samples: &[f64]) -> f64 {
    let (k, &y) = samples
        .iter()
        .enumerate()
        .fold((0, &f64::MIN), |acc, s| if s.1 > acc.1 { s } else { acc });
    if k == 0 || k + 1 >= samples.len() {
        y
    } else {
        vertex(samples[k - 1], y, samples[k + 1])
    }
}

/// Run one impact to separation.
///
/// # Examples
/// The paper's particle on a rigid wall at 1 m/s with e = 0.8:
/// ```
/// use granflow_contact::*;
/// use granflow_contact::impact::{simulate_impact, ImpactSetup, Scheme, Target};
/// use nalgebra::Vector3;
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
/// let out = simulate_impact(&model, &ImpactSetup {
///     a: p, b: Target::Wall(WallMaterial::Rigid),
///     velocity_a: Vector3::new(0.0, 0.0, -1.0), omega_a: Vector3::zeros(),
///     velocity_b: Vector3::zeros(), omega_b: Vector3::zeros(),
///     dt: 2.0e-6, phase: 0.5, scheme: Scheme::Predicted,
/// }).unwrap();
/// assert!((out.restitution - 0.8).abs() < 0.004);
/// ```
pub fn simulate_impact(
    model: &ContactModel,
    s: &ImpactSetup,
) -> Result<ImpactOutcome, ContactError> {
    crate::error::positive("dt", s.dt)?;
    if !(0.0..1.0).contains(&s.phase) {
        return Err(ContactError::InvalidParameter {
            name: "phase",
            value: s.phase,
            expected: "in [0, 1)",
        });
    }
    let ra = s.a.radius();
    let (pair, rb, mut b) = match s.b {
        Target::Sphere(sb) => (
            PairProperties::particle_particle(&s.a, &sb),
            sb.radius(),
            Some(Body {
                m: SphereMotion {
                    position: Vector3::zeros(),
                    velocity: s.velocity_b,
                    omega: s.omega_b,
                    radius: sb.radius(),
                },
                inv_mass: 1.0 / sb.mass(),
                inv_inertia: 1.0 / sb.moment_of_inertia(),
            }),
        ),
        Target::Wall(w) => (PairProperties::particle_wall(&s.a, &w), 0.0, None),
    };
    let vb = b.as_ref().map_or(Vector3::zeros(), |b| b.m.velocity);
    let approach = -(s.velocity_a - vb).z;
    if approach.is_nan() || approach <= 0.0 || !approach.is_finite() {
        return Err(ContactError::InvalidParameter {
            name: "velocity_a.z",
            value: s.velocity_a.z,
            expected: "such that a approaches b (relative normal velocity < 0)",
        });
    }
    let gap = approach * s.phase * s.dt;
    let mut a = Body {
        m: SphereMotion {
            position: Vector3::new(0.0, 0.0, ra + rb + gap),
            velocity: s.velocity_a,
            omega: s.omega_a,
            radius: ra,
        },
        inv_mass: 1.0 / s.a.mass(),
        inv_inertia: 1.0 / s.a.moment_of_inertia(),
    };
    let energy_before = a.energy() + b.as_ref().map_or(0.0, Body::energy);
    let t_start = s.phase * s.dt;
    let mut history = ContactHistory::default();
    // Forces at t = 0 (the pair is apart, but may touch within half a step).
    let kin0 = match b.as_ref() {
        Some(b) => ContactKinematics::sphere_sphere(&a.m, &b.m),
        None => Some(ContactKinematics::sphere_wall(
            &a.m,
            Vector3::z(),
            ra - a.m.position.z,
            Vector3::zeros(),
        )),
    };
    let c0 = kin0.map_or(Default::default(), |k| {
        model.evaluate(&pair, &k, &mut history, s.dt)
    });
    let (mut f, mut ta, mut tb) = (c0.force, c0.torque_a, c0.torque_b);
    let mut forces = Vec::new();
    let mut overlaps = Vec::new();
    let mut prev_overlap = -gap;
    let mut normal = Vector3::z();
    let mut t_end = None;
    let max_steps = 100_000_000usize;
    for step in 0..max_steps {
        a.kick(&f, &ta, 0.5 * s.dt);
        a.m.position += a.m.velocity * s.dt;
        if let Some(b) = b.as_mut() {
            b.kick(&(-f), &tb, 0.5 * s.dt);
            b.m.position += b.m.velocity * s.dt;
        }
        // The velocities the force sees: half-step (LIGGGHTS) or predicted
        // to the full step with the last force (Groot & Warren 1997, lambda = 1/2).
        let (ma, mb) = match s.scheme {
            Scheme::HalfStep => (a.m, b.as_ref().map(|b| b.m)),
            Scheme::Predicted => {
                let mut ma = a.m;
                ma.velocity += f * (0.5 * s.dt * a.inv_mass);
                ma.omega += ta * (0.5 * s.dt * a.inv_inertia);
                let mb = b.as_ref().map(|b| {
                    let mut mb = b.m;
                    mb.velocity -= f * (0.5 * s.dt * b.inv_mass);
                    mb.omega += tb * (0.5 * s.dt * b.inv_inertia);
                    mb
                });
                (ma, mb)
            }
        };
        let kin = match mb.as_ref() {
            Some(mb) => {
                ContactKinematics::sphere_sphere(&ma, mb).ok_or(ContactError::InvalidParameter {
                    name: "velocity_a",
                    value: s.velocity_a.norm(),
                    expected: "small enough that the centres never coincide",
                })?
            }
            None => ContactKinematics::sphere_wall(
                &ma,
                Vector3::z(),
                ra - a.m.position.z,
                Vector3::zeros(),
            ),
        };
        let c = model.evaluate(&pair, &kin, &mut history, s.dt);
        f = c.force;
        ta = c.torque_a;
        tb = c.torque_b;
        let overlap = kin.overlap;
        if overlap > 0.0 {
            normal = kin.normal;
            forces.push(c.normal_force);
            overlaps.push(overlap);
        }
        a.kick(&f, &ta, 0.5 * s.dt);
        if let Some(b) = b.as_mut() {
            b.kick(&(-f), &tb, 0.5 * s.dt);
        }
        if prev_overlap > 0.0 && overlap <= 0.0 {
            let t_prev = step as f64 * s.dt;
            t_end = Some(t_prev + s.dt * prev_overlap / (prev_overlap - overlap));
            break;
        }
        prev_overlap = overlap;
    }
    let Some(t_end) = t_end else {
        return Err(ContactError::InvalidParameter {
            name: "dt",
            value: s.dt,
            expected: "small enough for the contact to end within 1e8 steps",
        });
    };
    let vb_after = b.as_ref().map_or(Vector3::zeros(), |b| b.m.velocity);
    let restitution = (a.m.velocity - vb_after).dot(&normal) / approach;
    Ok(ImpactOutcome {
        duration: t_end - t_start,
        max_overlap: peak(&overlaps),
        peak_force: peak(&forces),
        restitution,
        velocity_a: a.m.velocity,
        omega_a: a.m.omega,
        velocity_b: vb_after,
        omega_b: b.as_ref().map_or(Vector3::zeros(), |b| b.m.omega),
        energy_before,
        energy_after: a.energy() + b.as_ref().map_or(0.0, Body::energy),
        contact_steps: forces.len(),
        force_history: forces,
        overlap_history: overlaps,
    })
}
