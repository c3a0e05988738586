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
        })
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
        let (lo, hi) = zone.bounding_box(margin);
        for i in 0..n {
            let p = &positions[i];
            let in_box = (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]);
            let now = in_box && zone.contains(p, radii[i], self.membership);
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
