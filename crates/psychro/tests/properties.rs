//! Property tests of psychrometrics and the film model (proptest).

use granflow_psychro::*;
use proptest::prelude::*;

fn air() -> Psychrometrics {
    Psychrometrics::new(101_325.0).unwrap()
}

proptest! {
    #[test]
    fn saturation_pressure_increases(t in 174.0..472.0f64, dt in 1e-3..1.0f64) {
        for c in [SaturationCurve::AshraeHylandWexler, SaturationCurve::Iapws97, SaturationCurve::Magnus] {
            let (lo, hi) = c.valid_range();
            if t < lo || t + dt > hi { continue; }
            prop_assert!(c.pressure(t + dt).unwrap() > c.pressure(t).unwrap());
        }
    }

    #[test]
    fn humidity_ratio_round_trips(pw in 0.0..50_000.0f64) {
        let a = air();
        let w = a.humidity_ratio(pw).unwrap();
        let back = a.vapour_pressure(w).unwrap();
        prop_assert!((back - pw).abs() <= 1e-10 * pw.max(1.0));
    }

    #[test]
    fn wet_bulb_between_dew_point_and_dry_bulb(t in 275.0..370.0f64, frac in 0.01..1.0f64) {
        let a = air();
        let w = frac * a.saturation_humidity_ratio(t).unwrap();
        let wb = a.wet_bulb(t, w).unwrap();
        let dp = a.dew_point(w).unwrap();
        prop_assert!(wb <= t + 1e-9 && wb >= dp - 1e-9, "dp {dp} wb {wb} t {t}");
        // The film balance is for liquid water: a surface that would freeze
        // is an error, never a wrong number.
        match a.psychrometric_wet_bulb(t, w, 1.0) {
            Ok(pwb) => prop_assert!(pwb <= t + 1e-9 && pwb >= dp - 1e-9),
            Err(e) => prop_assert!(wb < 274.0, "{e}"),
        }
    }

    #[test]
    fn relative_humidity_round_trips(t in 250.0..370.0f64, rh in 0.0..1.0f64) {
        let a = air();
        let w = a.humidity_ratio_from_rh(t, rh).unwrap();
        prop_assert!((a.relative_humidity(t, w).unwrap() - rh).abs() < 1e-12);
    }

    #[test]
    fn film_mass_bounded_and_never_above_gas(
        tp in 280.0..348.0f64, tgas in 300.0..370.0f64, y in 0.0..0.02f64,
        alpha in 10.0..800.0f64, lewis in 0.6..1.3f64, logdt in -7.0..1.0f64,
        cover in 0.0..1.0f64, steps in 1usize..20)
    {
        let params = FilmParams::paper();
        let d = 3e-3;
        let m = 1500.0 * std::f64::consts::PI / 6.0 * d * d * d;
        let tp = tp.min(tgas);
        let mut p = WetParticle::dry(d, m, tp).unwrap();
        let full = p.full_cover_mass(&params);
        deposit(&mut p, &params, &Suspension { mass: cover * full, solids_fraction: 0.0, temperature: tp }).unwrap();
        // Transfer coefficients of air and water: the psychrometric ratio
        // alpha / (beta_m c_h) is 0.85-0.9 for air-water (Lewis); far outside
        // that range a dry gas cools the film below freezing, which the
        // liquid-film model refuses with an error.
        let beta = alpha / (lewis * (1006.0 + 1860.0 * y));
        let gas = Surroundings { temperature: tgas, humidity_ratio: y, pressure: 101_325.0,
            alpha, beta_mass: beta, curve: SaturationCurve::AshraeHylandWexler };
        for _ in 0..steps {
            // Unsaturated gas only: a humid gas on a cold film condenses.
            if y > air().saturation_humidity_ratio(p.film_temperature.max(273.16)).unwrap() { break; }
            dry(&mut p, &params, &gas, 10f64.powf(logdt)).unwrap();
            prop_assert!(p.film_mass >= 0.0 && p.film_mass <= full * (1.0 + 1e-12));
            // Drying never heats film or particle above the gas when both
            // start at or below it.
            prop_assert!(p.film_temperature <= tgas + 1e-9);
            prop_assert!(p.temperature <= tgas + 1e-9);
        }
    }
}

#[test]
fn full_film_returns_the_excess() {
    let params = FilmParams::paper();
    let mut p = WetParticle::dry(3e-3, 2.12e-5, 300.0).unwrap();
    let full = p.full_cover_mass(&params);
    let s = Suspension {
        mass: 3.0 * full,
        solids_fraction: 0.5,
        temperature: 300.0,
    };
    let d = deposit(&mut p, &params, &s).unwrap();
    assert!((p.film_mass - full).abs() < 1e-18);
    assert!((d.water - full).abs() < 1e-18);
    assert!((d.solids - full).abs() < 1e-18); // as much solids as water at x = 0.5
    assert!((d.returned_mass - full).abs() < 1e-18);
    // Nothing more is taken once the film is full.
    let d2 = deposit(&mut p, &params, &s).unwrap();
    assert_eq!(d2.water, 0.0);
    assert_eq!(d2.returned_mass, s.mass);
}

#[test]
fn huge_step_dries_completely_without_negative_mass() {
    let params = FilmParams::paper();
    let mut p = WetParticle::dry(3e-3, 2.12e-5, 348.15).unwrap();
    let full = p.full_cover_mass(&params);
    deposit(
        &mut p,
        &params,
        &Suspension {
            mass: full,
            solids_fraction: 0.0,
            temperature: 348.15,
        },
    )
    .unwrap();
    let gas = Surroundings {
        temperature: 348.15,
        humidity_ratio: 0.005,
        pressure: 101_325.0,
        alpha: 150.0,
        beta_mass: 0.15,
        curve: SaturationCurve::AshraeHylandWexler,
    };
    let h0 = p.enthalpy(&params);
    let src = dry(&mut p, &params, &gas, 1.0e6).unwrap();
    assert_eq!(p.film_mass, 0.0);
    let h1 = p.enthalpy(&params);
    assert!(
        (h1 - h0 + src.vapour_enthalpy + src.sensible_heat).abs()
            < 1e-12 * h0.abs().max(src.vapour_enthalpy.abs())
    );
}

#[test]
fn bad_input_names_the_parameter() {
    let e = Psychrometrics::new(101_325.0)
        .unwrap()
        .relative_humidity(300.0, 0.5)
        .unwrap_err();
    assert!(e.to_string().starts_with("relative_humidity = "), "{e}");
    let e = Psychrometrics::new(-1.0).unwrap_err();
    assert!(e.to_string().starts_with("pressure = -1"), "{e}");
    let e = properties::air_viscosity(100.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "temperature = 100 is outside the valid range [250, 450]"
    );
    let e = WetParticle::dry(-3e-3, 1e-5, 300.0).unwrap_err();
    assert!(e.to_string().starts_with("diameter = -0.003"), "{e}");
    let e = Psychrometrics::new(101_325.0)
        .unwrap()
        .humidity_ratio_from_rh(300.0, 1.2)
        .unwrap_err();
    assert!(e.to_string().starts_with("relative_humidity = 1.2"), "{e}");
}

/// Regression (issue 17): the wet-bulb equation switched from water to ice
/// at 273.16 K instead of at 0 C, and near freezing the two branches have
/// different roots: 5 C, W = 0.001855 kg/kg gave -0.203 C where PsychroLib
/// 2.5 gives +0.1454 C (`tests/data/psychro_freezing.csv`).
#[test]
fn wet_bulb_switches_to_ice_at_the_freezing_point() {
    let air = granflow_psychro::Psychrometrics::new(101_325.0).unwrap();
    let twb = air.wet_bulb(278.15, 0.001855).unwrap() - 273.15;
    assert!((twb - 0.145_370_2).abs() < 2e-3, "{twb}");
}
