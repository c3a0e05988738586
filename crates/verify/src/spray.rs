//! Verification of `granflow-spray`.
//!
//! One file for the crate's 3 cases (each a function with its reference,
//! tolerance and the reason for it), so that they read as the crate's rows
//! of the verification table; the file is above 600 lines for that reason.
//!
//! - `spray-chord`: particles on straight lines at constant speed through the
//!   zone: residence time against the analytic chord length / speed, within
//!   one sampling interval (`--sweep`: the error against the interval).
//! - `spray-levels`: hand-built arrangements with answers worked from Eq. 6-7
//!   by hand, and random arrangements for the mass balance.
//! - `spray-statistics`: synthetic periodic trajectories of known pass time,
//!   period and unwetted fraction.

use granflow_spray::stats::{Histogram, coefficient_of_variation, residence_distribution};
use granflow_spray::*;
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "spray-chord",
            description: "straight lines through cone, hollow cone and cylinder: residence time against chord / speed",
            run: chord,
            sweep: Some(chord_sweep),
        },
        Case {
            name: "spray-levels",
            description: "Eq. 6-7 on hand-built arrangements (one per level, over-full, shadowing, refusing) and random mass balances",
            run: levels,
            sweep: None,
        },
        Case {
            name: "spray-statistics",
            description: "synthetic periodic passes: pass-time peak, peaks at multiples, unwetted fraction, cycle time, CV",
            run: statistics,
            sweep: None,
        },
    ]
}

const R_P: f64 = 1.5e-3;

/// Move one particle from `start` at velocity `v` for `duration` with DEM
/// step `dt`, sampling every `k`; its residence time and passes.
fn traverse(
    zone: &SprayZone,
    m: Membership,
    start: Vector3<f64>,
    v: Vector3<f64>,
    duration: f64,
    dt: f64,
    k: usize,
) -> (f64, u32) {
    let mut tr = ResidenceTracker::new(1, m, k).expect("k >= 1");
    let steps = (duration / dt).round() as usize;
    for n in 1..=steps {
        let t = n as f64 * dt;
        tr.record(zone, t, dt, &[start + v * t], &[R_P])
            .expect("valid");
    }
    (tr.total_times()[0], tr.passes()[0])
}

fn chord_cases(k: usize, out: &mut Vec<Quantity>) {
    let dt = 1e-5;
    let speed = 1.0;
    let (alpha, l) = (20f64.to_radians(), 0.1);
    let cone = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cone {
            half_angle: alpha,
            length: l,
        },
    )
    .expect("valid");
    // One sampling interval: entry and exit each fall somewhere within one
    // (the bound is reached when both fall on sample times; 1e-9 of it is
    // left for rounding).
    let tol = k as f64 * dt * (1.0 + 1e-9);
    let params = |q: Quantity| {
        q.param("sampling_every", k)
            .param("dt", dt)
            .param("tolerance_is", "one sampling interval")
    };
    for s in [0.02, 0.05, 0.08] {
        let r = s * alpha.tan();
        for b in [0.0, 0.3, 0.7] {
            let off = b * r;
            let start = Vector3::new(-0.05, off, s);
            let exact = 2.0 * (r * r - off * off).sqrt() / speed;
            let ((got, passes), wall) = timed(|| {
                traverse(
                    &cone,
                    Membership::Centre,
                    start,
                    Vector3::x() * speed,
                    0.1,
                    dt,
                    k,
                )
            });
            out.push(params(Quantity::absolute(
                "spray-chord",
                format!("cone_centre/s{s}/b{b}"),
                exact,
                got,
                tol,
                wall,
            )));
            out.push(Quantity::absolute(
                "spray-chord",
                format!("cone_centre_passes/s{s}/b{b}"),
                1.0,
                passes as f64,
                0.0,
                wall,
            ));
        }
        // Overlap membership, line through the axis: the sphere touches the
        // slanted surface when rho = s tan(alpha) + r_p / cos(alpha).
        let exact = 2.0 * (s * alpha.tan() + R_P / alpha.cos()) / speed;
        let ((got, _), wall) = timed(|| {
            traverse(
                &cone,
                Membership::Overlap,
                Vector3::new(-0.05, 0.0, s),
                Vector3::x() * speed,
                0.1,
                dt,
                k,
            )
        });
        out.push(params(Quantity::absolute(
            "spray-chord",
            format!("cone_overlap/s{s}"),
            exact,
            got,
            tol,
            wall,
        )));
    }
    // Along the axis: L by centre, L + 2 r_p by overlap.
    let start = Vector3::new(0.0, 0.0, -0.01);
    for (m, exact, name) in [
        (Membership::Centre, l, "cone_axis_centre"),
        (Membership::Overlap, l + 2.0 * R_P, "cone_axis_overlap"),
    ] {
        let ((got, _), wall) =
            timed(|| traverse(&cone, m, start, Vector3::z() * speed, 0.12, dt, k));
        out.push(params(Quantity::absolute(
            "spray-chord",
            name,
            exact / speed,
            got,
            tol,
            wall,
        )));
    }
    // Hollow cone, line through the axis: two passes through the sheet.
    let (ai, ao) = (10f64.to_radians(), 20f64.to_radians());
    let hollow = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::HollowCone {
            inner: ai,
            outer: ao,
            length: l,
        },
    )
    .expect("valid");
    let s = 0.06;
    let exact = 2.0 * s * (ao.tan() - ai.tan()) / speed;
    let ((got, passes), wall) = timed(|| {
        traverse(
            &hollow,
            Membership::Centre,
            Vector3::new(-0.05, 0.0, s),
            Vector3::x() * speed,
            0.1,
            dt,
            k,
        )
    });
    out.push(params(Quantity::absolute(
        "spray-chord",
        "hollow_cone_centre/s0.06",
        exact,
        got,
        2.0 * tol,
        wall,
    )));
    out.push(Quantity::absolute(
        "spray-chord",
        "hollow_cone_passes/s0.06",
        2.0,
        passes as f64,
        0.0,
        wall,
    ));
    // Cylinder, off-axis chord.
    let cyl = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cylinder {
            radius: 0.02,
            length: l,
        },
    )
    .expect("valid");
    let exact = 2.0 * (0.02f64.powi(2) - 0.012f64.powi(2)).sqrt() / speed;
    let ((got, _), wall) = timed(|| {
        traverse(
            &cyl,
            Membership::Centre,
            Vector3::new(-0.05, 0.012, 0.05),
            Vector3::x() * speed,
            0.1,
            dt,
            k,
        )
    });
    out.push(params(Quantity::absolute(
        "spray-chord",
        "cylinder_centre/b0.012",
        exact,
        got,
        tol,
        wall,
    )));
}

fn chord(_: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    chord_cases(1, &mut out);
    out
}

fn chord_sweep(_: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for k in [1, 3, 10, 30, 100] {
        chord_cases(k, &mut out);
    }
    out
}

fn cone45() -> SprayZone {
    SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cone {
            half_angle: 20f64.to_radians(),
            length: 0.045,
        },
    )
    .expect("valid")
}

/// Mean cross-section of a cone level [s1, s2], worked by hand:
/// (1/(s2 - s1)) integral pi (s tan a)^2 ds = pi tan^2 a (s2^3 - s1^3) / (3 (s2 - s1)).
fn level_area(s1: f64, s2: f64) -> f64 {
    std::f64::consts::PI * 20f64.to_radians().tan().powi(2) * (s2.powi(3) - s1.powi(3))
        / (3.0 * (s2 - s1))
}

fn run_levels(ps: &[(Vector3<f64>, bool)], refusal: Refusal) -> (DepositSummary, Vec<f64>) {
    let mut lv = LevelDeposition::new(cone45(), Levels::Count(3), refusal).expect("valid");
    let pos: Vec<_> = ps.iter().map(|p| p.0).collect();
    let rad = vec![R_P; ps.len()];
    let refuse: Vec<_> = ps.iter().map(|p| p.1).collect();
    let mut dep = vec![0.0; ps.len()];
    let s = lv
        .deposit(&pos, &rad, &refuse, 5e-5, 2e-4, &mut dep)
        .expect("valid");
    (s, dep)
}

fn levels(opts: &Options) -> Vec<Quantity> {
    const C: &str = "spray-levels";
    let m = 5e-5 * 2e-4; // the paper's spray rate over one CFD step
    let ap = std::f64::consts::PI * R_P * R_P;
    let (a1, a2, a3) = (
        level_area(0.0, 0.015),
        level_area(0.015, 0.03),
        level_area(0.03, 0.045),
    );
    let on_axis = |s: f64| Vector3::new(0.0, 0.0, s);
    let mut out = Vec::new();
    // 1e-14 relative: a few products and quotients of the same numbers.
    let tol = 1e-14;
    // (a) One particle per level: M1 A/A1; M2 = M1 (1 - A/A1), M2 A/A2; ...
    let ((s, dep), wall) = timed(|| {
        run_levels(
            &[
                (on_axis(0.0075), false),
                (on_axis(0.0225), false),
                (on_axis(0.0375), false),
            ],
            Refusal::PassOn,
        )
    });
    let m2 = m * (1.0 - ap / a1);
    let m3 = m2 * (1.0 - ap / a2);
    for (i, want) in [m * ap / a1, m2 * ap / a2, m3 * ap / a3]
        .into_iter()
        .enumerate()
    {
        out.push(Quantity::new(
            C,
            format!("one_per_level/share{}", i + 1),
            want,
            dep[i],
            tol,
            wall,
        ));
    }
    out.push(Quantity::new(
        C,
        "one_per_level/overspray",
        m3 * (1.0 - ap / a3),
        s.overspray,
        tol,
        wall,
    ));
    // (b) Over-full level 1 (10 particles, 10 A > A1): clamp, equal shares M/10, no overspray.
    let crowd: Vec<_> = (0..10)
        .map(|k| (Vector3::new(1e-4 * k as f64, 0.0, 0.012), false))
        .collect();
    let ((s, dep), wall) = timed(|| run_levels(&crowd, Refusal::PassOn));
    out.push(
        Quantity::new(C, "over_full/share", m / 10.0, dep[3], tol, wall)
            .param("sum_area_over_level_area", 10.0 * ap / a1),
    );
    out.push(Quantity::absolute(
        C,
        "over_full/overspray",
        0.0,
        s.overspray,
        0.0,
        wall,
    ));
    out.push(Quantity::absolute(
        C,
        "over_full/clamped_levels",
        1.0,
        s.clamped_levels as f64,
        0.0,
        wall,
    ));
    // (c) Shadowing: Q (listed first) in level 3 behind P in level 1.
    let ((_, dep), wall) = timed(|| {
        run_levels(
            &[(on_axis(0.04), false), (on_axis(0.01), false)],
            Refusal::PassOn,
        )
    });
    out.push(Quantity::new(
        C,
        "shadowing/behind",
        m * (1.0 - ap / a1) * ap / a3,
        dep[0],
        tol,
        wall,
    ));
    out.push(Quantity::new(
        C,
        "shadowing/front",
        m * ap / a1,
        dep[1],
        tol,
        wall,
    ));
    // (d) Refusing P in level 1, Q in level 2.
    let arr = [(on_axis(0.01), true), (on_axis(0.02), false)];
    let ((s, dep), wall) = timed(|| run_levels(&arr, Refusal::PassOn));
    out.push(Quantity::new(
        C,
        "refusing_pass_on/behind",
        m * ap / a2,
        dep[1],
        tol,
        wall,
    ));
    out.push(Quantity::absolute(
        C,
        "refusing_pass_on/refuser",
        0.0,
        dep[0],
        0.0,
        wall,
    ));
    let ((s2, dep), wall2) = timed(|| run_levels(&arr, Refusal::Lose));
    out.push(Quantity::new(
        C,
        "refusing_lose/behind",
        m * (1.0 - ap / a1) * ap / a2,
        dep[1],
        tol,
        wall2,
    ));
    out.push(Quantity::new(
        C,
        "refusing_lose/lost",
        m * ap / a1,
        s2.refused_lost,
        tol,
        wall2,
    ));
    out.push(Quantity::absolute(
        C,
        "refusing_pass_on/imbalance",
        0.0,
        s.imbalance().abs() / m,
        1e-15,
        wall,
    ));
    // (e) Random arrangements: 45,000 particles in a box around the zone,
    // dense near the tip, 10 % refusing; the worst relative imbalance.
    let steps = if opts.quick { 20 } else { 200 };
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let ((worst, lost_any, wetted), wall) = timed(|| {
        let mut lv =
            LevelDeposition::new(cone45(), Levels::Count(9), Refusal::Lose).expect("valid");
        let n = 45_000;
        let mut pos = vec![Vector3::zeros(); n];
        let mut rad = vec![R_P; n];
        let mut refuse = vec![false; n];
        let mut dep = vec![0.0; n];
        let (mut worst, mut lost, mut wetted) = (0.0f64, 0.0, 0usize);
        for _ in 0..steps {
            for i in 0..n {
                pos[i] = Vector3::new(
                    0.06 * next() - 0.03,
                    0.06 * next() - 0.03,
                    0.05 * next().powi(2),
                );
                rad[i] = 1e-3 + 1e-3 * next();
                refuse[i] = next() < 0.1;
            }
            let s = lv
                .deposit(&pos, &rad, &refuse, 5e-5, 2e-4, &mut dep)
                .expect("valid");
            worst = worst.max(s.imbalance().abs() / s.sprayed);
            lost += s.refused_lost;
            wetted += s.wetted;
        }
        (worst, lost, wetted)
    });
    // Round-off: the sum of a few hundred shares.
    out.push(
        Quantity::absolute(
            C,
            "random/worst_relative_imbalance",
            0.0,
            worst,
            1e-13,
            wall,
        )
        .param("steps", steps)
        .param("particles", 45_000)
        .param("wetted_per_step", wetted as f64 / steps as f64)
        .param("refused_lost_total", lost_any),
    );
    out
}

fn statistics(_: &Options) -> Vec<Quantity> {
    const C: &str = "spray-statistics";
    let tau = 0.022;
    let (duration, dt): (f64, f64) = (5.0, 1e-4);
    let n = 2000;
    let zone = SprayZone::new(
        Vector3::zeros(),
        Vector3::z(),
        Shape::Cylinder {
            radius: 0.01,
            length: 0.05,
        },
    )
    .expect("valid");
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        rng = rng
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    // 30 % never enter; the others pass for tau every period P in
    // [0.4, 1.6] s from a random phase: a Wurster-like circulation.
    let sched: Vec<Option<(f64, f64)>> = (0..n)
        .map(|_| {
            if next() < 0.3 {
                None
            } else {
                Some((0.4 + 1.2 * next(), next()))
            }
        })
        .collect();
    let (tr, wall) = timed(|| {
        let mut tr = ResidenceTracker::new(n, Membership::Centre, 1).expect("valid");
        let mut pos = vec![Vector3::new(1.0, 0.0, 0.0); n];
        let rad = vec![R_P; n];
        let steps = (duration / dt).round() as usize;
        for k in 1..=steps {
            let t = k as f64 * dt;
            for (i, s) in sched.iter().enumerate() {
                pos[i] = match s {
                    Some((p, ph)) if ((t / p + ph).fract()) * p < tau => {
                        Vector3::new(0.0, 0.0, 0.02)
                    }
                    _ => Vector3::new(1.0, 0.0, 0.0),
                };
            }
            tr.record(&zone, t, dt, &pos, &rad).expect("valid");
        }
        tr
    });
    let mut out = Vec::new();
    let unwetted_ref = sched.iter().filter(|s| s.is_none()).count() as f64 / n as f64;
    let rtd = residence_distribution(tr.total_times(), duration, 500).expect("valid");
    out.push(
        Quantity::absolute(
            C,
            "unwetted_fraction",
            unwetted_ref,
            rtd.unwetted_fraction,
            1e-12,
            wall,
        )
        .param("n", n),
    );
    // Pass durations: the histogram's peak at tau within half a 1 ms bin
    // plus one sampling step.
    let mut h = Histogram::new(-0.0005, 0.0995, 100).expect("valid");
    tr.pass_durations().iter().for_each(|d| h.add(*d));
    let peak = h.peaks(10).into_iter().max_by(|a, b| {
        let ca = h.counts()[((a + 0.0005) / h.width()) as usize];
        let cb = h.counts()[((b + 0.0005) / h.width()) as usize];
        ca.cmp(&cb)
    });
    out.push(Quantity::absolute(
        C,
        "pass_time_peak_s",
        tau,
        peak.unwrap_or(f64::NAN),
        0.5e-3 + dt,
        wall,
    ));
    // Total residence: every value is a whole number of passes times tau
    // (to a sampling step per pass), so the peaks sit at multiples of tau.
    let mut ht = Histogram::new(0.0, 0.4, 400).expect("valid");
    tr.total_times()
        .iter()
        .filter(|t| **t > 0.0)
        .for_each(|t| ht.add(*t));
    let worst = ht
        .peaks(5)
        .into_iter()
        .map(|x| {
            let k = (x / tau).round();
            (x - k * tau).abs()
        })
        .fold(0.0, f64::max);
    out.push(
        Quantity::absolute(
            C,
            "residence_peaks_off_multiples_of_tau_s",
            0.0,
            worst,
            ht.width() + 12.0 * dt,
            wall,
        )
        .param("peaks", ht.peaks(5).len()),
    );
    // Cycle times, worked from the schedule without the tracker: a particle
    // is entered at the first sample (if inside then) and at the first sample
    // at or after each period start t_m = (m - phase) p; the cycle times are
    // the differences of successive entries.
    let (mut expected, mut count) = (0.0, 0.0);
    let steps = (duration / dt).round();
    for &(p, ph) in sched.iter().flatten() {
        let inside = |t: f64| ((t / p + ph).fract()) * p < tau;
        let mut entries: Vec<f64> = Vec::new();
        if inside(dt) {
            entries.push(dt);
        }
        let mut m = (dt / p + ph).ceil();
        loop {
            let k = (((m - ph) * p) / dt).ceil().max(1.0);
            if k > steps {
                break;
            }
            let t = k * dt;
            if entries.last().is_none_or(|last| t - last > 1.5 * dt) && inside(t) && !inside(t - dt)
            {
                entries.push(t);
            }
            m += 1.0;
        }
        for w in entries.windows(2) {
            expected += w[1] - w[0];
            count += 1.0;
        }
    }
    let got = tr.cycle_times().iter().sum::<f64>() / tr.cycle_times().len() as f64;
    out.push(
        // The same sample times: rounding only.
        Quantity::new(C, "mean_cycle_time_s", expected / count, got, 1e-9, wall)
            .param("cycles", tr.cycle_times().len())
            .param("expected_cycles", count),
    );
    // CV of [1, 2, 3, 4]: mean 2.5, population std sqrt(1.25).
    let cv = coefficient_of_variation(&[1.0, 2.0, 3.0, 4.0]);
    out.push(Quantity::new(
        C,
        "coefficient_of_variation/1234",
        1.25f64.sqrt() / 2.5,
        cv,
        1e-15,
        0.0,
    ));
    // The largest time in the zone as a fraction of the run (the paper's
    // "up to 5 %" measure), counted from the schedule's inside samples.
    let most = sched
        .iter()
        .flatten()
        .map(|&(p, ph)| {
            (1..=steps as usize)
                .filter(|k| ((*k as f64 * dt / p + ph).fract()) * p < tau)
                .count()
        })
        .max()
        .unwrap_or(0) as f64;
    out.push(Quantity::new(
        C,
        "max_fraction_of_time",
        most * dt / duration,
        rtd.max_fraction_of_time,
        1e-9,
        wall,
    ));
    out
}
