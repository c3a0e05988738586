//! The run-control tables of a scene: `[scene]` (kind, name, seed, times,
//! steps, threads), `[filling]`, `[output]`, `[restart]` and `[limits]`,
//! each with its defaults.

use serde::{Deserialize, Serialize};

use super::*;

/// `[scene]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSection {
    /// The apparatus kind.
    pub kind: Kind,
    /// A name for the outputs (default: the kind): letters, digits, `-`,
    /// `_` and `.` (not leading), as it becomes part of a folder name.
    #[serde(default)]
    pub name: String,
    /// Seed of the filling (results are deterministic for a seed).
    #[serde(default = "d_seed")]
    pub seed: u64,
    /// Simulated time after the start-up, over which the statistics are
    /// taken (s); 0 runs the start-up only and ends with a checkpoint at
    /// the statistics start (variants of a scene can then start from one
    /// established circulation).
    pub duration: f64,
    /// Coupled time before the statistics start (s): the circulation or
    /// bubbling establishes itself.
    #[serde(default)]
    pub startup: f64,
    /// DEM time step (s).
    #[serde(default = "d_dem_dt")]
    pub dem_dt: f64,
    /// Gas time step (s), a whole number of DEM steps.
    #[serde(default = "d_gas_dt")]
    pub gas_dt: f64,
    /// Worker threads (0: one per core).
    #[serde(default)]
    pub threads: usize,
}

/// `[filling]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillingSection {
    /// Top of the region the batch is inserted into at random (m; default:
    /// from the batch volume at 30 % solids over the plate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// The bed counts as settled below this RMS speed (m/s).
    #[serde(default = "d_settle_rms")]
    pub settle_rms: f64,
    /// Settle at least this long (s).
    #[serde(default = "d_settle_min")]
    pub min_time: f64,
    /// And at most this long (s).
    #[serde(default = "d_settle_max")]
    pub max_time: f64,
}

impl Default for FillingSection {
    fn default() -> Self {
        Self {
            height: None,
            settle_rms: d_settle_rms(),
            min_time: d_settle_min(),
            max_time: d_settle_max(),
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Time-series sampling interval (s).
    #[serde(default = "d_series_every")]
    pub every: f64,
    /// VTK files every this many simulated seconds (0: none).
    #[serde(default = "d_vtk_every")]
    pub vtk_every: f64,
    /// PNG plots at the end.
    #[serde(default = "d_true")]
    pub plots: bool,
    /// Bins of the residence-time histogram.
    #[serde(default = "d_bins")]
    pub rtd_bins: usize,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self {
            every: d_series_every(),
            vtk_every: d_vtk_every(),
            plots: true,
            rtd_bins: d_bins(),
        }
    }
}

/// `[restart]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartSection {
    /// Checkpoint every this many simulated seconds (0: only at the end and
    /// on a stop).
    #[serde(default = "d_checkpoint_every")]
    pub every: f64,
}

impl Default for RestartSection {
    fn default() -> Self {
        Self {
            every: d_checkpoint_every(),
        }
    }
}

/// `[limits]`: a run that passes one stops as blown up, keeping its last
/// good checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Largest particle speed (m/s).
    #[serde(default = "d_max_speed")]
    pub max_speed: f64,
    /// Largest share of the particle volume the eps clamp may hold.
    #[serde(default = "d_clamp_share")]
    pub max_clamp_share: f64,
}

impl Default for LimitsSection {
    fn default() -> Self {
        Self {
            max_speed: d_max_speed(),
            max_clamp_share: d_clamp_share(),
        }
    }
}

fn d_seed() -> u64 {
    1
}

fn d_dem_dt() -> f64 {
    2.0e-6
}

fn d_gas_dt() -> f64 {
    2.0e-4
}

pub(super) fn d_true() -> bool {
    true
}

fn d_settle_rms() -> f64 {
    1e-3
}

fn d_settle_min() -> f64 {
    0.05
}

fn d_settle_max() -> f64 {
    0.5
}

fn d_series_every() -> f64 {
    0.005
}

fn d_vtk_every() -> f64 {
    0.05
}

fn d_bins() -> usize {
    60
}

fn d_checkpoint_every() -> f64 {
    0.5
}

fn d_max_speed() -> f64 {
    60.0
}

fn d_clamp_share() -> f64 {
    0.02
}
