//! Engine behaviour: input errors, bounds, history across rebuilds.

use granflow_contact::{ContactModel, ContactSpec, Material, WallMaterial};
use granflow_dem::*;
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

fn cfg() -> DemConfig {
    DemConfig {
        dt: 2e-6,
        skin: 3e-4,
        gravity: Vector3::zeros(),
        lo: Vector3::repeat(-0.05),
        hi: Vector3::repeat(0.05),
        material: Material::from_shear_modulus(1e8, 0.25).unwrap(),
        wall: WallMaterial::Rigid,
    }
}

fn model() -> ContactModel {
    ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap()
}

#[test]
fn initial_overlap_and_walls_are_errors() {
    let mut p = Particles::new();
    p.push(Vector3::zeros(), 1.5e-3, 1500.0).unwrap();
    p.push(Vector3::new(0.0, 0.0, 2.9e-3), 1.5e-3, 1500.0)
        .unwrap();
    let dem = Dem::new(p, WallSet::new(), model(), cfg()).unwrap();
    let e = dem.check_initial(1e-6).unwrap_err();
    assert!(
        matches!(e, DemError::InitialOverlap { i: 0, j: 1, .. }),
        "{e}"
    );
    let mut p = Particles::new();
    p.push(Vector3::new(0.0, 0.0, 1e-3), 1.5e-3, 1500.0)
        .unwrap();
    let mut w = WallSet::new();
    w.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .unwrap(),
    );
    let dem = Dem::new(p, w, model(), cfg()).unwrap();
    assert!(matches!(
        dem.check_initial(1e-6).unwrap_err(),
        DemError::InsideWall { i: 0, wall: 0, .. }
    ));
    assert!(
        Particles::new()
            .push(Vector3::zeros(), -1.0, 1500.0)
            .is_err()
    );
}

#[test]
fn leaving_the_domain_is_a_clear_error() {
    let mut p = Particles::new();
    p.push(Vector3::new(0.0, 0.0, 0.0499), 1.5e-3, 1500.0)
        .unwrap();
    p.velocity[0] = Vector3::new(0.0, 0.0, 10.0);
    let mut dem = Dem::new(p, WallSet::new(), model(), cfg()).unwrap();
    let e = dem.run(100).unwrap_err();
    assert!(
        matches!(
            e,
            DemError::OutOfBounds {
                count: 1,
                first: 0,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn time_step_check() {
    let mut p = Particles::new();
    p.push(Vector3::zeros(), 1.5e-3, 1500.0).unwrap();
    let mut c = cfg();
    c.dt = 1e-5; // half the Rayleigh step
    let dem = Dem::new(p.clone(), WallSet::new(), model(), c).unwrap();
    assert!(matches!(
        dem.check_time_step(11.0).unwrap_err(),
        DemError::TimeStep { .. }
    ));
    let dem = Dem::new(p, WallSet::new(), model(), cfg()).unwrap();
    dem.check_time_step(11.0).unwrap();
}

#[test]
fn history_survives_rebuilds_rolling_without_slip() {
    // A sphere pressed on a plate by gravity and pushed at its centre by a
    // horizontal force below mu m g rolls without slipping: friction holds
    // the contact point (through the tangential spring, across pair-list
    // rebuilds forced by a tiny skin) and the sphere accelerates at
    // a = F / (m + I / R^2) = F / (1.4 m), spinning at omega = v / R.
    let r = 1.5e-3;
    let mut p = Particles::new();
    p.push(Vector3::new(0.0, 0.0, r - 1e-7), r, 1500.0).unwrap();
    let mut w = WallSet::new();
    w.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .unwrap(),
    );
    let mut c = cfg();
    c.gravity = Vector3::new(0.0, 0.0, -9.81);
    c.skin = 1e-9;
    let mut dem = Dem::new(p, w, model(), c).unwrap();
    dem.run(20_000).unwrap();
    let m = dem.particles.mass[0];
    let f = 0.05 * 0.1 * m * 9.81;
    dem.particles.external_force[0] = Vector3::new(f, 0.0, 0.0);
    let x0 = dem.particles.position[0];
    let steps = 20_000;
    dem.run(steps).unwrap();
    let t = steps as f64 * 2e-6;
    let a = f / (1.4 * m);
    let moved = (dem.particles.position[0] - x0).x;
    // 1 %: the tangential spring's compliance and the settling oscillation.
    assert!(
        (moved / (0.5 * a * t * t) - 1.0).abs() < 1e-2,
        "moved {moved}, rolling predicts {}",
        0.5 * a * t * t
    );
    let v = dem.particles.velocity[0].x;
    let spin = dem.particles.omega[0].y;
    assert!(
        (spin * r / v - 1.0).abs() < 1e-2,
        "omega R / v = {}",
        spin * r / v
    );
    assert!(dem.stats().wall_contacts == 1 && dem.stats().rebuilds > 100);
}

#[test]
fn extra_fields_follow_particles() {
    let mut p = Particles::new();
    let moisture = p.field("moisture");
    p.push(Vector3::zeros(), 1e-3, 1000.0).unwrap();
    p.push(Vector3::new(0.01, 0.0, 0.0), 1e-3, 1000.0).unwrap();
    p.values_mut(moisture)[1] = 0.2;
    assert_eq!(p.values(moisture), &[0.0, 0.2]);
    assert_eq!(p.field("moisture"), moisture);
}
