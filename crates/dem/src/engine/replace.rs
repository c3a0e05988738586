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
    /// (seen from the particle of id `id_i`; `None` for a new pair), every
    /// wall list, the build positions, and the velocities predicted from
    /// the state's own velocities and forces. Only the pairs for which
    /// `keep_pair(i, j)` holds are listed (a rank drops those between two
    /// of its ghosts, whose forces it never uses). It counts as a list
    /// build.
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
    ) -> Result<(), DemError> {
        let n = particles.len();
        if wall_histories.len() != n {
            return Err(DemError::InvalidParameter {
                name: "wall_histories",
                value: wall_histories.len() as f64,
                expected: "one per particle",
            });
        }
        self.particles = particles;
        self.wall_hist = wall_histories;
        self.v_pred.resize(n, Vector3::zeros());
        self.w_pred.resize(n, Vector3::zeros());
        self.wall_out
            .resize(n, (Vector3::zeros(), Vector3::zeros()));
        self.wall_lists_stale = true;
        let p = &self.particles;
        let mut pairs = self.grid.pairs(&p.position, &p.radius, self.cfg.skin);
        pairs.retain(|&(i, j)| keep_pair(i as usize, j as usize));
        let hist = pairs
            .iter()
            .map(|&(i, j)| history(p.id[i as usize], p.id[j as usize]).unwrap_or_default())
            .collect();
        self.install_pairs(pairs, hist);
        self.x_build = self.particles.position.clone();
        self.build_wall_candidates();
        self.predict();
        self.stats.rebuilds += 1;
        self.stats.pairs = self.pairs.len();
        Ok(())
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
