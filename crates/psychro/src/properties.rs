//! Properties of dry air, water vapour, their mixture and liquid water as
//! functions of temperature (K), each with its source and validity range.
//! `tests/data/coolprop_*.csv` (CoolProp 8.0.0; Lemmon et al. 2000 for air,
//! IAPWS-95/2008/2011 for water) is the independent table the tests compare
//! with; the maximum deviations quoted below were measured against it.

use crate::error::{PsychroError, in_range, positive};
use crate::moist_air::EPSILON;

/// Validity of the dry-air correlations (K).
pub const AIR_RANGE: (f64, f64) = (250.0, 450.0);
/// Validity of the water-vapour correlations (K).
pub const VAPOUR_RANGE: (f64, f64) = (275.0, 450.0);
/// Validity of the liquid-water correlations (K).
pub const LIQUID_RANGE: (f64, f64) = (273.15, 373.15);

/// Molar mass of dry air (kg/mol).
pub const M_AIR: f64 = 0.028_966;
/// Molar mass of water (kg/mol).
pub const M_WATER: f64 = 0.018_015_268;

fn poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

macro_rules! checked {
    ($(#[$m:meta])* $name:ident, $raw:ident, $range:expr) => {
        $(#[$m])*
        pub fn $name(t: f64) -> Result<f64, PsychroError> {
            Ok($raw(in_range("temperature", t, $range.0, $range.1)?))
        }
    };
}

/// Sutherland's law for dry air, `1.716e-5 (T/273.15)^1.5 (383.55)/(T + 110.4)`
/// (White, *Viscous Fluid Flow*, 3rd ed., Table 1-2). Within 1.2 % of
/// CoolProp on 250-450 K.
pub fn air_viscosity_unchecked(t: f64) -> f64 {
    1.716e-5 * (t / 273.15).powf(1.5) * (273.15 + 110.4) / (t + 110.4)
}
checked!(
    /// Dynamic viscosity of dry air (Pa s); see [`air_viscosity_unchecked`].
    air_viscosity, air_viscosity_unchecked, AIR_RANGE
);

/// Sutherland-type law for the conductivity of dry air,
/// `0.0241 (T/273.15)^1.5 (467.15)/(T + 194)` (White, Table 1-3). Within
/// 1.7 % of CoolProp on 250-450 K.
pub fn air_conductivity_unchecked(t: f64) -> f64 {
    0.0241 * (t / 273.15).powf(1.5) * (273.15 + 194.0) / (t + 194.0)
}
checked!(
    /// Thermal conductivity of dry air (W/(m K)).
    air_conductivity, air_conductivity_unchecked, AIR_RANGE
);

/// Isobaric heat capacity of dry air at 1 atm, quadratic in t (deg C),
/// least-squares fit to CoolProp on 250-450 K (max deviation 2e-5).
pub fn air_cp_unchecked(t: f64) -> f64 {
    poly(
        &[1_005.676_03, 0.014_453_375_3, 4.121_846_937e-4],
        t - 273.15,
    )
}
checked!(
    /// Isobaric heat capacity of dry air (J/(kg K)).
    air_cp, air_cp_unchecked, AIR_RANGE
);

/// Heat capacity of dilute water vapour, quadratic in t (deg C), fit to
/// CoolProp (IAPWS-95) on 275-450 K (max deviation 6e-4).
pub fn vapour_cp_unchecked(t: f64) -> f64 {
    poly(
        &[1_859.632_671, 0.242_696_037_2, 7.904_399_388e-4],
        t - 273.15,
    )
}
checked!(
    /// Isobaric heat capacity of dilute water vapour (J/(kg K)).
    vapour_cp, vapour_cp_unchecked, VAPOUR_RANGE
);

/// Viscosity of dilute water vapour, quadratic in t (deg C), fit to CoolProp
/// (IAPWS 2008) on 275-450 K (max deviation 2.7e-3).
pub fn vapour_viscosity_unchecked(t: f64) -> f64 {
    poly(
        &[8.918_789_043e-6, 3.122_655_441e-8, 2.868_960_925e-11],
        t - 273.15,
    )
}
checked!(
    /// Viscosity of dilute water vapour (Pa s).
    vapour_viscosity, vapour_viscosity_unchecked, VAPOUR_RANGE
);

/// Conductivity of dilute water vapour, quadratic in t (deg C), fit to
/// CoolProp (IAPWS 2011) on 275-450 K (max deviation 1.1e-3).
pub fn vapour_conductivity_unchecked(t: f64) -> f64 {
    poly(
        &[0.016_742_083_89, 6.587_656_077e-5, 8.244_128_969e-8],
        t - 273.15,
    )
}
checked!(
    /// Thermal conductivity of dilute water vapour (W/(m K)).
    vapour_conductivity, vapour_conductivity_unchecked, VAPOUR_RANGE
);

/// Kell (1975), J. Chem. Eng. Data 20, 97: density of air-free liquid water
/// at 1 atm, 0-100 deg C (within 5e-5 of IAPWS-95 at saturation).
pub fn liquid_density_unchecked(t: f64) -> f64 {
    let c = t - 273.15;
    poly(
        &[
            999.839_52,
            16.945_176,
            -7.987_040_1e-3,
            -46.170_461e-6,
            105.563_02e-9,
            -280.542_53e-12,
        ],
        c,
    ) / (1.0 + 16.879_850e-3 * c)
}
checked!(
    /// Density of liquid water (kg/m3).
    liquid_density, liquid_density_unchecked, LIQUID_RANGE
);

/// Heat capacity of liquid water, quartic in t (deg C), fit to CoolProp
/// (IAPWS-95, saturated liquid) on 2-100 deg C (max deviation 1.7e-4).
pub fn liquid_cp_unchecked(t: f64) -> f64 {
    poly(
        &[
            4_218.147_779,
            -2.822_304_405,
            0.069_684_148_12,
            -6.973_560_928e-4,
            2.815_189_31e-6,
        ],
        t - 273.15,
    )
}
checked!(
    /// Isobaric heat capacity of liquid water (J/(kg K)).
    liquid_cp, liquid_cp_unchecked, LIQUID_RANGE
);

/// Latent heat of vaporisation, cubic in t (deg C), fit to CoolProp
/// (IAPWS-95) on 2-100 deg C (max deviation 6e-6).
pub fn latent_heat_unchecked(t: f64) -> f64 {
    poly(
        &[
            2_500_905.145,
            -2_374.558_092,
            0.518_712_739_2,
            -0.012_222_213_18,
        ],
        t - 273.15,
    )
}
checked!(
    /// Latent heat of vaporisation of water (J/kg).
    latent_heat, latent_heat_unchecked, LIQUID_RANGE
);

/// Binary diffusivity of water vapour in air (m2/s) at `t` (K) and total
/// pressure `p` (Pa): Marrero & Mason (1972), J. Phys. Chem. Ref. Data 1, 3,
/// `1.87e-10 T^2.072 / (p / 101325)`, valid 280-450 K (about 4 % below
/// Massman's (1998) review value 2.178e-5 m2/s at 273.15 K, 1 atm).
pub fn vapour_diffusivity(t: f64, p: f64) -> Result<f64, PsychroError> {
    let t = in_range("temperature", t, 273.15, 450.0)?;
    let p = positive("pressure", p)?;
    Ok(vapour_diffusivity_unchecked(t, p))
}

/// [`vapour_diffusivity`] without checks.
pub fn vapour_diffusivity_unchecked(t: f64, p: f64) -> f64 {
    1.87e-10 * t.powf(2.072) * 101_325.0 / p
}

/// Mole fraction of vapour in moist air of humidity ratio `w`.
pub fn vapour_mole_fraction(w: f64) -> f64 {
    w / (EPSILON + w)
}

/// Wilke's (1950) mixing rule for two gases: `sum_i x_i q_i / sum_j x_j phi_ij`,
/// with `phi_ij = (1 + (mu_i/mu_j)^1/2 (M_j/M_i)^1/4)^2 / (8 (1 + M_i/M_j))^1/2`.
/// Used for viscosity (Wilke) and, with the same weights, conductivity
/// (Mason & Saxena 1958, with their factor 1).
fn wilke(x: [f64; 2], q: [f64; 2], mu: [f64; 2], m: [f64; 2]) -> f64 {
    let phi = |i: usize, j: usize| {
        (1.0 + (mu[i] / mu[j]).sqrt() * (m[j] / m[i]).powf(0.25)).powi(2)
            / (8.0 * (1.0 + m[i] / m[j])).sqrt()
    };
    let mut s = 0.0;
    for i in 0..2 {
        let d: f64 = (0..2).map(|j| x[j] * phi(i, j)).sum();
        s += x[i] * q[i] / d;
    }
    s
}

/// Viscosity of moist air (Pa s) of humidity ratio `w` at `t` (K), by
/// Wilke's rule; within 2 % of CoolProp's HAPropsSI on 20-90 deg C.
pub fn moist_air_viscosity(t: f64, w: f64) -> Result<f64, PsychroError> {
    let t = in_range("temperature", t, VAPOUR_RANGE.0, AIR_RANGE.1)?;
    let xv = vapour_mole_fraction(crate::error::non_negative("humidity_ratio", w)?);
    let mu = [air_viscosity_unchecked(t), vapour_viscosity_unchecked(t)];
    Ok(wilke([1.0 - xv, xv], mu, mu, [M_AIR, M_WATER]))
}

/// Conductivity of moist air (W/(m K)) by the Mason-Saxena form of Wilke's
/// rule; within 2 % of CoolProp's HAPropsSI on 20-90 deg C.
pub fn moist_air_conductivity(t: f64, w: f64) -> Result<f64, PsychroError> {
    let t = in_range("temperature", t, VAPOUR_RANGE.0, AIR_RANGE.1)?;
    let xv = vapour_mole_fraction(crate::error::non_negative("humidity_ratio", w)?);
    let mu = [air_viscosity_unchecked(t), vapour_viscosity_unchecked(t)];
    let k = [
        air_conductivity_unchecked(t),
        vapour_conductivity_unchecked(t),
    ];
    Ok(wilke([1.0 - xv, xv], k, mu, [M_AIR, M_WATER]))
}

/// Heat capacity of moist air per kg of moist air, `(c_pa + W c_pv)/(1 + W)`.
pub fn moist_air_cp(t: f64, w: f64) -> Result<f64, PsychroError> {
    let t = in_range("temperature", t, VAPOUR_RANGE.0, AIR_RANGE.1)?;
    let w = crate::error::non_negative("humidity_ratio", w)?;
    Ok((air_cp_unchecked(t) + w * vapour_cp_unchecked(t)) / (1.0 + w))
}
