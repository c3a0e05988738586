//! Typed errors of the gas solver.

use thiserror::Error;

/// What can go wrong.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GasError {
    /// A parameter outside its valid range.
    #[error("invalid {name} = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The time step is beyond the stable range.
    #[error("time step {dt} s is beyond the stable range: {why} = {value} (limit {limit})")]
    TimeStep {
        /// The step (s).
        dt: f64,
        /// The violated criterion.
        why: &'static str,
        /// Its value.
        value: f64,
        /// Its limit.
        limit: f64,
    },
    /// A boundary condition that does not fit the mesh.
    #[error("boundary {side}: {why}")]
    Boundary {
        /// The side, as `-x`, `+y`, ...
        side: &'static str,
        /// What is wrong.
        why: String,
    },
    /// The pressure solve did not converge.
    #[error(
        "pressure solve did not converge: relative residual {residual} after {iterations} iterations"
    )]
    PressureSolve {
        /// Final relative residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// The solution blew up (non-finite values).
    #[error("the solution is no longer finite at step {step} (cell {cell})")]
    NotFinite {
        /// The step.
        step: u64,
        /// A cell index where it happened.
        cell: usize,
    },
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, GasError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(GasError::InvalidParameter {
            name,
            value: v,
            expected: "a finite value > 0",
        })
    }
}
