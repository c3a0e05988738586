//! Typed errors naming the particle or parameter.

use thiserror::Error;

/// What can go wrong setting up or running the DEM.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DemError {
    /// A parameter outside its valid range.
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// Two initial particles overlap beyond the tolerance.
    #[error("particles {i} and {j} overlap by {overlap} m at the start (tolerance {tolerance} m)")]
    InitialOverlap {
        /// First particle index.
        i: usize,
        /// Second particle index.
        j: usize,
        /// Overlap (m).
        overlap: f64,
        /// Allowed overlap (m).
        tolerance: f64,
    },
    /// Two particles start at the same position: no contact normal.
    #[error(
        "particles {i} and {j} start at the same position {position:?}: no contact normal, they would never separate"
    )]
    Coincident {
        /// First particle index.
        i: usize,
        /// Second particle index.
        j: usize,
        /// The position (m).
        position: [f64; 3],
    },
    /// A particle's state is not finite (the run blew up).
    #[error(
        "particle {i} has a non-finite state after step {step} (position {position:?}, velocity {velocity:?}); the time step {dt} s is {ratio:.2} of the smallest particle's Rayleigh step (check_time_step allows 0.3)"
    )]
    NonFinite {
        /// Particle index.
        i: usize,
        /// Steps done.
        step: u64,
        /// Its position.
        position: [f64; 3],
        /// Its velocity.
        velocity: [f64; 3],
        /// The time step (s).
        dt: f64,
        /// dt over the Rayleigh step of the smallest particle.
        ratio: f64,
    },
    /// A particle starts inside a wall.
    #[error("particle {i} starts inside wall {wall} (overlap {overlap} m)")]
    InsideWall {
        /// Particle index.
        i: usize,
        /// Wall index.
        wall: usize,
        /// Overlap (m).
        overlap: f64,
    },
    /// Particles left the grid bounds.
    #[error(
        "{count} particles left the domain (first: particle {first} at {position:?}; the time step {dt} s is {ratio:.2} of the smallest particle's Rayleigh step, check_time_step allows 0.3)"
    )]
    OutOfBounds {
        /// How many.
        count: usize,
        /// The first one's index.
        first: usize,
        /// Its position.
        position: [f64; 3],
        /// The time step (s).
        dt: f64,
        /// dt over the Rayleigh step of the smallest particle.
        ratio: f64,
    },
    /// The time step is beyond the stable range.
    #[error("time step {dt} s exceeds {limit} s ({why})")]
    TimeStep {
        /// Given step.
        dt: f64,
        /// The bound.
        limit: f64,
        /// Which bound.
        why: &'static str,
    },
    /// The filling region cannot take the requested particles.
    #[error("filling placed {placed} of {requested} particles after {attempts} attempts")]
    Filling {
        /// Placed.
        placed: usize,
        /// Asked for.
        requested: usize,
        /// Attempts made.
        attempts: usize,
    },
    /// A contact-law error.
    #[error(transparent)]
    Contact(#[from] granflow_contact::ContactError),
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, DemError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(DemError::InvalidParameter {
            name,
            value: v,
            expected: "finite and > 0",
        })
    }
}
