//! Property tests of the contact laws (proptest).

use granflow_contact::impact::{ImpactSetup, Scheme, Target, simulate_impact};
use granflow_contact::*;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = Vector3<f64>> {
    vec3(1.0)
        .prop_filter("non-degenerate", |v| v.norm() > 1e-3)
        .prop_map(|v| v.normalize())
}

fn sphere() -> impl Strategy<Value = Sphere> {
    (1e-4..1e-2f64, 500.0..8000.0f64, 1e7..1e11f64, -0.5..0.49f64)
        .prop_map(|(r, rho, e, nu)| Sphere::new(r, rho, Material::new(e, nu).unwrap()).unwrap())
}

fn rolling() -> impl Strategy<Value = RollingModel> {
    prop_oneof![
        Just(RollingModel::None),
        (0.0..0.5f64).prop_map(|c| RollingModel::ConstantTorque { coefficient: c }),
        (0.0..0.5f64, 0.0..1.0f64).prop_map(|(c, z)| RollingModel::Epsd {
            coefficient: c,
            damping_ratio: z
        }),
    ]
}

fn model() -> impl Strategy<Value = ContactModel> {
    (
        0.05..=1.0f64,
        0.0..1.0f64,
        rolling(),
        any::<bool>(),
        prop_oneof![
            Just(NormalModel::Hertz),
            (1e3..1e7f64).prop_map(|k| NormalModel::Linear { stiffness: k })
        ],
        prop_oneof![
            Just(DampingMapping::Tsuji),
            Just(DampingMapping::NoAttraction)
        ],
    )
        .prop_map(|(e, mu, rolling, td, normal, mapping)| {
            let tangential = match normal {
                NormalModel::Hertz => TangentialModel::MindlinNoSlip,
                NormalModel::Linear { stiffness } => TangentialModel::Linear {
                    stiffness: 0.3 * stiffness,
                },
            };
            ContactModel::new(ContactSpec {
                normal,
                tangential,
                rolling,
                restitution: e,
                mapping,
                friction: mu,
                tangential_damping: td,
                damping_quadrature: DampingQuadrature::StepAveraged,
            })
            .unwrap()
        })
}

fn kin(delta: f64) -> impl Strategy<Value = ContactKinematics> {
    (unit(), vec3(5.0), vec3(100.0)).prop_map(move |(n, v, w)| ContactKinematics {
        normal: n,
        overlap: delta,
        velocity: v,
        omega_rel: w,
    })
}

proptest! {
    #[test]
    fn zero_force_without_overlap(m in model(), a in sphere(), b in sphere(), k in kin(0.0),
                                  gap in 0.0..1e-3f64) {
        // Apart (or just touching) and not approaching: no force at all. (An
        // approaching pair that will touch within half a step gets the onset
        // damping impulse, by design: see DampingQuadrature.)
        let pair = PairProperties::particle_particle(&a, &b);
        let mut k = k;
        k.overlap = -gap;
        let vn = k.velocity.dot(&k.normal);
        if vn < 0.0 { k.velocity -= k.normal * (2.0 * vn); }
        let mut h = ContactHistory { tangential: Vector3::new(1e-6, 0.0, 0.0), ..Default::default() };
        let f = m.evaluate(&pair, &k, &mut h, 1e-6);
        prop_assert_eq!(f, ContactForce::default());
        prop_assert_eq!(h, ContactHistory::default());
        // And with dt = 0 (a static evaluation) even when approaching.
        k.velocity -= k.normal * 1.0;
        prop_assert_eq!(m.evaluate(&pair, &k, &mut h, 0.0), ContactForce::default());
    }

    #[test]
    fn elastic_force_continuous_and_vanishing(a in sphere(), b in sphere(), d in 1e-9..1e-4f64) {
        let pair = PairProperties::particle_particle(&a, &b);
        let f = |x: f64| Hertz.elastic(&pair, x).force;
        // Relative change of F over a relative change 1e-9 of delta is
        // 1.5e-9 (dF/F = 1.5 d delta/delta); 1e-8 leaves room for rounding.
        prop_assert!((f(d * (1.0 + 1e-9)) - f(d)).abs() <= 1e-8 * f(d));
        // F(delta) -> 0 as delta -> 0, like delta^1.5.
        prop_assert!(f(d * 1e-6) <= f(d) * 1.01e-9);
    }

    #[test]
    fn never_attractive_and_coulomb_bound(m in model(), a in sphere(), b in sphere(),
                                          ks in prop::collection::vec(kin(0.0), 1..20),
                                          deltas in prop::collection::vec(-1e-6..1e-4f64, 20)) {
        let pair = PairProperties::particle_particle(&a, &b);
        let mut h = ContactHistory::default();
        for (k, d) in ks.iter().zip(&deltas) {
            let mut k = *k;
            k.overlap = *d * a.radius().min(b.radius()) * 10.0;
            let f = m.evaluate(&pair, &k, &mut h, 1e-6);
            prop_assert!(f.normal_force >= 0.0);
            prop_assert!(f.force.dot(&k.normal) >= -1e-12 * f.force.norm());
            let ft = f.force - k.normal * f.force.dot(&k.normal);
            // Coulomb: |F_t| <= mu F_n, to rounding (1e-12 relative), and
            // to the rounding of the projection that recovers F_t from the
            // total force here (a few ulps of |F|: with mu = 0 the kernel's
            // tangential force is exactly zero, but the projection of the
            // normal force leaves about 1e-16 |F|; 1e-15 |F| bounds it).
            prop_assert!(
                ft.norm()
                    <= m.spec().friction * f.normal_force * (1.0 + 1e-12)
                        + 1e-15 * f.force.norm()
                        + 1e-300
            );
            // The history stays in the tangent plane.
            prop_assert!(h.tangential.dot(&k.normal).abs() <= 1e-12 * h.tangential.norm() + 1e-300);
            prop_assert!(f.force.iter().all(|x| x.is_finite()));
        }
    }

    #[test]
    fn symmetric_under_swap(m in model(), a in sphere(), b in sphere(),
                            xa in vec3(1e-3), dir in unit(), va in vec3(3.0), vb in vec3(3.0),
                            wa in vec3(50.0), wb in vec3(50.0), depth in 1e-4..0.05f64,
                            xi in vec3(1e-6)) {
        let dist = (a.radius() + b.radius()) * (1.0 - depth);
        let ma = SphereMotion { position: xa, velocity: va, omega: wa, radius: a.radius() };
        let mb = SphereMotion { position: xa - dir * dist, velocity: vb, omega: wb, radius: b.radius() };
        let kab = ContactKinematics::sphere_sphere(&ma, &mb).unwrap();
        let kba = ContactKinematics::sphere_sphere(&mb, &ma).unwrap();
        let pab = PairProperties::particle_particle(&a, &b);
        let pba = PairProperties::particle_particle(&b, &a);
        let mut hab = ContactHistory { tangential: xi, rolling: Vector3::zeros() };
        let mut hba = ContactHistory { tangential: -xi, rolling: Vector3::zeros() };
        let fab = m.evaluate(&pab, &kab, &mut hab, 1e-6);
        let fba = m.evaluate(&pba, &kba, &mut hba, 1e-6);
        let scale = fab.force.norm() + 1e-300;
        prop_assert!((fab.force + fba.force).norm() <= 1e-9 * scale);
        let tscale = fab.torque_a.norm() + fab.torque_b.norm() + 1e-300;
        prop_assert!((fab.torque_a - fba.torque_b).norm() <= 1e-9 * tscale);
        prop_assert!((fab.torque_b - fba.torque_a).norm() <= 1e-9 * tscale);
        prop_assert!((hab.tangential + hba.tangential).norm() <= 1e-9 * (hab.tangential.norm() + 1e-300));
    }

    #[test]
    fn invariant_under_rigid_rotation(m in model(), a in sphere(), b in sphere(), k in kin(0.0),
                                      depth in 1e-5..0.05f64, axis in unit(), angle in -3.0..3.0f64,
                                      xi in vec3(1e-6), mr in vec3(1e-6)) {
        let pair = PairProperties::particle_particle(&a, &b);
        let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let mut k = k;
        k.overlap = depth * a.radius().min(b.radius());
        let kr = ContactKinematics {
            normal: rot * k.normal, overlap: k.overlap,
            velocity: rot * k.velocity, omega_rel: rot * k.omega_rel,
        };
        let mut h = ContactHistory { tangential: xi, rolling: mr };
        let mut hr = ContactHistory { tangential: rot * xi, rolling: rot * mr };
        let f = m.evaluate(&pair, &k, &mut h, 1e-6);
        let fr = m.evaluate(&pair, &kr, &mut hr, 1e-6);
        prop_assert!((rot * f.force - fr.force).norm() <= 1e-9 * (f.force.norm() + 1e-300));
        let ts = f.torque_a.norm() + 1e-300;
        prop_assert!((rot * f.torque_a - fr.torque_a).norm() <= 1e-9 * ts);
        prop_assert!((rot * h.tangential - hr.tangential).norm() <= 1e-9 * (h.tangential.norm() + 1e-300));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn impact_never_gains_energy(m in model(), a in sphere(), b in sphere(), wall in any::<bool>(),
                                 v in 0.05..11.0f64, angle in 0.0..1.5f64, w in vec3(200.0),
                                 phase in 0.0..1.0f64) {
        let target = if wall { Target::Wall(WallMaterial::Rigid) } else { Target::Sphere(b) };
        let pair = match target {
            Target::Wall(w) => PairProperties::particle_wall(&a, &w),
            Target::Sphere(s) => PairProperties::particle_particle(&a, &s),
        };
        let tc = match m.spec().normal {
            NormalModel::Hertz => hertz_impact(&pair, v * angle.cos()).unwrap().duration,
            // Half period of the undamped linear oscillator.
            NormalModel::Linear { stiffness } => std::f64::consts::PI * (pair.m_eff / stiffness).sqrt(),
        };
        let dt = tc / 60.0;
        let run = simulate_impact(&m, &ImpactSetup {
            a, b: target,
            velocity_a: Vector3::new(v * angle.sin(), 0.0, -v * angle.cos()),
            omega_a: w, velocity_b: Vector3::zeros(), omega_b: Vector3::zeros(),
            dt, phase: phase.min(0.999), scheme: Scheme::Predicted,
        });
        // A set-up the harness refuses is not a case (proptest counts the
        // rejections and fails if most are: the test cannot pass vacuously).
        prop_assume!(run.is_ok(), "refused: {:?}", run.as_ref().err());
        let out = run.unwrap();
        // Kinetic energy (translation + rotation) never grows; 1e-9 relative
        // allows for rounding over some hundred steps.
        prop_assert!(out.energy_after <= out.energy_before * (1.0 + 1e-9),
            "{} > {}", out.energy_after, out.energy_before);
    }
}

#[test]
fn damped_sliding_creates_no_energy() {
    // Found by `impact_never_gains_energy`: a 9 mm sphere spinning into a
    // 0.1 mm one with a damped linear tangential spring gained 4 % of the
    // relative kinetic energy when the Coulomb reset stretched the spring to
    // the limit (turning damping into stored elastic energy). It must lose
    // energy at every step size.
    let spec = ContactSpec {
        normal: NormalModel::Linear {
            stiffness: 5.238_546_484_755_428_5e6,
        },
        tangential: TangentialModel::Linear {
            stiffness: 1.571_563_945_426_628_5e6,
        },
        rolling: RollingModel::None,
        restitution: 0.975_357_535_041_715_3,
        mapping: DampingMapping::Tsuji,
        friction: 0.731_941_484_322_783_6,
        tangential_damping: true,
        damping_quadrature: DampingQuadrature::StepAveraged,
    };
    let m = ContactModel::new(spec).unwrap();
    let mat = Material::new(1e7, 0.0).unwrap();
    let a = Sphere::new(0.009_037_390_093_875_542, 500.0, mat).unwrap();
    let b = Sphere::new(0.0001, 500.0, mat).unwrap();
    let pair = PairProperties::particle_particle(&a, &b);
    let (v, ang) = (10.496_085_140_568_198_f64, 1.163_489_206_612_218_9_f64);
    let tc = std::f64::consts::PI * (pair.m_eff / 5.238_546_484_755_428_5e6_f64).sqrt();
    for k in [60.0, 240.0, 960.0] {
        let o = simulate_impact(
            &m,
            &ImpactSetup {
                a,
                b: Target::Sphere(b),
                velocity_a: Vector3::new(v * ang.sin(), 0.0, -v * ang.cos()),
                omega_a: Vector3::new(0.0, 99.0, 0.0),
                velocity_b: Vector3::zeros(),
                omega_b: Vector3::zeros(),
                dt: tc / k,
                phase: 0.0,
                scheme: Scheme::Predicted,
            },
        )
        .unwrap();
        assert!(
            o.energy_after < o.energy_before,
            "{k} steps per contact: {} -> {}",
            o.energy_before,
            o.energy_after
        );
    }
}
