//! Property tests of the drag laws (proptest).

use granflow_drag::single::RE_CAP;
use granflow_drag::*;
use proptest::prelude::*;

fn slip(eps: f64, re: f64) -> Slip {
    // The paper's particle and 75 C air; the slip set by the Reynolds number.
    let (d, rho, mu) = (3e-3, 1.0139, 2.0656e-5);
    Slip {
        eps,
        slip: re * mu / (rho * d),
        diameter: d,
        density: rho,
        viscosity: mu,
    }
}

fn law() -> impl Strategy<Value = DragLaw> {
    prop::sample::select(DragLaw::ALL.to_vec())
}

proptest! {
    #[test]
    fn beta_non_negative_and_finite(l in law(), e in 0.0..1.0f64, re in 0.0..1e5f64) {
        let eps = l.eps_min() + e * (1.0 - l.eps_min()) * 0.999_999;
        let b = l.beta(&slip(eps, re));
        prop_assert!(b.is_finite() && b >= 0.0, "{l:?} eps {eps} re {re}: {b}");
    }

    #[test]
    fn blended_law_continuous(eps in 0.31..0.99f64, re in 0.0..1e4f64) {
        // Relative change over d eps = 1e-9 below 1e-6 (the switch function's
        // slope is 150 * 1.75 / pi = 84 at 0.8: 8e-8 per 1e-9).
        let a = DragLaw::HuilinGidaspow.beta(&slip(eps, re));
        let b = DragLaw::HuilinGidaspow.beta(&slip(eps + 1e-9, re));
        prop_assert!((a - b).abs() <= 1e-6 * a.max(b));
    }

    #[test]
    fn conversions_round_trip(beta in 0.0..1e6f64, eps in 0.01..0.999f64, v in 1e-12..1e-6f64) {
        for c in [Convention::ModelA, Convention::ModelB, Convention::PerParticleModelA, Convention::PerParticleModelB] {
            let back = c.to_granflow(c.from_granflow(beta, eps, v), eps, v);
            prop_assert!((back - beta).abs() <= 1e-12 * beta.max(1e-300));
        }
    }

    #[test]
    fn bad_input_is_an_error(eps in prop_oneof![Just(0.0), Just(-0.1), Just(1.5), Just(f64::NAN)]) {
        prop_assert!(DragModel::new(DragLaw::Gidaspow).beta(eps, 1.0, 3e-3, 1.0, 2e-5).is_err());
    }
}

#[test]
fn newton_cap_is_continuous() {
    // Schiller-Naumann meets 0.44 at RE_CAP to rounding.
    let below = SingleSphere::SchillerNaumann.cd(RE_CAP * (1.0 - 1e-12));
    assert!((below - 0.44).abs() < 1e-12, "{below}");
    assert_eq!(SingleSphere::SchillerNaumann.cd(RE_CAP), 0.44);
}

#[test]
fn dilute_limit_is_the_single_sphere() {
    // As eps -> 1 the per-particle coefficient k tends to 3/4 C_d rho s / d
    // = 3/4 (C_d Re) mu / d^2 of Schiller-Naumann for Wen-Yu and Gidaspow
    // (capped C_d) and Tenneti (uncapped, so below RE_CAP); Beetstra, Di Felice and Koch-Hill tend to their own
    // single-sphere curves (measured here, and in the book), Ergun does not.
    let eps = 1.0 - 1e-9;
    for re in [0.1, 1.0, 10.0, 100.0, 500.0, 5000.0] {
        let s = slip(eps, re);
        let sn = 0.75 * SingleSphere::SchillerNaumann.cd_re(re) * s.viscosity
            / (s.diameter * s.diameter);
        for l in [DragLaw::WenYu, DragLaw::Gidaspow] {
            assert!((l.k(&s) / sn - 1.0).abs() < 1e-6, "{l:?} {re}");
        }
        // The blend keeps a weight 1 - w(1) = 1/2 - atan(52.5)/pi = 0.0061
        // on Ergun at eps = 1, whose inertial term 1.75 rho s / d survives:
        // -0.6 % at low Re to +2.6 % at Re 5000, not exact.
        let r = DragLaw::HuilinGidaspow.k(&s) / sn;
        assert!((r - 1.0).abs() < 3e-2, "blend {re}: {r}");
        if re < RE_CAP {
            // Tenneti's 0.48 phi^(1/3) term vanishes slowly: at phi = 1e-12 it
            // is 4.8e-5 of the Stokes drag.
            let s12 = slip(1.0 - 1e-12, re);
            assert!(
                (DragLaw::Tenneti.k(&s12) / sn - 1.0).abs() < 1e-4,
                "Tenneti {re}"
            );
        }
        // Measured ratios to Schiller-Naumann over 0.1 <= Re <= 5000 (their
        // own single-sphere fits): Beetstra 0.94-1.49 (largest at Re 500),
        // Di Felice 1.01-1.27; Koch-Hill's dilute branch
        // F = F_2 + F_3 Re/2 -> 1 + 0.0367 Re/2 falls to 0.62 at Re 100 (the
        // law is for phi > 0.01). The bounds below hold those with 5 % room.
        for l in [DragLaw::Beetstra, DragLaw::DiFelice] {
            let r = l.k(&s) / sn;
            let (lo, hi) = if l == DragLaw::Beetstra {
                (0.89, 1.56)
            } else {
                (0.96, 1.33)
            };
            assert!(r > lo && r < hi, "{l:?} at Re {re}: {r}");
        }
        let r = DragLaw::KochHill.k(&s) / sn;
        assert!(r > 0.59 && r < 1.06, "Koch-Hill at Re {re}: {r}");
        assert!(!DragLaw::Ergun.tends_to_single_sphere());
    }
}

#[test]
fn below_validity_policy() {
    let strict = DragModel {
        law: DragLaw::Tenneti,
        below: BelowValidity::Error,
    };
    let e = strict.beta(0.45, 1.0, 3e-3, 1.0, 2e-5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "gas fraction 0.45 is below the validity of tenneti (eps >= 0.5)"
    );
    let clamp = DragModel::new(DragLaw::Tenneti);
    let b = clamp.beta(0.45, 1.0, 3e-3, 1.0, 2e-5).unwrap();
    let at_min = clamp.beta(0.5, 1.0, 3e-3, 1.0, 2e-5).unwrap() / 0.5 * 0.55;
    assert!((b - at_min).abs() < 1e-12 * b);
}
