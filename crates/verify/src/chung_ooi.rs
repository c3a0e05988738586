//! `chung-ooi-2011`: the eight benchmark tests of Chung & Ooi, "Benchmark
//! tests for verifying discrete element modelling codes at particle impact
//! level", Granular Matter 13 (2011) 643-656, with the parameters and
//! closed-form values of `shared/reference/chung_ooi_2011.md` (shipped as
//! `crates/verify/data/chung_ooi_2011.md`).
//!
//! - Tests 1-3: peak force, peak overlap and duration against the published
//!   closed-form table, tolerance 1 % (the issue's); test 3's e_out against
//!   e_in, tolerance 1 %.
//! - Tests 4-8, gross sliding (the contact slides throughout): final
//!   velocities and spins against the rigid-body impulse solution
//!   (normal impulse `m* (1 + e) v_n`, tangential impulse `mu` times it,
//!   opposing the initial slip), tolerance 1 %. A point is in gross sliding
//!   when the initial slip speed exceeds 1.05 times the slip the friction
//!   impulse can remove, `mu J_n (1/m_a + R_a^2/I_a + 1/m_b + R_b^2/I_b)`; the
//!   5 % margin keeps out points where the last instants of sticking, set by
//!   the tangential compliance, move the result.
//! - Tests 4-8, partial slip (below that threshold, where Mindlin's compliance
//!   decides): NOT checked against Maw, Barber & Fawcett (1976); their theory
//!   is not implemented here. Test 4 (alumina, every angle) is checked against
//!   LIGGGHTS 3.8, an independent implementation of the same Hertz-Mindlin
//!   (Tsuji) model (`crates/verify/data/liggghts_chung_ooi_test4.csv`, from
//!   `benches/peers/liggghts_chung_ooi_test4.sh`), within 1 % of the
//!   friction-impulse scale `mu (1 + e) v_n`; the partial-slip points of all
//!   tests are also checked for time-step convergence (the same model at
//!   dt/16 as reference, tolerance 0.01 of that scale), which checks the
//!   integration, not the model.

use granflow_contact::impact::{ImpactOutcome, ImpactSetup, Scheme, Target};
use granflow_contact::{
    ContactModel, ContactSpec, Material, PairProperties, Sphere, WallMaterial, hertz_impact,
};
use granflow_dem::impact::engine_impact;
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

const NAME: &str = "chung-ooi-2011";

pub fn case() -> Case {
    Case {
        name: NAME,
        description: "Chung & Ooi (2011) impact benchmarks 1-8: closed-form Hertz, e_out(e_in), oblique and spinning impacts",
        run,
        sweep: None,
    }
}

fn material(e: f64, nu: f64) -> Material {
    Material::new(e, nu).expect("benchmark material is valid")
}

fn sphere(r: f64, e: f64, nu: f64, rho: f64) -> Sphere {
    Sphere::new(r, rho, material(e, nu)).expect("benchmark sphere is valid")
}

fn model(e: f64, mu: f64) -> ContactModel {
    ContactModel::new(ContactSpec::hertz_mindlin(e, mu)).expect("benchmark model is valid")
}

fn pair(a: &Sphere, b: &Target) -> PairProperties {
    match b {
        Target::Wall(w) => PairProperties::particle_wall(a, w),
        Target::Sphere(s) => PairProperties::particle_particle(a, s),
    }
}

struct Shot {
    a: Sphere,
    b: Target,
    va: Vector3<f64>,
    wa: Vector3<f64>,
    vb: Vector3<f64>,
    wb: Vector3<f64>,
}

impl Shot {
    fn approach(&self) -> f64 {
        -(self.va - self.vb).z
    }
    /// A step resolving the contact with `n` steps (from Hertz's duration).
    fn dt(&self, n: f64) -> f64 {
        let hz = hertz_impact(&pair(&self.a, &self.b), self.approach()).expect("approach > 0");
        hz.duration / n
    }
    fn run(&self, model: &ContactModel, dt: f64) -> ImpactOutcome {
        self.run_at(model, dt, 0.5)
    }

    /// As [`Shot::run`] with contact beginning `phase` into the first step.
    fn run_at(&self, model: &ContactModel, dt: f64, phase: f64) -> ImpactOutcome {
        engine_impact(
            model,
            &ImpactSetup {
                a: self.a,
                b: self.b,
                velocity_a: self.va,
                omega_a: self.wa,
                velocity_b: self.vb,
                omega_b: self.wb,
                dt,
                phase,
                scheme: Scheme::Predicted,
            },
        )
        .expect("valid benchmark impact")
    }

    /// Rigid-body gross-sliding outcome, or `None` if the slip would stop
    /// (within the 5 % margin) before separation.
    fn rigid_sliding(&self, e: f64, mu: f64) -> Option<[Vector3<f64>; 4]> {
        let n = Vector3::z();
        let ra = self.a.radius();
        let (ma, ia) = (self.a.mass(), self.a.moment_of_inertia());
        let (rb, inv_mb, inv_ib) = match self.b {
            Target::Wall(_) => (0.0, 0.0, 0.0),
            Target::Sphere(s) => (s.radius(), 1.0 / s.mass(), 1.0 / s.moment_of_inertia()),
        };
        let m_eff = 1.0 / (1.0 / ma + inv_mb);
        let jn = m_eff * (1.0 + e) * self.approach();
        let vc = self.va - self.vb - (self.wa * ra + self.wb * rb).cross(&n);
        let vct = vc - n * vc.dot(&n);
        let k = 1.0 / ma + ra * ra / ia + inv_mb + rb * rb * inv_ib;
        if vct.norm() <= 1.05 * mu * jn * k {
            return None;
        }
        let jt = -vct.normalize() * (mu * jn);
        let j = n * jn + jt;
        Some([
            self.va + j / ma,
            self.wa + (-n.cross(&jt) * ra) / ia,
            self.vb - j * inv_mb,
            self.wb + (-n.cross(&jt) * rb) * inv_ib,
        ])
    }
}

/// Tests 1-3, e = 1: closed-form table of the reference file.
fn normal_elastic(out: &mut Vec<Quantity>) {
    // (test, material, shot, delta_max, F_max, t_c) from chung_ooi_2011.md.
    let rows: [(&str, Shot, f64, f64, f64); 6] = [
        (
            "1/glass",
            two_spheres(0.01, (48e9, 0.20, 2800.0), 10.0),
            274.1e-6,
            10.70e3,
            40.34e-6,
        ),
        (
            "1/limestone",
            two_spheres(0.01, (20e9, 0.25, 2500.0), 10.0),
            368.3e-6,
            7.108e3,
            54.20e-6,
        ),
        (
            "2/al_alloy",
            on_plane(0.1, (70e9, 0.30, 2699.0), 0.2),
            49.72e-6,
            11.37e3,
            731.7e-6,
        ),
        (
            "2/mg_alloy",
            on_plane(0.1, (40e9, 0.35, 1800.0), 0.2),
            52.12e-6,
            7.233e3,
            767.1e-6,
        ),
        (
            "3/al_oxide",
            on_plane(2.5e-3, (380e9, 0.23, 4000.0), 3.9),
            8.089e-6,
            615.4,
            6.105e-6,
        ),
        (
            "3/cast_iron",
            on_plane(2.5e-3, (100e9, 0.25, 7000.0), 3.9),
            17.19e-6,
            506.8,
            12.97e-6,
        ),
    ];
    let m = model(1.0, 0.0);
    for (label, shot, dmax, fmax, tc) in rows {
        let dt = shot.dt(400.0);
        let (o, wall) = timed(|| shot.run(&m, dt));
        for (q, r, v) in [
            ("max_overlap", dmax, o.max_overlap),
            ("peak_force", fmax, o.peak_force),
            ("contact_duration", tc, o.duration),
        ] {
            // 1 %: the tolerance; the table has four digits.
            out.push(
                Quantity::new(NAME, format!("test{label}/{q}"), r, v, 1e-2, wall)
                    .param("dt", dt)
                    .param("steps_per_contact", o.contact_steps),
            );
        }
    }
}

fn on_plane(r: f64, (e, nu, rho): (f64, f64, f64), v: f64) -> Shot {
    Shot {
        a: sphere(r, e, nu, rho),
        b: Target::Wall(WallMaterial::Rigid),
        va: Vector3::new(0.0, 0.0, -v),
        wa: Vector3::zeros(),
        vb: Vector3::zeros(),
        wb: Vector3::zeros(),
    }
}

fn two_spheres(r: f64, (e, nu, rho): (f64, f64, f64), v: f64) -> Shot {
    let s = sphere(r, e, nu, rho);
    Shot {
        a: s,
        b: Target::Sphere(s),
        va: Vector3::new(0.0, 0.0, -v),
        wa: Vector3::zeros(),
        vb: Vector3::new(0.0, 0.0, v),
        wb: Vector3::zeros(),
    }
}

/// Test 3: e_out against e_in.
fn restitution(out: &mut Vec<Quantity>, opts: &Options) {
    let es: &[f64] = if opts.quick {
        &[0.2, 0.6, 1.0]
    } else {
        &[0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    };
    for (label, mat) in [
        ("al_oxide", (380e9, 0.23, 4000.0)),
        ("cast_iron", (100e9, 0.25, 7000.0)),
    ] {
        let shot = on_plane(2.5e-3, mat, 3.9);
        let dt = shot.dt(400.0);
        for &e in es {
            let m = model(e, 0.0);
            let (o, wall) = timed(|| shot.run(&m, dt));
            out.push(
                Quantity::new(
                    NAME,
                    format!("test3/{label}/e_out"),
                    e,
                    o.restitution,
                    1e-2,
                    wall,
                )
                .param("e_in", e)
                .param("dt", dt),
            );
        }
    }
}

/// One oblique or spinning impact: against the rigid-body limit when it
/// slides throughout, else against the same model at dt/16.
fn oblique(out: &mut Vec<Quantity>, label: String, shot: Shot, e: f64, mu: f64, knob: f64) {
    let m = model(e, mu);
    // 800 steps per contact: the stick-slip transitions of the partial-slip
    // regime converge at first order (400 steps left 1 % of the
    // friction-impulse scale at test 4, 10 deg).
    let dt = shot.dt(800.0);
    let (o, wall) = timed(|| shot.run(&m, dt));
    let scale = mu * (1.0 + e) * shot.approach();
    let sphere_b = matches!(shot.b, Target::Sphere(_));
    let ra = shot.a.radius();
    let rb = match shot.b {
        Target::Sphere(s) => s.radius(),
        Target::Wall(_) => 0.0,
    };
    let got = [
        o.velocity_a.x,
        o.omega_a.y * ra,
        o.velocity_b.x,
        o.omega_b.y * rb,
    ];
    let names = ["vx_a", "r_wy_a", "vx_b", "r_wy_b"];
    let count = if sphere_b { 4 } else { 2 };
    match shot.rigid_sliding(e, mu) {
        Some([va, wa, vb, wb]) => {
            let want = [va.x, wa.y * ra, vb.x, wb.y * rb];
            for i in 0..count {
                out.push(
                    Quantity::new(
                        NAME,
                        format!("{label}/gross_sliding/{}", names[i]),
                        want[i],
                        got[i],
                        1e-2,
                        wall,
                    )
                    .param("knob", knob)
                    .param("dt", dt)
                    .param("reference_kind", "rigid-body impulse limit"),
                );
            }
        }
        None => {
            let fine = shot.run(&m, dt / 16.0);
            let want = [
                fine.velocity_a.x,
                fine.omega_a.y * ra,
                fine.velocity_b.x,
                fine.omega_b.y * rb,
            ];
            for i in 0..count {
                let err = (got[i] - want[i]).abs() / scale;
                let mut q = Quantity::new(
                    NAME,
                    format!("{label}/partial_slip_convergence/{}", names[i]),
                    0.0,
                    err,
                    1e-2,
                    wall,
                );
                q = q
                    .param("knob", knob)
                    .param("dt", dt)
                    .param("value_dt", got[i] / scale)
                    .param("value_dt_over_16", want[i] / scale)
                    .param("reference_kind", "same model at dt/16 (convergence only)");
                out.push(q);
            }
        }
    }
}

/// Rebound velocity and spin of `o` against LIGGGHTS's, normalised by the
/// friction-impulse scale `mu (1 + e) v_n`.
#[allow(clippy::too_many_arguments)]
fn push_vs_liggghts(
    out: &mut Vec<Quantity>,
    label: String,
    o: &ImpactOutcome,
    r: f64,
    scale: f64,
    want: (f64, f64),
    tol: f64,
    wall: f64,
) {
    for (name, got, want) in [
        ("vx", o.velocity_a.x, want.0),
        ("r_wy", o.omega_a.y * r, want.1 * r),
    ] {
        out.push(
            Quantity::absolute(
                NAME,
                format!("{label}/{name}"),
                0.0,
                (got - want).abs() / scale,
                tol,
                wall,
            )
            .param("granflow", got / scale)
            .param("liggghts", want / scale)
            .param("reference_kind", "LIGGGHTS 3.8, same model and step"),
        );
    }
}

/// The regime name of a shot.
fn regime(s: &Shot, e: f64, mu: f64) -> &'static str {
    if s.rigid_sliding(e, mu).is_some() {
        "gross_sliding"
    } else {
        "partial_slip"
    }
}

const LIGGGHTS_TEST4: &str = include_str!("../data/liggghts_chung_ooi_test4.csv");

/// Test 4 (alumina) against LIGGGHTS 3.8 (`crates/verify/data/liggghts_chung_ooi_test4.csv`,
/// from `benches/peers/liggghts_chung_ooi_test4.sh`): an independent
/// implementation of the same Hertz-Mindlin (Tsuji) model, run with the same
/// start (1e-7 m above the plane) and step (1e-8 s). This covers the
/// partial-slip angles, where the tangential compliance decides.
fn liggghts_test4(out: &mut Vec<Quantity>) {
    let (h, rows) = super::csv(LIGGGHTS_TEST4);
    let col = |n: &str| h.iter().position(|c| c == n).expect("column");
    let (e, mu, v, r) = (0.98, 0.092, 3.9, 2.5e-3);
    let m = model(e, mu);
    for row in &rows {
        let th: f64 = row[col("theta_deg")];
        let t = th.to_radians();
        let mut s = on_plane(r, (380e9, 0.23, 4000.0), 1.0);
        s.va = Vector3::new(v * t.sin(), 0.0, -v * t.cos());
        let vn = v * t.cos();
        let dt = 1e-8;
        // LIGGGHTS starts 1e-7 m away: contact begins that far into the run.
        let phase = (1e-7 / (vn * dt)).fract();
        let (o, wall) = timed(|| s.run_at(&m, dt, phase));
        // 1 % of the friction-impulse scale: the two codes differ in how the
        // Coulomb reset treats the damping part, in the normal damping
        // mapping (granflow never attracts) and in the contact's start within
        // a step.
        let label = format!("test4/al_oxide/theta{th}/vs_liggghts/{}", regime(&s, e, mu));
        let want = (row[col("vx_after")], row[col("omega_y_after")]);
        push_vs_liggghts(out, label, &o, r, mu * (1.0 + e) * vn, want, 1e-2, wall);
    }
}

const LIGGGHTS_PLANE: &str = include_str!("../data/liggghts_chung_ooi_plane.csv");

/// Test 5 (sliding, e = 1) on a rigid plane against LIGGGHTS 3.8
/// (`crates/verify/data/liggghts_chung_ooi_plane.csv`, from
/// `benches/peers/liggghts_chung_ooi_plane.sh`), same start and step.
///
/// The table also holds test 6 (spinning, e = 0.5), which is not compared:
/// LIGGGHTS lets the normal force turn attractive and caps friction with
/// `mu |F_n|`, so it keeps rubbing while the contact pulls, and its
/// tangential impulse comes out 17 % above `mu` times the normal impulse
/// (granflow, which never attracts, meets the rigid-body limit to 1e-5):
/// the two models differ there, by design.
fn liggghts_plane(out: &mut Vec<Quantity>) {
    let (h, rows) = super::csv(LIGGGHTS_PLANE);
    let col = |n: &str| h.iter().position(|c| c == n).expect("column");
    let text: Vec<&str> = LIGGGHTS_PLANE
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    for (row, line) in rows.iter().zip(text) {
        let label = line.split(',').nth(1).unwrap_or("");
        let test = row[col("test")] as u32;
        if test != 5 {
            continue;
        }
        let knob = row[col("knob")];
        let dt = row[col("dt")];
        let mat = if label == "steel" {
            (208e9, 0.30, 7850.0)
        } else {
            (1e9, 0.40, 1400.0)
        };
        let (r, e, mu, vx, vn, wy) = (0.01, 1.0, 0.3, knob, 5.0, 0.0);
        let mut s = on_plane(r, mat, vn);
        s.va.x = vx;
        s.wa = Vector3::new(0.0, wy, 0.0);
        let m = model(e, mu);
        let phase = (1e-7 / (vn * dt)).fract();
        let (o, wall) = timed(|| s.run_at(&m, dt, phase));
        // 1 % of the friction-impulse scale for steel, as for test 4; 3 % for
        // polyethylene, whose overlap reaches 2.7 % of its radius: LIGGGHTS
        // takes the lever arm of the friction torque as R - delta, granflow
        // (and Chung & Ooi's rigid-body limits) as R.
        let tol = if label == "steel" { 1e-2 } else { 3e-2 };
        let name = format!(
            "test{test}/{label}/knob{knob}/vs_liggghts/{}",
            regime(&s, e, mu)
        );
        let want = (row[col("vx_after")], row[col("omega_y_after")]);
        push_vs_liggghts(out, name, &o, r, mu * (1.0 + e) * vn, want, tol, wall);
    }
}

fn grid(opts: &Options, full: &[f64], quick: &[f64]) -> Vec<f64> {
    if opts.quick {
        quick.to_vec()
    } else {
        full.to_vec()
    }
}

fn run(opts: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    normal_elastic(&mut out);
    restitution(&mut out, opts);
    // Test 4: |v| = 3.9 m/s at 5..85 deg from the normal, e = 0.98, mu = 0.092.
    let angles = grid(
        opts,
        &[
            5., 10., 15., 20., 25., 30., 35., 40., 45., 50., 55., 60., 65., 70., 75., 80., 85.,
        ],
        &[10., 30., 45., 70., 85.],
    );
    for (label, mat) in [
        ("al_oxide", (380e9, 0.23, 4000.0)),
        ("al_alloy", (70e9, 0.33, 2700.0)),
    ] {
        for &th in &angles {
            let mut s = on_plane(2.5e-3, mat, 1.0);
            let t = th.to_radians();
            s.va = Vector3::new(3.9 * t.sin(), 0.0, -3.9 * t.cos());
            oblique(
                &mut out,
                format!("test4/{label}/theta{th}"),
                s,
                0.98,
                0.092,
                th,
            );
        }
    }
    liggghts_test4(&mut out);
    liggghts_plane(&mut out);
    // Test 5: v_n = 5 m/s, v_t = 0.1..21 m/s, e = 1, mu = 0.3 (R = 10 mm; the
    // test is scale-free in its normalised quantities).
    let vts = grid(
        opts,
        &[
            0.1, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 18.0, 21.0,
        ],
        &[0.5, 4.0, 12.0, 21.0],
    );
    for (label, mat) in [
        ("steel", (208e9, 0.30, 7850.0)),
        ("polyethylene", (1e9, 0.40, 1400.0)),
    ] {
        for &vt in &vts {
            let mut s = on_plane(0.01, mat, 5.0);
            s.va.x = vt;
            oblique(&mut out, format!("test5/{label}/vt{vt}"), s, 1.0, 0.3, vt);
        }
    }
    // Tests 6-8: v_n = 0.2 m/s, spin w0 = 0.175..21 rad/s, e = 0.5, mu = 0.4.
    let spins = grid(
        opts,
        &[0.175, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 15.0, 21.0],
        &[0.5, 4.0, 21.0],
    );
    let al = (70e9, 0.33, 2700.0);
    for (label, mat) in [("al_alloy", al), ("nylon", (2.5e9, 0.40, 1000.0))] {
        for &w in &spins {
            let mut s = on_plane(0.1, mat, 0.2);
            s.wa = Vector3::new(0.0, w, 0.0);
            oblique(&mut out, format!("test6/{label}/w{w}"), s, 0.5, 0.4, w);
        }
    }
    for (label, mat) in [("al_alloy", al), ("copper", (120e9, 0.35, 8900.0))] {
        for &w in &spins {
            let mut s = two_spheres(0.1, mat, 0.2);
            s.wa = Vector3::new(0.0, w, 0.0);
            s.wb = Vector3::new(0.0, w, 0.0);
            oblique(&mut out, format!("test7/{label}/w{w}"), s, 0.5, 0.4, w);
        }
    }
    for (label, (e, nu, rho)) in [("al_alloy", al), ("nylon", (2.5e9, 0.40, 1000.0))] {
        for &w in &spins {
            let s = Shot {
                a: sphere(0.1, e, nu, rho),
                b: Target::Sphere(sphere(0.5, e, nu, rho)),
                va: Vector3::new(0.0, 0.0, -0.2),
                wa: Vector3::new(0.0, w, 0.0),
                vb: Vector3::zeros(),
                wb: Vector3::zeros(),
            };
            oblique(&mut out, format!("test8/{label}/w{w}"), s, 0.5, 0.4, w);
        }
    }
    out
}
