//! Verification of `granflow-drag`.
//!
//! - `drag-laws`: every law on a grid of (eps, slip) against
//!   `crates/drag/tests/data/drag_reference.csv`, written by
//!   `reference_drag.py` there: a separate Python implementation from the
//!   published formulas in the form MFIX's `model/drag_gs.f` evaluates them
//!   (Model A), not from this crate's code.
//! - `ergun-limit`: Gidaspow below eps = 0.8 against Ergun's packed-bed
//!   pressure drop, to round-off.
//! - `u-mf`: the paper's particles in air at 75 deg C: u_mf from Wen-Yu's
//!   correlation and from the Gidaspow law, and the paper's ratios.
//! - `terminal-velocity`: a single particle in air at 75 deg C.

use granflow_drag::correlations::{self, Suspension};
use granflow_drag::{DragLaw, SingleSphere, Slip};
use granflow_psychro::{Psychrometrics, properties};

use super::{Case, Options, Quantity, timed};

const REFERENCE: &str = include_str!("../../drag/tests/data/drag_reference.csv");

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "drag-laws",
            description: "eight drag laws on an (eps, slip) grid against an independent Python evaluation of the published formulas (MFIX Model A form)",
            run: laws,
            sweep: None,
        },
        Case {
            name: "ergun-limit",
            description: "Gidaspow below eps = 0.8 reproduces Ergun's fixed-bed pressure drop to round-off",
            run: ergun_limit,
            sweep: None,
        },
        Case {
            name: "u-mf",
            description: "paper's particles in 75 C air: u_mf from Wen-Yu's correlation and from the law; the paper's ratios 3.7, 10, 5.1",
            run: u_mf,
            sweep: None,
        },
        Case {
            name: "terminal-velocity",
            description: "single paper particle in 75 C air: terminal velocity against the Newton-regime closed form and the paper's 11.5 m/s",
            run: terminal,
            sweep: None,
        },
    ]
}

/// The paper's particles in dry air at 75 deg C and 1 atm, properties from
/// granflow-psychro.
pub(crate) fn paper_suspension() -> Suspension {
    let t = 348.15;
    let air = Psychrometrics::new(101_325.0).expect("1 atm");
    Suspension {
        diameter: 3e-3,
        particle_density: 1500.0,
        gas_density: air.density(t, 0.0).expect("in range"),
        viscosity: properties::air_viscosity(t).expect("in range"),
        gravity: 9.81,
    }
}

fn law_by_name(name: &str) -> Option<DragLaw> {
    DragLaw::ALL.into_iter().find(|l| l.name() == name)
}

fn laws(opts: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for line in REFERENCE
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .enumerate()
    {
        let (i, l) = line;
        if opts.quick && i % 7 != 0 {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        let Some(law) = law_by_name(f[0]) else {
            continue;
        };
        let n = |k: usize| f[k].parse::<f64>().unwrap_or(f64::NAN);
        let s = Slip {
            eps: n(1),
            slip: n(2),
            diameter: n(3),
            density: n(4),
            viscosity: n(5),
        };
        let (beta, wall) = timed(|| law.beta(&s));
        // 1e-12: the same formulas in two languages; what differs is the
        // order of floating-point operations (a few ulp, amplified by
        // powers like eps^-2.65).
        out.push(
            Quantity::new(
                "drag-laws",
                format!("beta/{}/eps{}/slip{}", f[0], f[1], f[2]),
                n(6),
                beta,
                1e-12,
                wall,
            )
            .param("law", f[0])
            .param("eps", s.eps)
            .param("slip", s.slip)
            .param("re_superficial", s.reynolds_superficial()),
        );
    }
    out
}

fn ergun_limit(_: &Options) -> Vec<Quantity> {
    let s = paper_suspension();
    let mut out = Vec::new();
    for eps in [0.36, 0.4, 0.45, 0.5, 0.6, 0.7, 0.79] {
        for u in [0.01, 0.1, 1.0, 4.0] {
            // Fixed bed, Model A, steady: -eps dp/dz = beta s with the
            // interstitial slip s = U / eps, so dp/dz = beta U / eps^2.
            let slip = Slip {
                eps,
                slip: u / eps,
                diameter: s.diameter,
                density: s.gas_density,
                viscosity: s.viscosity,
            };
            let (dpdz, wall) = timed(|| DragLaw::Gidaspow.beta(&slip) * u / (eps * eps));
            let reference = correlations::ergun_pressure_gradient(&s, eps, u);
            // Round-off: 1e-14 relative.
            out.push(
                Quantity::new(
                    "ergun-limit",
                    format!("pressure_gradient/eps{eps}/U{u}"),
                    reference,
                    dpdz,
                    1e-14,
                    wall,
                )
                .param("eps", eps)
                .param("superficial_velocity", u),
            );
        }
    }
    out
}

fn u_mf(_: &Options) -> Vec<Quantity> {
    const C: &str = "u-mf";
    let s = paper_suspension();
    let mut out = Vec::new();
    let (wy, wall) = timed(|| correlations::minimum_fluidization_wen_yu(&s).expect("valid"));
    // paper-parameters.toml: u_mf_wen_yu = 1.12 m/s (derived for 3 mm,
    // 1500 kg/m3, air at 75 C, 1 atm); 1 %: its three digits.
    out.push(
        Quantity::new(C, "u_mf_wen_yu", 1.12, wy, 1e-2, wall)
            .param("archimedes", s.archimedes())
            .param("gas_density", s.gas_density)
            .param("viscosity", s.viscosity),
    );
    // From the law at eps_mf = 0.4 (random loose packing of 3 mm spheres):
    // against the closed-form root of Ergun's quadratic
    // 1.75 rho U^2 / (eps^3 d) + 150 mu phi U / (eps^3 d^2) = (rho_p - rho_g) g.
    for eps_mf in [0.4, 0.45] {
        let (u, wall) = timed(|| {
            correlations::minimum_fluidization_from_law(DragLaw::Gidaspow, &s, eps_mf)
                .expect("valid")
        });
        let e3 = eps_mf * eps_mf * eps_mf;
        let a = 1.75 * s.gas_density / (e3 * s.diameter);
        let b = 150.0 * s.viscosity * (1.0 - eps_mf) / (e3 * s.diameter * s.diameter);
        let c = -(s.particle_density - s.gas_density) * s.gravity;
        let closed = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        // Bisection to 1e-14; 1e-12 allows for the quadratic's rounding.
        out.push(
            Quantity::new(
                C,
                format!("u_mf_gidaspow/eps_mf{eps_mf}"),
                closed,
                u,
                1e-12,
                wall,
            )
            .param("eps_mf", eps_mf),
        );
    }
    // The paper's ratios (Table 1): 4 m/s = 3.7 u_mf, 11 m/s = 10 u_mf,
    // 5.5 m/s = 5.1 u_mf, against Wen-Yu's u_mf. 5 %: the paper states two
    // digits and neither its air properties nor its u_mf.
    for (v, ratio, name) in [
        (4.0, 3.7, "annulus"),
        (11.0, 10.0, "draft_tube"),
        (5.5, 5.1, "top_spray"),
    ] {
        out.push(
            Quantity::new(
                C,
                format!("velocity_over_u_mf/{name}"),
                ratio,
                v / wy,
                5e-2,
                0.0,
            )
            .param("velocity", v)
            .param("u_mf", wy),
        );
    }
    out
}

fn terminal(_: &Options) -> Vec<Quantity> {
    const C: &str = "terminal-velocity";
    let s = paper_suspension();
    let mut out = Vec::new();
    let (u, wall) = timed(|| {
        correlations::terminal_velocity(SingleSphere::SchillerNaumann, &s).expect("valid")
    });
    // Newton regime (Re > 1000, C_d = 0.44): u_t = sqrt(4 g d (rho_p - rho_g) / (3 * 0.44 rho_g)).
    let newton = (4.0 * s.gravity * s.diameter * (s.particle_density - s.gas_density)
        / (3.0 * 0.44 * s.gas_density))
        .sqrt();
    let re = s.gas_density * u * s.diameter / s.viscosity;
    out.push(
        Quantity::new(
            C,
            "u_t_schiller_naumann/newton_closed_form",
            newton,
            u,
            1e-12,
            wall,
        )
        .param("reynolds", re),
    );
    // paper-parameters.toml: terminal_velocity = 11.5 m/s (derived,
    // Schiller-Naumann); 1 %: its three digits.
    out.push(Quantity::new(
        C,
        "u_t_schiller_naumann/paper",
        11.5,
        u,
        1e-2,
        wall,
    ));
    // Brown-Lawler against its own force balance solved by a separate
    // fixed-point iteration u = sqrt(4 g d drho / (3 C_d(Re(u)) rho_g)).
    let (bl, wall) =
        timed(|| correlations::terminal_velocity(SingleSphere::BrownLawler, &s).expect("valid"));
    let mut fp = newton;
    for _ in 0..200 {
        let re = s.gas_density * fp * s.diameter / s.viscosity;
        fp = (4.0 * s.gravity * s.diameter * (s.particle_density - s.gas_density)
            / (3.0 * SingleSphere::BrownLawler.cd(re) * s.gas_density))
            .sqrt();
    }
    out.push(Quantity::new(
        C,
        "u_t_brown_lawler/fixed_point",
        fp,
        bl,
        1e-12,
        wall,
    ));
    // Stokes limit: a 20 um particle, Re ~ 0.03; Schiller-Naumann differs
    // from Stokes by 0.15 Re^0.687 (about 1.4 %): tolerance 2 %.
    let small = Suspension {
        diameter: 20e-6,
        ..s
    };
    let (u, wall) = timed(|| {
        correlations::terminal_velocity(SingleSphere::SchillerNaumann, &small).expect("valid")
    });
    let stokes =
        (small.particle_density - small.gas_density) * small.gravity * small.diameter.powi(2)
            / (18.0 * small.viscosity);
    out.push(Quantity::new(C, "u_t_20um/stokes", stokes, u, 2e-2, wall));
    out
}
