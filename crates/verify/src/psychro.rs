//! Verification of `granflow-psychro`.
//!
//! One file for the crate's 4 cases (each a function with its reference,
//! tolerance and the reason for it), so that they read as the crate's rows
//! of the verification table; the file is above 600 lines for that reason.
//!
//! - `psychrometrics`: against `crates/psychro/tests/data/psychro_oracle.csv`
//!   (PsychroLib 2.5.0 and CoolProp 8.0.0, 20-90 deg C, W = 0.001-0.03, 1 atm)
//!   and the CoolProp property tables beside it.
//! - `lumped-heating`: a dry 3.6 mm particle (8850 kg/m3, c_p 55 J/(kg K),
//!   373.15 K) in 6 m/s air at 298.15 K, Ranz-Marshall: the film model's dry
//!   step against the analytic exponential built from CoolProp's air
//!   properties.
//! - `film-wet-bulb`: a wet particle in 75 deg C air with Y = 0.005: the
//!   settled film temperature, the evaporation flux and the decay of the
//!   wetted area against the wet-bulb temperature and the analytic solution.
//! - `film-balance`: random deposition and drying sequences; water and
//!   energy balances to rounding.

use granflow_psychro::properties as props;
use granflow_psychro::*;

use super::{Case, Options, Quantity, csv, timed};

const ORACLE: &str = include_str!("../../psychro/tests/data/psychro_oracle.csv");
const FREEZING: &str = include_str!("../../psychro/tests/data/psychro_freezing.csv");
const AIR: &str = include_str!("../../psychro/tests/data/coolprop_air.csv");
const VAPOUR: &str = include_str!("../../psychro/tests/data/coolprop_vapour.csv");
const LIQUID: &str = include_str!("../../psychro/tests/data/coolprop_liquid.csv");
const LUMPED: &str = include_str!("../../psychro/tests/data/lumped_air_298K.csv");

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "psychrometrics",
            description: "saturation pressure, humidity, wet bulb, dew point, enthalpy, volume, properties against PsychroLib 2.5 and CoolProp 8.0",
            run: psychrometrics,
            sweep: None,
        },
        Case {
            name: "lumped-heating",
            description: "dry 3.6 mm particle cooling in 6 m/s air (Ranz-Marshall) against the analytic exponential",
            run: lumped,
            sweep: Some(lumped_sweep),
        },
        Case {
            name: "film-wet-bulb",
            description: "wet particle in 75 C air, Y = 0.005: film at the wet bulb, evaporation rate, wetted-area decay",
            run: wet_bulb,
            sweep: None,
        },
        Case {
            name: "film-balance",
            description: "random deposition/drying sequences, dt 1e-7..1 s: water and energy balances, film mass >= 0",
            run: balance,
            sweep: None,
        },
    ]
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name} in the shipped table"))
}

fn psychrometrics(opts: &Options) -> Vec<Quantity> {
    const C: &str = "psychrometrics";
    let air = Psychrometrics::new(101_325.0).expect("1 atm");
    let if97 = SaturationCurve::Iapws97;
    let (h, rows) = csv(ORACLE);
    let mut out = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if opts.quick && i % 5 != 0 {
            continue;
        }
        let (tc, w) = (r[col(&h, "T_C")], r[col(&h, "W")]);
        let t = tc + 273.15;
        let tag = format!("T{tc}_W{w}");
        let g = |n: &str| r[col(&h, n)];
        let ((psat, p97, wsat, rh, twb, tdp, en, v, mu, k), wall) = timed(|| {
            (
                air.saturation_pressure(t).expect("in range"),
                if97.pressure(t).expect("in range"),
                air.saturation_humidity_ratio(t).expect("in range"),
                air.relative_humidity(t, w).expect("in range"),
                air.wet_bulb(t, w).expect("in range") - 273.15,
                air.dew_point(w).expect("in range") - 273.15,
                air.enthalpy(t, w).expect("in range"),
                air.specific_volume(t, w).expect("in range"),
                props::moist_air_viscosity(t, w).expect("in range"),
                props::moist_air_conductivity(t, w).expect("in range"),
            )
        });
        // Tolerances against PsychroLib (the issue's): p_sat 0.05 %, wet
        // bulb 0.05 K, enthalpy 0.1 %, RH 0.2 %; the same equations, so the
        // errors are rounding. Dew point 0.05 K, volume 0.1 % likewise.
        let q = [
            Quantity::new(
                C,
                format!("p_sat_ashrae/{tag}"),
                g("Psat_psy"),
                psat,
                5e-4,
                wall,
            ),
            // IF97 region 4 is one closed formula: 1e-9 is rounding.
            Quantity::new(
                C,
                format!("p_sat_if97/{tag}"),
                g("Psat_IF97"),
                p97,
                1e-9,
                wall,
            ),
            // IF97 vs IAPWS-95 (the scientific formulation): IF97's stated
            // consistency is 0.025 % in p_s.
            Quantity::new(
                C,
                format!("p_sat_if97_vs_iapws95/{tag}"),
                g("Psat_IAPWS95"),
                p97,
                2.5e-4,
                wall,
            ),
            Quantity::new(C, format!("w_sat/{tag}"), g("Wsat_psy"), wsat, 5e-4, wall),
            Quantity::new(
                C,
                format!("relative_humidity/{tag}"),
                g("RH_psy"),
                rh,
                2e-3,
                wall,
            ),
            Quantity::absolute(
                C,
                format!("wet_bulb_C/{tag}"),
                g("Twb_psy"),
                twb,
                0.05,
                wall,
            ),
            Quantity::absolute(
                C,
                format!("dew_point_C/{tag}"),
                g("Tdp_psy"),
                tdp,
                0.05,
                wall,
            ),
            Quantity::new(C, format!("enthalpy/{tag}"), g("h_psy"), en, 1e-3, wall),
            Quantity::new(
                C,
                format!("specific_volume/{tag}"),
                g("v_psy"),
                v,
                1e-3,
                wall,
            ),
            // Against CoolProp's real-gas HAPropsSI: the ideal-gas ASHRAE
            // equations omit the enhancement factor (0.4-0.5 % in p_w at
            // 1 atm) and CoolProp's Wsat includes it: 1.5 % covers 20-90 C.
            Quantity::new(
                C,
                format!("w_sat_vs_coolprop/{tag}"),
                g("Wsat_CP"),
                wsat,
                1.5e-2,
                wall,
            ),
            Quantity::new(
                C,
                format!("relative_humidity_vs_coolprop/{tag}"),
                g("RH_CP"),
                rh,
                1e-2,
                wall,
            ),
            Quantity::absolute(
                C,
                format!("wet_bulb_vs_coolprop_C/{tag}"),
                g("Twb_CP"),
                twb,
                0.1,
                wall,
            ),
            Quantity::new(
                C,
                format!("enthalpy_vs_coolprop/{tag}"),
                g("h_CP"),
                en,
                3e-3,
                wall,
            ),
            // Wilke/Mason-Saxena mixing of Sutherland air and the vapour fits:
            // 2 % (Sutherland alone is within 1.2 %/1.7 % of CoolProp).
            Quantity::new(
                C,
                format!("viscosity_vs_coolprop/{tag}"),
                g("mu_CP"),
                mu,
                2e-2,
                wall,
            ),
            Quantity::new(
                C,
                format!("conductivity_vs_coolprop/{tag}"),
                g("k_CP"),
                k,
                2e-2,
                wall,
            ),
        ];
        out.extend(q.into_iter().map(|q| q.param("T_C", tc).param("W", w)));
    }
    // Property tables (CoolProp 8.0.0).
    table(
        &mut out,
        AIR,
        &[
            ("air_cp", "cp_J_kgK", props::air_cp, 4e-5),
            ("air_viscosity", "mu_Pa_s", props::air_viscosity, 2.4e-2),
            (
                "air_conductivity",
                "k_W_mK",
                props::air_conductivity,
                3.4e-2,
            ),
        ],
    );
    table(
        &mut out,
        VAPOUR,
        &[
            ("vapour_cp", "cp_J_kgK", props::vapour_cp, 1.2e-3),
            (
                "vapour_viscosity",
                "mu_Pa_s",
                props::vapour_viscosity,
                5.4e-3,
            ),
            (
                "vapour_conductivity",
                "k_W_mK",
                props::vapour_conductivity,
                2.2e-3,
            ),
        ],
    );
    table(
        &mut out,
        LIQUID,
        &[
            ("liquid_density", "rho_kg_m3", props::liquid_density, 1e-4),
            ("liquid_cp", "cp_J_kgK", props::liquid_cp, 3.4e-4),
            ("latent_heat", "h_fg_J_kg", props::latent_heat, 1.2e-5),
            (
                "p_sat_if97_liquid_table",
                "p_sat_Pa",
                |t| SaturationCurve::Iapws97.pressure(t),
                2.5e-4,
            ),
        ],
    );
    // Diffusivity: Massman (1998) review value at 273.15 K, 1 atm,
    // 2.178e-5 m2/s; Marrero & Mason lie 4 % below it: tolerance 5 %.
    let d = props::vapour_diffusivity(273.15, 101_325.0).expect("in range");
    out.push(Quantity::new(
        C,
        "vapour_diffusivity/massman1998_273K",
        2.178e-5,
        d,
        5e-2,
        0.0,
    ));
    // Wet bulbs near 0 C against PsychroLib 2.5 (the same saturation curve
    // and the same water/ice switch at 0 C): 2e-3 K covers both
    // bisections' tolerances and the table's digits; the two branches'
    // roots are ~0.35 K apart, so a wrong switch fails by far.
    let (fh, frows) = csv(FREEZING);
    for r in &frows {
        let (tc, w) = (r[col(&fh, "T_C")], r[col(&fh, "W")]);
        let (twb, wall) = timed(|| air.wet_bulb(tc + 273.15, w).map(|t| t - 273.15));
        match twb {
            Ok(twb) => out.push(
                Quantity::absolute(
                    C,
                    format!("wet_bulb_near_freezing_C/T{tc}_W{w}"),
                    r[col(&fh, "Twb_psy")],
                    twb,
                    2e-3,
                    wall,
                )
                .param("source", "PsychroLib 2.5 GetTWetBulbFromHumRatio"),
            ),
            Err(e) => out.push(Quantity::absolute(
                C,
                format!("wet_bulb_near_freezing_C/T{tc}_W{w}: {e}"),
                r[col(&fh, "Twb_psy")],
                f64::NAN,
                2e-3,
                wall,
            )),
        }
    }
    out
}

/// A property of temperature with its checked range.
type Property = fn(f64) -> Result<f64, PsychroError>;

/// One quantity per row and property of a CoolProp table: (name, column,
/// property, tolerance). Tolerances: twice the deviation quoted in each
/// correlation's doc comment.
fn table(out: &mut Vec<Quantity>, text: &str, checks: &[(&str, &str, Property, f64)]) {
    let (h, rows) = csv(text);
    for r in &rows {
        let t = r[col(&h, "T_K")];
        for &(name, column, property, tol) in checks {
            let v = property(t).expect("table inside the valid range");
            out.push(
                Quantity::new(
                    "psychrometrics",
                    format!("{name}/T{t}"),
                    r[col(&h, column)],
                    v,
                    tol,
                    0.0,
                )
                .param("T_K", t),
            );
        }
    }
}

const LUMPED_D: f64 = 3.6e-3;
const LUMPED_RHO: f64 = 8850.0;
const LUMPED_CP: f64 = 55.0;
const LUMPED_T0: f64 = 373.15;
const LUMPED_TA: f64 = 298.15;

/// alpha from Ranz-Marshall with given air properties, W = 0 (Nu = Sh analogy
/// not needed: dry).
fn lumped_alpha(rho: f64, mu: f64, k: f64, cp: f64) -> f64 {
    let re = rho * 6.0 * LUMPED_D / mu;
    NusseltCorrelation::RanzMarshall.number(re, cp * mu / k, 1.0) * k / LUMPED_D
}

fn lumped_run(dt: f64) -> (Vec<(f64, f64, f64)>, f64) {
    let (h, rows) = csv(LUMPED);
    let r = &rows[0];
    let alpha_ref = lumped_alpha(
        r[col(&h, "rho_kg_m3")],
        r[col(&h, "mu_Pa_s")],
        r[col(&h, "k_W_mK")],
        r[col(&h, "cp_J_kgK")],
    );
    let air = Psychrometrics::new(101_325.0).expect("1 atm");
    let ta = LUMPED_TA;
    let alpha = lumped_alpha(
        air.density(ta, 0.0).expect("in range"),
        props::air_viscosity(ta).expect("in range"),
        props::air_conductivity(ta).expect("in range"),
        props::air_cp(ta).expect("in range"),
    );
    let mass = LUMPED_RHO * std::f64::consts::PI / 6.0 * LUMPED_D.powi(3);
    let params = FilmParams {
        solid_heat_capacity: LUMPED_CP,
        ..FilmParams::paper()
    };
    let gas = Surroundings {
        temperature: ta,
        humidity_ratio: 0.0,
        pressure: 101_325.0,
        alpha,
        beta_mass: 0.0,
        curve: SaturationCurve::AshraeHylandWexler,
    };
    let tau = LUMPED_RHO * LUMPED_CP * LUMPED_D / (6.0 * alpha_ref);
    let mut p = WetParticle::dry(LUMPED_D, mass, LUMPED_T0).expect("valid particle");
    let mut out = Vec::new();
    let mut t = 0.0;
    for target in [1.0, 2.0, 5.0] {
        while t < target - 1e-12 {
            let h = dt.min(target - t);
            dry(&mut p, &params, &gas, h).expect("valid step");
            t += h;
        }
        let exact = ta + (LUMPED_T0 - ta) * (-target / tau).exp();
        out.push((target, exact, p.temperature));
    }
    (out, alpha / alpha_ref)
}

/// T(1, 2, 5 s) at step `dt` against the analytic exponential.
fn lumped_at(dt: f64) -> Vec<Quantity> {
    let ((rows, ratio), wall) = timed(|| lumped_run(dt));
    rows.into_iter()
        .zip([341.7, 323.4, 303.1])
        .map(|((t, exact, got), about)| {
            // 0.3 K: Sutherland's air viscosity and conductivity lie 0.4 % and
            // 0.6 % below CoolProp at 298 K, which moves alpha by about 0.5 %
            // and T(t) by up to 0.2 K; the step itself is exact.
            Quantity::absolute(
                "lumped-heating",
                format!("temperature_K/t{t}s"),
                exact,
                got,
                0.3,
                wall,
            )
            .param("dt", dt)
            .param("alpha_over_alpha_coolprop", ratio)
            .param("issue_value_about", about)
        })
        .collect()
}

fn lumped(_: &Options) -> Vec<Quantity> {
    lumped_at(0.01)
}

fn lumped_sweep(_: &Options) -> Vec<Quantity> {
    [1.0, 0.1, 0.01, 1e-3]
        .into_iter()
        .flat_map(lumped_at)
        .collect()
}

/// The paper's particle fully wetted at 75 C in 75 C air, Y = 0.005, with
/// the given transfer coefficients; no particle-film conduction (so that the
/// film's balance per wetted area is independent of the area: see the
/// module doc). Returns the film temperatures at 20 s, the flux per wetted
/// area at 20 s, and the area ratio A(60)/A(20).
fn wet_run(alpha: f64, beta_mass: f64, dt: f64) -> (f64, f64, f64, f64) {
    let d = 3.0e-3;
    let mass = 1500.0 * std::f64::consts::PI / 6.0 * d * d * d;
    let params = FilmParams {
        film_particle_conductance: 0.0,
        ..FilmParams::paper()
    };
    let ta = 348.15;
    let gas = Surroundings {
        temperature: ta,
        humidity_ratio: 0.005,
        pressure: 101_325.0,
        alpha,
        beta_mass,
        curve: SaturationCurve::AshraeHylandWexler,
    };
    let mut p = WetParticle::dry(d, mass, ta).expect("valid");
    let full = p.full_cover_mass(&params);
    deposit(
        &mut p,
        &params,
        &Suspension {
            mass: full,
            solids_fraction: 0.0,
            temperature: ta,
        },
    )
    .expect("valid");
    let mut t = 0.0;
    let step_to = |p: &mut WetParticle, end: f64, t: &mut f64| {
        while *t < end - 1e-12 {
            let h = dt.min(end - *t);
            dry(p, &params, &gas, h).expect("valid");
            *t += h;
        }
    };
    step_to(&mut p, 20.0, &mut t);
    let (tf20, a20, m20) = (p.film_temperature, p.wetted_area(&params), p.film_mass);
    // Flux per wetted area over one short step.
    let small = 1e-3;
    dry(&mut p, &params, &gas, small).expect("valid");
    t += small;
    let flux = (m20 - p.film_mass) / (small * p.wetted_area(&params));
    step_to(&mut p, 60.0, &mut t);
    let ratio = p.wetted_area(&params) / a20;
    (tf20, flux, ratio, p.film_temperature)
}

fn wet_bulb(_: &Options) -> Vec<Quantity> {
    const C: &str = "film-wet-bulb";
    let air = Psychrometrics::new(101_325.0).expect("1 atm");
    let (ta, ya) = (348.15, 0.005);
    let (h, rows) = csv(ORACLE);
    let twb_psychrolib = rows
        .iter()
        .find(|r| r[col(&h, "T_C")] == 75.0 && r[col(&h, "W")] == 0.005)
        .map(|r| r[col(&h, "Twb_psy")])
        .expect("oracle row 75 C, W = 0.005");
    let ch = air.humid_heat(ya);
    let ll = FilmParams::paper();
    let ysat = |t: f64| air.saturation_humidity_ratio(t).expect("in range");
    let mut out = Vec::new();
    // (a) alpha / (beta_m c_h) = 1: the film settles at the thermodynamic
    // wet bulb. 0.05 K: the latent heat fit differs from ASHRAE's linear
    // 2501 - 2.326 t by 2e-4 at 28 C, about 0.01 K in the wet bulb.
    let alpha = 150.0;
    let ((tf, flux, ratio, _), wall) = timed(|| wet_run(alpha, alpha / ch, 0.01));
    out.push(
        Quantity::absolute(
            C,
            "film_temperature_C/lewis1",
            twb_psychrolib,
            tf - 273.15,
            0.05,
            wall,
        )
        .param("alpha", alpha)
        .param("reference", "PsychroLib 2.5 wet bulb"),
    );
    let analytic_flux = alpha / ch * (ysat(tf) - ya);
    // Flux and decay against the analytic constant-thickness solution at
    // the settled film temperature. Flux: measured as the mass lost over a
    // 1 ms step per end-of-step wetted area, which overstates it by
    // k dt / 2 = 1.5e-5 (k = beta_m dY / (rho_l L) = 0.03 /s): tolerance 1e-4.
    // Decay: the step integrates the film mass exactly at a settled T_f, so
    // only rounding remains: tolerance 1e-9.
    out.push(Quantity::new(
        C,
        "evaporation_flux/lewis1",
        analytic_flux,
        flux,
        1e-4,
        wall,
    ));
    let k = alpha / ch * (ysat(tf) - ya) / (ll.liquid_density * ll.film_thickness);
    out.push(
        Quantity::new(
            C,
            "wetted_area_ratio_60s_over_20s/lewis1",
            (-k * 40.0).exp(),
            ratio,
            1e-9,
            wall,
        )
        .param("decay_rate_per_s", k),
    );
    // (b) Ranz-Marshall Nu and Sh at 4 m/s slip: the settled film temperature
    // against the derived psychrometric wet bulb (the root of
    // alpha (T_a - T_f) = beta_m (Y_sat(T_f) - Y_a) h_fg(T_f)); 1e-3 K is
    // far below the transient left after 20 s (about 30 film time constants).
    let gas = GasProperties {
        density: air.density(ta, ya).expect("in range"),
        viscosity: props::moist_air_viscosity(ta, ya).expect("in range"),
        conductivity: props::moist_air_conductivity(ta, ya).expect("in range"),
        heat_capacity: props::moist_air_cp(ta, ya).expect("in range"),
        diffusivity: props::vapour_diffusivity(ta, 101_325.0).expect("in range"),
    };
    let tc = TransferCoefficients::new(NusseltCorrelation::RanzMarshall, &gas, 3e-3, 4.0, 1.0)
        .expect("valid");
    let lewis = tc.alpha / (tc.beta_mass * ch);
    let derived = air.psychrometric_wet_bulb(ta, ya, lewis).expect("in range");
    let ((tf, flux, ratio, tf60), wall) = timed(|| wet_run(tc.alpha, tc.beta_mass, 0.01));
    out.push(
        Quantity::absolute(
            C,
            "film_temperature_K/ranz_marshall",
            derived,
            tf,
            1e-3,
            wall,
        )
        .param("lewis_ratio", lewis)
        .param("alpha", tc.alpha)
        .param("beta_mass", tc.beta_mass),
    );
    out.push(Quantity::absolute(
        C,
        "film_temperature_K_at_60s/ranz_marshall",
        derived,
        tf60,
        1e-3,
        wall,
    ));
    let analytic_flux = tc.beta_mass * (ysat(derived) - ya);
    out.push(Quantity::new(
        C,
        "evaporation_flux/ranz_marshall",
        analytic_flux,
        flux,
        1e-4,
        wall,
    ));
    let k = analytic_flux / (ll.liquid_density * ll.film_thickness);
    out.push(
        Quantity::new(
            C,
            "wetted_area_ratio_60s_over_20s/ranz_marshall",
            (-k * 40.0).exp(),
            ratio,
            1e-9,
            wall,
        )
        .param("decay_rate_per_s", k),
    );
    out
}

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn balance(opts: &Options) -> Vec<Quantity> {
    const C: &str = "film-balance";
    let sequences = if opts.quick { 20 } else { 200 };
    let mut worst_water: f64 = 0.0;
    let mut worst_energy: f64 = 0.0;
    let mut min_mass = f64::MAX;
    let mut steps = 0usize;
    let params = FilmParams::paper();
    let (_, wall) = timed(|| {
        for seq in 0..sequences {
            let mut rng = Lcg(0x5EED + seq as u64);
            let d = 3.0e-3;
            let mass = 1500.0 * std::f64::consts::PI / 6.0 * d * d * d;
            let mut p = WetParticle::dry(d, mass, rng.range(290.0, 350.0)).expect("valid");
            let (w0, h0) = (p.film_mass, p.enthalpy(&params));
            let (mut water_in, mut vapour, mut energy_in, mut energy_out, mut scale) =
                (0.0, 0.0, 0.0, 0.0, 0.0f64);
            for _ in 0..200 {
                if rng.next() < 0.3 {
                    let s = Suspension {
                        mass: rng.range(0.0, 1.5) * p.full_cover_mass(&params),
                        solids_fraction: rng.range(0.0, 0.4),
                        temperature: rng.range(280.0, 340.0),
                    };
                    let dep = deposit(&mut p, &params, &s).expect("valid");
                    water_in += dep.water;
                    energy_in += dep.offered_enthalpy - dep.returned_enthalpy;
                    scale = scale.max(dep.offered_enthalpy.abs());
                } else {
                    let dt = 10f64.powf(rng.range(-7.0, 0.0));
                    let gas = Surroundings {
                        temperature: rng.range(300.0, 360.0),
                        humidity_ratio: rng.range(0.0, 0.02),
                        pressure: 101_325.0,
                        alpha: rng.range(10.0, 500.0),
                        beta_mass: rng.range(0.01, 0.5),
                        curve: SaturationCurve::AshraeHylandWexler,
                    };
                    let src = dry(&mut p, &params, &gas, dt).expect("valid step");
                    vapour += src.vapour_mass;
                    energy_out += src.vapour_enthalpy + src.sensible_heat;
                    scale = scale.max(src.vapour_enthalpy.abs() + src.sensible_heat.abs());
                }
                steps += 1;
                min_mass = min_mass.min(p.film_mass);
            }
            let water_scale = water_in.max(p.full_cover_mass(&params));
            worst_water =
                worst_water.max((p.film_mass - w0 - water_in + vapour).abs() / water_scale);
            let h1 = p.enthalpy(&params);
            scale = scale.max(h0.abs()).max(h1.abs());
            worst_energy = worst_energy.max((h1 - h0 - energy_in + energy_out).abs() / scale);
        }
    });
    vec![
        // 1e-12 relative: the bar; the bookkeeping is exact, so what
        // remains is rounding over 200 steps.
        Quantity::absolute(C, "water_balance_relative", 0.0, worst_water, 1e-12, wall)
            .param("sequences", sequences)
            .param("steps", steps),
        Quantity::absolute(C, "energy_balance_relative", 0.0, worst_energy, 1e-12, wall)
            .param("sequences", sequences),
        Quantity::absolute(
            C,
            "film_mass_negative_part",
            0.0,
            (-min_mass).max(0.0),
            0.0,
            wall,
        )
        .param("min_film_mass", min_mass),
    ]
}
