//! Saturation vapour pressure of water.
//!
//! - [`SaturationCurve::AshraeHylandWexler`]: ASHRAE Handbook Fundamentals
//!   2017, ch. 1, Eq. 5 (over ice, below the triple point 273.16 K) and Eq. 6
//!   (over liquid water), from Hyland & Wexler (1983); 173.15-473.15 K. The
//!   same equations as PsychroLib 2.5.
//! - [`SaturationCurve::Iapws97`]: IAPWS-IF97 region 4 (Wagner et al. 2000),
//!   the saturation line of liquid water, 273.15-647.096 K.
//! - [`SaturationCurve::Magnus`]: the Magnus form with the constants of
//!   Alduchov & Eskridge (1996), `610.94 exp(17.625 t / (t + 243.04))` (t in
//!   deg C): cheap (one exp), over water, 233.15-333.15 K; within 0.4 % of
//!   Hyland-Wexler on 273.15-333.15 K (measured in the tests).

use crate::error::{PsychroError, in_range, positive};

/// Triple point of water (K).
pub const TRIPLE_POINT: f64 = 273.16;

/// Which saturation-pressure equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SaturationCurve {
    /// ASHRAE 2017 / Hyland-Wexler (ice below 273.16 K).
    #[default]
    AshraeHylandWexler,
    /// IAPWS-IF97 region 4 (liquid only).
    Iapws97,
    /// Magnus, Alduchov-Eskridge constants (liquid only).
    Magnus,
}

impl SaturationCurve {
    /// Temperature range (K) where the equation is valid.
    pub fn valid_range(&self) -> (f64, f64) {
        match self {
            Self::AshraeHylandWexler => (173.15, 473.15),
            Self::Iapws97 => (273.15, 647.096),
            Self::Magnus => (233.15, 333.15),
        }
    }

    /// Saturation vapour pressure (Pa) at `t` (K).
    ///
    /// # Examples
    /// ```
    /// use granflow_psychro::SaturationCurve;
    /// // 75 deg C, the paper's air (PsychroLib 2.5: 38 592.357 Pa).
    /// let p = SaturationCurve::AshraeHylandWexler.pressure(348.15).unwrap();
    /// assert!((p - 38_592.357).abs() < 1e-2);
    /// ```
    pub fn pressure(&self, t: f64) -> Result<f64, PsychroError> {
        let (lo, hi) = self.valid_range();
        let t = in_range("temperature", t, lo, hi)?;
        Ok(self.pressure_unchecked(t))
    }

    /// As [`Self::pressure`] without the range check (hot loops that have
    /// checked their inputs).
    #[inline]
    pub fn pressure_unchecked(&self, t: f64) -> f64 {
        match self {
            Self::AshraeHylandWexler => hyland_wexler(t),
            Self::Iapws97 => if97(t),
            Self::Magnus => {
                let c = t - 273.15;
                610.94 * (17.625 * c / (c + 243.04)).exp()
            }
        }
    }

    /// The temperature (K) at which the saturation pressure is `p` (Pa): the
    /// dew point of vapour at partial pressure `p`.
    pub fn temperature(&self, p: f64) -> Result<f64, PsychroError> {
        let p = positive("vapour_pressure", p)?;
        let (lo, hi) = self.valid_range();
        let (plo, phi) = (self.pressure_unchecked(lo), self.pressure_unchecked(hi));
        let p = in_range("vapour_pressure", p, plo, phi)?;
        // ln p_s is smooth and increasing in T: Newton on ln p with a
        // bisection safeguard, to 1e-12 K.
        let lp = p.ln();
        let (mut a, mut b) = (lo, hi);
        let mut t = 0.5 * (lo + hi);
        for _ in 0..200 {
            let f = self.pressure_unchecked(t).ln() - lp;
            if f > 0.0 {
                b = t;
            } else {
                a = t;
            }
            let h = 1e-6 * t;
            let df = (self.pressure_unchecked(t + h).ln() - self.pressure_unchecked(t - h).ln())
                / (2.0 * h);
            let mut next = t - f / df;
            if !(next > a && next < b) {
                next = 0.5 * (a + b);
            }
            if (next - t).abs() < 1e-12 {
                return Ok(next);
            }
            t = next;
        }
        Ok(t)
    }
}

fn hyland_wexler(t: f64) -> f64 {
    let ln = if t <= TRIPLE_POINT {
        -5.674_535_9e3 / t + 6.392_524_7 - 9.677_843e-3 * t
            + 6.221_570_1e-7 * t * t
            + 2.074_782_5e-9 * t.powi(3)
            - 9.484_024e-13 * t.powi(4)
            + 4.163_501_9 * t.ln()
    } else {
        -5.800_220_6e3 / t + 1.391_499_3 - 4.864_023_9e-2 * t + 4.176_476_8e-5 * t * t
            - 1.445_209_3e-8 * t.powi(3)
            + 6.545_967_3 * t.ln()
    };
    ln.exp()
}

fn if97(t: f64) -> f64 {
    const N: [f64; 10] = [
        0.116_705_214_527_67e4,
        -0.724_213_167_032_06e6,
        -0.170_738_469_400_92e2,
        0.120_208_247_024_70e5,
        -0.323_255_503_223_33e7,
        0.149_151_086_135_30e2,
        -0.482_326_573_615_91e4,
        0.405_113_405_420_57e6,
        -0.238_555_575_678_49,
        0.650_175_348_447_98e3,
    ];
    let th = t + N[8] / (t - N[9]);
    let a = th * th + N[0] * th + N[1];
    let b = N[2] * th * th + N[3] * th + N[4];
    let c = N[5] * th * th + N[6] * th + N[7];
    let x = 2.0 * c / (-b + (b * b - 4.0 * a * c).sqrt());
    x.powi(4) * 1.0e6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn if97_verification_values() {
        // IAPWS-IF97, Table 35: p_s(300 K) = 0.353658941e-2 MPa,
        // p_s(500 K) = 0.263889776e1 MPa, p_s(600 K) = 0.123443146e2 MPa.
        for (t, p) in [
            (300.0, 0.353658941e4),
            (500.0, 0.263889776e7),
            (600.0, 0.123443146e8),
        ] {
            let got = SaturationCurve::Iapws97.pressure(t).unwrap();
            assert!((got / p - 1.0).abs() < 1e-8, "{t}: {got}");
        }
    }

    #[test]
    fn dew_point_inverts() {
        for c in [
            SaturationCurve::AshraeHylandWexler,
            SaturationCurve::Iapws97,
            SaturationCurve::Magnus,
        ] {
            for t in [250.0, 273.16, 290.0, 330.0] {
                let (lo, hi) = c.valid_range();
                if t < lo || t > hi {
                    continue;
                }
                let p = c.pressure(t).unwrap();
                assert!((c.temperature(p).unwrap() - t).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn magnus_error_is_as_documented() {
        let mut worst: f64 = 0.0;
        for i in 0..=60 {
            let t = 273.15 + i as f64;
            let m = SaturationCurve::Magnus.pressure(t).unwrap();
            let h = SaturationCurve::AshraeHylandWexler.pressure(t).unwrap();
            worst = worst.max((m / h - 1.0).abs());
        }
        assert!(worst < 4e-3, "{worst}");
    }

    #[test]
    fn out_of_range_is_an_error() {
        let e = SaturationCurve::Iapws97.pressure(200.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "temperature = 200 is outside the valid range [273.15, 647.096]"
        );
    }
}
