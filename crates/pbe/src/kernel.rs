//! The coalescence kernel per pair of size classes, and its estimate from
//! counted events.

use crate::error::{PbeError, check};

/// Where a kernel value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Counted: at least the estimate's minimum of events in this pair of
    /// classes.
    Measured,
    /// The pooled mean of all the pairs' events over all their exposure
    /// (too few events here).
    Pooled,
    /// Given (a constant kernel).
    Given,
}

/// `beta_ab` (1/s per pair of agglomerates) for classes `0..classes`,
/// symmetric.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    classes: usize,
    beta: Vec<f64>,
    source: Vec<Source>,
}

impl Kernel {
    /// The same `beta` for every pair of the `classes` classes; refused
    /// for no class or a `beta` that is negative or not finite.
    pub fn constant(classes: usize, beta: f64) -> Result<Self, PbeError> {
        check("classes", classes as f64, classes > 0, "at least 1")?;
        check("beta", beta, beta >= 0.0, "finite and at least 0")?;
        Ok(Self {
            classes,
            beta: vec![beta; classes * classes],
            source: vec![Source::Given; classes * classes],
        })
    }

    /// The number of classes.
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// `beta` of classes `a` and `b` (beyond the last: the last's).
    pub fn beta(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (a.min(self.classes - 1), b.min(self.classes - 1));
        self.beta[a * self.classes + b]
    }

    /// Where `beta(a, b)` comes from.
    pub fn source(&self, a: usize, b: usize) -> Source {
        let (a, b) = (a.min(self.classes - 1), b.min(self.classes - 1));
        self.source[a * self.classes + b]
    }
}

/// Counted coalescence events and exposures per pair of classes.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelEstimate {
    classes: usize,
    /// Events per pair `(a, b)`, `a <= b`, at `a * classes + b`.
    pub events: Vec<u64>,
    /// `integral n_a n_b dt` (`n_a (n_a - 1) / 2` for `a = b`), s.
    pub exposure: Vec<f64>,
}

impl KernelEstimate {
    /// An empty estimate over `classes` classes (at least 1).
    pub fn new(classes: usize) -> Result<Self, PbeError> {
        check("classes", classes as f64, classes > 0, "at least 1")?;
        Ok(Self {
            classes,
            events: vec![0; classes * classes],
            exposure: vec![0.0; classes * classes],
        })
    }

    /// The number of classes.
    pub fn classes(&self) -> usize {
        self.classes
    }

    fn at(&self, a: usize, b: usize) -> usize {
        let (a, b) = (a.min(self.classes - 1), b.min(self.classes - 1));
        a.min(b) * self.classes + a.max(b)
    }

    /// `dt` seconds with `counts[k]` agglomerates in class `k` (classes
    /// beyond the last counted in the last).
    pub fn expose(&mut self, counts: &[u64], dt: f64) {
        let k = self.classes;
        let mut n = vec![0u64; k];
        for (c, &m) in counts.iter().enumerate() {
            n[c.min(k - 1)] += m;
        }
        for a in 0..k {
            let na = n[a] as f64;
            self.exposure[a * k + a] += 0.5 * na * (na - 1.0).max(0.0) * dt;
            for (b, &nb) in n.iter().enumerate().skip(a + 1) {
                self.exposure[a * k + b] += na * nb as f64 * dt;
            }
        }
    }

    /// One event: an agglomerate of class `a` and one of class `b` became
    /// one.
    pub fn record(&mut self, a: usize, b: usize) {
        let m = self.at(a, b);
        self.events[m] += 1;
    }

    /// The events counted in all pairs.
    pub fn total_events(&self) -> u64 {
        self.events.iter().sum()
    }

    /// The kernel: `events / exposure` where at least `min_events` were
    /// counted, the pooled `sum events / sum exposure` elsewhere (zero
    /// with no exposure at all).
    pub fn kernel(&self, min_events: u64) -> Kernel {
        let k = self.classes;
        let (e, x): (u64, f64) = (0..k)
            .flat_map(|a| (a..k).map(move |b| a * k + b))
            .fold((0, 0.0), |(e, x), m| {
                (e + self.events[m], x + self.exposure[m])
            });
        let pooled = if x > 0.0 { e as f64 / x } else { 0.0 };
        let mut beta = vec![pooled; k * k];
        let mut source = vec![Source::Pooled; k * k];
        for a in 0..k {
            for b in a..k {
                let m = a * k + b;
                let (v, s) = if self.events[m] >= min_events.max(1) && self.exposure[m] > 0.0 {
                    (self.events[m] as f64 / self.exposure[m], Source::Measured)
                } else {
                    (pooled, Source::Pooled)
                };
                for idx in [a * k + b, b * k + a] {
                    beta[idx] = v;
                    source[idx] = s;
                }
            }
        }
        Kernel {
            classes: k,
            beta,
            source,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Events at a known rate over a known exposure give it back; pairs
    /// with too few events take the pooled mean.
    #[test]
    fn the_estimate_is_events_over_exposure() {
        let mut e = KernelEstimate::new(3).unwrap();
        // 10 s with 100 singles and 10 pairs: exposures 4950 x 10 and
        // 1000 x 10 pair-seconds.
        for _ in 0..10 {
            e.expose(&[100, 10], 1.0);
        }
        for _ in 0..99 {
            e.record(0, 0);
        }
        for _ in 0..5 {
            e.record(1, 0);
        }
        let k = e.kernel(10);
        assert!((k.beta(0, 0) - 99.0 / 49_500.0).abs() < 1e-15);
        assert_eq!(k.source(0, 0), Source::Measured);
        let pooled = 104.0 / (49_500.0 + 10_000.0 + 450.0);
        assert!((k.beta(0, 1) - pooled).abs() < 1e-15);
        assert_eq!(k.source(1, 0), Source::Pooled);
        assert_eq!(k.beta(2, 7), k.beta(2, 2));
        assert!(Kernel::constant(0, 1.0).is_err() && Kernel::constant(2, -1.0).is_err());
    }
}
