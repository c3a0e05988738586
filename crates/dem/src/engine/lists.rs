//! The neighbour lists: the pair list from the cell grid with the
//! histories carried over by pair, each particle's wall and triangle
//! candidates, and the incidence lists of the force sum.

use super::*;

impl Dem {
    pub(super) fn rebuild(&mut self) {
        let p = &self.particles;
        let new = self.grid.pairs(&p.position, &p.radius, self.list_reach());
        // Carry histories over by pair (both lists are sorted).
        let mut hist = vec![ContactHistory::default(); new.len()];
        let mut k = 0;
        for (m, pr) in new.iter().enumerate() {
            while k < self.pairs.len() && self.pairs[k] < *pr {
                k += 1;
            }
            if k < self.pairs.len() && self.pairs[k] == *pr {
                hist[m] = self.hist[k];
            }
        }
        self.carry_bridges(&new);
        self.install_pairs(new, hist);
        self.x_build = self.particles.position.clone();
        self.build_wall_candidates();
        self.stats.rebuilds += 1;
        self.stats.pairs = self.pairs.len();
        self.lists_foreign = false;
    }

    /// Per particle, the walls (and a mesh's triangles) it can touch before
    /// the next list build: those within `r + skin` plus the damping
    /// look-ahead of where the list was made, and every moving wall, in
    /// wall and triangle order. A particle's list is kept at a rebuild while
    /// it is within half the skin of where its list was made (it moves at
    /// most another half skin before the next rebuild: the list's full skin
    /// covers both), and remade otherwise, or for all after a re-sort.
    /// Candidates beyond reach give no contact, so any such superset finds
    /// exactly the contacts of a loop over all walls, in the same order:
    /// the wall cost per particle-step does not grow with the number of
    /// walls or triangles, and results do not depend on when lists were
    /// made (a restart remakes them all).
    ///
    /// With each remade list goes the particle's clearance: how far its
    /// nearest candidate is beyond the contact reach (`r` plus the
    /// look-ahead; minus infinity with a moving wall), and where that was
    /// measured. A touch distance changes by at most the distance moved
    /// (see [`Wall::candidates`]), so while the particle is within its
    /// clearance of that point, no wall is in reach and the wall pass skips
    /// it; a pass that asks the walls measures the clearance again there.
    /// In a fluidized Wurster bed a fifth of the particles have candidates
    /// but one in a hundred of those touches a wall.
    ///
    /// [`Wall::candidates`]: granflow_walls::Wall::candidates
    pub(super) fn build_wall_candidates(&mut self) {
        let p = &self.particles;
        let n = p.len();
        let walls = self.walls.walls();
        let skin = self.cfg.skin;
        // (With the wet contacts, their reach too: the wall bridges'.)
        let wet_reach = self.wet.as_ref().map_or(0.0, |s| s.cfg.reach);
        let reach_extra = skin + (25.0 * self.cfg.dt).max(wet_reach) + 1e-9;
        // The wall pass's reach, and 1 nm more (as `reach_extra`) so that
        // round-off in the distances never skips a particle in reach.
        let contact_extra = 25.0 * self.cfg.dt + 1e-9;
        let all = self.wall_lists_stale || self.x_wall.len() != n || self.wall_start.len() != n + 1;
        let keep = |i: usize| {
            !all && (p.position[i] - self.x_wall[i]).norm_squared() <= 0.25 * skin * skin
        };
        // Per particle to remake: (wall, triangles of a mesh wall).
        type Near = (Vec<(u32, Vec<u32>)>, f64);
        let lists: Vec<Option<Near>> = (0..n)
            .into_par_iter()
            .map(|i| {
                if keep(i) {
                    return None;
                }
                let (x, r) = (&p.position[i], p.radius[i]);
                let mut near = Vec::new();
                let mut clear = f64::INFINITY;
                for (k, w) in walls.iter().enumerate() {
                    let moving =
                        w.velocity != Vector3::zeros() || w.angular_velocity != Vector3::zeros();
                    let mut tris = Vec::new();
                    // A moving wall is asked whole every step (a mesh moves
                    // under the particle: no triangle list).
                    if moving {
                        near.push((k as u32, Vec::new()));
                        clear = f64::NEG_INFINITY;
                    } else if let Some(d) = w.candidates(x, r + reach_extra, &mut tris) {
                        near.push((k as u32, tris));
                        clear = clear.min(d - r - contact_extra);
                    }
                }
                Some((near, clear))
            })
            .collect();
        let (mut ws, mut wc, mut ts, mut tc) = (
            Vec::with_capacity(n + 1),
            Vec::with_capacity(self.wall_cand.len()),
            Vec::with_capacity(self.tri_start.len()),
            Vec::with_capacity(self.tri_cand.len()),
        );
        ws.push(0u32);
        ts.push(0u32);
        // The clearances by candidate slot: a remade list's measured here, a
        // kept one's carried from its old slot (both slot lists ascend).
        let old_ids = std::mem::take(&mut self.wall_ids);
        let (old_x, old_clear) = (
            std::mem::take(&mut self.slot_x),
            std::mem::take(&mut self.slot_clear),
        );
        let mut old_slot = 0;
        let (mut ids, mut sx, mut sc) = (
            Vec::with_capacity(old_ids.len()),
            Vec::with_capacity(old_ids.len()),
            Vec::with_capacity(old_ids.len()),
        );
        for (i, list) in lists.into_iter().enumerate() {
            match list {
                Some((near, clear)) => {
                    if !near.is_empty() {
                        ids.push(i as u32);
                        sx.push(p.position[i]);
                        sc.push(clear);
                    }
                    for (w, tris) in near {
                        wc.push(w);
                        tc.extend_from_slice(&tris);
                        ts.push(tc.len() as u32);
                    }
                    if i < self.x_wall.len() {
                        self.x_wall[i] = p.position[i];
                    }
                }
                None => {
                    if self.wall_start[i] < self.wall_start[i + 1] {
                        while old_slot < old_ids.len() && (old_ids[old_slot] as usize) < i {
                            old_slot += 1;
                        }
                        ids.push(i as u32);
                        if old_ids.get(old_slot) == Some(&(i as u32)) {
                            sx.push(old_x[old_slot]);
                            sc.push(old_clear[old_slot]);
                        } else {
                            // (Not reached: a kept list with candidates had
                            // its slot. Asked every step rather than wrong.)
                            sx.push(p.position[i]);
                            sc.push(f64::NEG_INFINITY);
                        }
                    }
                    for slot in self.wall_start[i] as usize..self.wall_start[i + 1] as usize {
                        wc.push(self.wall_cand[slot]);
                        tc.extend_from_slice(
                            &self.tri_cand
                                [self.tri_start[slot] as usize..self.tri_start[slot + 1] as usize],
                        );
                        ts.push(tc.len() as u32);
                    }
                }
            }
            ws.push(wc.len() as u32);
            // A particle without candidates touches no wall until its list
            // is remade (a touching one has the wall among them): its
            // output and history are cleared here once, and the wall pass
            // skips it.
            if ws[i] == ws[i + 1] {
                self.wall_out[i] = (Vector3::zeros(), Vector3::zeros());
                self.wall_hist[i].clear();
            }
        }
        if all {
            self.x_wall = p.position.clone();
        }
        // Whether each has histories, and its output marked as possibly
        // non-zero (the first pass zeroes it if it is apart).
        self.slot_flags = ids
            .iter()
            .map(|&i| forces::flags_after(&self.wall_hist[i as usize]))
            .collect();
        self.wall_ids = ids;
        self.slot_x = sx;
        self.slot_clear = sc;
        self.stats.wall_particles = self.wall_ids.len();
        self.stats.wall_candidates = wc.len();
        self.stats.triangle_candidates = tc.len();
        self.wall_start = ws;
        self.wall_cand = wc;
        self.tri_start = ts;
        self.tri_cand = tc;
        self.wall_lists_stale = false;
    }

    /// Make `new` (sorted, `i < j`) the pair list with its histories. The
    /// incidence lists that the gathering force sum reads are made when it
    /// first needs them (see [`Dem::build_incidence`]).
    pub(super) fn install_pairs(&mut self, new: Vec<(u32, u32)>, hist: Vec<ContactHistory>) {
        // Every slot is written by the pair pass before the sum reads it:
        // resized, not re-zeroed (14 MB a build for the full Wurster), and
        // so each marked live, for that pass to write.
        self.pair_out.resize(
            new.len(),
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
        );
        self.pair_live.clear();
        self.pair_live.resize(new.len(), true);
        self.acting.resize(new.len(), 0);
        self.run_acting
            .resize(new.len().div_ceil(forces::PAIR_RUN), 0);
        self.pairs = new;
        self.hist = hist;
        self.incidence_stale = true;
    }

    /// The incidence lists of the pair list: each particle's pairs as the
    /// second particle (`j`), by pair index, and as the first (`i`), one
    /// run of the sorted list, after those.
    pub(super) fn build_incidence(&mut self) {
        let n = self.particles.len();
        let mut count = std::mem::take(&mut self.inc_start);
        let mut own = std::mem::take(&mut self.own_start);
        count.clear();
        count.resize(n + 1, 0);
        own.clear();
        own.resize(n + 1, 0);
        for &(i, j) in &self.pairs {
            own[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
            own[i + 1] += own[i];
        }
        let mut fill = count.clone();
        let inc = &mut self.inc;
        inc.resize(self.pairs.len(), 0);
        for (k, &(_, j)) in self.pairs.iter().enumerate() {
            inc[fill[j as usize] as usize] = k as u32;
            fill[j as usize] += 1;
        }
        self.inc_start = count;
        self.own_start = own;
        self.incidence_stale = false;
    }
}
