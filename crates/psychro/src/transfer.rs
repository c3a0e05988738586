//! Particle-gas heat and mass transfer: Nusselt correlations and the
//! heat/mass analogy.
//!
//! Convention: the caller gives the **interstitial** slip speed
//! `|u_g - v_p|` (the gas velocity in the pores, not the superficial one);
//! each correlation builds its Reynolds number as its source defines it:
//! Ranz-Marshall with the interstitial slip (`Re = rho |u - v| d / mu`),
//! Gunn and Wakao-Kaguei with the superficial slip (`Re = eps rho |u - v| d / mu`).
//! The Sherwood number is the Nusselt correlation with `Sc` in place of `Pr`
//! (Chilton-Colburn analogy). The mass transfer coefficient is returned in
//! m/s (`beta = Sh D / d`) and in kg/(m2 s) (`beta_mass = rho_g beta`): the
//! paper's `M_vap = beta A_film (Y_sat - Y_a)` with `Y` a mass ratio needs
//! the latter.

use crate::error::{PsychroError, in_range, positive};

/// A Nusselt-number correlation for a sphere in a gas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum NusseltCorrelation {
    /// Ranz & Marshall (1952), single sphere: `Nu = 2 + 0.6 Re^1/2 Pr^1/3`.
    #[default]
    RanzMarshall,
    /// Gunn (1978), Int. J. Heat Mass Transfer 21, 467, fixed and fluidized
    /// beds, eps in [0.35, 1], Re up to 1e5:
    /// `Nu = (7 - 10 eps + 5 eps^2)(1 + 0.7 Re^0.2 Pr^1/3) + (1.33 - 2.4 eps + 1.2 eps^2) Re^0.7 Pr^1/3`.
    Gunn,
    /// Wakao & Kaguei (1982), packed beds, Re in [15, 8500]:
    /// `Nu = 2 + 1.1 Re^0.6 Pr^1/3`.
    WakaoKaguei,
}

impl NusseltCorrelation {
    /// Nusselt (or, with `sc` for `pr`, Sherwood) number for interstitial
    /// Reynolds number `re_i = rho |u - v| d / mu`, Prandtl (Schmidt) number
    /// and gas fraction `eps`.
    ///
    /// # Examples
    /// ```
    /// use granflow_psychro::NusseltCorrelation;
    /// let nu = NusseltCorrelation::RanzMarshall.number(100.0, 0.7, 1.0);
    /// assert!((nu - (2.0 + 0.6 * 10.0 * 0.7f64.cbrt())).abs() < 1e-12);
    /// ```
    pub fn number(&self, re_i: f64, pr: f64, eps: f64) -> f64 {
        let p3 = pr.cbrt();
        match self {
            Self::RanzMarshall => 2.0 + 0.6 * re_i.sqrt() * p3,
            Self::Gunn => {
                let re = eps * re_i;
                (7.0 - 10.0 * eps + 5.0 * eps * eps) * (1.0 + 0.7 * re.powf(0.2) * p3)
                    + (1.33 - 2.4 * eps + 1.2 * eps * eps) * re.powf(0.7) * p3
            }
            Self::WakaoKaguei => 2.0 + 1.1 * (eps * re_i).powf(0.6) * p3,
        }
    }
}

/// The gas around a particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasProperties {
    /// Density (kg/m3).
    pub density: f64,
    /// Dynamic viscosity (Pa s).
    pub viscosity: f64,
    /// Thermal conductivity (W/(m K)).
    pub conductivity: f64,
    /// Isobaric heat capacity (J/(kg K)).
    pub heat_capacity: f64,
    /// Diffusivity of vapour in the gas (m2/s).
    pub diffusivity: f64,
}

/// Heat and mass transfer coefficients of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferCoefficients {
    /// Heat transfer coefficient alpha (W/(m2 K)).
    pub alpha: f64,
    /// Mass transfer coefficient beta (m/s).
    pub beta: f64,
    /// `rho_g beta` (kg/(m2 s)) per unit humidity-ratio difference.
    pub beta_mass: f64,
    /// Interstitial Reynolds number.
    pub reynolds: f64,
    /// Nusselt number.
    pub nusselt: f64,
    /// Sherwood number.
    pub sherwood: f64,
}

impl TransferCoefficients {
    /// Coefficients of a sphere of `diameter` (m) at interstitial slip speed
    /// `slip` (m/s) in gas fraction `eps`.
    ///
    /// # Examples
    /// The paper's particle (3 mm) at 4 m/s slip in 75 deg C air, dilute:
    /// ```
    /// use granflow_psychro::*;
    /// let t = 348.15;
    /// let gas = GasProperties {
    ///     density: Psychrometrics::new(101_325.0).unwrap().density(t, 0.005).unwrap(),
    ///     viscosity: properties::moist_air_viscosity(t, 0.005).unwrap(),
    ///     conductivity: properties::moist_air_conductivity(t, 0.005).unwrap(),
    ///     heat_capacity: properties::moist_air_cp(t, 0.005).unwrap(),
    ///     diffusivity: properties::vapour_diffusivity(t, 101_325.0).unwrap(),
    /// };
    /// let c = TransferCoefficients::new(NusseltCorrelation::RanzMarshall, &gas, 3e-3, 4.0, 1.0).unwrap();
    /// assert!(c.reynolds > 500.0 && c.reynolds < 700.0);
    /// assert!(c.alpha > 100.0 && c.alpha < 200.0);
    /// ```
    pub fn new(
        correlation: NusseltCorrelation,
        gas: &GasProperties,
        diameter: f64,
        slip: f64,
        eps: f64,
    ) -> Result<Self, PsychroError> {
        let d = positive("diameter", diameter)?;
        let slip = in_range("slip_speed", slip, 0.0, 1e3)?;
        let eps = in_range("gas_fraction", eps, 0.2, 1.0)?;
        let rho = positive("gas.density", gas.density)?;
        let mu = positive("gas.viscosity", gas.viscosity)?;
        let k = positive("gas.conductivity", gas.conductivity)?;
        let cp = positive("gas.heat_capacity", gas.heat_capacity)?;
        let dv = positive("gas.diffusivity", gas.diffusivity)?;
        let re = rho * slip * d / mu;
        let pr = cp * mu / k;
        let sc = mu / (rho * dv);
        let nusselt = correlation.number(re, pr, eps);
        let sherwood = correlation.number(re, sc, eps);
        let beta = sherwood * dv / d;
        Ok(Self {
            alpha: nusselt * k / d,
            beta,
            beta_mass: rho * beta,
            reynolds: re,
            nusselt,
            sherwood,
        })
    }
}
