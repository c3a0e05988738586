//! Verification of `granflow-walls`.
//!
//! - `wall-queries`: distances and normals of the primitives against closed
//!   forms at random points (the tube's rims as tori, the cone-cylinder
//!   junction), a tessellated cylinder against the analytic one within its
//!   sagitta (`--sweep`: triangles, error, query time), and the solid volume
//!   of the rasterised draft tube against pi (r_o^2 - r_i^2) L.
//! - `wall-leak`: 10,000 of the paper's particles fired at 11 m/s in random
//!   directions inside a closed Wurster-like vessel with a 2 mm draft tube,
//!   dt = 2e-6 s, elastic Hertz wall contacts: no particle may end up inside a
//!   wall or outside the vessel, and the largest overlap must stay at Hertz's
//!   value for 11 m/s.

use granflow_contact::{
    ContactHistory, ContactKinematics, ContactModel, ContactSpec, PairProperties, Sphere,
    SphereMotion, TangentialModel, WallMaterial, hertz_impact,
};
use granflow_walls::raster::cell_fractions;
use granflow_walls::*;
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "wall-queries",
            description: "primitive distances and normals vs closed forms (tube rims, cone-cylinder junction); mesh vs analytic cylinder; rasterised tube volume",
            run: queries,
            sweep: Some(queries_sweep),
        },
        Case {
            name: "wall-leak",
            description: "10,000 particles at 11 m/s in a Wurster-like vessel with a 2 mm draft tube: zero leaks, max overlap at Hertz",
            run: leak,
            sweep: None,
        },
    ]
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn direction(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 1e-3 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

fn frame_z(z: f64) -> Frame {
    Frame::new(Vector3::new(0.0, 0.0, z), Vector3::z()).expect("valid")
}

const TUBE: (f64, f64, f64, f64) = (0.025, 0.027, 0.015, 0.2); // inner, outer, base z, length

fn draft_tube(rim: Rim) -> Primitive {
    Primitive::Tube {
        frame: frame_z(TUBE.2),
        inner: TUBE.0,
        outer: TUBE.1,
        length: TUBE.3,
        rim,
    }
}

/// A closed-form distance and normal at a point.
type ClosedForm<'a> = dyn Fn(&Vector3<f64>) -> (f64, Vector3<f64>) + 'a;

/// Worst |distance - closed form| and worst normal error over random points.
fn check(
    out: &mut Vec<Quantity>,
    name: &str,
    prim: Primitive,
    n: usize,
    rng: &mut Rng,
    sample: &dyn Fn(&mut Rng) -> Vector3<f64>,
    closed: &ClosedForm<'_>,
) {
    let (worst, wall) = timed(|| {
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..n {
            let p = sample(rng);
            let t = prim.touch(&p).expect("a free wall always answers");
            let (d, nrm) = closed(&p);
            worst.0 = worst.0.max((t.distance - d).abs());
            worst.1 = worst.1.max((t.normal - nrm).norm());
            // The contact point is the centre moved back along the normal.
            worst.0 = worst.0.max((t.point + t.normal * t.distance - p).norm());
        }
        worst
    });
    // 1e-12 m: rounding of sqrt and products at 0.1-m coordinates.
    out.push(
        Quantity::absolute(
            "wall-queries",
            format!("{name}/distance_m"),
            0.0,
            worst.0,
            1e-12,
            wall,
        )
        .param("points", n),
    );
    out.push(
        Quantity::absolute(
            "wall-queries",
            format!("{name}/normal"),
            0.0,
            worst.1,
            1e-9,
            wall,
        )
        .param("points", n),
    );
}

fn radial(p: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    (rho, Vector3::new(p.x / rho, p.y / rho, 0.0))
}

fn primitives(out: &mut Vec<Quantity>, n: usize) {
    let mut rng = Rng(0xC0FFEE);
    // Plane z = 0, normal +z.
    check(
        out,
        "plane",
        Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        },
        n,
        &mut rng,
        &|r| Vector3::new(r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-0.01, 0.1)),
        &|p| (p.z, Vector3::z()),
    );
    // Chamber: cylinder R = 0.1 seen from inside: distance R - rho, normal -radial.
    let cyl = Primitive::Cylinder {
        frame: frame_z(0.0),
        radius: 0.1,
        length: 0.35,
        side: Side::Inside,
        ends: [End::Free; 2],
    };
    check(
        out,
        "cylinder_inside",
        cyl,
        n,
        &mut rng,
        &|r| {
            Vector3::new(
                r.range(-0.11, 0.11),
                r.range(-0.11, 0.11),
                r.range(0.001, 0.349),
            )
        },
        &|p| {
            let (rho, e) = radial(p);
            (0.1 - rho, -e)
        },
    );
    // Frustum r = 0.05 + 0.5 z on z in [0, 0.1], inside: distance to the line
    // rho = 0.05 + 0.5 s, measured along its normal, where the foot lies on it.
    let fr = Primitive::Frustum {
        frame: frame_z(0.0),
        r0: 0.05,
        r1: 0.1,
        length: 0.1,
        side: Side::Inside,
        ends: [End::Free, End::Joined],
    };
    let k = 0.5f64;
    let c = (1.0 + k * k).sqrt();
    check(
        out,
        "frustum_inside",
        fr,
        n,
        &mut rng,
        &|r| loop {
            let p = Vector3::new(r.range(-0.1, 0.1), r.range(-0.1, 0.1), r.range(0.01, 0.09));
            let (rho, _) = radial(&p);
            // Keep points whose foot on the line lies within the frustum.
            let t = (p.z + k * (rho - 0.05)) / (1.0 + k * k);
            if t > 0.0 && t < 0.1 && rho > 1e-3 {
                return p;
            }
        },
        &|p| {
            let (rho, e) = radial(p);
            ((0.05 + k * p.z - rho) / c, (Vector3::z() * k - e) / c)
        },
    );
    // Junction of that frustum with a cylinder R = 0.1 on z in [0.1, 0.4]:
    // near the corner circle (rho = 0.1, z = 0.1), from inside, the nearer of
    // the two faces (both feet on their faces: the corner is concave).
    let jc = Primitive::Cylinder {
        frame: frame_z(0.1),
        radius: 0.1,
        length: 0.3,
        side: Side::Inside,
        ends: [End::Joined, End::Free],
    };
    let (worst, wall) = timed(|| {
        let mut worst = 0.0f64;
        let mut count = 0;
        while count < n {
            let p = Vector3::new(rng.range(0.08, 0.1), 0.0, rng.range(0.09, 0.12));
            let rho = p.x;
            let t = (p.z + k * (rho - 0.05)) / (1.0 + k * k);
            if !(t > 0.0 && t < 0.1) || p.z <= 0.1 || rho >= 0.05 + k * p.z.min(0.1) {
                continue;
            }
            count += 1;
            let want = ((0.05 + k * p.z - rho) / c).min(0.1 - rho);
            let got = [fr, jc]
                .iter()
                .filter_map(|w| w.touch(&p))
                .map(|t| t.distance)
                .fold(f64::INFINITY, f64::min);
            worst = worst.max((got - want).abs());
        }
        worst
    });
    out.push(
        Quantity::absolute(
            "wall-queries",
            "cone_cylinder_junction/distance_m",
            0.0,
            worst,
            1e-12,
            wall,
        )
        .param("points", n),
    );
    // Draft tube, rounded rims: near the top rim the distance is the torus's,
    // sqrt((rho - r_mid)^2 + (z - z_c)^2) - t/2, z_c = top - t/2.
    let (ri, ro, z0, l) = TUBE;
    let (rm, ht) = (0.5 * (ri + ro), 0.5 * (ro - ri));
    let zc = z0 + l - ht;
    check(
        out,
        "tube_rounded_top_rim",
        draft_tube(Rim::Rounded),
        n,
        &mut rng,
        &|r| {
            let a = r.range(0.0, std::f64::consts::TAU);
            let rho = r.range(0.02, 0.032);
            Vector3::new(rho * a.cos(), rho * a.sin(), r.range(zc + 1e-6, zc + 0.005))
        },
        &|p| {
            let (rho, e) = radial(p);
            let (dr, dz) = (rho - rm, p.z - zc);
            let q = (dr * dr + dz * dz).sqrt();
            (q - ht, (e * dr + Vector3::z() * dz) / q)
        },
    );
    // Square rims: beyond the top and outside, the corner circle.
    check(
        out,
        "tube_square_outer_corner",
        draft_tube(Rim::Square),
        n,
        &mut rng,
        &|r| {
            let a = r.range(0.0, std::f64::consts::TAU);
            let rho = r.range(ro + 1e-6, ro + 0.004);
            Vector3::new(
                rho * a.cos(),
                rho * a.sin(),
                r.range(z0 + l + 1e-6, z0 + l + 0.004),
            )
        },
        &|p| {
            let (rho, e) = radial(p);
            let (dr, dz) = (rho - ro, p.z - z0 - l);
            let q = (dr * dr + dz * dz).sqrt();
            (q, (e * dr + Vector3::z() * dz) / q)
        },
    );
    // Inside the bore, along the tube: distance rho_in - rho, normal -radial.
    check(
        out,
        "tube_bore",
        draft_tube(Rim::Rounded),
        n,
        &mut rng,
        &|r| loop {
            let p = Vector3::new(
                r.range(-0.025, 0.025),
                r.range(-0.025, 0.025),
                r.range(z0 + 0.005, z0 + l - 0.005),
            );
            if radial(&p).0 > 1e-3 && radial(&p).0 < ri {
                return p;
            }
        },
        &|p| {
            let (rho, e) = radial(p);
            (ri - rho, -e)
        },
    );
}

/// Tessellated cylinder vs the analytic one: worst |d_mesh - d| against the
/// sagitta, and the cost per query.
fn mesh_vs_analytic(out: &mut Vec<Quantity>, around: usize, n: usize) {
    let (r, l) = (0.1, 0.35);
    let soup = tessellate::cylinder(r, l, around, 8).expect("valid");
    let mesh = MeshWall::new("cylinder", &soup, false).expect("valid");
    let analytic = Primitive::Cylinder {
        frame: frame_z(0.0),
        radius: r,
        length: l,
        side: Side::Inside,
        ends: [End::Free; 2],
    };
    let mut rng = Rng(0xBEEF + around as u64);
    let pts: Vec<Vector3<f64>> = (0..n)
        .map(|_| {
            let a = rng.range(0.0, std::f64::consts::TAU);
            let rho = rng.range(0.09, 0.0995);
            Vector3::new(rho * a.cos(), rho * a.sin(), rng.range(0.05, 0.3))
        })
        .collect();
    let mut ts = Vec::new();
    let (worst, wall) = timed(|| {
        let mut worst = 0.0f64;
        for p in &pts {
            ts.clear();
            mesh.touches(p, 0.02, &mut ts);
            let d_mesh = ts.iter().map(|t| t.distance).fold(f64::INFINITY, f64::min);
            let d = analytic.touch(p).expect("inside").distance;
            worst = worst.max((d_mesh - d).abs());
        }
        worst
    });
    let sag = tessellate::cylinder_sagitta(r, around);
    // The facets lie inside the circle by at most the sagitta: the mesh
    // distance differs from the analytic one by at most that (plus rounding).
    out.push(
        Quantity::absolute(
            "wall-queries",
            format!("mesh_cylinder/around{around}/distance_error_m"),
            0.0,
            worst,
            sag * (1.0 + 1e-9) + 1e-15,
            wall,
        )
        .param("triangles", mesh.len())
        .param("sagitta_m", sag)
        .param("query_s", wall / n as f64),
    );
}

fn raster(out: &mut Vec<Quantity>, samples: usize) {
    // The draft tube (square rims) rasterised on 2 mm cells over its bounds.
    let mut set = WallSet::new();
    set.push(Wall::primitive(draft_tube(Rim::Square)).expect("valid"));
    let (ri, ro, z0, l) = TUBE;
    let h = 2e-3;
    let exact = std::f64::consts::PI * (ro * ro - ri * ri) * l;
    let (vol, wall) = timed(|| {
        let n = (2.0 * ro / h).ceil() as i64 + 2;
        let mut vol = 0.0;
        // Cells in one quadrant ring band only (symmetry would do, but keep
        // it plain): x, y in [-ro - h, ro + h], z over the tube.
        for i in -n / 2 - 1..=n / 2 {
            for j in -n / 2 - 1..=n / 2 {
                let (x0, y0) = (i as f64 * h, j as f64 * h);
                let rmin = ((x0.max(-x0 - h).max(0.0)).powi(2)
                    + (y0.max(-y0 - h).max(0.0)).powi(2))
                .sqrt();
                let rmax = ((x0.abs().max((x0 + h).abs())).powi(2)
                    + (y0.abs().max((y0 + h).abs())).powi(2))
                .sqrt();
                if rmax < ri || rmin > ro {
                    continue;
                }
                let lo = Vector3::new(x0, y0, z0);
                let hi = Vector3::new(x0 + h, y0 + h, z0 + l);
                let f = cell_fractions(&set, &lo, &hi, samples);
                vol += f.solid * h * h * l;
            }
        }
        vol
    });
    // Tolerance: 1 % at 8 samples per direction (the ring is 1 cell wide:
    // errors of order 1/n per cut cell, partly cancelling).
    out.push(
        Quantity::new(
            "wall-queries",
            format!("raster_tube_volume/samples{samples}"),
            exact,
            vol,
            if samples >= 8 { 1e-2 } else { 5e-2 },
            wall,
        )
        .param("cell_m", h)
        .param("samples_per_direction", samples),
    );
}

fn queries(opts: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    let n = if opts.quick { 2_000 } else { 20_000 };
    primitives(&mut out, n);
    mesh_vs_analytic(&mut out, 64, n / 4);
    raster(&mut out, 8);
    out
}

fn queries_sweep(_: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for around in [16, 32, 64, 128, 256, 512] {
        mesh_vs_analytic(&mut out, around, 2_000);
    }
    for s in [2, 4, 8, 16] {
        raster(&mut out, s);
    }
    out
}

fn leak(opts: &Options) -> Vec<Quantity> {
    const C: &str = "wall-leak";
    let (rv, hv) = (0.1, 0.35);
    let (ri, ro, z0, l) = TUBE;
    let r = 1.5e-3;
    let n = if opts.quick { 2_000 } else { 10_000 };
    let steps = if opts.quick { 2_500 } else { 5_000 };
    let dt = 2e-6;
    let mut set = WallSet::new();
    set.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .expect("valid"),
    );
    set.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::new(0.0, 0.0, hv),
            normal: -Vector3::z(),
        })
        .expect("valid"),
    );
    set.push(
        Wall::primitive(Primitive::Cylinder {
            frame: frame_z(0.0),
            radius: rv,
            length: hv,
            side: Side::Inside,
            ends: [End::Free; 2],
        })
        .expect("valid"),
    );
    set.push(Wall::primitive(draft_tube(Rim::Rounded)).expect("valid"));
    let mat = granflow_contact::paper::material();
    let sphere = Sphere::new(r, 1500.0, mat).expect("paper particle");
    let pair = PairProperties::particle_wall(&sphere, &WallMaterial::Rigid);
    let spec = ContactSpec {
        tangential: TangentialModel::Frictionless,
        ..ContactSpec::hertz_mindlin(1.0, 0.0)
    };
    let model = ContactModel::new(spec).expect("valid");
    let hertz = hertz_impact(&pair, 11.0).expect("v > 0").max_overlap;
    let m = sphere.mass();
    // Start: a third near the draft tube (bore, outside, rims), a third near
    // the chamber wall and plates, a third anywhere; 11 m/s, random direction.
    let mut rng = Rng(0x1EAF);
    let mut pos = Vec::with_capacity(n);
    while pos.len() < n {
        let k = pos.len() % 3;
        let a = rng.range(0.0, std::f64::consts::TAU);
        let (rho, z) = match k {
            0 => (
                rng.range(ri - 0.006, ro + 0.006),
                rng.range(z0 - 0.006, z0 + l + 0.006),
            ),
            1 => (
                if rng.next() < 0.5 {
                    rng.range(rv - 0.008, rv)
                } else {
                    rng.range(0.0, rv)
                },
                if rng.next() < 0.5 {
                    rng.range(0.0, 0.008)
                } else {
                    rng.range(hv - 0.008, hv)
                },
            ),
            _ => (rng.range(0.0, rv), rng.range(0.0, hv)),
        };
        let p = Vector3::new(rho * a.cos(), rho * a.sin(), z);
        let mut cs = Vec::new();
        set.contacts(&p, r * 1.01, &mut cs);
        let outside = rho > rv - r || z < r || z > hv - r;
        if cs.is_empty() && !outside && !set.walls()[3].solid_at(&p) {
            pos.push(p);
        }
    }
    let mut vel: Vec<Vector3<f64>> = (0..n).map(|_| rng.direction() * 11.0).collect();
    let mut force = vec![Vector3::zeros(); n];
    let ((max_overlap, leaked_ever, contacts), wall) = timed(|| {
        let mut cs = Vec::new();
        let mut max_overlap = 0.0f64;
        let mut leaked = vec![false; n];
        let mut contacts = 0usize;
        let mut hist = ContactHistory::default();
        for _ in 0..steps {
            for i in 0..n {
                vel[i] += force[i] * (0.5 * dt / m);
                pos[i] += vel[i] * dt;
                cs.clear();
                set.contacts(&pos[i], r, &mut cs);
                let mut f = Vector3::zeros();
                for (_, c) in &cs {
                    contacts += 1;
                    max_overlap = max_overlap.max(c.overlap);
                    let motion = SphereMotion {
                        position: pos[i],
                        velocity: vel[i],
                        omega: Vector3::zeros(),
                        radius: r,
                    };
                    let kin = ContactKinematics::sphere_wall(
                        &motion,
                        c.normal,
                        c.overlap,
                        c.wall_velocity,
                    );
                    f += model.evaluate(&pair, &kin, &mut hist, dt).force;
                    if c.overlap > r {
                        leaked[i] = true;
                    }
                }
                force[i] = f;
                vel[i] += force[i] * (0.5 * dt / m);
                let p = pos[i];
                let rho = (p.x * p.x + p.y * p.y).sqrt();
                if rho > rv || p.z < 0.0 || p.z > hv || set.walls()[3].solid_at(&p) {
                    leaked[i] = true;
                }
            }
        }
        (max_overlap, leaked.iter().filter(|x| **x).count(), contacts)
    });
    vec![
        Quantity::absolute(C, "leaked_particles", 0.0, leaked_ever as f64, 0.0, wall)
            .param("particles", n)
            .param("steps", steps)
            .param("dt", dt)
            .param("wall_contact_evaluations", contacts),
        // The largest overlap of an elastic wall impact is Hertz's at the
        // normal speed, at most 11 m/s: 0.5 % above covers the step's error
        // (19 steps per contact), and a near-head-on impact among 10,000
        // random directions gets within 5 % of it.
        Quantity::new(
            C,
            "max_overlap_over_hertz_11ms",
            1.0,
            max_overlap / hertz,
            5e-2,
            wall,
        )
        .param("hertz_max_overlap_m", hertz)
        .param("max_overlap_m", max_overlap),
        Quantity::absolute(
            C,
            "max_overlap_excess_over_hertz",
            0.0,
            (max_overlap / hertz - 1.0).max(0.0),
            5e-3,
            wall,
        ),
    ]
}
