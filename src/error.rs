//! The granulator's errors: bad input names the scene key (or file) and
//! what was expected; a failing run says what failed.

use thiserror::Error;

/// Anything a scene, an apparatus or a run can fail with.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The file is not a valid scene (syntax, unknown or missing key, type).
    #[error("scene {file}: {message}")]
    Parse {
        /// The scene file.
        file: String,
        /// The parser's message (it names the key and the line).
        message: String,
    },
    /// A file could not be read or written.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// A value out of its range.
    #[error("{key} = {value}: {expected}")]
    Value {
        /// The scene key, `table.key`.
        key: String,
        /// The value given.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// A checkpoint that cannot be used.
    #[error("checkpoint {file}: {why}")]
    Checkpoint {
        /// The checkpoint file.
        file: String,
        /// Why.
        why: String,
    },
    /// An output folder that already holds results.
    #[error("output folder {dir} already holds results ({what}); pass --force to overwrite them")]
    OutputExists {
        /// The folder.
        dir: String,
        /// What is there.
        what: String,
    },
    /// The run blew up; the last good checkpoint is kept.
    #[error("run stopped at t = {time:.6} s: {why}")]
    BlowUp {
        /// Simulated time (s).
        time: f64,
        /// What went wrong.
        why: String,
    },
    /// A physics crate refused something while building or stepping.
    #[error("{stage}: {message}")]
    Physics {
        /// Which part (apparatus walls, DEM, gas, coupling, spray, ...).
        stage: &'static str,
        /// The crate's message.
        message: String,
    },
}

impl SceneError {
    /// A value error.
    pub fn value(key: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> Self {
        SceneError::Value {
            key: key.to_string(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// A physics crate's error, tagged with the stage.
    pub fn physics(stage: &'static str, e: impl std::fmt::Display) -> Self {
        SceneError::Physics {
            stage,
            message: e.to_string(),
        }
    }

    /// The process exit code: 2 for bad input (scene, checkpoint, output
    /// folder), 1 for a run that failed.
    pub fn exit_code(&self) -> u8 {
        match self {
            SceneError::BlowUp { .. } | SceneError::Physics { .. } => 1,
            _ => 2,
        }
    }
}
