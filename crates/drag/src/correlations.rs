//! Correlations derived from the laws: minimum fluidization velocity,
//! terminal velocity, packed-bed pressure gradient.

use crate::error::{DragError, positive};
use crate::laws::{DragLaw, Slip};
use crate::single::SingleSphere;

/// A particle and its gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Particle diameter (m).
    pub diameter: f64,
    /// Particle density (kg/m3).
    pub particle_density: f64,
    /// Gas density (kg/m3).
    pub gas_density: f64,
    /// Gas viscosity (Pa s).
    pub viscosity: f64,
    /// Gravity (m/s2).
    pub gravity: f64,
}

impl Suspension {
    fn check(&self) -> Result<(), DragError> {
        positive("diameter", self.diameter)?;
        positive("particle_density", self.particle_density)?;
        positive("gas_density", self.gas_density)?;
        positive("viscosity", self.viscosity)?;
        positive("gravity", self.gravity)?;
        if self.particle_density <= self.gas_density {
            return Err(DragError::InvalidParameter {
                name: "particle_density",
                value: self.particle_density,
                expected: "greater than the gas density",
            });
        }
        Ok(())
    }

    /// Archimedes number `rho_g (rho_p - rho_g) g d^3 / mu^2`.
    pub fn archimedes(&self) -> f64 {
        self.gas_density
            * (self.particle_density - self.gas_density)
            * self.gravity
            * self.diameter.powi(3)
            / (self.viscosity * self.viscosity)
    }
}

/// Bisection for an increasing `f` with `f(0) < 0`, on (0, limit].
fn solve_increasing(
    f: impl Fn(f64) -> f64,
    limit: f64,
    what: &'static str,
) -> Result<f64, DragError> {
    let mut hi = 1e-6;
    while f(hi) < 0.0 {
        hi *= 2.0;
        if hi > limit {
            return Err(DragError::NoSolution { what, limit });
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if f(m) < 0.0 {
            lo = m;
        } else {
            hi = m;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Minimum fluidization velocity (superficial, m/s) from a drag law at gas
/// fraction `eps_mf`: the bed's buoyant weight carried by the drag,
/// `beta(eps, U/eps) U/eps = eps (1 - eps)(rho_p - rho_g) g` (Model A steady
/// force balance of particle and gas).
///
/// # Examples
/// ```
/// use granflow_drag::{correlations::*, DragLaw};
/// let s = Suspension { diameter: 3e-3, particle_density: 1500.0, gas_density: 1.0139,
///                      viscosity: 2.0656e-5, gravity: 9.81 };
/// let u = minimum_fluidization_from_law(DragLaw::Gidaspow, &s, 0.4).unwrap();
/// assert!(u > 0.8 && u < 1.5);
/// ```
pub fn minimum_fluidization_from_law(
    law: DragLaw,
    s: &Suspension,
    eps_mf: f64,
) -> Result<f64, DragError> {
    s.check()?;
    if !(eps_mf > 0.0 && eps_mf < 1.0) {
        return Err(DragError::InvalidParameter {
            name: "eps_mf",
            value: eps_mf,
            expected: "in (0, 1)",
        });
    }
    let weight = eps_mf * (1.0 - eps_mf) * (s.particle_density - s.gas_density) * s.gravity;
    let f = |u: f64| {
        let slip = Slip {
            eps: eps_mf,
            slip: u / eps_mf,
            diameter: s.diameter,
            density: s.gas_density,
            viscosity: s.viscosity,
        };
        law.beta(&slip) * slip.slip - weight
    };
    solve_increasing(f, 1e3, "minimum fluidization velocity")
}

/// Wen & Yu's (1966) correlation: `Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7`,
/// `u_mf = Re_mf mu / (rho_g d)` (superficial, m/s).
pub fn minimum_fluidization_wen_yu(s: &Suspension) -> Result<f64, DragError> {
    s.check()?;
    let re = (33.7f64.powi(2) + 0.0408 * s.archimedes()).sqrt() - 33.7;
    Ok(re * s.viscosity / (s.gas_density * s.diameter))
}

/// Terminal velocity of a single sphere (m/s):
/// `C_d(Re) rho_g u^2 / 2 * pi d^2 / 4 = (rho_p - rho_g) g pi d^3 / 6`.
pub fn terminal_velocity(cd: SingleSphere, s: &Suspension) -> Result<f64, DragError> {
    s.check()?;
    let weight = (s.particle_density - s.gas_density)
        * s.gravity
        * std::f64::consts::PI
        * s.diameter.powi(3)
        / 6.0;
    let f = |u: f64| {
        let re = s.gas_density * u * s.diameter / s.viscosity;
        // C_d rho u^2/2 A = (C_d Re) mu u pi d / 8.
        cd.cd_re(re) * s.viscosity * u * std::f64::consts::PI * s.diameter / 8.0 - weight
    };
    solve_increasing(f, 1e4, "terminal velocity")
}

/// Ergun's (1952) packed-bed pressure gradient (Pa/m) at superficial
/// velocity `u`: `150 mu phi^2 U / (eps^3 d^2) + 1.75 rho phi U^2 / (eps^3 d)`.
pub fn ergun_pressure_gradient(s: &Suspension, eps: f64, u: f64) -> f64 {
    let phi = 1.0 - eps;
    let e3 = eps * eps * eps;
    150.0 * s.viscosity * phi * phi * u / (e3 * s.diameter * s.diameter)
        + 1.75 * s.gas_density * phi * u * u / (e3 * s.diameter)
}
