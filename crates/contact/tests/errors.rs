//! Bad input gives typed errors naming the parameter and the value.

use granflow_contact::*;

fn name_of(e: ContactError) -> &'static str {
    match e {
        ContactError::InvalidParameter { name, .. } => name,
        ContactError::NoDampingForRestitution { .. } => "restitution",
    }
}

#[test]
fn bad_materials_and_spheres() {
    let ok = Material::new(1e9, 0.3).unwrap();
    for (r, name) in [
        (Material::new(-1.0, 0.3).map(|_| ()), "youngs_modulus"),
        (Material::new(0.0, 0.3).map(|_| ()), "youngs_modulus"),
        (Material::new(f64::NAN, 0.3).map(|_| ()), "youngs_modulus"),
        (Material::new(1e9, 0.5).map(|_| ()), "poisson_ratio"),
        (Material::new(1e9, -1.0).map(|_| ()), "poisson_ratio"),
        (
            Material::from_shear_modulus(-1e8, 0.25).map(|_| ()),
            "shear_modulus",
        ),
        (Sphere::new(0.0, 1000.0, ok).map(|_| ()), "radius"),
        (Sphere::new(-1e-3, 1000.0, ok).map(|_| ()), "radius"),
        (Sphere::new(1e-3, 0.0, ok).map(|_| ()), "density"),
        (Sphere::new(1e-3, f64::INFINITY, ok).map(|_| ()), "density"),
    ] {
        assert_eq!(name_of(r.unwrap_err()), name);
    }
}

#[test]
fn bad_models() {
    let base = ContactSpec::hertz_mindlin(0.8, 0.1);
    let cases = [
        (
            ContactSpec {
                restitution: 0.0,
                ..base
            },
            "restitution",
        ),
        (
            ContactSpec {
                restitution: 1.01,
                ..base
            },
            "restitution",
        ),
        (
            ContactSpec {
                restitution: f64::NAN,
                ..base
            },
            "restitution",
        ),
        (
            ContactSpec {
                friction: -0.1,
                ..base
            },
            "friction",
        ),
        (
            ContactSpec {
                normal: NormalModel::Linear { stiffness: -1.0 },
                ..base
            },
            "normal.stiffness",
        ),
        (
            ContactSpec {
                rolling: RollingModel::Epsd {
                    coefficient: 0.1,
                    damping_ratio: -1.0,
                },
                ..base
            },
            "rolling.damping_ratio",
        ),
    ];
    for (spec, name) in cases {
        let e = ContactModel::new(spec).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
        assert_eq!(name_of(e), name);
    }
}

#[test]
fn error_message_names_value() {
    let e = Material::new(1e9, 0.7).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid poisson_ratio = 0.7: must be in (-1, 0.5)"
    );
}
