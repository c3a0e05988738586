//! Drag coefficient of a single sphere.

/// The Reynolds number where Schiller-Naumann meets the Newton value 0.44:
/// the root of `24 (1 + 0.15 Re^0.687) = 0.44 Re`.
pub const RE_CAP: f64 = 988.947_853_119_583_4;

/// A single-sphere drag coefficient `C_d(Re)`, `Re = rho |u - v| d / mu`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SingleSphere {
    /// Schiller & Naumann (1933): `24/Re (1 + 0.15 Re^0.687)`, capped at 0.44
    /// (the Newton regime; the cap of Gidaspow/MFIX, which CFDEM's Gidaspow
    /// drops). The cap starts where the two meet, Re = 988.948 ([`RE_CAP`]),
    /// not at the customary Re = 1000, where the customary switch jumps by
    /// 0.4 %. Within about 5 % of the standard curve to Re = 1000.
    #[default]
    SchillerNaumann,
    /// Brown & Lawler (2003), J. Environ. Eng. 129, 222:
    /// `24/Re (1 + 0.150 Re^0.681) + 0.407 / (1 + 8710 / Re)`, a fit to
    /// 480 corrected measurements for Re < 2e5 (rms deviation 2.6 %).
    BrownLawler,
}

impl SingleSphere {
    /// `C_d` at Reynolds number `re > 0`.
    ///
    /// # Examples
    /// ```
    /// use granflow_drag::SingleSphere;
    /// assert_eq!(SingleSphere::SchillerNaumann.cd(2000.0), 0.44);
    /// let cd = SingleSphere::SchillerNaumann.cd(1.0);
    /// assert!((cd - 24.0 * 1.15).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn cd(&self, re: f64) -> f64 {
        match self {
            Self::SchillerNaumann => {
                if re < RE_CAP {
                    24.0 / re * (1.0 + 0.15 * re.powf(0.687))
                } else {
                    0.44
                }
            }
            Self::BrownLawler => {
                24.0 / re * (1.0 + 0.150 * re.powf(0.681)) + 0.407 / (1.0 + 8710.0 / re)
            }
        }
    }

    /// `C_d Re` (finite at Re = 0: 24).
    #[inline]
    pub fn cd_re(&self, re: f64) -> f64 {
        match self {
            Self::SchillerNaumann => {
                if re < RE_CAP {
                    24.0 * (1.0 + 0.15 * re.powf(0.687))
                } else {
                    0.44 * re
                }
            }
            Self::BrownLawler => {
                24.0 * (1.0 + 0.150 * re.powf(0.681)) + 0.407 * re * re / (re + 8710.0)
            }
        }
    }
}
