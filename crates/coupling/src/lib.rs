//! # granflow-coupling
//!
//! Two-way coupling of `granflow-dem` and `granflow-gas` through
//! `granflow-drag` (the paper's Eq. 1 and 3):
//!
//! - [`void_fraction`]: particle volume to the gas fraction of each cell,
//!   by particle centre or divided among the cells a particle covers, with a
//!   lower clamp whose excess volume is counted, never lost silently;
//! - [`Coupling`]: one gas step per `interval` DEM steps; every DEM step the
//!   drag `V k (u_g - v)` and the pressure force `-V grad p` (Model A; Model
//!   B: the drag over eps and the buoyancy `-V rho_g g`) from the frozen gas
//!   (u_g, eps and grad p at the particle at the start of the interval, the
//!   drag recomputed with its velocity every step), and the time average of the drag impulses over the
//!   interval given back to the gas as an explicit momentum source, so that
//!   what the particles gained the gas lost, to round-off (the gas solver
//!   reports what it applied, face by face); eps at the end of the interval
//!   goes to the gas with its time derivative;
//! - timing of DEM, coupling and gas.
//!
//! Sources: the paper's Eq. 1-3; Xiao & Sun (2011) and the CFDEM "divided"
//! void-fraction model for the divided method; Zhu et al. (2007) for the
//! forms of the coupling terms.

pub mod coupling;
pub mod error;
pub mod void_fraction;

pub use coupling::{Coupling, CouplingConfig, DragUpdate, IntervalReport, Timing};
pub use error::CouplingError;
pub use void_fraction::{VoidFraction, VoidFractionField};
