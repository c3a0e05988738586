//! Moist air at a given total pressure: humidity ratio, vapour pressure,
//! relative humidity, dew point, enthalpy, volume and density, wet-bulb
//! temperatures (ASHRAE Handbook Fundamentals 2017, ch. 1; the equations of
//! PsychroLib 2.5, which is the independent oracle of the tests).
//!
//! Units: temperatures in K, pressures in Pa, humidity ratio `W` in kg water
//! per kg dry air, enthalpy in J per kg dry air.

use crate::error::{PsychroError, in_range, non_negative};
use crate::properties;
use crate::saturation::SaturationCurve;

/// The freezing point of water at one atmosphere (K): where the wet-bulb
/// equation switches from water to ice.
pub const FREEZING_POINT: f64 = 273.15;

/// Ratio of the molar masses of water and dry air, 18.015268 / 28.966
/// (ASHRAE 2017, Eq. 20).
pub const EPSILON: f64 = 0.621_945;

/// Psychrometric functions at one total pressure.
///
/// # Examples
/// The paper's air, 75 deg C and W = 0.005 at 1 atm:
/// ```
/// use granflow_psychro::Psychrometrics;
/// let air = Psychrometrics::new(101_325.0).unwrap();
/// let t = 348.15;
/// assert!((air.relative_humidity(t, 0.005).unwrap() - 0.020939).abs() < 1e-5);
/// assert!((air.wet_bulb(t, 0.005).unwrap() - (273.15 + 28.2539)).abs() < 1e-3);
/// assert!((air.enthalpy(t, 0.005).unwrap() - 88_652.5).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Psychrometrics {
    pressure: f64,
    curve: SaturationCurve,
}

impl Psychrometrics {
    /// At total pressure `pressure` (Pa), with the ASHRAE saturation curve.
    pub fn new(pressure: f64) -> Result<Self, PsychroError> {
        Self::with_curve(pressure, SaturationCurve::AshraeHylandWexler)
    }

    /// At total pressure `pressure` (Pa), with the given saturation curve.
    pub fn with_curve(pressure: f64, curve: SaturationCurve) -> Result<Self, PsychroError> {
        Ok(Self {
            pressure: in_range("pressure", pressure, 1.0e3, 1.0e7)?,
            curve,
        })
    }

    /// Total pressure (Pa).
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// The saturation curve in use.
    pub fn curve(&self) -> SaturationCurve {
        self.curve
    }

    /// Saturation vapour pressure (Pa) at `t` (K).
    pub fn saturation_pressure(&self, t: f64) -> Result<f64, PsychroError> {
        self.curve.pressure(t)
    }

    /// Humidity ratio from vapour partial pressure, `W = eps p_w / (p - p_w)`.
    pub fn humidity_ratio(&self, vapour_pressure: f64) -> Result<f64, PsychroError> {
        let pw = in_range(
            "vapour_pressure",
            vapour_pressure,
            0.0,
            self.pressure * (1.0 - 1e-12),
        )?;
        Ok(EPSILON * pw / (self.pressure - pw))
    }

    /// Vapour partial pressure from humidity ratio, `p_w = p W / (eps + W)`.
    pub fn vapour_pressure(&self, w: f64) -> Result<f64, PsychroError> {
        let w = non_negative("humidity_ratio", w)?;
        Ok(self.pressure * w / (EPSILON + w))
    }

    /// Saturation humidity ratio at `t` (K).
    pub fn saturation_humidity_ratio(&self, t: f64) -> Result<f64, PsychroError> {
        let ps = self.curve.pressure(t)?;
        self.humidity_ratio(ps)
    }

    /// Relative humidity `p_w / p_ws(t)`; an error if above 1 (supersaturated).
    pub fn relative_humidity(&self, t: f64, w: f64) -> Result<f64, PsychroError> {
        let pw = self.vapour_pressure(w)?;
        let rh = pw / self.curve.pressure(t)?;
        in_range("relative_humidity", rh, 0.0, 1.0 + 1e-12)
    }

    /// Humidity ratio at relative humidity `rh` in [0, 1].
    pub fn humidity_ratio_from_rh(&self, t: f64, rh: f64) -> Result<f64, PsychroError> {
        let rh = in_range("relative_humidity", rh, 0.0, 1.0)?;
        self.humidity_ratio(rh * self.curve.pressure(t)?)
    }

    /// Dew-point temperature (K) of air of humidity ratio `w > 0`.
    pub fn dew_point(&self, w: f64) -> Result<f64, PsychroError> {
        let w = in_range("humidity_ratio", w, f64::MIN_POSITIVE, f64::MAX)?;
        self.curve.temperature(self.vapour_pressure(w)?)
    }

    /// Moist-air enthalpy per kg dry air, `1006 t + W (2 501 000 + 1860 t)`
    /// (t in deg C; ASHRAE 2017 Eq. 32).
    pub fn enthalpy(&self, t: f64, w: f64) -> Result<f64, PsychroError> {
        let w = non_negative("humidity_ratio", w)?;
        let c = in_range("temperature", t, 173.15, 473.15)? - 273.15;
        Ok(1006.0 * c + w * (2_501_000.0 + 1860.0 * c))
    }

    /// Specific volume per kg dry air, `287.042 T (1 + 1.607858 W) / p`
    /// (ASHRAE 2017 Eq. 26, ideal gas).
    pub fn specific_volume(&self, t: f64, w: f64) -> Result<f64, PsychroError> {
        let w = non_negative("humidity_ratio", w)?;
        let t = in_range("temperature", t, 173.15, 473.15)?;
        Ok(287.042 * t * (1.0 + 1.607_858 * w) / self.pressure)
    }

    /// Density of moist air (kg/m3), `(1 + W) / v`.
    pub fn density(&self, t: f64, w: f64) -> Result<f64, PsychroError> {
        Ok((1.0 + w) / self.specific_volume(t, w)?)
    }

    /// Humid heat `c_pa + W c_pv` (J per kg dry air per K) with the ASHRAE
    /// constants 1006 and 1860: the slope of [`Self::enthalpy`] in `t`.
    pub fn humid_heat(&self, w: f64) -> f64 {
        1006.0 + 1860.0 * w
    }

    /// Thermodynamic wet-bulb (adiabatic saturation) temperature (K): the
    /// root of ASHRAE 2017 Eq. 33 in the closed form of Eq. 35 (over water)
    /// or 37 (over ice, below the freezing point), found by bisection between
    /// the dew point and the dry bulb to 1e-10 K; always converges.
    pub fn wet_bulb(&self, t: f64, w: f64) -> Result<f64, PsychroError> {
        let (lo, hi) = self.curve.valid_range();
        let t = in_range("temperature", t, lo, hi)?;
        let wsat = self.saturation_humidity_ratio(t)?;
        let w = in_range("humidity_ratio", w, 0.0, wsat)?;
        let tc = t - 273.15;
        let w_of = |ts: f64| -> f64 {
            let sc = ts - 273.15;
            let ws = EPSILON * {
                let ps = self.curve.pressure_unchecked(ts);
                ps / (self.pressure - ps)
            };
            // ASHRAE's Eq. 35 over water from the freezing point up, Eq.
            // 37 over ice below it (PsychroLib's switch, at 0 C: the
            // saturation pressure switches at the triple point, 0.01 C).
            if ts >= FREEZING_POINT {
                ((2501.0 - 2.326 * sc) * ws - 1.006 * (tc - sc)) / (2501.0 + 1.86 * tc - 4.186 * sc)
            } else {
                ((2830.0 - 0.24 * sc) * ws - 1.006 * (tc - sc)) / (2830.0 + 1.86 * tc - 2.1 * sc)
            }
        };
        let mut a = if w > 0.0 {
            self.dew_point(w)?.max(lo)
        } else {
            lo
        };
        let mut b = t;
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if w_of(m) > w {
                b = m;
            } else {
                a = m;
            }
            if b - a < 1e-10 {
                break;
            }
        }
        Ok(0.5 * (a + b))
    }

    /// Psychrometric wet-bulb temperature (K) of a wet surface exchanging
    /// heat and vapour with the air: the root of
    /// `L c_h (t - t_s) = (W_s(t_s) - W) h_fg(t_s)` with `c_h` the humid heat,
    /// `h_fg` the latent heat of [`properties::latent_heat`] and
    /// `L = alpha / (beta_m c_h)` the psychrometric (Lewis) ratio of the
    /// transfer coefficients (`beta_m` in kg/(m2 s) per unit humidity ratio).
    /// With `L = 1` this is the adiabatic-saturation temperature up to the
    /// latent-heat correlation (ASHRAE's `2501 - 2.326 t` kJ/kg against
    /// IAPWS-95: < 0.02 K apart at 75 deg C). Bisection, always converges.
    pub fn psychrometric_wet_bulb(
        &self,
        t: f64,
        w: f64,
        lewis_ratio: f64,
    ) -> Result<f64, PsychroError> {
        let (lo, _) = self.curve.valid_range();
        let t = in_range(
            "temperature",
            t,
            properties::LIQUID_RANGE.0,
            properties::LIQUID_RANGE.1,
        )?;
        let lewis = in_range("lewis_ratio", lewis_ratio, 1e-3, 1e3)?;
        let wsat = self.saturation_humidity_ratio(t)?;
        let w = in_range("humidity_ratio", w, 0.0, wsat)?;
        let ch = self.humid_heat(w);
        let f = |ts: f64| {
            let ps = self.curve.pressure_unchecked(ts);
            let ws = EPSILON * ps / (self.pressure - ps);
            lewis * ch * (t - ts) - (ws - w) * properties::latent_heat_unchecked(ts)
        };
        let mut a = (if w > 0.0 { self.dew_point(w)? } else { lo }).max(properties::LIQUID_RANGE.0);
        let mut b = t;
        if f(a) < 0.0 {
            // The surface would sit below the liquid range (ice): not modelled.
            return Err(PsychroError::OutOfRange {
                name: "wet_bulb_temperature",
                value: a,
                min: properties::LIQUID_RANGE.0,
                max: t,
            });
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if f(m) > 0.0 {
                a = m;
            } else {
                b = m;
            }
            if b - a < 1e-10 {
                break;
            }
        }
        Ok(0.5 * (a + b))
    }
}
