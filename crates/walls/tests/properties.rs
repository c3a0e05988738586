//! Property tests of the wall queries, and STL/mesh input errors.

use granflow_walls::stl::{TriangleSoup, parse, write_binary};
use granflow_walls::*;
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;

fn frame() -> Frame {
    Frame::new(Vector3::new(0.0, 0.0, 0.015), Vector3::z()).unwrap()
}

fn prims() -> Vec<Primitive> {
    vec![
        Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        },
        Primitive::Disk {
            frame: frame(),
            radius: 0.05,
        },
        Primitive::Annulus {
            frame: frame(),
            inner: 0.02,
            outer: 0.05,
        },
        Primitive::Cylinder {
            frame: frame(),
            radius: 0.1,
            length: 0.3,
            side: Side::Inside,
            ends: [End::Free; 2],
        },
        Primitive::Cylinder {
            frame: frame(),
            radius: 0.02,
            length: 0.3,
            side: Side::Outside,
            ends: [End::Free; 2],
        },
        Primitive::Frustum {
            frame: frame(),
            r0: 0.05,
            r1: 0.1,
            length: 0.1,
            side: Side::Inside,
            ends: [End::Free; 2],
        },
        Primitive::Tube {
            frame: frame(),
            inner: 0.025,
            outer: 0.027,
            length: 0.2,
            rim: Rim::Rounded,
        },
        Primitive::Tube {
            frame: frame(),
            inner: 0.025,
            outer: 0.027,
            length: 0.2,
            rim: Rim::Square,
        },
    ]
}

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (-0.12..0.12f64, -0.12..0.12f64, -0.02..0.35f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #[test]
    fn normal_is_unit_and_consistent(p in point(), k in 0usize..8) {
        let w = prims()[k];
        if let Some(t) = w.touch(&p) {
            prop_assert!((t.normal.norm() - 1.0).abs() < 1e-12);
            // The centre sits at the signed distance along the normal.
            prop_assert!((t.point + t.normal * t.distance - p).norm() < 1e-12);
        }
    }

    #[test]
    fn distance_continuous_along_a_path(p in point(), d in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), k in 0usize..8) {
        let w = prims()[k];
        let dir = Vector3::new(d.0, d.1, d.2);
        prop_assume!(dir.norm() > 1e-3);
        let h = 1e-7 * dir.normalize();
        if let (Some(a), Some(b)) = (w.touch(&p), w.touch(&(p + h))) {
            // A distance is 1-Lipschitz; a one-sided face changes sign only
            // through zero, so the signed value is continuous too, except on
            // the cut line of a thin two-sided wall (distance 0 there).
            prop_assert!((a.distance - b.distance).abs() <= 1e-7 * (1.0 + 1e-9));
        }
    }

    #[test]
    fn rigid_motion_changes_nothing(p in point(), axis in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
                                    angle in -3.0..3.0f64, t in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), k in 0usize..8) {
        let ax = Vector3::new(axis.0, axis.1, axis.2);
        prop_assume!(ax.norm() > 1e-3);
        let mut w = Wall::primitive(prims()[k]).unwrap();
        let mut a = Vec::new();
        w.touches(&p, 1.0, &mut a);
        w.rotation = Rotation3::from_axis_angle(&Unit::new_normalize(ax), angle);
        w.translation = Vector3::new(t.0, t.1, t.2);
        let q = w.rotation * p + w.translation;
        let mut b = Vec::new();
        w.touches(&q, 1.0, &mut b);
        prop_assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            prop_assert!((x.distance - y.distance).abs() < 1e-12);
            prop_assert!((w.rotation * x.normal - y.normal).norm() < 1e-9);
        }
    }

    /// What a DEM's wall candidates rely on: on the particles' side, no
    /// touch after a move `h` is nearer than the candidate distance less
    /// `|h|`, across joined ends too (a vessel's cone and cylinder).
    #[test]
    fn candidate_distance_bounds_every_later_touch(p in point(), d in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
                                                    len in 0.0..0.01f64, k in 0usize..10) {
        let mut all = prims();
        let joined = [End::Joined; 2];
        all.push(Primitive::Cylinder { frame: frame(), radius: 0.1, length: 0.15, side: Side::Inside, ends: joined });
        all.push(Primitive::Frustum { frame: frame(), r0: 0.05, r1: 0.1, length: 0.1, side: Side::Inside, ends: joined });
        let w = all[k];
        let dir = Vector3::new(d.0, d.1, d.2);
        prop_assume!(dir.norm() > 1e-3);
        let h = len * dir.normalize();
        let before = w.candidate_distance(&p);
        prop_assume!(before >= 0.0);
        if let Some(t) = w.touch(&(p + h)).filter(|t| t.distance >= 0.0) {
            prop_assert!(t.distance >= before - len - 1e-12, "{} then {}", before, t.distance);
            // Where there is a touch, it is the candidate distance.
            prop_assert_eq!(t.distance, w.candidate_distance(&(p + h)));
        }
    }

    #[test]
    fn mesh_agrees_with_the_cylinder(p in (0.0..6.3f64, 0.05..0.099f64, 0.02..0.28f64)) {
        let soup = tessellate::cylinder(0.1, 0.3, 96, 6).unwrap();
        let mesh = MeshWall::new("c", &soup, false).unwrap();
        let q = Vector3::new(p.1 * p.0.cos(), p.1 * p.0.sin(), p.2);
        let mut ts = Vec::new();
        mesh.touches(&q, 0.06, &mut ts);
        let d = ts.iter().map(|t| t.distance).fold(f64::INFINITY, f64::min);
        let exact = 0.1 - p.1;
        prop_assert!((d - exact).abs() <= tessellate::cylinder_sagitta(0.1, 96) + 1e-12);
    }
}

fn square() -> TriangleSoup {
    TriangleSoup {
        vertices: vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

#[test]
fn flat_edge_gives_one_contact() {
    let mesh = MeshWall::new("square", &square(), false).unwrap();
    // Centre above the shared diagonal, and beside it over one triangle.
    for p in [
        Vector3::new(0.5, 0.5, 0.01),
        Vector3::new(0.5005, 0.4995, 0.01),
        Vector3::new(0.2, 0.1, 0.01),
    ] {
        let mut ts = Vec::new();
        mesh.touches(&p, 0.02, &mut ts);
        assert_eq!(ts.len(), 1, "{p:?}: {ts:?}");
        assert!((ts[0].distance - 0.01).abs() < 1e-15);
    }
}

#[test]
fn stl_round_trip_and_errors() {
    let soup = tessellate::cylinder(0.1, 0.3, 12, 2).unwrap();
    let bytes = write_binary(&soup);
    let back = parse(&bytes, "c.stl").unwrap();
    assert_eq!(back.triangles.len(), soup.triangles.len());
    // Truncated binary: an error naming the file, never a panic.
    for cut in [0, 10, 83, 84, 100, bytes.len() - 1] {
        let e = parse(&bytes[..cut], "cut.stl");
        assert!(e.is_err(), "cut {cut}");
        assert!(e.unwrap_err().to_string().contains("cut.stl"));
    }
    let bad = b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zero\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    let e = parse(bad, "bad.stl").unwrap_err().to_string();
    assert!(e.contains("bad.stl") && e.contains("line 5"), "{e}");
    let degenerate = b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\nendsolid\n";
    assert!(
        parse(degenerate, "d.stl")
            .unwrap_err()
            .to_string()
            .contains("degenerate")
    );
    assert!(
        parse(b"solid empty\nendsolid\n", "e.stl")
            .unwrap_err()
            .to_string()
            .contains("empty")
    );
    // An open cylinder is not watertight.
    let e = MeshWall::new("open", &soup, true).unwrap_err().to_string();
    assert!(e.contains("not watertight"), "{e}");
}

#[test]
fn bad_dimensions_are_errors() {
    let f = frame();
    for p in [
        Primitive::Disk {
            frame: f,
            radius: 0.0,
        },
        Primitive::Annulus {
            frame: f,
            inner: 0.05,
            outer: 0.02,
        },
        Primitive::Cylinder {
            frame: f,
            radius: -1.0,
            length: 1.0,
            side: Side::Inside,
            ends: [End::Free; 2],
        },
        Primitive::Tube {
            frame: f,
            inner: 0.0,
            outer: 0.03,
            length: 0.2,
            rim: Rim::Square,
        },
        Primitive::Tube {
            frame: f,
            inner: 0.03,
            outer: 0.02,
            length: 0.2,
            rim: Rim::Square,
        },
    ] {
        assert!(p.validate().is_err(), "{p:?}");
    }
    let e = Primitive::Tube {
        frame: f,
        inner: -0.01,
        outer: 0.03,
        length: 0.2,
        rim: Rim::Rounded,
    }
    .validate()
    .unwrap_err();
    assert!(e.to_string().contains("inner = -0.01"));
    assert!(Frame::new(Vector3::zeros(), Vector3::zeros()).is_err());
}

#[test]
fn moving_wall_velocity_enters_the_contact() {
    let mut w = Wall::primitive(Primitive::Plane {
        point: Vector3::zeros(),
        normal: Vector3::z(),
    })
    .unwrap();
    w.velocity = Vector3::new(0.5, 0.0, 0.0);
    w.angular_velocity = Vector3::new(0.0, 0.0, 2.0);
    let mut cs = Vec::new();
    w.contacts(&Vector3::new(1.0, 0.0, 0.001), 0.0015, &mut cs);
    assert_eq!(cs.len(), 1);
    // v + w x r at the contact point (1, 0, 0): (0.5, 2, 0).
    assert!((cs[0].wall_velocity - Vector3::new(0.5, 2.0, 0.0)).norm() < 1e-12);
    w.advance(0.1);
    assert!((w.translation - Vector3::new(0.05, 0.0, 0.0)).norm() < 1e-15);
}
