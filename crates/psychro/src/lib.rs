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
