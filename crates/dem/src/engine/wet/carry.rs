//! The bridges and bonds carried through the pair list's rebuilds and
//! the particles' re-orders and removals.

use granflow_contact::wet::liquid;

use super::super::*;
use super::{PairLiquid, give_back};

impl Dem {
    /// The bridges and bonds carried to a new pair list `new` (sorted, as
    /// the old): by pair; an old bridge whose pair is not in it given
    /// back, an old bond whose pair is not in it broken.
    pub(in crate::engine) fn carry_bridges(&mut self, new: &[(u32, u32)]) {
        let Some(s) = self.wet.as_mut() else {
            return;
        };
        let films = self.particles.values_mut(s.film);
        let mut pair = vec![PairLiquid::default(); new.len()];
        let mut m = 0;
        for (k, &pr) in self.pairs.iter().enumerate() {
            let old = &mut s.pair[k];
            if old.bridge == 0.0 && !old.bond.holds() {
                continue;
            }
            while m < new.len() && new[m] < pr {
                m += 1;
            }
            if m < new.len() && new[m] == pr {
                pair[m] = *old;
            } else {
                if old.bridge > 0.0 {
                    give_back(films, pr.0 as usize, pr.1 as usize, &mut old.bridge);
                    s.stats.ruptured += 1;
                }
                if old.bond.holds() {
                    s.stats.bonds_broken += 1;
                }
            }
        }
        s.pair = pair;
        s.event.clear();
        s.event.resize(new.len(), 0);
        s.run_events.clear();
        s.run_events.resize(new.len().div_ceil(forces::PAIR_RUN), 0);
    }

    /// Before the particles are put in the order `order` (`order[new] =
    /// old`, `new_of[old]` its inverse, `u32::MAX` for a removed one):
    /// the bridges and bonds renamed with their pairs, sorted by pair (a
    /// pair whose particles swap order has its bond's shear seen from the
    /// new first particle); a removed particle's film and its half of each
    /// of its bridges are counted removed, the other half given to the
    /// particle that stays, and its bonds are broken.
    pub(in crate::engine) fn renamed_bridges(
        &mut self,
        new_of: &[u32],
    ) -> Vec<((u32, u32), PairLiquid)> {
        let Some(s) = self.wet.as_mut() else {
            return Vec::new();
        };
        let films = self.particles.values_mut(s.film);
        let kept = new_of.iter().filter(|&&k| k != u32::MAX).count();
        let mut wall = vec![Vec::new(); kept];
        for (i, &k) in new_of.iter().enumerate() {
            let w = std::mem::take(&mut s.wall[i]);
            if k == u32::MAX {
                s.stats.removed += std::mem::take(&mut films[i]);
                s.stats.removed += w.iter().map(|b| b.volume).sum::<f64>();
            } else {
                wall[k as usize] = w;
            }
        }
        s.wall = wall;
        let mut out = Vec::new();
        for (&(i, j), pw) in self.pairs.iter().zip(&mut s.pair) {
            if pw.bridge == 0.0 && !pw.bond.holds() {
                continue;
            }
            let (a, b) = (new_of[i as usize], new_of[j as usize]);
            match (a == u32::MAX, b == u32::MAX) {
                (false, false) => {
                    let mut kept = *pw;
                    if a > b {
                        kept.bond.shear = -kept.bond.shear;
                    }
                    out.push(((a.min(b), a.max(b)), kept));
                }
                (gone_a, gone_b) => {
                    if pw.bridge > 0.0 {
                        if gone_a && gone_b {
                            s.stats.removed += pw.bridge;
                        } else {
                            let (to_stay, gone) = liquid::given_back(pw.bridge, false);
                            films[if gone_a { j } else { i } as usize] += to_stay;
                            s.stats.removed += gone;
                            s.stats.ruptured += 1;
                        }
                    }
                    if pw.bond.holds() {
                        s.stats.bonds_broken += 1;
                    }
                }
            }
            *pw = PairLiquid::default();
        }
        out.sort_unstable_by_key(|b| b.0);
        out
    }

    /// The bridges and bonds `renamed` (see [`Dem::renamed_bridges`])
    /// laid on the pair list (each of their pairs is in it).
    pub(in crate::engine) fn lay_bridges(&mut self, renamed: &[((u32, u32), PairLiquid)]) {
        let Some(s) = self.wet.as_mut() else {
            return;
        };
        s.pair.clear();
        s.pair.resize(self.pairs.len(), PairLiquid::default());
        let mut m = 0;
        for &(pr, pw) in renamed {
            while self.pairs[m] < pr {
                m += 1;
            }
            s.pair[m] = pw;
        }
    }
}
