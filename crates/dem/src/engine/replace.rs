//! A new particle set in place of the present one, for a caller that
//! moves particles between engines (the ranks of a decomposed domain):
//! the lists remade at once, the pair histories from the caller, and the
//! read access to the lists that such a caller hands on.

use super::*;

impl Dem {
    /// Replace the particles by `particles` (their order is the memory
    /// order from now on), with their wall-contact histories, and remake
    /// the lists at the present positions as a rebuild does: the pair list
    /// (sorted, `i < j`), each pair's history from `history(id_i, id_j)`
    /// (seen from the particle of id `id_i`; `None` for a new pair; asked
    /// only where one of the two is not kept when `previous` is given and
    /// keeps the order: the pairs of two kept ones carry theirs), every
    /// wall list, the build positions, and the velocities predicted from
    /// the state's own velocities and forces. Only the pairs for which
    /// `keep_pair(i, j)` holds are listed (a rank drops those between two
    /// of its ghosts, whose forces it never uses). It counts as a list
    /// build.
    ///
    /// `previous[k]`, where given, is new particle `k`'s index before the
    /// replacement, `None` for a particle new here; where the particles
    /// kept are in their old order, their wall lists are kept as a rebuild
    /// keeps them (remade only for those that moved half the skin since
    /// theirs were made), else every list is remade (the results are the
    /// same either way: a wall list is a superset of the walls in reach).
    ///
    /// Inside a step (between [`Dem::begin_step`] and
    /// [`Dem::finish_step`]), the particles' velocities and forces are
    /// those of the sweep: half kicked, and the last evaluation's.
    pub fn replace_particles(
        &mut self,
        particles: Particles,
        wall_histories: Vec<WallHist>,
        history: &dyn Fn(u64, u64) -> Option<ContactHistory>,
        keep_pair: &dyn Fn(usize, usize) -> bool,
        previous: Option<&[Option<u32>]>,
    ) -> Result<(), DemError> {
        let n = particles.len();
        if self.wet.is_some() {
            return Err(DemError::InvalidParameter {
                name: "wetting",
                value: 1.0,
                expected: "off for an engine whose particles are replaced (ranks do not carry bridges)",
            });
        }
        if wall_histories.len() != n {
            return Err(DemError::InvalidParameter {
                name: "wall_histories",
                value: wall_histories.len() as f64,
                expected: "one per particle",
            });
        }
        let carried = previous
            .filter(|prev| prev.len() == n && self.wall_start.len() == self.particles.len() + 1)
            .filter(|prev| {
                let mut kept = prev.iter().flatten();
                let ascending = kept.clone().zip(kept.clone().skip(1)).all(|(a, b)| a < b);
                ascending && kept.all(|&o| (o as usize) < self.particles.len())
            });
        // The histories of the pairs between particles kept, renamed (a
        // map that keeps the order keeps the list sorted), to carry over
        // by pair as a rebuild does.
        let mut kept_pairs: Vec<((u32, u32), ContactHistory)> = Vec::new();
        if let Some(prev) = carried {
            let mut new_of = vec![u32::MAX; self.particles.len()];
            for (k, p) in prev.iter().enumerate() {
                if let Some(o) = p {
                    new_of[*o as usize] = k as u32;
                }
            }
            kept_pairs = self
                .pairs
                .iter()
                .zip(&self.hist)
                .filter_map(|(&(i, j), h)| {
                    let (a, b) = (new_of[i as usize], new_of[j as usize]);
                    (a != u32::MAX && b != u32::MAX).then_some(((a, b), *h))
                })
                .collect();
        }
        match carried {
            Some(prev) => self.carry_wall_lists(prev),
            None => {
                self.wall_out.clear();
                self.wall_out
                    .resize(n, (Vector3::zeros(), Vector3::zeros()));
                self.wall_lists_stale = true;
            }
        }
        self.particles = particles;
        self.wall_hist = wall_histories;
        self.v_pred.resize(n, Vector3::zeros());
        self.w_pred.resize(n, Vector3::zeros());
        let p = &self.particles;
        let mut pairs = self.grid.pairs(&p.position, &p.radius, self.cfg.skin);
        pairs.retain(|&(i, j)| keep_pair(i as usize, j as usize));
        // A pair of two particles kept takes its history from the merge
        // (none if it is new); any other asks `history`.
        let kept = |i: u32| carried.is_some_and(|prev| prev[i as usize].is_some());
        let mut k = 0;
        let hist = pairs
            .iter()
            .map(|&(i, j)| {
                if kept(i) && kept(j) {
                    while k < kept_pairs.len() && kept_pairs[k].0 < (i, j) {
                        k += 1;
                    }
                    match kept_pairs.get(k) {
                        Some(&(pr, h)) if pr == (i, j) => h,
                        _ => ContactHistory::default(),
                    }
                } else {
                    history(p.id[i as usize], p.id[j as usize]).unwrap_or_default()
                }
            })
            .collect();
        self.install_pairs(pairs, hist);
        self.x_build = self.particles.position.clone();
        self.build_wall_candidates();
        self.predict();
        self.stats.rebuilds += 1;
        self.stats.pairs = self.pairs.len();
        Ok(())
    }

    /// The wall lists, their points and clearances and the wall outputs
    /// of the particles kept, moved to their new indices (`prev[k]`: new
    /// particle `k`'s old index, ascending where given); a particle new
    /// here gets no list and a build point that is not a number, so that
    /// the list build remakes it.
    fn carry_wall_lists(&mut self, prev: &[Option<u32>]) {
        let n = prev.len();
        let (mut ws, mut wc, mut ts, mut tc) = (
            Vec::with_capacity(n + 1),
            Vec::with_capacity(self.wall_cand.len()),
            Vec::with_capacity(self.tri_start.len()),
            Vec::with_capacity(self.tri_cand.len()),
        );
        ws.push(0u32);
        ts.push(0u32);
        let mut x_wall = Vec::with_capacity(n);
        let mut wall_out = Vec::with_capacity(n);
        let mut new_of = vec![u32::MAX; self.wall_start.len().saturating_sub(1)];
        for (k, p) in prev.iter().enumerate() {
            match *p {
                Some(o) => {
                    let o = o as usize;
                    new_of[o] = k as u32;
                    for slot in self.wall_start[o] as usize..self.wall_start[o + 1] as usize {
                        wc.push(self.wall_cand[slot]);
                        tc.extend_from_slice(
                            &self.tri_cand
                                [self.tri_start[slot] as usize..self.tri_start[slot + 1] as usize],
                        );
                        ts.push(tc.len() as u32);
                    }
                    x_wall.push(
                        self.x_wall
                            .get(o)
                            .copied()
                            .unwrap_or(Vector3::repeat(f64::NAN)),
                    );
                    wall_out.push(self.wall_out[o]);
                }
                None => {
                    x_wall.push(Vector3::repeat(f64::NAN));
                    wall_out.push((Vector3::zeros(), Vector3::zeros()));
                }
            }
            ws.push(wc.len() as u32);
        }
        // The slots of the particles kept, renamed (still ascending).
        let (mut ids, mut sx, mut sc) = (Vec::new(), Vec::new(), Vec::new());
        for (slot, &i) in self.wall_ids.iter().enumerate() {
            let k = new_of.get(i as usize).copied().unwrap_or(u32::MAX);
            if k != u32::MAX {
                ids.push(k);
                sx.push(self.slot_x[slot]);
                sc.push(self.slot_clear[slot]);
            }
        }
        self.wall_start = ws;
        self.wall_cand = wc;
        self.tri_start = ts;
        self.tri_cand = tc;
        self.x_wall = x_wall;
        self.wall_out = wall_out;
        self.wall_ids = ids;
        self.slot_x = sx;
        self.slot_clear = sc;
        self.wall_lists_stale = false;
    }

    /// Count steps of these particles taken elsewhere (by ranks that hold
    /// them, each its part), after the caller wrote their result into
    /// [`Dem::particles`]: `steps` more steps to the engine's time
    /// `time`, the one engine's list builds and re-sorts so far
    /// (`rebuilds`, `sorts`), and the order the memory took over them
    /// (`order[new] = old`, as [`Dem::last_order`] reports it; `None`
    /// for none). The lists and contact histories held here belong to
    /// the particles as they were: they are dropped, and a step of this
    /// engine builds its lists anew (without the histories: the run
    /// continues whole where it was stepped).
    pub fn adopt_steps(
        &mut self,
        steps: u64,
        time: f64,
        [rebuilds, sorts]: [u64; 2],
        order: Option<Vec<usize>>,
    ) {
        let n = self.particles.len();
        // (Bridges, if any, go back to the films: the lists are dropped.)
        self.carry_bridges(&[]);
        self.install_pairs(Vec::new(), Vec::new());
        self.wall_hist.clear();
        self.wall_hist.resize(n, WallHist::new());
        self.wall_lists_stale = true;
        self.lists_foreign = true;
        self.kick_pending = false;
        self.stats.steps += steps;
        self.stats.rebuilds = rebuilds;
        self.stats.sorts = sorts;
        self.stats.pairs = 0;
        self.time = time;
        self.last_order = order;
    }

    /// The pair list (sorted, `i < j`, memory indices).
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// The contact history of each listed pair, seen from its first
    /// particle.
    pub fn histories(&self) -> &[ContactHistory] {
        &self.hist
    }

    /// Where each particle was at the last list build (the rebuild
    /// criterion's origin).
    pub fn positions_at_build(&self) -> &[Vector3<f64>] {
        &self.x_build
    }

    /// The wall-contact histories, per particle.
    pub fn wall_histories(&self) -> &[WallHist] {
        &self.wall_hist
    }
}
