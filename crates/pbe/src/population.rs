//! The agglomerates of a batch, stepped event by event.

use crate::classes;
use crate::error::{PbeError, check};
use crate::kernel::Kernel;

/// The agglomerates by volume, with their classes, a clock and a seeded
/// generator.
#[derive(Debug, Clone)]
pub struct Population {
    volume: Vec<f64>,
    alive: Vec<bool>,
    class: Vec<usize>,
    /// Per class: the indices of its agglomerates, and each one's place.
    members: Vec<Vec<usize>>,
    place: Vec<usize>,
    v0: f64,
    time: f64,
    events: u64,
    rng: u64,
}

impl Population {
    /// Agglomerates of the volumes `volumes` (m3), classed against the
    /// smallest primary's volume `v0`, with the generator seeded by
    /// `seed`. Refused for a volume or `v0` not finite and positive.
    pub fn new(volumes: Vec<f64>, v0: f64, seed: u64) -> Result<Self, PbeError> {
        check("v0", v0, v0 > 0.0, "finite and > 0")?;
        if let Some(&v) = volumes.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(PbeError::InvalidParameter {
                name: "volumes",
                value: v,
                expected: "each finite and > 0",
            });
        }
        let mut p = Self {
            alive: vec![true; volumes.len()],
            class: vec![0; volumes.len()],
            members: Vec::new(),
            place: vec![0; volumes.len()],
            volume: volumes,
            v0,
            time: 0.0,
            events: 0,
            rng: seed ^ 0x9E37_79B9_7F4A_7C15,
        };
        for i in 0..p.volume.len() {
            p.insert(i);
        }
        Ok(p)
    }

    fn insert(&mut self, i: usize) {
        let c = classes::of(self.volume[i], self.v0);
        if self.members.len() <= c {
            self.members.resize(c + 1, Vec::new());
        }
        self.class[i] = c;
        self.place[i] = self.members[c].len();
        self.members[c].push(i);
    }

    fn remove(&mut self, i: usize) {
        let c = self.class[i];
        let at = self.place[i];
        self.members[c].swap_remove(at);
        if let Some(&moved) = self.members[c].get(at) {
            self.place[moved] = at;
        }
    }

    /// splitmix64: uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pick(&mut self, c: usize, not: Option<usize>) -> usize {
        let len = self.members[c].len();
        loop {
            let k = ((self.uniform() * len as f64) as usize).min(len - 1);
            let i = self.members[c][k];
            if Some(i) != not {
                return i;
            }
        }
    }

    /// The rate (1/s) of each pair of classes `(a, b)`, `a <= b`, in
    /// order, and their sum.
    fn rates(&self, kernel: &Kernel, out: &mut Vec<(usize, usize, f64)>) -> f64 {
        out.clear();
        let k = self.members.len();
        let mut total = 0.0;
        for a in 0..k {
            let na = self.members[a].len() as f64;
            if na == 0.0 {
                continue;
            }
            for b in a..k {
                let nb = self.members[b].len() as f64;
                let pairs = if a == b {
                    0.5 * na * (na - 1.0)
                } else {
                    na * nb
                };
                let r = kernel.beta(a, b) * pairs;
                if r > 0.0 {
                    total += r;
                    out.push((a, b, r));
                }
            }
        }
        total
    }

    /// Run the events up to the time `t_end` (s, from this population's
    /// clock), or until no pair can coalesce; the events taken.
    pub fn run(&mut self, kernel: &Kernel, t_end: f64) -> u64 {
        let mut rates = Vec::new();
        let mut taken = 0;
        loop {
            let total = self.rates(kernel, &mut rates);
            if total <= 0.0 {
                self.time = self.time.max(t_end);
                return taken;
            }
            let dt = -(1.0 - self.uniform()).ln() / total;
            if self.time + dt > t_end {
                // Memoryless: the wait past `t_end` is drawn anew there.
                self.time = t_end;
                return taken;
            }
            self.time += dt;
            let mut pick = self.uniform() * total;
            let &(a, b, _) = rates
                .iter()
                .find(|r| {
                    pick -= r.2;
                    pick < 0.0
                })
                .unwrap_or(rates.last().expect("a positive total has a pair"));
            let i = self.pick(a, None);
            let j = self.pick(b, Some(i));
            self.remove(i);
            self.remove(j);
            self.alive[j] = false;
            self.volume[i] += self.volume[j];
            self.volume[j] = 0.0;
            self.insert(i);
            self.events += 1;
            taken += 1;
        }
    }

    /// The agglomerates now.
    pub fn len(&self) -> usize {
        self.members.iter().map(Vec::len).sum()
    }

    /// Whether none is left (an empty population).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Their volumes (m3), in index order.
    pub fn volumes(&self) -> Vec<f64> {
        self.volume
            .iter()
            .zip(&self.alive)
            .filter(|(_, a)| **a)
            .map(|(v, _)| *v)
            .collect()
    }

    /// The agglomerates per class.
    pub fn class_counts(&self) -> Vec<u64> {
        self.members.iter().map(|m| m.len() as u64).collect()
    }

    /// The volume of all agglomerates (m3): conserved by every event.
    pub fn total_volume(&self) -> f64 {
        self.volumes().iter().sum()
    }

    /// The clock (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The events so far.
    pub fn events(&self) -> u64 {
        self.events
    }
}
