//! One impact run through the engine: the `granflow-contact` impact set-up
//! (a sphere onto a sphere or onto the plane `z = 0`) stepped by [`Dem`], so
//! that the contact-law verification prints the engine's numbers, not a
//! second integrator's.
//!
//! The outcome has the meaning of [`granflow_contact::impact::simulate_impact`]'s:
//! contact duration from the exact start (the gap is `phase` of a step's
//! travel) to the interpolated end, peak overlap and force by parabolic
//! interpolation, the normal restitution of the centres' relative velocity.
//! Only [`Scheme::Predicted`] exists in the engine (the other is refused).

use granflow_contact::impact::{ImpactOutcome, ImpactSetup, Scheme, Target, peak};
use granflow_contact::{ContactModel, WallMaterial};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

use crate::engine::{Dem, DemConfig};
use crate::error::DemError;
use crate::particles::Particles;

/// Run the impact `s` to separation through the engine.
///
/// A sphere target must be of the moving sphere's material (the engine has
/// one particle material); a wall target is the plane `z = 0`.
///
/// # Examples
/// The paper's particle on a rigid wall at 1 m/s with e = 0.8:
/// ```
/// use granflow_contact::*;
/// use granflow_contact::impact::{ImpactSetup, Scheme, Target};
/// use nalgebra::Vector3;
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
/// let out = granflow_dem::impact::engine_impact(&model, &ImpactSetup {
///     a: p, b: Target::Wall(WallMaterial::Rigid),
///     velocity_a: Vector3::new(0.0, 0.0, -1.0), omega_a: Vector3::zeros(),
///     velocity_b: Vector3::zeros(), omega_b: Vector3::zeros(),
///     dt: 2.0e-6, phase: 0.5, scheme: Scheme::Predicted,
/// }).unwrap();
/// assert!((out.restitution - 0.8).abs() < 0.004);
/// ```
pub fn engine_impact(model: &ContactModel, s: &ImpactSetup) -> Result<ImpactOutcome, DemError> {
    if s.scheme != Scheme::Predicted {
        return Err(DemError::InvalidParameter {
            name: "scheme",
            value: f64::NAN,
            expected: "Scheme::Predicted (the engine's)",
        });
    }
    if !(0.0..1.0).contains(&s.phase) {
        return Err(DemError::InvalidParameter {
            name: "phase",
            value: s.phase,
            expected: "in [0, 1)",
        });
    }
    let ra = s.a.radius();
    let (rb, wall) = match s.b {
        Target::Sphere(b) => {
            if b.material() != s.a.material() {
                return Err(DemError::InvalidParameter {
                    name: "b.material",
                    value: b.material().youngs_modulus(),
                    expected: "the moving sphere's material",
                });
            }
            (b.radius(), WallMaterial::Rigid)
        }
        Target::Wall(w) => (0.0, w),
    };
    let vb = match s.b {
        Target::Sphere(_) => s.velocity_b,
        Target::Wall(_) => Vector3::zeros(),
    };
    let approach = -(s.velocity_a - vb).z;
    if !approach.is_finite() || approach <= 0.0 {
        return Err(DemError::InvalidParameter {
            name: "velocity_a.z",
            value: s.velocity_a.z,
            expected: "such that a approaches b (relative normal velocity < 0)",
        });
    }
    let gap = approach * s.phase * s.dt;
    let mut p = Particles::new();
    p.push(Vector3::new(0.0, 0.0, ra + rb + gap), ra, s.a.density())?;
    p.velocity[0] = s.velocity_a;
    p.omega[0] = s.omega_a;
    let mut walls = WallSet::new();
    if let Target::Sphere(b) = s.b {
        p.push(Vector3::zeros(), b.radius(), b.density())?;
        p.velocity[1] = s.velocity_b;
        p.omega[1] = s.omega_b;
    } else {
        walls.push(
            Wall::primitive(Primitive::Plane {
                point: Vector3::zeros(),
                normal: Vector3::z(),
            })
            .map_err(|_| DemError::InvalidParameter {
                name: "wall",
                value: 0.0,
                expected: "the plane z = 0",
            })?,
        );
    }
    let energy = |p: &Particles| p.kinetic_energy();
    let energy_before = energy(&p);
    // A domain of a few grid cells, far larger than what an impact travels
    // (its speed times a contact time, well under a radius); a run that
    // leaves it ends with the engine's out-of-bounds error.
    let span = 10.0 * (ra + rb.max(ra));
    let cfg = DemConfig {
        wall,
        ..DemConfig::new(
            s.dt,
            0.1 * ra,
            Vector3::repeat(-span),
            Vector3::repeat(span),
            s.a.material(),
        )
    };
    let two = p.len() == 2;
    let mut dem = Dem::new(p, walls, *model, cfg)?;
    let (mut forces, mut overlaps) = (Vec::new(), Vec::new());
    let mut prev_overlap = -gap;
    let mut normal = Vector3::z();
    let mut t_end = None;
    for step in 0..100_000_000usize {
        dem.step()?;
        let x = &dem.particles.position;
        let (overlap, n) = if two {
            let d = x[0] - x[1];
            let dist = d.norm();
            (ra + rb - dist, d / dist)
        } else {
            (ra - x[0].z, Vector3::z())
        };
        if overlap > 0.0 {
            normal = n;
            // The contact force on a is all the force there is (no gravity);
            // its normal part is the clamped normal force.
            forces.push(dem.particles.force[0].dot(&n).max(0.0));
            overlaps.push(overlap);
        }
        if prev_overlap > 0.0 && overlap <= 0.0 {
            let t_prev = step as f64 * s.dt;
            t_end = Some(t_prev + s.dt * prev_overlap / (prev_overlap - overlap));
            break;
        }
        prev_overlap = overlap;
    }
    let t_end = t_end.ok_or(DemError::InvalidParameter {
        name: "dt",
        value: s.dt,
        expected: "small enough for the contact to end within 1e8 steps",
    })?;
    let p = &dem.particles;
    let (v_b, w_b) = if two {
        (p.velocity[1], p.omega[1])
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    Ok(ImpactOutcome {
        duration: t_end - s.phase * s.dt,
        max_overlap: peak(&overlaps),
        peak_force: peak(&forces),
        restitution: (p.velocity[0] - v_b).dot(&normal) / approach,
        velocity_a: p.velocity[0],
        omega_a: p.omega[0],
        velocity_b: v_b,
        omega_b: w_b,
        energy_before,
        energy_after: energy(p),
        contact_steps: forces.len(),
        force_history: forces,
        overlap_history: overlaps,
    })
}
