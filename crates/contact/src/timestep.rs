//! Time-step estimates: the Rayleigh time step and Hertz's closed-form
//! impact (duration, maximum overlap, peak force), so that a scene can be
//! checked before it runs.

use crate::error::{ContactError, positive};
use crate::material::Sphere;
use crate::pair::PairProperties;

/// Rayleigh time step `pi R sqrt(rho / G) / (0.1631 nu + 0.8766)` (s): the
/// time a Rayleigh surface wave takes to cross a particle (Li, Xu & Thornton
/// 2005, Powder Technol. 160, 219). DEM steps are usually 10-40 % of it.
///
/// # Examples
/// The paper's particle (paper-parameters.toml: 1.99e-5 s):
/// ```
/// use granflow_contact::{rayleigh_time_step, Material, Sphere};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// assert!((rayleigh_time_step(&p) - 1.99e-5).abs() < 5e-8);
/// ```
pub fn rayleigh_time_step(p: &Sphere) -> f64 {
    let nu = p.material().poisson_ratio();
    std::f64::consts::PI * p.radius() * (p.density() / p.material().shear_modulus()).sqrt()
        / (0.1631 * nu + 0.8766)
}

/// Hertz's elastic impact at normal approach speed `v` (Johnson 1985, §11.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzImpact {
    /// `delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)` (m).
    pub max_overlap: f64,
    /// `F_max = 4/3 E* sqrt(R*) delta_max^(3/2)` (N).
    pub peak_force: f64,
    /// `t_c = 2 I delta_max / v`, `I = integral_0^1 (1 - x^(5/2))^(-1/2) dx
    /// = (2/5) B(2/5, 1/2) = 1.47162...` (s); `2 I (15/16)^(2/5) = 2.8682`,
    /// the constant of the usual `2.868 (m*^2 / (R* E*^2 v))^(1/5)`.
    pub duration: f64,
}

/// `2 I = (4/5) B(2/5, 1/2)`, the dimensionless Hertz contact duration in
/// units of `delta_max / v`.
pub fn hertz_duration_constant() -> f64 {
    0.8 * (ln_gamma(0.4) + ln_gamma(0.5) - ln_gamma(0.9)).exp()
}

/// The closed-form elastic Hertz impact of `pair` at approach speed `v`.
///
/// # Examples
/// Two of the paper's particles: t_c = 6.96e-5 s at 1 m/s and
/// delta_max = 1.61e-4 m at 11 m/s (paper-parameters.toml).
/// ```
/// use granflow_contact::{hertz_impact, Material, PairProperties, Sphere};
/// let p = Sphere::new(1.5e-3, 1500.0, Material::from_shear_modulus(1.0e8, 0.25).unwrap()).unwrap();
/// let pair = PairProperties::particle_particle(&p, &p);
/// assert!((hertz_impact(&pair, 1.0).unwrap().duration - 6.96e-5).abs() < 5e-8);
/// assert!((hertz_impact(&pair, 11.0).unwrap().max_overlap - 1.61e-4).abs() < 5e-7);
/// ```
pub fn hertz_impact(pair: &PairProperties, v: f64) -> Result<HertzImpact, ContactError> {
    let v = positive("impact_velocity", v)?;
    let sr = pair.r_eff.sqrt();
    let max_overlap = (15.0 * pair.m_eff * v * v / (16.0 * pair.e_eff * sr)).powf(0.4);
    Ok(HertzImpact {
        max_overlap,
        peak_force: 4.0 / 3.0 * pair.e_eff * sr * max_overlap.powf(1.5),
        duration: hertz_duration_constant() * max_overlap / v,
    })
}

/// `ln Gamma(x)` for `x > 0` by the Lanczos approximation (g = 7, n = 9;
/// relative error below 1e-14, Press et al., *Numerical Recipes*, §6.1).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_known_values() {
        // Gamma(1/2) = sqrt(pi), Gamma(5) = 24, Gamma(0.4) = 2.218159543757688
        // (Abramowitz & Stegun, Table 6.1). Tolerance 1e-13: Lanczos accuracy.
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(5.0) - 24.0_f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.4) - 2.218_159_543_757_688_f64.ln()).abs() < 1e-13);
    }

    #[test]
    fn duration_constant_matches_quadrature() {
        // Independent check: midpoint quadrature of (1 - x^2.5)^(-1/2) after
        // the substitution x = 1 - s^2 that removes the end singularity.
        let n = 200_000;
        let mut sum = 0.0;
        for i in 0..n {
            let s = (i as f64 + 0.5) / n as f64;
            let x: f64 = 1.0 - s * s;
            sum += 2.0 * s / (1.0 - x.powf(2.5)).sqrt() / n as f64;
        }
        assert!((2.0 * sum - hertz_duration_constant()).abs() < 1e-8);
        assert!((hertz_duration_constant() * (15.0_f64 / 16.0).powf(0.4) - 2.868).abs() < 5e-4);
    }
}
