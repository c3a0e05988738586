//! Hard cases of the DEM engine.

use granflow_contact::{ContactModel, ContactSpec, PairProperties, Sphere, WallMaterial};
use granflow_dem::fill::lattice_fill;
use granflow_dem::*;
use granflow_walls::{Frame, Primitive, Rim, Wall, WallSet};
use nalgebra::Vector3;

const R: f64 = 1.5e-3;

fn cfg(lo: Vector3<f64>, hi: Vector3<f64>, g: f64) -> DemConfig {
    DemConfig {
        dt: 2e-6,
        skin: 3e-4,
        gravity: Vector3::new(0.0, 0.0, -g),
        lo,
        hi,
        material: granflow_contact::paper::material(),
        wall: WallMaterial::Rigid,
        leaving: Leaving::Error,
        sort_every: 20,
        rotation: true,
        max_initial_overlap: 0.05,
    }
}

fn plate() -> WallSet {
    let mut w = WallSet::new();
    w.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .unwrap(),
    );
    w
}

#[test]
fn column_of_100_settles_to_the_hertz_height_and_does_not_creep() {
    // Contact k from the top carries k weights: delta_k = (k m g / k_n)^(2/3),
    // k_n = 4/3 E* sqrt(R*); the base contact has the rigid-wall E* and R* = R.
    let n = 100;
    let mut p = Particles::new();
    for k in 0..n {
        p.push(Vector3::new(0.0, 0.0, R + 2.0 * R * k as f64), R, 1500.0)
            .unwrap();
    }
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.5, 0.1)).unwrap();
    let mut dem = Dem::new(
        p,
        plate(),
        model,
        cfg(Vector3::repeat(-0.01), Vector3::new(0.01, 0.01, 0.31), 9.81),
    )
    .unwrap();
    let s = Sphere::new(R, 1500.0, granflow_contact::paper::material()).unwrap();
    let pp = PairProperties::particle_particle(&s, &s);
    let pw = PairProperties::particle_wall(&s, &WallMaterial::Rigid);
    let w = s.mass() * 9.81;
    let kpp = 4.0 / 3.0 * pp.e_eff * pp.r_eff.sqrt();
    let kpw = 4.0 / 3.0 * pw.e_eff * pw.r_eff.sqrt();
    let mut top = R + 2.0 * R * (n - 1) as f64 - ((n as f64) * w / kpw).powf(2.0 / 3.0);
    for k in 1..n {
        top -= (k as f64 * w / kpp).powf(2.0 / 3.0);
    }
    // The soft top contacts (little load, weak delta^1/4 damping) ring with a
    // period of about 0.15 s: average the top height over two windows of
    // 0.15 s after 0.3 s.
    dem.run(150_000).unwrap();
    let mut mean = [0.0; 2];
    for m in &mut mean {
        for _ in 0..150 {
            dem.run(500).unwrap();
            *m += dem.particles.position[n - 1].z / 150.0;
        }
    }
    let z2 = dem.particles.position[n - 1];
    // The mean top within 1 % of the total compression (about 0.16 mm) of Hertz's value.
    let compression = R + 2.0 * R * (n - 1) as f64 - top;
    assert!(
        (mean[1] - top).abs() < 1e-2 * compression,
        "top {} vs Hertz {top} (compression {compression})",
        mean[1]
    );
    // No creep between the windows (1 % of the compression), and upright.
    assert!(
        (mean[1] - mean[0]).abs() < 1e-2 * compression,
        "crept {}",
        mean[1] - mean[0]
    );
    assert!(z2.x.abs() < 1e-12 && z2.y.abs() < 1e-12);
}

#[test]
fn fast_particle_into_a_dense_bed_stays_bounded() {
    // 11 m/s into a touching lattice bed: overlaps stay below the Hertz value
    // for 11 m/s pair impacts (1.61e-4 m) with margin, nothing leaves.
    let mut p = Particles::new();
    let l = 0.03;
    lattice_fill(
        &mut p,
        &WallSet::new(),
        Vector3::zeros(),
        Vector3::new(l, l, 0.015),
        10_000,
        R,
        1500.0,
        0.0,
    )
    .unwrap();
    let i = p
        .push(Vector3::new(0.5 * l, 0.5 * l, 0.03), R, 1500.0)
        .unwrap();
    p.velocity[i] = Vector3::new(0.0, 0.0, -11.0);
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
    let mut dem = Dem::new(
        p,
        plate(),
        model,
        cfg(
            Vector3::repeat(-0.02),
            Vector3::new(l + 0.02, l + 0.02, 0.1),
            9.81,
        ),
    )
    .unwrap();
    let mut worst = 0.0f64;
    for _ in 0..20 {
        dem.run(100).unwrap();
        let x = &dem.particles.position;
        for a in 0..x.len() {
            for b in (a + 1)..x.len() {
                let d = (x[a] - x[b]).norm();
                if d < 2.0 * R {
                    worst = worst.max(2.0 * R - d);
                }
            }
        }
    }
    assert!(worst < 1.61e-4, "overlap {worst}");
    assert!(dem.particles.kinetic_energy().is_finite());
}

#[test]
fn all_particles_in_one_cell() {
    // 27 particles in a cluster smaller than one grid cell would hold if the
    // domain were one cell: every pair is found.
    let mut p = Particles::new();
    for k in 0..27 {
        let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
        p.push(
            Vector3::new(i as f64, j as f64, l as f64) * 2.0 * R,
            R,
            1500.0,
        )
        .unwrap();
    }
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
    let dem = Dem::new(
        p,
        WallSet::new(),
        model,
        cfg(Vector3::repeat(-R), Vector3::repeat(5.0 * R + 1e-3), 0.0),
    )
    .unwrap();
    // Touching neighbours in a 3x3x3 cube: 3 * 3 * 3 * ... = 54 pairs at
    // distance 2R, all within the skin.
    assert!(dem.stats().pairs >= 54, "{}", dem.stats().pairs);
}

#[test]
fn particle_wedged_under_the_draft_tube_rim() {
    // A particle squeezed between the plate and a rounded tube rim 2.999 mm
    // above it: both contacts hold, nothing blows up, the overlaps stay at
    // their static values.
    let mut w = plate();
    let frame = Frame::new(Vector3::new(0.0, 0.0, 2.999e-3 - 0.0), Vector3::z()).unwrap();
    w.push(
        Wall::primitive(Primitive::Tube {
            frame,
            inner: 0.025,
            outer: 0.027,
            length: 0.2,
            rim: Rim::Rounded,
        })
        .unwrap(),
    );
    let mut p = Particles::new();
    // Under the rim's lowest point (rho = 26 mm).
    p.push(Vector3::new(0.026, 0.0, R), R, 1500.0).unwrap();
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
    let mut dem = Dem::new(
        p,
        w,
        model,
        cfg(Vector3::repeat(-0.05), Vector3::new(0.05, 0.05, 0.25), 9.81),
    )
    .unwrap();
    dem.run(20_000).unwrap();
    assert_eq!(dem.stats().wall_contacts, 2);
    let x = dem.particles.position[0];
    assert!(
        (x - Vector3::new(0.026, 0.0, R)).norm() < 1e-5,
        "moved to {x:?}"
    );
    assert!(dem.particles.kinetic_energy() < 1e-12);
}

/// A vessel of a cone joined to a cylinder (both ends at the joint
/// `Joined`: each leaves the points beyond it to the other). A particle
/// whose wall list is made just below the joint, where only the cone is a
/// surface, moves up across the joint and out onto the cylinder within
/// half a skin of where its list was made (no list is remade: it is the
/// only particle). The cylinder must take the contact once the particle
/// reaches it, as a loop over all walls would.
#[test]
fn a_particle_crossing_a_joined_edge_meets_the_next_wall() {
    use granflow_walls::{End, Side};
    let cfg = DemConfig {
        // Half a skin (1 mm) is more than the particle moves here.
        skin: 2e-3,
        ..cfg(Vector3::repeat(-0.05), Vector3::repeat(0.05), 0.0)
    };
    let mut walls = WallSet::new();
    // Cone from r = 30 mm at z = -40 mm to r = 40 mm at the joint z = 0
    // (slope 0.25), then the cylinder of r = 40 mm up to z = 40 mm.
    walls.push(
        Wall::primitive(Primitive::Frustum {
            frame: Frame::new(Vector3::new(0.0, 0.0, -0.04), Vector3::z()).unwrap(),
            r0: 0.03,
            r1: 0.04,
            length: 0.04,
            side: Side::Inside,
            ends: [End::Free, End::Joined],
        })
        .unwrap(),
    );
    walls.push(
        Wall::primitive(Primitive::Cylinder {
            frame: Frame::new(Vector3::zeros(), Vector3::z()).unwrap(),
            radius: 0.04,
            length: 0.04,
            side: Side::Inside,
            ends: [End::Joined, End::Free],
        })
        .unwrap(),
    );
    let r = 1.5e-3;
    // 20 um below the joint, 60 um from the cone's surface (beyond the
    // contact look-ahead), 113 um from the cylinder's radius.
    let cos = 1.0 / (1.0f64 + 0.25 * 0.25).sqrt();
    let z0 = -20e-6;
    let x0 = Vector3::new(0.04 + 0.25 * z0 - (r + 60e-6) / cos, 0.0, z0);
    let mut p = Particles::new();
    p.push(x0, r, 1500.0).unwrap();
    // Up at 2 m/s and out at 0.48 m/s: away from the cone (slope 0.25),
    // across the joint after 5 steps, onto the cylinder after about 118.
    p.velocity[0] = Vector3::new(0.48, 0.0, 2.0);
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap();
    let mut dem = Dem::new(p, walls, model, cfg).unwrap();
    dem.run(150).unwrap();
    let x = dem.particles.position[0];
    assert!(
        (x - x0).norm() < 0.5 * cfg.skin,
        "moved {} m",
        (x - x0).norm()
    );
    // It would overlap the cylinder by 31 um had it gone through: the
    // contact has turned it back, and it is on record.
    assert_eq!(dem.stats().wall_contacts, 1, "at {x:?}");
    assert!(
        dem.particles.velocity[0].x < 0.48,
        "{:?}",
        dem.particles.velocity[0]
    );
}

/// A random fill of the box around an STL vessel (a revolved cylinder,
/// open at both ends, its normals in, solid behind) places every sphere
/// inside it: a mesh's distances are unsigned, and the box's corners lie
/// outside the vessel as far from its surface as its inside does.
#[test]
fn random_fill_stays_inside_an_open_mesh_vessel() {
    use granflow_walls::{Geometry, MeshSolid, MeshWall, tessellate::revolve};
    let radius = 0.03;
    // The profile from the top down: the revolved normals point to the
    // axis (into the vessel), as a vessel's must.
    let soup = revolve(&[(0.1, radius), (0.0, radius)], 64, 0.01).unwrap();
    let mesh = MeshWall::new("vessel", &soup, false)
        .unwrap()
        .with_solid(MeshSolid::Behind);
    assert!(
        mesh.solid_at(&Vector3::new(0.029, 0.029, 0.05)),
        "the corner is behind"
    );
    assert!(
        !mesh.solid_at(&Vector3::new(0.0, 0.0, 0.05)),
        "the axis is in front"
    );
    let mut walls = plate();
    walls.push(Wall::fixed(Geometry::Mesh(Box::new(mesh))));
    let mut p = Particles::new();
    let lo = Vector3::new(-radius, -radius, 0.0);
    let hi = Vector3::new(radius, radius, 0.1);
    granflow_dem::fill::random_fill(&mut p, &walls, lo, hi, 500, |_| R, 1500.0, 1e-5, 7).unwrap();
    // The polygon is inscribed: its flats lie r (1 - cos(pi/64)) inside.
    let inner = radius * (std::f64::consts::PI / 64.0).cos();
    for x in &p.position {
        assert!(
            x.xy().norm() <= inner - R + 1e-12,
            "{x:?} outside the vessel"
        );
    }
}
