//! # granflow-psychro
//!
//! Psychrometrics, air and water properties, particle-gas heat and mass
//! transfer, and the liquid-film drying model of one particle (the seed
//! paper's Eq. 8-11), usable alone by any process code.
//!
//! - [`SaturationCurve`]: saturation vapour pressure (ASHRAE/Hyland-Wexler,
//!   IAPWS-IF97, Magnus) and its inverse;
//! - [`Psychrometrics`]: humidity ratio, vapour pressure, relative humidity,
//!   dew point, enthalpy, volume, density, wet-bulb temperatures;
//! - [`properties`]: viscosity, conductivity and heat capacity of air, vapour
//!   and their mixture, vapour diffusivity, latent heat, liquid density and
//!   heat capacity, each with source and validity range;
//! - [`transfer`]: Ranz-Marshall, Gunn, Wakao-Kaguei; Nu -> alpha, Sh -> beta;
//! - [`film`]: deposition, spreading, evaporation and heating of the film.
//!
//! ## Conventions
//! SI units: K, Pa, kg, J, s. Humidity ratio `W` (or `Y`) in kg water per kg
//! dry air; moist-air enthalpy per kg dry air. Functions return typed errors
//! naming the parameter, its value and its valid range.
//!
//! ## Sources
//! ASHRAE Handbook Fundamentals 2017, ch. 1; IAPWS-IF97; Kell (1975);
//! White, *Viscous Fluid Flow*; Marrero & Mason (1972); Wilke (1950); Ranz &
//! Marshall (1952); Gunn (1978); Wakao & Kaguei (1982). Independent oracles
//! of the tests: PsychroLib 2.5.0 and CoolProp 8.0.0 (`tests/data/`).

//!
//! # Example
//! The paper's particle (3 mm, 1500 kg/m3) with its film of 0.1 mm covering
//! it whole, in the paper's 75 deg C air (Y = 0.005) at 4 m/s slip: over one
//! second it loses water, and evaporation cools the particle (it starts at
//! 40 deg C) towards the air's wet bulb (28.3 deg C).
//! ```
//! use granflow_psychro::*;
//! let (t, y, p) = (348.15, 0.005, 101_325.0);
//! let air = Psychrometrics::new(p)?;
//! let gas = GasProperties {
//!     density: air.density(t, y)?,
//!     viscosity: properties::moist_air_viscosity(t, y)?,
//!     conductivity: properties::moist_air_conductivity(t, y)?,
//!     heat_capacity: properties::moist_air_cp(t, y)?,
//!     diffusivity: properties::vapour_diffusivity(t, p)?,
//! };
//! let c = TransferCoefficients::new(NusseltCorrelation::RanzMarshall, &gas, 3e-3, 4.0, 1.0)?;
//! let film = FilmParams::paper();
//! let m = 1500.0 * std::f64::consts::PI / 6.0 * 3e-3f64.powi(3);
//! let mut wet = WetParticle::dry(3e-3, m, 313.15)?;
//! wet.film_mass = wet.full_cover_mass(&film);
//! wet.film_temperature = 313.15;
//! let around = Surroundings {
//!     temperature: t,
//!     humidity_ratio: y,
//!     pressure: p,
//!     alpha: c.alpha,
//!     beta_mass: c.beta_mass,
//!     curve: air.curve(),
//! };
//! let start = wet.film_mass;
//! for _ in 0..100 {
//!     dry(&mut wet, &film, &around, 0.01)?;
//! }
//! assert!(wet.film_mass < start && wet.film_mass > 0.5 * start);
//! let wet_bulb = air.wet_bulb(t, y)?;
//! assert!(wet.film_temperature < 313.15 && wet.film_temperature > wet_bulb);
//! # Ok::<(), PsychroError>(())
//! ```
#![warn(missing_docs)]

pub mod error;
pub mod film;
pub mod moist_air;
pub mod properties;
pub mod saturation;
pub mod transfer;

pub use error::PsychroError;
pub use film::{
    Deposition, FilmParams, GasSources, Surroundings, Suspension, WetParticle, deposit, dry,
};
pub use moist_air::{EPSILON, Psychrometrics};
pub use saturation::SaturationCurve;
pub use transfer::{GasProperties, NusseltCorrelation, TransferCoefficients};
