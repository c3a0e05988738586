//! The agglomerates: connected sets of bonds (and of bridges held long
//! enough), by union-find.

use super::super::*;
use super::PairLiquid;

impl Dem {
    /// The agglomerates: per particle (memory order), the smallest
    /// particle id ([`Particles::id`]) of the connected set of bonds it
    /// belongs to (its own id when unbonded). The labels follow the
    /// particles, not their memory order: the same for any re-sort.
    pub fn agglomerates(&self) -> Vec<u64> {
        self.bound_sets(None)
    }

    /// As [`Dem::agglomerates`], the sets joined by bonds and by bridges
    /// that have held for `stuck` seconds or more: the pairs whose wet
    /// collision stuck (a pair that rebounds breaks its bridge within
    /// milliseconds, the time to separate to the rupture distance).
    pub fn stuck_sets(&self, stuck: f64) -> Vec<u64> {
        self.bound_sets(Some(stuck))
    }

    fn bound_sets(&self, stuck: Option<f64>) -> Vec<u64> {
        let n = self.particles.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut i: u32) -> u32 {
            while parent[i as usize] != i {
                let up = parent[parent[i as usize] as usize];
                parent[i as usize] = up;
                i = up;
            }
            i
        }
        let pair = self.wet.as_ref().map_or(&[][..], |s| &s.pair[..]);
        let now = self.time;
        let joins = |p: &PairLiquid| {
            p.bond.holds() || stuck.is_some_and(|t| p.bridge > 0.0 && now - p.since >= t)
        };
        for (&(i, j), _) in self.pairs.iter().zip(pair).filter(|(_, p)| joins(p)) {
            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
            if a != b {
                parent[a.max(b) as usize] = a.min(b);
            }
        }
        let id = &self.particles.id;
        let mut least = vec![u64::MAX; n];
        for (i, &pid) in id.iter().enumerate() {
            let r = root(&mut parent, i as u32) as usize;
            least[r] = least[r].min(pid);
        }
        (0..n)
            .map(|i| least[root(&mut parent, i as u32) as usize])
            .collect()
    }
}
