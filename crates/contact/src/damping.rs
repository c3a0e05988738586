//! Viscous normal damping from the coefficient of restitution, and the
//! mapping that keeps the requested restitution when attraction is clamped.
//!
//! # The damping law
//! The normal damping force is `F_d = gamma_n * d(delta)/dt` with
//! `gamma_n = c_d sqrt(m* S_n)`, where `S_n = dF_n/d delta` is the normal
//! tangent stiffness. For Hertz `S_n = 2 E* sqrt(R* delta)`, so
//! `gamma_n ~ delta^(1/4)` (Tsuji, Tanaka & Ishida 1992); for the linear spring
//! `S_n = k_n` and the damper is constant.
//!
//! # The Tsuji mapping
//! LIGGGHTS and EDEM choose `c_d = -2 sqrt(5/6) beta` for Hertz and
//! `c_d = -2 beta` for the linear spring, with `beta = ln e / sqrt(ln^2 e + pi^2)`.
//! If the force may turn attractive, both return the requested `e`: exactly
//! for the linear spring (the damped oscillator), and, as the dimensionless
//! equation below shows to 1e-9 over e in [0.1, 0.99], for Hertz too.
//!
//! # The no-attraction mapping
//! Near the end of a damped contact, the damper pulls harder than the spring
//! pushes: the total force turns attractive. A physical contact cannot pull,
//! so granflow clamps the normal force at zero. The particles then separate
//! when the force first vanishes, earlier and faster than without the clamp,
//! and the achieved restitution is higher than requested.
//!
//! Scaling `delta = delta_0 x`, `t = t_0 tau` with `delta_0 = (m* v^2 / k)^(2/5)`
//! and `t_0 = delta_0 / v` turns the Hertz impact into
//! `x'' = -(x^(3/2) + c x^(1/4) x')`, `x(0) = 0`, `x'(0) = 1`,
//! with `c = sqrt(3/2) c_d`; the linear impact becomes `x'' = -(x + c x')`
//! with `c = c_d`. Neither contains the impact velocity, so the achieved
//! restitution is a function of `c_d` alone, for any velocity, size and
//! stiffness. [`achieved_restitution`] integrates this equation to 1e-9 (RK4,
//! events located by bisection), and [`DampingMapping::NoAttraction`] inverts
//! it by root finding, so that the clamped contact returns the requested `e`.

use crate::error::ContactError;
use crate::normal::NormalShape;

/// How the damping coefficient is derived from the requested restitution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DampingMapping {
    /// `c_d = -2 sqrt(5/6) beta` (Hertz) or `-2 beta` (linear): the LIGGGHTS /
    /// EDEM form. With the no-attraction clamp the achieved `e` drifts above
    /// the requested one.
    Tsuji,
    /// `c_d` chosen so that the clamped (never attractive) contact achieves the
    /// requested `e` exactly (to the integration tolerance, 1e-9).
    #[default]
    NoAttraction,
}

/// `beta = ln e / sqrt(ln^2 e + pi^2)`, negative for `e < 1`.
pub fn beta(restitution: f64) -> f64 {
    let l = restitution.ln();
    l / (l * l + std::f64::consts::PI.powi(2)).sqrt()
}

fn check_restitution(e: f64) -> Result<f64, ContactError> {
    if e.is_finite() && e > 0.0 && e <= 1.0 {
        Ok(e)
    } else {
        Err(ContactError::InvalidParameter {
            name: "restitution",
            value: e,
            expected: "in (0, 1]",
        })
    }
}

/// The factor `s` in `c = s c_d` of the dimensionless impact equation.
fn scale(shape: NormalShape) -> f64 {
    match shape {
        NormalShape::Hertz => 1.5_f64.sqrt(),
        NormalShape::Linear => 1.0,
    }
}

/// The damping coefficient `c_d` (dimensionless) for the requested
/// restitution.
///
/// # Examples
/// The paper's e = 0.8 with Hertz:
/// ```
/// use granflow_contact::{damping_coefficient, DampingMapping, NormalShape};
/// let tsuji = damping_coefficient(NormalShape::Hertz, 0.8, DampingMapping::Tsuji).unwrap();
/// assert!((tsuji - 0.12936).abs() < 1e-5);  // -2 sqrt(5/6) beta, beta = -0.070851
/// let clamp = damping_coefficient(NormalShape::Hertz, 0.8, DampingMapping::NoAttraction).unwrap();
/// assert!(clamp > tsuji); // the clamp needs more damping for the same e
/// ```
pub fn damping_coefficient(
    shape: NormalShape,
    restitution: f64,
    mapping: DampingMapping,
) -> Result<f64, ContactError> {
    let e = check_restitution(restitution)?;
    if e == 1.0 {
        return Ok(0.0);
    }
    match mapping {
        DampingMapping::Tsuji => Ok(match shape {
            NormalShape::Hertz => -2.0 * (5.0_f64 / 6.0).sqrt() * beta(e),
            NormalShape::Linear => -2.0 * beta(e),
        }),
        DampingMapping::NoAttraction => {
            let s = scale(shape);
            let f = |c: f64| restitution_dimensionless(shape, c, true) - e;
            // e(c) falls monotonically from 1 at c = 0; bracket the root.
            let mut hi = 0.5;
            while f(hi) > 0.0 {
                hi *= 2.0;
                if hi > 1.0e4 {
                    return Err(ContactError::NoDampingForRestitution { restitution: e });
                }
            }
            let c = illinois(f, 0.0, hi, 1.0e-12);
            Ok(c / s)
        }
    }
}

/// The restitution that damping coefficient `c_d` achieves on the given
/// normal law, with (`clamped`) or without the no-attraction clamp, from the
/// dimensionless impact equation.
///
/// # Examples
/// ```
/// use granflow_contact::{achieved_restitution, damping_coefficient, DampingMapping, NormalShape};
/// let c = damping_coefficient(NormalShape::Linear, 0.5, DampingMapping::Tsuji).unwrap();
/// // The Tsuji form is exact for the linear spring without the clamp:
/// assert!((achieved_restitution(NormalShape::Linear, c, false) - 0.5).abs() < 1e-8);
/// ```
pub fn achieved_restitution(shape: NormalShape, c_d: f64, clamped: bool) -> f64 {
    restitution_dimensionless(shape, scale(shape) * c_d, clamped)
}

/// Dimensionless force `x^p + c x^q x'`.
#[inline]
fn force(shape: NormalShape, c: f64, x: f64, v: f64) -> f64 {
    match shape {
        NormalShape::Hertz => {
            let r = x.max(0.0).sqrt().sqrt(); // x^(1/4)
            r * (r * r * r * r * r + c * v) // x^(3/2) = x^(1/4) x^(5/4)
        }
        NormalShape::Linear => x + c * v,
    }
}

fn rk4(shape: NormalShape, c: f64, (x, v): (f64, f64), h: f64) -> (f64, f64) {
    let a = |x: f64, v: f64| -force(shape, c, x, v);
    let (k1x, k1v) = (v, a(x, v));
    let (k2x, k2v) = (v + 0.5 * h * k1v, a(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
    let (k3x, k3v) = (v + 0.5 * h * k2v, a(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
    let (k4x, k4v) = (v + h * k3v, a(x + h * k3x, v + h * k3v));
    (
        x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )
}

/// Integrate `x'' = -f(x, x')` from `x = 0`, `x' = 1` to separation; return
/// `-x'` at separation. Separation is `x = 0` without the clamp and `f = 0`
/// on the way out with it (after which the force stays zero: `f / x^q`
/// decreases monotonically once `x' < 0` is constant).
fn restitution_dimensionless(shape: NormalShape, c: f64, clamped: bool) -> f64 {
    // Step 1e-4 of a dimensionless duration of about 3.2: the achieved e
    // changes by < 1e-9 when the step is halved (see the tests).
    restitution_with_step(shape, c, clamped, 1.0e-4)
}

fn restitution_with_step(shape: NormalShape, c: f64, clamped: bool, h: f64) -> f64 {
    let event = |(x, v): (f64, f64)| -> f64 {
        if v >= 0.0 {
            1.0 // still compressing: no separation possible
        } else if clamped {
            force(shape, c, x, v).min(x)
        } else {
            x
        }
    };
    // x^(1/4) is singular at x = 0: start from the series solution
    // x = t - (16/45) c t^(9/4), x' = 1 - (4/5) c t^(5/4) (Hertz; t - c t^2/2
    // for the linear law) at t = 1e-8, and grow the step geometrically
    // (5 % of t) up to h.
    let t0: f64 = 1e-8;
    let mut s = match shape {
        NormalShape::Hertz => (
            t0 - 16.0 / 45.0 * c * t0.powf(2.25),
            1.0 - 0.8 * c * t0.powf(1.25),
        ),
        NormalShape::Linear => (t0 - 0.5 * c * t0 * t0, 1.0 - c * t0),
    };
    let mut t = t0;
    loop {
        // Also shrink the step as x -> 0 on the way out (the same
        // singularity at the end of an unclamped contact).
        let end = if s.1 < 0.0 {
            (0.05 * s.0 / -s.1).max(1e-10)
        } else {
            h
        };
        let step = h.min(0.05 * t).min(end);
        let n = rk4(shape, c, s, step);
        t += step;
        if event(n) <= 0.0 {
            // Bisect the step length for the event.
            let (mut lo, mut hi) = (0.0, step);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if event(rk4(shape, c, s, mid)) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return -rk4(shape, c, s, hi).1;
        }
        s = n;
        if t > 1.0e3 {
            // Overdamped linear contact without clamp: never returns.
            return 0.0;
        }
    }
}

/// The Illinois variant of regula falsi for a root of `f` in `[a, b]`.
fn illinois(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let (mut fa, mut fb) = (f(a), f(b));
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a).abs() < tol * (1.0 + c.abs()) {
            return c;
        }
        if fc * fb > 0.0 {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if fc.abs() < 1e-13 {
            return c;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_unclamped_matches_closed_form() {
        // Damped harmonic oscillator: e = exp(-zeta pi / sqrt(1 - zeta^2)),
        // zeta = c/2 (exact, any textbook). Tolerance 1e-8: RK4 at h = 1e-4.
        for e in [0.1, 0.3, 0.5, 0.8, 0.95] {
            let c = damping_coefficient(NormalShape::Linear, e, DampingMapping::Tsuji).unwrap();
            let z = c / 2.0;
            let closed = (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
            assert!((closed - e).abs() < 1e-12);
            assert!((achieved_restitution(NormalShape::Linear, c, false) - e).abs() < 1e-8);
        }
    }

    #[test]
    fn dimensionless_solution_is_converged() {
        for c in [0.01, 0.1, 0.5, 2.0] {
            for clamped in [false, true] {
                let a = restitution_with_step(NormalShape::Hertz, c, clamped, 1e-4);
                let b = restitution_with_step(NormalShape::Hertz, c, clamped, 5e-5);
                assert!((a - b).abs() < 1e-9, "c {c} clamped {clamped}: {a} {b}");
            }
        }
    }

    #[test]
    fn tsuji_mapping_is_exact_when_attraction_is_allowed() {
        // Measured, not assumed: with gamma ~ delta^(1/4) and
        // c_d = -2 sqrt(5/6) beta the unclamped Hertz impact returns e to the
        // integration tolerance over the whole range.
        for e in [0.1, 0.3, 0.5, 0.8, 0.95, 0.99] {
            let c = damping_coefficient(NormalShape::Hertz, e, DampingMapping::Tsuji).unwrap();
            let got = achieved_restitution(NormalShape::Hertz, c, false);
            assert!((got - e).abs() < 1e-8, "{e}: {got}");
        }
    }

    #[test]
    fn hertz_undamped_is_elastic() {
        assert!((achieved_restitution(NormalShape::Hertz, 0.0, true) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn no_attraction_mapping_inverts() {
        for shape in [NormalShape::Hertz, NormalShape::Linear] {
            for e in [0.1, 0.2, 0.5, 0.8, 0.9, 0.99] {
                let c = damping_coefficient(shape, e, DampingMapping::NoAttraction).unwrap();
                let got = achieved_restitution(shape, c, true);
                assert!((got - e).abs() < 1e-9, "{shape:?} {e} {got}");
            }
        }
    }

    #[test]
    fn clamp_raises_restitution_with_tsuji_mapping() {
        let c = damping_coefficient(NormalShape::Hertz, 0.8, DampingMapping::Tsuji).unwrap();
        let free = achieved_restitution(NormalShape::Hertz, c, false);
        let clamped = achieved_restitution(NormalShape::Hertz, c, true);
        assert!(clamped > free);
    }

    #[test]
    fn bad_restitution_is_an_error() {
        for e in [0.0, -0.1, 1.5, f64::NAN] {
            assert!(damping_coefficient(NormalShape::Hertz, e, DampingMapping::Tsuji).is_err());
        }
    }
}
