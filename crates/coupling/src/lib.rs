//! # granflow-coupling
//!
//! Two-way coupling of `granflow-dem` and `granflow-gas` through
//! `granflow-drag` (the paper's Eq. 1 and 3):
//!
//! - [`void_fraction`]: particle volume to the gas fraction of each cell,
//!   by particle centre or divided among the cells a particle covers (over
//!   its own sphere, or one `void_fraction_spread` times larger for
//!   coarse-grained parcels), with a lower clamp whose excess volume is
//!   counted, never lost silently;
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

//!
//! # Example
//! Twenty-seven of the paper's particles in a 2 cm column of 75 deg C air
//! blown at 3 m/s from below (periodic sideways), Gidaspow's drag, 100 DEM
//! steps per gas step: over ten gas steps the momentum the particles take
//! from the drag is what the gas gives up, to round-off.
//! ```
//! use granflow_contact::{ContactModel, ContactSpec, Material};
//! use granflow_coupling::*;
//! use granflow_dem::{Dem, DemConfig, Particles};
//! use granflow_drag::{DragLaw, DragModel};
//! use granflow_gas::*;
//! use granflow_walls::WallSet;
//! use nalgebra::Vector3;
//! let (lo, hi) = (Vector3::zeros(), Vector3::new(0.02, 0.02, 0.06));
//! let mut p = Particles::new();
//! for k in 0..27 {
//!     let x = Vector3::new(4e-3 + 6e-3 * (k % 3) as f64, 4e-3 + 6e-3 * (k / 3 % 3) as f64, 0.01 + 6e-3 * (k / 9) as f64);
//!     p.push(x, 1.5e-3, 1500.0)?;
//! }
//! let mut cfg = DemConfig::new(2e-6, 3e-4, lo, hi, Material::from_shear_modulus(1e8, 0.25)?);
//! cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
//! let dem = Dem::new(p, WallSet::new(), ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1))?, cfg)?;
//! let mesh = Mesh::new(lo, hi, [2, 2, 6])?;
//! let bc = [
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::Periodic,
//!     Boundary::inlet_uniform(&mesh, Side { axis: 2, high: false }, 3.0),
//!     Boundary::Outlet { pressure: 0.0 },
//! ];
//! let mut g = GasConfig::air_75c(2e-4);
//! g.gravity = Vector3::new(0.0, 0.0, -9.81);
//! let gas = Gas::new(mesh, bc, g)?;
//! let c = CouplingConfig {
//!     drag: DragModel::new(DragLaw::Gidaspow),
//!     model: ModelForm::A,
//!     void_fraction: VoidFraction::Divided,
//!     eps_min: 0.3,
//!     interval: 100,
//!     drag_update: DragUpdate::EveryStep,
//!     implicit_drag: false,
//!     coarse_grain: 1.0,
//!     void_fraction_spread: 1.0,
//! };
//! let mut bed = Coupling::new(dem, gas, c)?;
//! for _ in 0..10 {
//!     let r = bed.step()?;
//!     assert!(r.particle_impulse.z > 0.0);
//!     assert!((r.particle_impulse + r.gas_impulse).norm() < 1e-12 * r.particle_impulse.norm());
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod coupling;
pub mod error;
pub mod void_fraction;

pub use coupling::{CellProperties, Coupling, CouplingConfig, DragUpdate, IntervalReport, Timing};
pub use error::CouplingError;
pub use void_fraction::{VoidFraction, VoidFractionField};
