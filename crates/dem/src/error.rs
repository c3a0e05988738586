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
    #[error("{count} particles left the domain (first: particle {first} at {position:?})")]
    OutOfBounds {
        /// How many.
        count: usize,
        /// The first one's index.
        first: usize,
        /// Its position.
        position: [f64; 3],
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
