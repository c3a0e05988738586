//! Per-particle residence in the spray zone: cumulative time, passes (an
//! entry followed by an exit), the duration of every pass and the time
//! between successive entries (the cycle time).
//!
//! The tracker samples membership every `k` calls of [`ResidenceTracker::record`]
//! (one call per DEM step) and credits each sample with `k dt`. Each pass is
//! then measured to within one sampling interval `k dt` (its entry and its
//! exit each fall somewhere in an interval): the error bound checked by the
//! `spray-chord` verification.

use nalgebra::Vector3;

use crate::error::{SprayError, positive};
use crate::zone::{Membership, SprayZone};

/// The evolving state of a [`ResidenceTracker`], to checkpoint it (all
/// per-particle arrays in the tracker's particle order).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerState {
    /// Sampling calls made so far.
    pub calls: u64,
    /// Cumulative residence time per particle (s).
    pub total: Vec<f64>,
    /// Completed passes per particle.
    pub passes: Vec<u32>,
    /// Inside at the last sample.
    pub inside: Vec<bool>,
    /// Duration of the open pass (s).
    pub current: Vec<f64>,
    /// Time of the last entry (s; NaN before the first).
    pub last_entry: Vec<f64>,
    /// Durations of the completed passes (s).
    pub pass_durations: Vec<f64>,
    /// Cycle times so far (s).
    pub cycle_times: Vec<f64>,
}

/// Residence bookkeeping for `n` particles (structure of arrays).
#[derive(Debug, Clone)]
pub struct ResidenceTracker {
    membership: Membership,
    every: usize,
    calls: usize,
    total: Vec<f64>,
    passes: Vec<u32>,
    inside: Vec<bool>,
    current: Vec<f64>,
    last_entry: Vec<f64>,
    pass_durations: Vec<f64>,
    cycle_times: Vec<f64>,
    /// The zones' bounding boxes of the last call (kept: no allocation
    /// per call).
    boxes: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl ResidenceTracker {
    /// A tracker for `n` particles sampling every `every` steps (>= 1).
    pub fn new(n: usize, membership: Membership, every: usize) -> Result<Self, SprayError> {
        if every == 0 {
            return Err(SprayError::InvalidParameter {
                name: "every",
                value: 0.0,
                expected: "at least 1 (sample every k-th step)",
            });
        }
        Ok(Self {
            membership,
            every,
            calls: 0,
            total: vec![0.0; n],
            passes: vec![0; n],
            inside: vec![false; n],
            current: vec![0.0; n],
            last_entry: vec![f64::NAN; n],
            pass_durations: Vec::new(),
            cycle_times: Vec::new(),
            boxes: Vec::new(),
        })
    }

    /// The state, to checkpoint it.
    pub fn state(&self) -> TrackerState {
        TrackerState {
            calls: self.calls as u64,
            total: self.total.clone(),
            passes: self.passes.clone(),
            inside: self.inside.clone(),
            current: self.current.clone(),
            last_entry: self.last_entry.clone(),
            pass_durations: self.pass_durations.clone(),
            cycle_times: self.cycle_times.clone(),
        }
    }

    /// A tracker continuing from `state` (arrays of one length).
    pub fn from_state(
        state: TrackerState,
        membership: Membership,
        every: usize,
    ) -> Result<Self, SprayError> {
        let n = state.total.len();
        for (name, got) in [
            ("passes", state.passes.len()),
            ("inside", state.inside.len()),
            ("current", state.current.len()),
            ("last_entry", state.last_entry.len()),
        ] {
            if got != n {
                return Err(SprayError::LengthMismatch {
                    name,
                    got,
                    expected: n,
                });
            }
        }
        let mut t = Self::new(n, membership, every)?;
        t.calls = state.calls as usize;
        t.total = state.total;
        t.passes = state.passes;
        t.inside = state.inside;
        t.current = state.current;
        t.last_entry = state.last_entry;
        t.pass_durations = state.pass_durations;
        t.cycle_times = state.cycle_times;
        Ok(t)
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.total.len()
    }

    /// Whether it tracks no particle.
    pub fn is_empty(&self) -> bool {
        self.total.is_empty()
    }

    /// Call once per DEM step at time `t` (end of the step) with step `dt`.
    pub fn record(
        &mut self,
        zone: &SprayZone,
        t: f64,
        dt: f64,
        positions: &[Vector3<f64>],
        radii: &[f64],
    ) -> Result<(), SprayError> {
        self.record_any(std::slice::from_ref(zone), t, dt, positions, radii)
    }

    /// [`ResidenceTracker::record`] for the union of several zones (the
    /// spray zones of several nozzles): a particle is inside when it is
    /// inside any of them. One zone gives `record`'s result.
    pub fn record_any(
        &mut self,
        zones: &[SprayZone],
        t: f64,
        dt: f64,
        positions: &[Vector3<f64>],
        radii: &[f64],
    ) -> Result<(), SprayError> {
        let dt = positive("dt", dt)?;
        let n = self.total.len();
        if positions.len() != n {
            return Err(SprayError::LengthMismatch {
                name: "positions",
                got: positions.len(),
                expected: n,
            });
        }
        if radii.len() != n {
            return Err(SprayError::LengthMismatch {
                name: "radii",
                got: radii.len(),
                expected: n,
            });
        }
        self.calls += 1;
        if !self.calls.is_multiple_of(self.every) {
            return Ok(());
        }
        let weight = dt * self.every as f64;
        let margin = match self.membership {
            Membership::Centre => 0.0,
            Membership::Overlap => radii.iter().cloned().fold(0.0, f64::max),
        };
        self.boxes.clear();
        self.boxes
            .extend(zones.iter().map(|z| z.bounding_box(margin)));
        for i in 0..n {
            let p = &positions[i];
            let now = zones.iter().zip(&self.boxes).any(|(zone, (lo, hi))| {
                (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k])
                    && zone.contains(p, radii[i], self.membership)
            });
            if now {
                self.total[i] += weight;
                if !self.inside[i] {
                    if self.last_entry[i].is_finite() {
                        self.cycle_times.push(t - self.last_entry[i]);
                    }
                    self.last_entry[i] = t;
                    self.current[i] = 0.0;
                }
                self.current[i] += weight;
            } else if self.inside[i] {
                self.passes[i] += 1;
                self.pass_durations.push(self.current[i]);
                self.current[i] = 0.0;
            }
            self.inside[i] = now;
        }
        Ok(())
    }

    /// Cumulative residence time of each particle (s), open passes included.
    pub fn total_times(&self) -> &[f64] {
        &self.total
    }

    /// Completed passes of each particle.
    pub fn passes(&self) -> &[u32] {
        &self.passes
    }

    /// Durations of all completed passes (s).
    pub fn pass_durations(&self) -> &[f64] {
        &self.pass_durations
    }

    /// Times between successive entries of the same particle (s).
    pub fn cycle_times(&self) -> &[f64] {
        &self.cycle_times
    }

    /// Whether each particle is in the zone at the last sample.
    pub fn inside(&self) -> &[bool] {
        &self.inside
    }
}
