//! The drag laws, in granflow's convention (see the crate docs): each gives
//! `k = beta / (1 - eps)`, the momentum exchange per unit solids volume, so
//! that the drag on one particle of volume `V` is `V k (u_g - v_p)` and
//! `beta = (1 - eps) k` per unit mixture volume.

use crate::single::SingleSphere;

/// The state a drag law needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slip {
    /// Gas volume fraction eps in (0, 1].
    pub eps: f64,
    /// Interstitial slip speed `|u_g - v_p|` (m/s).
    pub slip: f64,
    /// Particle diameter (m).
    pub diameter: f64,
    /// Gas density (kg/m3).
    pub density: f64,
    /// Gas viscosity (Pa s).
    pub viscosity: f64,
}

impl Slip {
    /// Particle Reynolds number with the interstitial slip and without eps,
    /// `rho d |u - v| / mu`.
    #[inline]
    pub fn reynolds(&self) -> f64 {
        self.density * self.diameter * self.slip / self.viscosity
    }
    /// With the superficial slip, `eps rho d |u - v| / mu` (MFIX's `Re_g`,
    /// the Re of Wen-Yu, Di Felice, Beetstra, Tenneti).
    #[inline]
    pub fn reynolds_superficial(&self) -> f64 {
        self.eps * self.reynolds()
    }
}

/// A gas-particle drag law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DragLaw {
    /// Ergun (1952) for every eps: `beta = 150 phi^2 mu / (eps d^2) + 1.75 phi rho s / d`.
    Ergun,
    /// Wen & Yu (1966) for every eps, Schiller-Naumann `C_d(eps Re)` capped
    /// at 0.44: `beta = 3/4 C_d eps phi rho s eps^-2.65 / d`.
    WenYu,
    /// Gidaspow (1994; Ding & Gidaspow 1990): Ergun for eps < 0.8, Wen-Yu
    /// above. The paper's law. Jumps at eps = 0.8.
    #[default]
    Gidaspow,
    /// Huilin & Gidaspow (2003), Chem. Eng. Sci. 58, 3777: the blend
    /// `(1 - w) Ergun + w WenYu`, `w = atan(150 * 1.75 (eps - 0.8)) / pi + 1/2`;
    /// continuous in eps.
    HuilinGidaspow,
    /// Di Felice (1994), Int. J. Multiphase Flow 20, 153:
    /// `beta = 3/4 C_d rho phi eps^(2 - chi) s / d`, `C_d = (0.63 + 4.8 / Re_s^1/2)^2`,
    /// `chi = 3.7 - 0.65 exp(-(1.5 - log10 Re_s)^2 / 2)`.
    DiFelice,
    /// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53, 489
    /// (monodisperse; lattice-Boltzmann, phi <= 0.6, Re_s <= 1000):
    /// `beta = 18 mu eps^2 phi F / d^2`,
    /// `F = 10 phi / eps^2 + eps^2 (1 + 1.5 phi^1/2) + 0.413 Re_s / (24 eps^2) (1/eps + 3 eps phi + 8.4 Re_s^-0.343) / (1 + 10^(3 phi) Re_s^-(1 + 4 phi)/2)`.
    Beetstra,
    /// Tenneti, Garg & Subramaniam (2011), Int. J. Multiphase Flow 37, 1072
    /// (particle-resolved DNS, phi <= 0.5, Re_s <= 300): `beta = 18 mu eps^2 phi F / d^2`,
    /// `F = (1 + 0.15 Re_s^0.687) / eps^3 + 5.81 phi / eps^3 + 0.48 phi^1/3 / eps^4 + phi^3 Re_s (0.95 + 0.61 phi^3 / eps^2)`.
    Tenneti,
    /// Koch & Hill (2001; Hill, Koch & Ladd 2001) as modified by Benyahia,
    /// Syamlal & O'Brien (2006), Powder Technol. 162, 166 (the MFIX form):
    /// `beta = 18 mu eps^2 phi F / d^2` with the piecewise `F(phi, Re_s / 2)`.
    KochHill,
}

impl DragLaw {
    /// Every law, in a fixed order.
    pub const ALL: [DragLaw; 8] = [
        Self::Ergun,
        Self::WenYu,
        Self::Gidaspow,
        Self::HuilinGidaspow,
        Self::DiFelice,
        Self::Beetstra,
        Self::Tenneti,
        Self::KochHill,
    ];

    /// Name used in scenes and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Ergun => "ergun",
            Self::WenYu => "wen-yu",
            Self::Gidaspow => "gidaspow",
            Self::HuilinGidaspow => "huilin-gidaspow",
            Self::DiFelice => "di-felice",
            Self::Beetstra => "beetstra",
            Self::Tenneti => "tenneti",
            Self::KochHill => "koch-hill",
        }
    }

    /// The smallest gas fraction of the data the law was fitted to.
    pub fn eps_min(&self) -> f64 {
        match self {
            Self::Ergun | Self::WenYu | Self::Gidaspow | Self::HuilinGidaspow | Self::DiFelice => {
                0.3
            }
            Self::Beetstra => 0.4,
            Self::Tenneti => 0.5,
            Self::KochHill => 0.36,
        }
    }

    /// Whether the law tends to a single-sphere drag as eps -> 1. Wen-Yu,
    /// Gidaspow and Tenneti (below Re 989) tend to Schiller-Naumann exactly;
    /// Huilin-Gidaspow to within 3 % (its switch keeps a weight 0.0061 on
    /// Ergun at eps = 1); Di Felice to its own C_d = (0.63 + 4.8/Re^1/2)^2
    /// (Dallavalle, 1.01-1.27 times Schiller-Naumann for Re 0.1-5000) and
    /// Beetstra to its own fit (0.94-1.49 times); Koch-Hill's dilute branch
    /// falls to 0.62 times at Re 100 (the law is for phi > 0.01). Measured in
    /// the tests. Ergun does not
    /// (a packed-bed law: its inertial term survives at eps = 1).
    pub fn tends_to_single_sphere(&self) -> bool {
        !matches!(self, Self::Ergun)
    }

    /// `k = beta / (1 - eps)` (kg/(m3 s)) without any check: the drag force
    /// per unit particle volume per unit slip.
    ///
    /// # Examples
    /// Gidaspow for the paper's 3 mm particles in 75 deg C air at eps = 0.5
    /// and 4 m/s slip: Ergun's `150 phi mu / (eps d^2) + 1.75 rho s / d`.
    /// ```
    /// use granflow_drag::{DragLaw, Slip};
    /// let s = Slip { eps: 0.5, slip: 4.0, diameter: 3e-3, density: 1.0139, viscosity: 2.0656e-5 };
    /// let k = DragLaw::Gidaspow.k(&s);
    /// let ergun = 150.0 * 0.5 * 2.0656e-5 / (0.5 * 9e-6) + 1.75 * 1.0139 * 4.0 / 3e-3;
    /// assert!((k - ergun).abs() < 1e-9 * ergun);
    /// ```
    #[inline]
    pub fn k(&self, s: &Slip) -> f64 {
        let eps = s.eps;
        let phi = 1.0 - eps;
        let (mu, d) = (s.viscosity, s.diameter);
        match self {
            Self::Ergun => ergun_k(s),
            Self::WenYu => wen_yu_k(s),
            Self::Gidaspow => {
                if eps < 0.8 {
                    ergun_k(s)
                } else {
                    wen_yu_k(s)
                }
            }
            Self::HuilinGidaspow => {
                let w = (150.0 * 1.75 * (eps - 0.8)).atan() / std::f64::consts::PI + 0.5;
                (1.0 - w) * ergun_k(s) + w * wen_yu_k(s)
            }
            Self::DiFelice => {
                let re = s.reynolds_superficial();
                let chi = if re > 0.0 {
                    3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp()
                } else {
                    3.7
                };
                // 3/4 C_d rho eps^(2-chi) s / d with C_d s = (0.63 Re^1/2 + 4.8)^2 mu / (eps rho d).
                0.75 * (0.63 * re.sqrt() + 4.8).powi(2) * mu * eps.powf(1.0 - chi) / (d * d)
            }
            Self::Beetstra => {
                let re = s.reynolds_superficial();
                let e2 = eps * eps;
                let mut f = 10.0 * phi / e2 + e2 * (1.0 + 1.5 * phi.sqrt());
                if re > 0.0 {
                    f += 0.413 * re / (24.0 * e2)
                        * (1.0 / eps + 3.0 * eps * phi + 8.4 * re.powf(-0.343))
                        / (1.0 + 10f64.powf(3.0 * phi) * re.powf(-(0.5 + 2.0 * phi)));
                }
                18.0 * mu * e2 * f / (d * d)
            }
            Self::Tenneti => {
                let re = s.reynolds_superficial();
                let e3 = eps * eps * eps;
                let f = (1.0 + 0.15 * re.powf(0.687)) / e3
                    + 5.81 * phi / e3
                    + 0.48 * phi.cbrt() / (e3 * eps)
                    + phi.powi(3) * re * (0.95 + 0.61 * phi.powi(3) / (eps * eps));
                18.0 * mu * eps * eps * f / (d * d)
            }
            Self::KochHill => {
                18.0 * mu * eps * eps * koch_hill_f(phi, 0.5 * s.reynolds_superficial()) / (d * d)
            }
        }
    }

    /// `beta = (1 - eps) k` (kg/(m3 s)), per unit mixture volume.
    #[inline]
    pub fn beta(&self, s: &Slip) -> f64 {
        (1.0 - s.eps) * self.k(s)
    }
}

#[inline]
fn ergun_k(s: &Slip) -> f64 {
    let phi = 1.0 - s.eps;
    150.0 * phi * s.viscosity / (s.eps * s.diameter * s.diameter)
        + 1.75 * s.density * s.slip / s.diameter
}

#[inline]
fn wen_yu_k(s: &Slip) -> f64 {
    // 3/4 C_d eps rho s eps^-2.65 / d with C_d eps rho s = (C_d Re_s) mu / d.
    0.75 * SingleSphere::SchillerNaumann.cd_re(s.reynolds_superficial())
        * s.viscosity
        * s.eps.powf(-2.65)
        / (s.diameter * s.diameter)
}

/// Koch-Hill's dimensionless drag `F(phi, Re)`, `Re = eps rho s d / (2 mu)`
/// (based on the radius), in the piecewise form of Benyahia et al. (2006).
fn koch_hill_f(phi: f64, re: f64) -> f64 {
    if phi <= 0.0 {
        return 1.0 + 0.375 * re;
    }
    let w = (-10.0 * (0.4 - phi) / phi).exp();
    let dense = 10.0 * phi / (1.0 - phi).powi(3);
    let dilute = |c1: f64, c2: f64, c3: f64| {
        (1.0 + 3.0 * (phi / 2.0).sqrt() + 135.0 / 64.0 * phi * phi.ln() + c1 * phi)
            / (1.0 + 0.681 * phi - c2 * phi * phi + c3 * phi.powi(3))
    };
    let f0 = if phi < 0.4 {
        (1.0 - w) * dilute(17.14, 8.48, 8.16) + w * dense
    } else {
        dense
    };
    let f1 = if phi <= 0.1 {
        (2.0 / phi).sqrt() / 40.0
    } else {
        0.11 + 5.1e-4 * (11.6 * phi).exp()
    };
    let f2 = if phi < 0.4 {
        (1.0 - w) * dilute(17.89, 11.03, 15.41) + w * dense
    } else {
        dense
    };
    let f3 = if phi < 0.0953 {
        0.9351 * phi + 0.03667
    } else {
        0.0673 + 0.212 * phi + 0.0232 / (1.0 - phi).powi(5)
    };
    if phi <= 0.01 {
        let re_t1 = (f2 - 1.0) / (0.375 - f3);
        if re <= re_t1 {
            1.0 + 0.375 * re
        } else {
            f2 + f3 * re
        }
    } else {
        let re_t2 = (f3 + (f3 * f3 - 4.0 * f1 * (f0 - f2)).sqrt()) / (2.0 * f1);
        if re <= re_t2 {
            f0 + f1 * re * re
        } else {
            f2 + f3 * re
        }
    }
}
