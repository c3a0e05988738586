//! The particles in memory: sorted by cell for locality, and any
//! reordering a caller asks for, with every per-particle array, history
//! and list following.

use super::*;

impl Dem {
    /// Re-sort the particles in memory by grid cell (x fastest, then y, z;
    /// ties in the present order), so that neighbours sit close in memory.
    pub(super) fn sort_by_cell(&mut self) {
        let cells: Vec<usize> = self
            .particles
            .position
            .par_iter()
            .map(|x| self.grid.cell_of(x))
            .collect();
        let mut order: Vec<usize> = (0..cells.len()).collect();
        order.sort_by_key(|&i| cells[i]);
        self.stats.sorts += 1;
        self.reorder_unchecked(&order);
    }

    /// Keep the particles `order` names, in that order (`order[new] = old`):
    /// a permutation, or a subset to delete the others. Every array, extra
    /// column and contact history follows its particle; the pair list is
    /// rebuilt. Indices out of range or repeated are an error.
    pub fn reorder(&mut self, order: &[usize]) -> Result<(), DemError> {
        let n = self.particles.len();
        let mut seen = vec![false; n];
        for &o in order {
            if o >= n || seen[o] {
                return Err(DemError::InvalidParameter {
                    name: "order",
                    value: o as f64,
                    expected: if o >= n {
                        "particle indices below the particle count"
                    } else {
                        "each index once"
                    },
                });
            }
            seen[o] = true;
        }
        self.reorder_unchecked(order);
        Ok(())
    }

    /// If the last step, run (all its steps together) or [`Dem::reorder`]
    /// re-ordered or removed particles, the order it applied
    /// (`order[new] = old`), so that a caller keeping per-particle state
    /// can follow it.
    pub fn last_order(&self) -> Option<&[usize]> {
        self.last_order.as_deref()
    }

    pub(super) fn reorder_unchecked(&mut self, order: &[usize]) {
        self.last_order = Some(order.to_vec());
        self.wall_lists_stale = true;
        let n_old = self.particles.len();
        let mut new_of = vec![u32::MAX; n_old];
        for (new, &old) in order.iter().enumerate() {
            new_of[old] = new as u32;
        }
        let bridges = self.renamed_bridges(&new_of);
        self.particles.gather(order);
        self.wall_hist = order
            .iter()
            .map(|&o| std::mem::take(&mut self.wall_hist[o]))
            .collect();
        let n = order.len();
        self.v_pred.resize(n, Vector3::zeros());
        self.w_pred.resize(n, Vector3::zeros());
        self.wall_out
            .resize(n, (Vector3::zeros(), Vector3::zeros()));
        // Pairs renamed; a pair whose particles swap order keeps its history
        // as seen from the new first particle (the tangential spring of `a`
        // on `b` is minus that of `b` on `a`, the rolling one too).
        let mut carried: Vec<((u32, u32), ContactHistory)> = self
            .pairs
            .iter()
            .zip(&self.hist)
            .filter_map(|(&(i, j), h)| {
                let (a, b) = (new_of[i as usize], new_of[j as usize]);
                if a == u32::MAX || b == u32::MAX {
                    None
                } else if a < b {
                    Some(((a, b), *h))
                } else {
                    Some(((b, a), h.swapped()))
                }
            })
            .collect();
        carried.sort_unstable_by_key(|c| c.0);
        self.pairs = carried.iter().map(|c| c.0).collect();
        self.hist = carried.into_iter().map(|c| c.1).collect();
        self.lay_bridges(&bridges);
        self.rebuild();
    }
}
