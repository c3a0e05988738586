//! The domain cut into slabs along one axis, one per rank, balanced by
//! the particles they hold: rank `r` owns the particles whose centres lie
//! in `[cut[r-1], cut[r])` (the first and last slabs open to the domain's
//! ends). Each slab is at least the halo thick (the pair cut-off plus the
//! skin), so a particle's partners lie in its own slab or the next ones.

use nalgebra::Vector3;

use crate::ParallelError;

/// Bins of the particle histogram the cuts are placed on.
pub const BINS: usize = 1024;

/// The slabs of a decomposition.
#[derive(Debug, Clone, PartialEq)]
pub struct Slabs {
    axis: usize,
    lo: f64,
    hi: f64,
    /// The `ranks - 1` interior cuts, ascending.
    cuts: Vec<f64>,
}

impl Slabs {
    /// The bin of a coordinate along the axis (clamped to the domain).
    pub fn bin(axis_lo: f64, axis_hi: f64, x: f64) -> usize {
        let f = (x - axis_lo) / (axis_hi - axis_lo) * BINS as f64;
        (f.max(0.0) as usize).min(BINS - 1)
    }

    /// Slabs for `ranks` along `axis` of `[lo, hi]`, cut where the
    /// cumulative particle count `counts` (by [`BINS`] bins) passes each
    /// rank's share, each at least `halo` thick. A domain too short for
    /// that many slabs of the halo is refused with the figures.
    pub fn balanced(
        counts: &[u64],
        axis: usize,
        lo: &Vector3<f64>,
        hi: &Vector3<f64>,
        ranks: usize,
        halo: f64,
    ) -> Result<Self, ParallelError> {
        let (a, b) = (lo[axis], hi[axis]);
        let length = b - a;
        let fits = length >= ranks as f64 * halo; // false for a NaN too
        if ranks == 0 || !fits {
            return Err(ParallelError::SlabsTooThin {
                ranks,
                axis,
                length,
                halo,
            });
        }
        let total: u64 = counts.iter().sum();
        let edge = |k: usize| a + length * k as f64 / BINS as f64;
        let mut cuts = Vec::with_capacity(ranks - 1);
        let mut cum = 0u64;
        let mut bin = 0;
        for r in 1..ranks {
            // The first bin edge at or past r/ranks of the particles
            // (integer arithmetic: the same cuts on every rank).
            while bin < BINS && (cum * ranks as u64) < r as u64 * total {
                cum += counts[bin];
                bin += 1;
            }
            cuts.push(if total == 0 {
                a + length * r as f64 / ranks as f64
            } else {
                edge(bin)
            });
        }
        // At least the halo apart and from the ends: forward, then back.
        let mut prev = a;
        for c in cuts.iter_mut() {
            *c = c.max(prev + halo);
            prev = *c;
        }
        let mut next = b;
        for c in cuts.iter_mut().rev() {
            *c = c.min(next - halo);
            next = *c;
        }
        Ok(Self {
            axis,
            lo: a,
            hi: b,
            cuts,
        })
    }

    /// The rank owning a particle at `x`.
    pub fn owner(&self, x: &Vector3<f64>) -> usize {
        self.cuts.partition_point(|&c| c <= x[self.axis])
    }

    /// The ranks other than `owner` whose slab, widened by `halo` on both
    /// sides, holds `x`: those that keep a ghost of the particle.
    pub fn ghost_ranks(&self, x: &Vector3<f64>, halo: f64, owner: usize) -> Vec<usize> {
        let z = x[self.axis];
        (0..=self.cuts.len())
            .filter(|&r| {
                let lo = if r == 0 {
                    f64::NEG_INFINITY
                } else {
                    self.cuts[r - 1]
                };
                let hi = self.cuts.get(r).copied().unwrap_or(f64::INFINITY);
                r != owner && z >= lo - halo && z < hi + halo
            })
            .collect()
    }

    /// The interior cuts (m).
    pub fn cuts(&self) -> &[f64] {
        &self.cuts
    }

    /// The cut axis (0 x, 1 y, 2 z) and the domain's extent along it.
    pub fn axis(&self) -> (usize, f64, f64) {
        (self.axis, self.lo, self.hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn domain() -> (Vector3<f64>, Vector3<f64>) {
        (Vector3::zeros(), Vector3::new(0.1, 0.1, 1.0))
    }

    #[test]
    fn a_bed_at_the_bottom_is_shared_out_by_its_particles() {
        let (lo, hi) = domain();
        // All particles in the lowest tenth of a 1 m column.
        let mut counts = vec![0u64; BINS];
        for c in counts.iter_mut().take(BINS / 10) {
            *c = 100;
        }
        let s = Slabs::balanced(&counts, 2, &lo, &hi, 4, 0.007).unwrap();
        let owned = |r: usize| {
            (0..BINS)
                .filter(|&k| {
                    let z = (k as f64 + 0.5) / BINS as f64;
                    s.owner(&Vector3::new(0.0, 0.0, z)) == r
                })
                .map(|k| counts[k])
                .sum::<u64>()
        };
        let total: u64 = counts.iter().sum();
        for r in 0..4 {
            // Each within one bin's count of a quarter.
            assert!(
                owned(r).abs_diff(total / 4) <= 100,
                "rank {r}: {}",
                owned(r)
            );
        }
    }

    #[test]
    fn more_slabs_than_the_halo_allows_are_refused_with_the_figures() {
        let (lo, hi) = domain();
        let e = Slabs::balanced(&[0; BINS], 0, &lo, &hi, 20, 0.007).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("20 ranks") && msg.contains("0.007"), "{msg}");
    }

    proptest! {
        /// Every slab is at least the halo thick, and a particle's
        /// partners (within the halo) are on its owner or a ghost rank.
        #[test]
        fn slabs_are_halo_thick_and_ghosts_cover_the_partners(
            counts in proptest::collection::vec(0u64..50, BINS),
            ranks in 1usize..8,
            z in 0.0f64..1.0,
            dz in -0.007f64..0.007,
        ) {
            let (lo, hi) = domain();
            let halo = 0.007;
            let s = Slabs::balanced(&counts, 2, &lo, &hi, ranks, halo).unwrap();
            let mut prev = 0.0;
            for &c in s.cuts().iter().chain([1.0].iter()) {
                prop_assert!(c - prev >= halo * (1.0 - 1e-12));
                prev = c;
            }
            let x = Vector3::new(0.0, 0.0, z);
            let y = Vector3::new(0.0, 0.0, (z + dz).clamp(0.0, 1.0));
            let oy = s.owner(&y);
            let holders = s.ghost_ranks(&y, halo, oy);
            let ox = s.owner(&x);
            prop_assert!(ox == oy || holders.contains(&ox));
        }
    }
}
