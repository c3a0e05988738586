//! Level-by-level deposition (the seed paper's Eq. 6-7).
//!
//! The zone is cut into levels along its axis, from the tip. A particle
//! belongs to the level that holds its centre. The suspension reaching level
//! `j` in a step, `M_j`, is shared in proportion to projected area:
//! particle `i` intercepts `M_j A_pp,i / A_j` (Eq. 6), with `A_j` the level's
//! mean cross-section; the rest, `M_j (1 - sum A_pp / A_j)`, passes to level
//! `j + 1` (Eq. 7). What passes the last level is overspray.
//!
//! - **Over-full level** (`sum A_pp > A_j`, particles shadowing each other in
//!   a dense level): the shares are clamped to `M_j A_pp,i / sum A_pp`, so the
//!   level takes everything and nothing passes (the documented clamp).
//! - **Refusing particles** (the caller says which: a fully wetted film takes
//!   no more) still intercept their share; by [`Refusal`] it passes on to the
//!   next level or is lost (counted apart).
//!
//! Bookkeeping: `sprayed = sum deposited + overspray + refused_lost`, to
//! round-off, every step.

use nalgebra::Vector3;

use crate::error::{SprayError, non_negative, positive};
use crate::zone::{Membership, SprayZone};

/// How the levels are laid out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Levels {
    /// This many levels of equal thickness over the zone's length.
    Count(usize),
    /// Levels of this thickness (m); the last one is cut at the zone's end.
    Thickness(f64),
}

/// What happens to the share a refusing particle intercepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Refusal {
    /// It passes on to the next level.
    #[default]
    PassOn,
    /// It is lost (runs off), counted in `refused_lost`.
    Lose,
}

/// The totals of one deposition step (kg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DepositSummary {
    /// Suspension sprayed in the step, `rate dt`.
    pub sprayed: f64,
    /// Deposited on particles.
    pub deposited: f64,
    /// Passed the last level.
    pub overspray: f64,
    /// Intercepted by refusing particles and lost (with [`Refusal::Lose`]).
    pub refused_lost: f64,
    /// Levels whose projected particle area exceeded their area (clamped).
    pub clamped_levels: usize,
    /// Particles that received suspension.
    pub wetted: usize,
}

impl DepositSummary {
    /// `sprayed - deposited - overspray - refused_lost`: zero to round-off.
    pub fn imbalance(&self) -> f64 {
        self.sprayed - self.deposited - self.overspray - self.refused_lost
    }
}

/// The level model of one zone, with its scratch buffers (no allocation per
/// step once warm).
#[derive(Debug, Clone)]
pub struct LevelDeposition {
    zone: SprayZone,
    edges: Vec<f64>,
    areas: Vec<f64>,
    refusal: Refusal,
    area_factor: f64,
    members: Vec<(u32, u32)>,
    counts: Vec<usize>,
    order: Vec<u32>,
}

impl LevelDeposition {
    /// Levels over `zone`.
    pub fn new(zone: SprayZone, levels: Levels, refusal: Refusal) -> Result<Self, SprayError> {
        let l = zone.length();
        let edges: Vec<f64> = match levels {
            Levels::Count(0) => {
                return Err(SprayError::InvalidParameter {
                    name: "levels",
                    value: 0.0,
                    expected: "at least 1",
                });
            }
            Levels::Count(n) => (0..=n).map(|k| l * k as f64 / n as f64).collect(),
            Levels::Thickness(h) => {
                let h = positive("level_thickness", h)?;
                let n = (l / h).ceil().max(1.0) as usize;
                (0..=n).map(|k| (h * k as f64).min(l)).collect()
            }
        };
        let areas = edges
            .windows(2)
            .map(|w| zone.mean_area(w[0], w[1]))
            .collect::<Vec<_>>();
        let n = areas.len();
        Ok(Self {
            zone,
            edges,
            areas,
            refusal,
            area_factor: 1.0,
            members: Vec::new(),
            counts: vec![0; n + 1],
            order: Vec::new(),
        })
    }

    /// Each particle shades `factor` times its own projected area: a
    /// coarse-grained parcel of `k` real diameters stands for `k^3` real
    /// particles, whose projected area is `k^3 pi r^2 = k pi (k r)^2`, so
    /// `factor = k` (1, the default, for real particles). Its share is
    /// then its real particles' together.
    ///
    /// ```
    /// use granflow_spray::{Levels, LevelDeposition, Refusal, Shape, SprayZone};
    /// use nalgebra::Vector3;
    /// // The paper's Wurster zone: 40 deg, 50 mm.
    /// let cone = Shape::Cone { half_angle: 0.3491, length: 0.05 };
    /// let zone = SprayZone::new(Vector3::zeros(), Vector3::z(), cone).unwrap();
    /// // One parcel of k = 2 (3 mm particles) on the axis, 40 mm from the tip.
    /// let x = [Vector3::new(0.0, 0.0, 0.04)];
    /// let (mut one, mut parcel) = ([0.0], [0.0]);
    /// LevelDeposition::new(zone.clone(), Levels::Count(10), Refusal::PassOn).unwrap()
    ///     .deposit(&x, &[1.5e-3], &[false], 1e-3, 1e-3, &mut one).unwrap();
    /// LevelDeposition::new(zone, Levels::Count(10), Refusal::PassOn).unwrap()
    ///     .with_area_factor(2.0).unwrap()
    ///     .deposit(&x, &[3.0e-3], &[false], 1e-3, 1e-3, &mut parcel).unwrap();
    /// // Eight particles' shares: 2 x (2^2 the area).
    /// assert!((parcel[0] / one[0] - 8.0).abs() < 1e-12);
    /// ```
    pub fn with_area_factor(mut self, factor: f64) -> Result<Self, SprayError> {
        if !(factor >= 1.0 && factor.is_finite()) {
            return Err(SprayError::InvalidParameter {
                name: "area_factor",
                value: factor,
                expected: "at least 1 (a parcel's k)",
            });
        }
        self.area_factor = factor;
        Ok(self)
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.areas.len()
    }

    /// Mean cross-section area of each level (m2).
    pub fn areas(&self) -> &[f64] {
        &self.areas
    }

    /// Level boundaries along the axis from the tip (m).
    pub fn edges(&self) -> &[f64] {
        &self.edges
    }

    /// One step: spray `rate` (kg/s) for `dt` (s) onto the particles at
    /// `positions` with `radii`; `refuses[i]` says particle `i` takes no
    /// liquid. Adds each particle's suspension to `deposited[i]` (kg).
    pub fn deposit(
        &mut self,
        positions: &[Vector3<f64>],
        radii: &[f64],
        refuses: &[bool],
        rate: f64,
        dt: f64,
        deposited: &mut [f64],
    ) -> Result<DepositSummary, SprayError> {
        let rate = non_negative("rate", rate)?;
        let dt = positive("dt", dt)?;
        let n = positions.len();
        for (name, len) in [
            ("radii", radii.len()),
            ("refuses", refuses.len()),
            ("deposited", deposited.len()),
        ] {
            if len != n {
                return Err(SprayError::LengthMismatch {
                    name,
                    got: len,
                    expected: n,
                });
            }
        }
        // 1. Members of each level (counting sort by level).
        let nl = self.areas.len();
        let (lo, hi) = self.zone.bounding_box(0.0);
        self.members.clear();
        for (i, p) in positions.iter().enumerate() {
            if !(0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]) {
                continue;
            }
            if !self.zone.contains(p, radii[i], Membership::Centre) {
                continue;
            }
            let (s, _) = self.zone.meridional(p);
            let j = self
                .edges
                .partition_point(|e| *e <= s)
                .saturating_sub(1)
                .min(nl - 1);
            self.members.push((j as u32, i as u32));
        }
        self.counts.iter_mut().for_each(|c| *c = 0);
        for &(j, _) in &self.members {
            self.counts[j as usize + 1] += 1;
        }
        for j in 0..nl {
            self.counts[j + 1] += self.counts[j];
        }
        self.order.clear();
        self.order.resize(self.members.len(), 0);
        let mut fill = self.counts.clone();
        for &(j, i) in &self.members {
            self.order[fill[j as usize]] = i;
            fill[j as usize] += 1;
        }
        // 2. Levels from the tip.
        let sprayed = rate * dt;
        let mut summary = DepositSummary {
            sprayed,
            ..DepositSummary::default()
        };
        let mut flux = sprayed;
        let af = self.area_factor;
        for j in 0..nl {
            let range = self.counts[j]..self.counts[j + 1];
            if range.is_empty() || flux <= 0.0 {
                continue;
            }
            let sum_a: f64 = self.order[range.clone()]
                .iter()
                .map(|&i| std::f64::consts::PI * radii[i as usize].powi(2) * af)
                .sum();
            let clamped = sum_a > self.areas[j];
            let denom = if clamped { sum_a } else { self.areas[j] };
            if clamped {
                summary.clamped_levels += 1;
            }
            let (mut taken, mut passed) = (0.0, 0.0);
            for &i in &self.order[range] {
                let i = i as usize;
                // The ratio first: a share never exceeds the flux, even by an ulp.
                let share = flux * (std::f64::consts::PI * radii[i].powi(2) * af / denom);
                if refuses[i] {
                    match self.refusal {
                        Refusal::PassOn => passed += share,
                        Refusal::Lose => {
                            summary.refused_lost += share;
                            taken += share;
                        }
                    }
                } else {
                    deposited[i] += share;
                    summary.deposited += share;
                    summary.wetted += 1;
                    taken += share;
                }
            }
            // What leaves the level downstream: the rest of the flux (none if
            // clamped) plus the refused shares passed on.
            flux = if clamped { passed } else { flux - taken };
        }
        summary.overspray = flux;
        Ok(summary)
    }
}
