//! The liquid film on one particle (the seed paper's Eq. 8-11): deposition of
//! suspension, spreading at constant thickness, evaporation, and the heat
//! exchanged between gas, film and particle.
//!
//! # Model
//! The particle (dry mass `m_s`, heat capacity `c_s`, temperature `T_p`) carries
//! a film of liquid water (mass `m_l`, temperature `T_f`) of constant
//! thickness `L`: the wetted area is `A_f = min(A_p, m_l / (rho_l L))`, with
//! `A_p = pi d^2`; the full-cover mass is `rho_l A_p L`.
//!
//! - evaporation (Eq. 9): `M_vap = beta_m A_f (Y_sat(T_f) - Y_a)`, `beta_m`
//!   in kg/(m2 s) (see [`crate::transfer`]);
//! - gas to film (Eq. 10): `Q_af = alpha A_f (T_a - T_f)`;
//! - gas to dry surface (Eq. 11): `Q_ap = alpha (A_p - A_f)(T_a - T_p)`;
//! - particle to film: `Q_pf = k_pf A_f (T_p - T_f)`, `k_pf` a conductance
//!   (W/(m2 K); default `2 k_l / L`, conduction across half the film);
//! - film enthalpy (Eq. 8): `dH_f/dt = H_susp + Q_pf - H_vap + Q_af`, with
//!   `H_vap = M_vap (c_l (T_f - T_0) + h_fg(T_f))`; particle:
//!   `m_s c_s dT_p/dt = Q_ap - Q_pf`.
//!
//! Enthalpies are referred to liquid water and solids at `T_0 = 273.15 K`;
//! `c_l` and `c_s` are constants (a parameter each), so the enthalpy
//! bookkeeping is exact.
//!
//! # Integration
//! One step of length `dt` with the gas state frozen: the film temperature
//! at the end of the step `T_f` is held over the step; the film mass follows
//! the exact solution at that temperature (linear while the film covers the
//! particle, then `m_l ~ exp(-t beta_m A_p dY / m_full)`); the heat terms use
//! the exact time-averaged wetted area `A_p M_vap / (dt beta_m A_p dY)`; the
//! temperatures are implicit (backward Euler). The one unknown `T_f` is found
//! by bracketed root finding: unconditionally stable, monotone, no negative
//! film mass, and, because the balance per wetted area does not depend on the
//! area, no overshoot of the wet-bulb temperature whatever the step. The fluxes of the step are then fixed and the new film and
//! particle enthalpies are set from them, so that mass and energy balances
//! close to rounding whatever the root-finding tolerance. A dry particle
//! relaxes to the gas temperature by the exact exponential. A film below
//! 1e-12 of the full-cover mass is evaporated outright (its latent heat taken
//! from the particle).

use crate::error::{PsychroError, in_range, non_negative, positive};
use crate::moist_air::EPSILON;
use crate::properties::{self, LIQUID_RANGE};
use crate::saturation::SaturationCurve;

/// Reference temperature of the enthalpies (K).
pub const T_REF: f64 = 273.15;

/// Parameters of the film model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmParams {
    /// Film thickness L (m); the paper's 0.1 mm.
    pub film_thickness: f64,
    /// Liquid density (kg/m3).
    pub liquid_density: f64,
    /// Liquid heat capacity c_l (J/(kg K)), constant.
    pub liquid_heat_capacity: f64,
    /// Heat capacity of the particle solids c_s (J/(kg K)); the paper's 900.
    pub solid_heat_capacity: f64,
    /// Film-particle conductance k_pf (W/(m2 K)).
    pub film_particle_conductance: f64,
}

impl FilmParams {
    /// The paper's values: L = 0.1 mm, c_s = 900 J/(kg K); water at 40 deg C
    /// (Kell density 992.2 kg/m3, c_l 4179 J/(kg K)); `k_pf = 2 k_l / L` with
    /// k_l = 0.63 W/(m K).
    pub fn paper() -> Self {
        let l = 1.0e-4;
        Self {
            film_thickness: l,
            liquid_density: properties::liquid_density_unchecked(313.15),
            liquid_heat_capacity: properties::liquid_cp_unchecked(313.15),
            solid_heat_capacity: 900.0,
            film_particle_conductance: 2.0 * 0.63 / l,
        }
    }

    /// Check every parameter.
    pub fn validate(&self) -> Result<(), PsychroError> {
        positive("film_thickness", self.film_thickness)?;
        positive("liquid_density", self.liquid_density)?;
        positive("liquid_heat_capacity", self.liquid_heat_capacity)?;
        positive("solid_heat_capacity", self.solid_heat_capacity)?;
        non_negative("film_particle_conductance", self.film_particle_conductance)?;
        Ok(())
    }
}

/// One particle with its film.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WetParticle {
    /// Diameter (m), constant (no growth).
    pub diameter: f64,
    /// Dry (solids) mass (kg).
    pub dry_mass: f64,
    /// Particle temperature T_p (K).
    pub temperature: f64,
    /// Film (liquid water) mass (kg).
    pub film_mass: f64,
    /// Film temperature T_f (K); meaningless while the film mass is zero.
    pub film_temperature: f64,
}

impl WetParticle {
    /// A dry particle.
    ///
    /// # Examples
    /// The paper's particle: 3 mm, 1500 kg/m3; the film of 0.1 mm covering it
    /// whole holds 2.8 mg of water, 13 % of its dry mass.
    /// ```
    /// use granflow_psychro::{FilmParams, WetParticle};
    /// let m = 1500.0 * std::f64::consts::PI / 6.0 * 3e-3f64.powi(3);
    /// let p = WetParticle::dry(3e-3, m, 348.15).unwrap();
    /// let full = p.full_cover_mass(&FilmParams::paper());
    /// assert!((full - 2.805e-6).abs() < 1e-9);
    /// ```
    pub fn dry(diameter: f64, dry_mass: f64, temperature: f64) -> Result<Self, PsychroError> {
        Ok(Self {
            diameter: positive("diameter", diameter)?,
            dry_mass: positive("dry_mass", dry_mass)?,
            temperature: in_range("temperature", temperature, 200.0, 1000.0)?,
            film_mass: 0.0,
            film_temperature: temperature,
        })
    }

    /// Surface area `pi d^2` (m2).
    pub fn surface_area(&self) -> f64 {
        std::f64::consts::PI * self.diameter * self.diameter
    }

    /// Film mass that covers the whole surface (kg).
    pub fn full_cover_mass(&self, p: &FilmParams) -> f64 {
        p.liquid_density * self.surface_area() * p.film_thickness
    }

    /// Wetted area `min(A_p, m_l / (rho_l L))` (m2).
    pub fn wetted_area(&self, p: &FilmParams) -> f64 {
        self.surface_area() * (self.film_mass / self.full_cover_mass(p)).min(1.0)
    }

    /// Enthalpy of particle and film relative to [`T_REF`] (J).
    pub fn enthalpy(&self, p: &FilmParams) -> f64 {
        self.dry_mass * p.solid_heat_capacity * (self.temperature - T_REF)
            + self.film_mass * p.liquid_heat_capacity * (self.film_temperature - T_REF)
    }

    /// Moisture content, film mass per dry mass.
    pub fn moisture(&self) -> f64 {
        self.film_mass / self.dry_mass
    }
}

/// Sprayed suspension arriving on a particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Mass (kg).
    pub mass: f64,
    /// Mass fraction of solids, in [0, 1).
    pub solids_fraction: f64,
    /// Temperature (K).
    pub temperature: f64,
}

/// What a deposition did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deposition {
    /// Water added to the film (kg).
    pub water: f64,
    /// Solids added to the particle (kg).
    pub solids: f64,
    /// Suspension not accepted (the film was full), returned to the caller (kg).
    pub returned_mass: f64,
    /// Enthalpy of the returned suspension (J, relative to [`T_REF`]).
    pub returned_enthalpy: f64,
    /// Enthalpy of the whole suspension offered (J).
    pub offered_enthalpy: f64,
}

/// Add suspension to a particle: its water joins the film (mixing
/// enthalpies), its solids the particle; what a full film cannot take is
/// returned, water and solids in proportion.
pub fn deposit(
    particle: &mut WetParticle,
    params: &FilmParams,
    s: &Suspension,
) -> Result<Deposition, PsychroError> {
    params.validate()?;
    let m = non_negative("suspension.mass", s.mass)?;
    let x = in_range(
        "suspension.solids_fraction",
        s.solids_fraction,
        0.0,
        1.0 - 1e-12,
    )?;
    let ts = in_range(
        "suspension.temperature",
        s.temperature,
        LIQUID_RANGE.0,
        LIQUID_RANGE.1,
    )?;
    let (cl, cs) = (params.liquid_heat_capacity, params.solid_heat_capacity);
    let offered = m * (x * cs + (1.0 - x) * cl) * (ts - T_REF);
    let water = (1.0 - x) * m;
    let capacity = (particle.full_cover_mass(params) - particle.film_mass).max(0.0);
    let f = if water > capacity {
        capacity / water
    } else {
        1.0
    };
    let (wa, sa) = (f * water, f * x * m);
    if wa > 0.0 {
        let h =
            particle.film_mass * cl * (particle.film_temperature - T_REF) + wa * cl * (ts - T_REF);
        particle.film_mass += wa;
        particle.film_temperature = T_REF + h / (particle.film_mass * cl);
    }
    if sa > 0.0 {
        let h = particle.dry_mass * cs * (particle.temperature - T_REF) + sa * cs * (ts - T_REF);
        particle.dry_mass += sa;
        particle.temperature = T_REF + h / (particle.dry_mass * cs);
    }
    Ok(Deposition {
        water: wa,
        solids: sa,
        returned_mass: (1.0 - f) * m,
        returned_enthalpy: (1.0 - f) * offered,
        offered_enthalpy: offered,
    })
}

/// The gas around a particle during a step, and the transfer coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surroundings {
    /// Gas temperature T_a (K).
    pub temperature: f64,
    /// Gas humidity ratio Y_a (kg/kg dry air).
    pub humidity_ratio: f64,
    /// Total pressure (Pa).
    pub pressure: f64,
    /// Heat transfer coefficient alpha (W/(m2 K)).
    pub alpha: f64,
    /// Mass transfer coefficient beta_m (kg/(m2 s)).
    pub beta_mass: f64,
    /// Saturation curve for `Y_sat(T_f)`.
    pub curve: SaturationCurve,
}

/// What a drying step sent to the gas.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GasSources {
    /// Vapour mass released (kg; negative if vapour condensed).
    pub vapour_mass: f64,
    /// Enthalpy carried by that vapour, `M (c_l (T_f - T_0) + h_fg(T_f))` (J).
    pub vapour_enthalpy: f64,
    /// Sensible heat given to the gas, `-(Q_af + Q_ap) dt` (J; negative when
    /// the gas heats the particle).
    pub sensible_heat: f64,
}

/// Advance particle and film by `dt` (s) in `gas`.
pub fn dry(
    particle: &mut WetParticle,
    params: &FilmParams,
    gas: &Surroundings,
    dt: f64,
) -> Result<GasSources, PsychroError> {
    params.validate()?;
    let dt = non_negative("dt", dt)?;
    let ta = in_range("gas.temperature", gas.temperature, 250.0, 450.0)?;
    let ya = non_negative("gas.humidity_ratio", gas.humidity_ratio)?;
    let p = in_range("gas.pressure", gas.pressure, 1.0e4, 1.0e7)?;
    let alpha = non_negative("gas.alpha", gas.alpha)?;
    let g = non_negative("gas.beta_mass", gas.beta_mass)?;
    non_negative("particle.film_mass", particle.film_mass)?;
    positive("particle.dry_mass", particle.dry_mass)?;
    let (cl, kpf) = (
        params.liquid_heat_capacity,
        params.film_particle_conductance,
    );
    let cs = particle.dry_mass * params.solid_heat_capacity;
    let ap = particle.surface_area();
    let mf = particle.full_cover_mass(params);
    let (tp0, tf0, m0) = (
        particle.temperature,
        particle.film_temperature,
        particle.film_mass,
    );

    if m0 <= 0.0 || dt == 0.0 {
        // Dry particle: exact exponential relaxation towards the gas.
        let tp1 = if m0 <= 0.0 {
            ta + (tp0 - ta) * (-dt * alpha * ap / cs).exp()
        } else {
            tp0
        };
        particle.temperature = tp1;
        return Ok(GasSources {
            sensible_heat: -cs * (tp1 - tp0),
            ..GasSources::default()
        });
    }
    in_range(
        "particle.film_temperature",
        tf0,
        LIQUID_RANGE.0,
        LIQUID_RANGE.1,
    )?;
    let curve = gas.curve;
    let ysat = |t: f64| {
        let ps = curve.pressure_unchecked(t);
        EPSILON * ps / (p - ps).max(1e-9 * p)
    };
    // The state at the end of the step for a trial T_f (held over the step):
    // the film mass follows its exact solution, and the heat terms use the
    // time-averaged wetted area, `A_p M_vap / k` (`dm/ds = -k A / A_p`).
    let state = |tf: f64| {
        let k = dt * g * ap * (ysat(tf) - ya);
        let m1 = film_mass_after(m0, mf, k);
        let a_mean = if k != 0.0 {
            (ap * (m0 - m1) / k).clamp(0.0, ap)
        } else {
            ap * (m0 / mf).min(1.0)
        };
        let dry_area = ap - a_mean;
        let tp1 = (cs * tp0 + dt * alpha * dry_area * ta + dt * kpf * a_mean * tf)
            / (cs + dt * alpha * dry_area + dt * kpf * a_mean);
        (m1, a_mean, tp1)
    };
    let residual = |tf: f64| {
        let (m1, a, tp1) = state(tf);
        m0 * cl * (tf - tf0) - dt * (alpha * a * (ta - tf) + kpf * a * (tp1 - tf))
            + (m0 - m1) * properties::latent_heat_unchecked(tf)
    };
    // The film ends the step between the freezing point (its residual is
    // negative there while gas, film and particle are liquid-warm) and the
    // warmest of gas, film and particle.
    let lo = LIQUID_RANGE.0;
    let hi = (tf0.max(tp0).max(ta) + 1.0).min(LIQUID_RANGE.1);
    let (rlo, rhi) = (residual(lo), residual(hi));
    if rlo > 0.0 {
        return Err(PsychroError::OutOfRange {
            name: "film_temperature",
            value: lo,
            min: LIQUID_RANGE.0,
            max: LIQUID_RANGE.1,
        });
    }
    if rhi < 0.0 {
        return Err(PsychroError::OutOfRange {
            name: "film_temperature",
            value: hi,
            min: LIQUID_RANGE.0,
            max: LIQUID_RANGE.1,
        });
    }
    let tf = illinois(residual, lo, hi, rlo, rhi);
    // Fix the fluxes of the step at the solved state; set the new enthalpies
    // from them (exact bookkeeping).
    let (m1, a, tp1) = state(tf);
    let q_af = dt * alpha * a * (ta - tf);
    let q_ap = dt * alpha * (ap - a) * (ta - tp1);
    let q_pf = dt * kpf * a * (tp1 - tf);
    let mv = m0 - m1;
    let hv = cl * (tf - T_REF) + properties::latent_heat_unchecked(tf);
    let mut sources = GasSources {
        vapour_mass: mv,
        vapour_enthalpy: mv * hv,
        sensible_heat: -(q_af + q_ap),
    };
    let hf1 = m0 * cl * (tf0 - T_REF) + q_af + q_pf - mv * hv;
    let mut hp1 = cs * (tp0 - T_REF) + q_ap - q_pf;
    if m1 <= 1e-12 * mf {
        // Evaporate the vanishing rest; its latent heat comes from the particle.
        let hfg = properties::latent_heat_unchecked(tf);
        sources.vapour_mass += m1;
        sources.vapour_enthalpy += hf1 + m1 * hfg;
        hp1 -= m1 * hfg;
        particle.film_mass = 0.0;
        particle.film_temperature = T_REF + hp1 / cs;
    } else {
        particle.film_mass = m1;
        particle.film_temperature = T_REF + hf1 / (m1 * cl);
    }
    particle.temperature = T_REF + hp1 / cs;
    Ok(sources)
}

/// Film mass after a step in which `dm/ds = -k min(1, m / m_full)` for
/// `s` in [0, 1] (`k = dt beta_m A_p dY`): linear while the film covers the
/// particle, exponential once it does not; growth (condensation, `k < 0`)
/// likewise in reverse.
fn film_mass_after(m0: f64, mf: f64, k: f64) -> f64 {
    if k >= 0.0 {
        if m0 >= mf {
            if m0 - k >= mf {
                m0 - k
            } else {
                let s = (m0 - mf) / k;
                mf * (-(1.0 - s) * k / mf).exp()
            }
        } else {
            m0 * (-k / mf).exp()
        }
    } else {
        let kk = -k;
        if m0 >= mf || m0 <= 0.0 {
            m0 + if m0 > 0.0 { kk } else { 0.0 }
        } else {
            let s = mf / kk * (mf / m0).ln();
            if s >= 1.0 {
                m0 * (kk / mf).exp()
            } else {
                mf + kk * (1.0 - s)
            }
        }
    }
}

/// Illinois regula falsi on a bracket with `f(a) <= 0 <= f(b)`, to 1e-11 K.
fn illinois(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    let mut side = 0;
    for _ in 0..200 {
        if fb - fa == 0.0 {
            break;
        }
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a) < 1e-11 {
            return c;
        }
        if fc < 0.0 {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b - a) < 1e-11 {
            break;
        }
    }
    0.5 * (a + b)
}
