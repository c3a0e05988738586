//! The DEM engine: velocity Verlet with rotation, Verlet lists from a cell
//! grid, contact history that persists across rebuilds, wall contacts, and
//! forces summed in a fixed order so that results are bit-identical for any
//! thread count.
//!
//! One step:
//! 1. half kick `v += dt/2 F/m`, `w += dt/2 T/I`; drift `x += dt v`;
//! 2. rebuild the pair list when the largest displacement since the last
//!    build exceeds half the skin (histories carried over by pair);
//! 3. contact forces from the new positions and the velocities predicted to
//!    the full step with the last force (`v + dt/2 F/m`, the scheme of
//!    `granflow-contact`'s verification: second order in the damping), one
//!    result per pair and per particle-wall contact, computed in parallel;
//! 4. per particle, in a fixed order: gravity + external + wall + pair
//!    forces (with [`Dem::set_linear_external`] on, the external force's
//!    linear part `-c v` at the predicted velocity too, and `v dt` summed
//!    for the caller's impulse); the second half kick.

use granflow_contact::{
    ContactForce, ContactHistory, ContactKinematics, ContactModel, Kernel, KernelVisitor, Material,
    NormalLaw, PairProperties, RollingLaw, SphereMotion, TangentialLaw, WallMaterial,
};
use granflow_walls::{Touch, WallSet};
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::{DemError, positive};
use crate::grid::CellGrid;
use crate::particles::Particles;

/// What the engine does with a particle that leaves the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Leaving {
    /// Stop with [`DemError::OutOfBounds`] (the step is not completed).
    #[default]
    Error,
    /// Remove it, count it in [`Stats::removed`] and go on (an outlet).
    Remove,
}

/// Settings of a DEM run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemConfig {
    /// Time step (s).
    pub dt: f64,
    /// Verlet skin (m).
    pub skin: f64,
    /// Gravity (m/s2).
    pub gravity: Vector3<f64>,
    /// Lower corner of the domain (m).
    pub lo: Vector3<f64>,
    /// Upper corner of the domain (m).
    pub hi: Vector3<f64>,
    /// The particles' material.
    pub material: Material,
    /// The walls' material.
    pub wall: WallMaterial,
    /// What happens to a particle leaving `[lo, hi]`.
    pub leaving: Leaving,
    /// Re-sort the particles in memory by grid cell every this many pair-list
    /// rebuilds, for cache locality (0: never).
    pub sort_every: u32,
    /// Integrate the rotation (off: angular velocities stay zero, the
    /// contacts act as on spheres that cannot turn).
    pub rotation: bool,
    /// Largest initial overlap [`Dem::new`] accepts, as a fraction of the
    /// smaller radius (default 0.05; `f64::INFINITY` for overlapping
    /// starts); particles at the same position are refused whatever it is.
    pub max_initial_overlap: f64,
}

impl DemConfig {
    /// A configuration with no gravity, rigid walls, an error for a particle
    /// leaving the domain and a memory re-sort every 20 rebuilds.
    pub fn new(dt: f64, skin: f64, lo: Vector3<f64>, hi: Vector3<f64>, material: Material) -> Self {
        Self {
            dt,
            skin,
            gravity: Vector3::zeros(),
            lo,
            hi,
            material,
            wall: WallMaterial::Rigid,
            leaving: Leaving::Error,
            sort_every: 20,
            rotation: true,
            max_initial_overlap: 0.05,
        }
    }
}

/// Counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Steps taken.
    pub steps: u64,
    /// Pair-list rebuilds.
    pub rebuilds: u64,
    /// Pairs in the current list.
    pub pairs: usize,
    /// Particle-particle contacts (overlap > 0) in the last step.
    pub contacts: usize,
    /// Particle-wall contacts in the last step.
    pub wall_contacts: usize,
    /// Particles removed on leaving the domain ([`Leaving::Remove`]).
    pub removed: u64,
    /// Memory re-sorts by cell.
    pub sorts: u64,
}

type PairOut = (Vector3<f64>, Vector3<f64>, Vector3<f64>);
/// The tangential histories of one particle's wall contacts, by (wall,
/// feature).
pub type WallHist = Vec<(u32, u32, ContactHistory)>;

/// Wall time of the engine by pass (s), summed over the steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DemTiming {
    /// Kicks and drift, the bounds check and the rebuild criterion.
    pub integrate: f64,
    /// Neighbour-list builds, wall candidates and memory re-sorts.
    pub lists: f64,
    /// Velocity prediction and the pair kernel.
    pub pairs: f64,
    /// The wall kernel.
    pub walls: f64,
    /// Summing the forces per particle.
    pub sum: f64,
}

/// The evolving state of a [`Dem`] (see [`Dem::state`]).
#[derive(Debug, Clone)]
pub struct DemState {
    /// The particles, with their forces of the last evaluation.
    pub particles: Particles,
    /// The pair list (sorted, `i < j`).
    pub pairs: Vec<(u32, u32)>,
    /// Contact history per pair.
    pub histories: Vec<ContactHistory>,
    /// Wall-contact histories per particle.
    pub wall_histories: Vec<WallHist>,
    /// Positions at the last pair-list build (the rebuild criterion).
    pub positions_at_build: Vec<Vector3<f64>>,
    /// Counters (the re-sort cadence reads the rebuild count).
    pub stats: Stats,
    /// Simulated time (s).
    pub time: f64,
}

/// The engine.
pub struct Dem {
    /// The particles.
    pub particles: Particles,
    /// The walls.
    pub walls: WallSet,
    model: ContactModel,
    cfg: DemConfig,
    e_pp: f64,
    g_pp: f64,
    e_pw: f64,
    g_pw: f64,
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    pair_prop: Vec<PairProperties>,
    hist: Vec<ContactHistory>,
    pair_out: Vec<PairOut>,
    inc_start: Vec<u32>,
    inc: Vec<(u32, bool)>,
    wall_hist: Vec<WallHist>,
    wall_out: Vec<(Vector3<f64>, Vector3<f64>)>,
    x_build: Vec<Vector3<f64>>,
    wall_start: Vec<u32>,
    wall_cand: Vec<u32>,
    tri_start: Vec<u32>,
    tri_cand: Vec<u32>,
    x_wall: Vec<Vector3<f64>>,
    wall_lists_stale: bool,
    linear_external: bool,
    v_pred: Vec<Vector3<f64>>,
    w_pred: Vec<Vector3<f64>>,
    stats: Stats,
    time: f64,
    last_order: Option<Vec<usize>>,
    timing: DemTiming,
}

fn pair_props(e: f64, g: f64, ra: f64, rb: f64, ma: f64, mb: f64) -> PairProperties {
    let (ia, ib) = (1.4 * ma * ra * ra, 1.4 * mb * rb * rb); // I + m R^2 = 7/5 m R^2
    PairProperties {
        r_eff: ra * rb / (ra + rb),
        m_eff: ma * mb / (ma + mb),
        e_eff: e,
        g_eff: g,
        radius_a: ra,
        radius_b: rb,
        i_roll: ia * ib / (ia + ib),
    }
}

impl Dem {
    /// An engine over `particles` and `walls` with a contact model. Particles
    /// at the same position and overlaps above `cfg.max_initial_overlap` of
    /// the smaller radius are refused (typed errors naming the pair).
    pub fn new(
        particles: Particles,
        walls: WallSet,
        model: ContactModel,
        cfg: DemConfig,
    ) -> Result<Self, DemError> {
        Self::build(particles, walls, model, cfg, false)
    }

    fn build(
        particles: Particles,
        walls: WallSet,
        model: ContactModel,
        cfg: DemConfig,
        restoring: bool,
    ) -> Result<Self, DemError> {
        positive("dt", cfg.dt)?;
        positive("skin", cfg.skin)?;
        let span = cfg.hi - cfg.lo;
        if span.min().is_nan() || span.min() <= 0.0 {
            return Err(DemError::InvalidParameter {
                name: "hi - lo",
                value: span.min(),
                expected: "a region of positive size",
            });
        }
        // Effective moduli of one material, and against the walls.
        let probe = granflow_contact::Sphere::new(1.0, 1.0, cfg.material)?;
        let pp = PairProperties::particle_particle(&probe, &probe);
        let pw = PairProperties::particle_wall(&probe, &cfg.wall);
        let rmax = particles.radius.iter().cloned().fold(0.0, f64::max);
        // At most 27 cells per particle (and 4,096 for a few particles).
        let grid = CellGrid::new(
            cfg.lo,
            cfg.hi,
            (2.0 * rmax + cfg.skin).max(1e-9),
            (27 * particles.len()).max(4096),
        );
        let n = particles.len();
        let mut dem = Self {
            particles,
            walls,
            model,
            cfg,
            e_pp: pp.e_eff,
            g_pp: pp.g_eff,
            e_pw: pw.e_eff,
            g_pw: pw.g_eff,
            grid,
            pairs: Vec::new(),
            pair_prop: Vec::new(),
            hist: Vec::new(),
            pair_out: Vec::new(),
            inc_start: Vec::new(),
            inc: Vec::new(),
            wall_hist: vec![Vec::new(); n],
            wall_out: vec![(Vector3::zeros(), Vector3::zeros()); n],
            x_build: Vec::new(),
            wall_start: Vec::new(),
            wall_cand: Vec::new(),
            tri_start: Vec::new(),
            tri_cand: Vec::new(),
            x_wall: Vec::new(),
            wall_lists_stale: true,
            linear_external: false,
            v_pred: vec![Vector3::zeros(); n],
            w_pred: vec![Vector3::zeros(); n],
            stats: Stats::default(),
            time: 0.0,
            last_order: None,
            timing: DemTiming::default(),
        };
        dem.check_bounds()?;
        dem.rebuild();
        if !restoring {
            dem.check_start()?;
        }
        // Velocity Verlet starts from the forces at t = 0 (gravity, and
        // contacts already touching or about to within half a step).
        dem.particles
            .force
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
        dem.particles
            .torque
            .iter_mut()
            .for_each(|t| *t = Vector3::zeros());
        dem.evaluate_forces();
        Ok(dem)
    }

    /// Refuse initial overlaps above `tolerance` (m) and particles inside walls.
    pub fn check_initial(&self, tolerance: f64) -> Result<(), DemError> {
        let p = &self.particles;
        for &(i, j) in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            let ov = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
            if ov > tolerance {
                return Err(DemError::InitialOverlap {
                    i,
                    j,
                    overlap: ov,
                    tolerance,
                });
            }
        }
        let mut ts: Vec<Touch> = Vec::new();
        for i in 0..p.len() {
            for (w, wall) in self.walls.walls().iter().enumerate() {
                ts.clear();
                wall.touches(&p.position[i], p.radius[i], &mut ts);
                if let Some(t) = ts.iter().find(|t| p.radius[i] - t.distance > tolerance) {
                    return Err(DemError::InsideWall {
                        i,
                        wall: w,
                        overlap: p.radius[i] - t.distance,
                    });
                }
            }
        }
        Ok(())
    }

    /// Check the time step against the Rayleigh step (at most 30 %) and the
    /// Hertz contact time at `v_max` (at least 10 steps per contact).
    pub fn check_time_step(&self, v_max: f64) -> Result<(), DemError> {
        let p = &self.particles;
        let dt = self.cfg.dt;
        for i in 0..p.len() {
            let s = granflow_contact::Sphere::new(
                p.radius[i],
                p.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3)),
                self.cfg.material,
            )?;
            let ray = granflow_contact::rayleigh_time_step(&s);
            if dt > 0.3 * ray {
                return Err(DemError::TimeStep {
                    dt,
                    limit: 0.3 * ray,
                    why: "30 % of the Rayleigh step",
                });
            }
            let pair = PairProperties::particle_particle(&s, &s);
            let tc = granflow_contact::hertz_impact(&pair, v_max)?.duration;
            if dt > tc / 10.0 {
                return Err(DemError::TimeStep {
                    dt,
                    limit: tc / 10.0,
                    why: "a tenth of the Hertz contact time at v_max",
                });
            }
        }
        Ok(())
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Everything of the run that evolves, to checkpoint it: restored with
    /// [`Dem::from_state`] (and the same walls, model and configuration),
    /// the run continues bit for bit as if it had never stopped.
    pub fn state(&self) -> DemState {
        DemState {
            particles: self.particles.clone(),
            pairs: self.pairs.clone(),
            histories: self.hist.clone(),
            wall_histories: self.wall_hist.clone(),
            positions_at_build: self.x_build.clone(),
            stats: self.stats,
            time: self.time,
        }
    }

    /// An engine continuing from `state` (see [`Dem::state`]). The forces
    /// of the state's last evaluation are kept (velocity Verlet needs them
    /// for its first half kick); lengths and pair indices are checked.
    pub fn from_state(
        state: DemState,
        walls: WallSet,
        model: ContactModel,
        cfg: DemConfig,
    ) -> Result<Self, DemError> {
        let n = state.particles.len();
        let bad = |name: &'static str, value: usize| DemError::InvalidParameter {
            name,
            value: value as f64,
            expected: "consistent with the particle count of the state",
        };
        if state.histories.len() != state.pairs.len() {
            return Err(bad("histories", state.histories.len()));
        }
        if state.wall_histories.len() != n {
            return Err(bad("wall_histories", state.wall_histories.len()));
        }
        if state.positions_at_build.len() != n {
            return Err(bad("positions_at_build", state.positions_at_build.len()));
        }
        let sorted = state.pairs.windows(2).all(|w| w[0] < w[1]);
        if !sorted || state.pairs.iter().any(|&(i, j)| i >= j || j as usize >= n) {
            return Err(DemError::InvalidParameter {
                name: "pairs",
                value: state.pairs.len() as f64,
                expected: "sorted pairs (i, j), i < j < particle count",
            });
        }
        let forces = (
            state.particles.force.clone(),
            state.particles.torque.clone(),
        );
        let mut dem = Self::build(state.particles, walls, model, cfg, true)?;
        dem.particles.force = forces.0;
        dem.particles.torque = forces.1;
        dem.install_pairs(state.pairs, state.histories);
        dem.wall_hist = state.wall_histories;
        dem.x_build = state.positions_at_build;
        dem.build_wall_candidates();
        dem.stats = state.stats;
        dem.time = state.time;
        dem.last_order = None;
        Ok(dem)
    }

    /// Switch the linear external force on or off: on, each force
    /// evaluation adds `-c v` ([`Particles::external_damping`]) to the
    /// external force and sums `v dt` into
    /// [`Particles::velocity_integral`]; off (the default), neither (the
    /// step is then the plain one, bit for bit).
    pub fn set_linear_external(&mut self, on: bool) {
        self.linear_external = on;
    }

    /// Whether the linear external force is on.
    pub fn linear_external(&self) -> bool {
        self.linear_external
    }

    /// Counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Wall time so far, by pass.
    pub fn timing(&self) -> DemTiming {
        self.timing
    }

    /// The configuration.
    pub fn config(&self) -> &DemConfig {
        &self.cfg
    }

    /// Switch the rotation on or off from the next step (off: the angular
    /// velocities are zeroed and stay zero).
    pub fn set_rotation(&mut self, on: bool) {
        self.cfg.rotation = on;
        if !on {
            self.particles
                .omega
                .iter_mut()
                .for_each(|w| *w = Vector3::zeros());
        }
    }

    fn check_bounds(&self) -> Result<(), DemError> {
        let (lo, hi) = (self.cfg.lo, self.cfg.hi);
        let inside = |x: &Vector3<f64>| (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k]);
        if self.particles.position.par_iter().all(inside) {
            return Ok(());
        }
        let out: Vec<usize> = (0..self.particles.len())
            .filter(|&i| {
                let x = self.particles.position[i];
                !(0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
            })
            .collect();
        let ratio = self.cfg.dt / self.smallest_rayleigh_step();
        let p = &self.particles;
        let finite = |i: usize| {
            p.position[i].iter().all(|c| c.is_finite())
                && p.velocity[i].iter().all(|c| c.is_finite())
        };
        if let Some(i) = out.iter().copied().find(|&i| !finite(i)) {
            let (x, v) = (p.position[i], p.velocity[i]);
            return Err(DemError::NonFinite {
                i,
                step: self.stats.steps,
                position: [x.x, x.y, x.z],
                velocity: [v.x, v.y, v.z],
                dt: self.cfg.dt,
                ratio,
            });
        }
        if let Some(&first) = out.first() {
            let x = self.particles.position[first];
            return Err(DemError::OutOfBounds {
                count: out.len(),
                first,
                position: [x.x, x.y, x.z],
                dt: self.cfg.dt,
                ratio,
            });
        }
        Ok(())
    }

    /// The Rayleigh step of the smallest particle (s; infinite without
    /// particles).
    fn smallest_rayleigh_step(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter_map(|i| {
                let r = p.radius[i];
                let rho = p.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
                granflow_contact::Sphere::new(r, rho, self.cfg.material)
                    .ok()
                    .map(|s| granflow_contact::rayleigh_time_step(&s))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Refuse particles at the same position (no contact normal) and
    /// overlaps above `max_initial_overlap` of the smaller radius.
    fn check_start(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let limit = self.cfg.max_initial_overlap;
        for &(i, j) in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            let d = (p.position[i] - p.position[j]).norm();
            if d == 0.0 {
                let x = p.position[i];
                return Err(DemError::Coincident {
                    i,
                    j,
                    position: [x.x, x.y, x.z],
                });
            }
            let tolerance = limit * p.radius[i].min(p.radius[j]);
            let overlap = p.radius[i] + p.radius[j] - d;
            if overlap > tolerance {
                return Err(DemError::InitialOverlap {
                    i,
                    j,
                    overlap,
                    tolerance,
                });
            }
        }
        Ok(())
    }

    fn inside(&self, x: &Vector3<f64>) -> bool {
        (0..3).all(|k| x[k] >= self.cfg.lo[k] && x[k] <= self.cfg.hi[k])
    }

    /// Remove the particles outside the domain (their contacts' histories go
    /// with them); the rest keep their order.
    fn remove_outside(&mut self) {
        if self.particles.position.par_iter().all(|x| self.inside(x)) {
            return;
        }
        let keep: Vec<usize> = (0..self.particles.len())
            .filter(|&i| self.inside(&self.particles.position[i]))
            .collect();
        self.stats.removed += (self.particles.len() - keep.len()) as u64;
        self.reorder_unchecked(&keep);
    }

    /// Re-sort the particles in memory by grid cell (x fastest, then y, z;
    /// ties in the present order), so that neighbours sit close in memory.
    fn sort_by_cell(&mut self) {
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

    /// If the last step (or [`Dem::reorder`]) re-ordered or removed
    /// particles, the order it applied (`order[new] = old`), so that a
    /// caller keeping per-particle state can follow it.
    pub fn last_order(&self) -> Option<&[usize]> {
        self.last_order.as_deref()
    }

    fn reorder_unchecked(&mut self, order: &[usize]) {
        self.last_order = Some(order.to_vec());
        self.wall_lists_stale = true;
        let n_old = self.particles.len();
        let mut new_of = vec![u32::MAX; n_old];
        for (new, &old) in order.iter().enumerate() {
            new_of[old] = new as u32;
        }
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
        self.rebuild();
    }

    fn rebuild(&mut self) {
        let p = &self.particles;
        let new = self.grid.pairs(&p.position, &p.radius, self.cfg.skin);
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
        self.install_pairs(new, hist);
        self.x_build = self.particles.position.clone();
        self.build_wall_candidates();
        self.stats.rebuilds += 1;
        self.stats.pairs = self.pairs.len();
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
    fn build_wall_candidates(&mut self) {
        let p = &self.particles;
        let n = p.len();
        let walls = self.walls.walls();
        let skin = self.cfg.skin;
        let reach_extra = skin + 25.0 * self.cfg.dt + 1e-9;
        let all = self.wall_lists_stale || self.x_wall.len() != n || self.wall_start.len() != n + 1;
        let keep = |i: usize| {
            !all && (p.position[i] - self.x_wall[i]).norm_squared() <= 0.25 * skin * skin
        };
        // Per particle to remake: (wall, triangles of a mesh wall).
        type Near = Vec<(u32, Vec<u32>)>;
        let lists: Vec<Option<Near>> = (0..n)
            .into_par_iter()
            .map(|i| {
                if keep(i) {
                    return None;
                }
                let (x, r) = (&p.position[i], p.radius[i]);
                let mut near: Near = Vec::new();
                for (k, w) in walls.iter().enumerate() {
                    let moving =
                        w.velocity != Vector3::zeros() || w.angular_velocity != Vector3::zeros();
                    let mut tris = Vec::new();
                    // A moving wall is asked whole every step (a mesh moves
                    // under the particle: no triangle list).
                    if moving {
                        near.push((k as u32, Vec::new()));
                    } else if w.candidates(x, r + reach_extra, &mut tris) {
                        near.push((k as u32, tris));
                    }
                }
                Some(near)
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
        for (i, list) in lists.into_iter().enumerate() {
            match list {
                Some(near) => {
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
        }
        if all {
            self.x_wall = p.position.clone();
        }
        self.wall_start = ws;
        self.wall_cand = wc;
        self.tri_start = ts;
        self.tri_cand = tc;
        self.wall_lists_stale = false;
    }

    /// Make `new` (sorted, `i < j`) the pair list with its histories: the
    /// incidence lists and per-pair properties that the force pass reads.
    fn install_pairs(&mut self, new: Vec<(u32, u32)>, hist: Vec<ContactHistory>) {
        let p = &self.particles;
        let n = p.len();
        let mut count = vec![0u32; n + 1];
        for &(i, j) in &new {
            count[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut inc = vec![(0u32, false); 2 * new.len()];
        for (k, &(i, j)) in new.iter().enumerate() {
            inc[fill[i as usize] as usize] = (k as u32, true);
            fill[i as usize] += 1;
            inc[fill[j as usize] as usize] = (k as u32, false);
            fill[j as usize] += 1;
        }
        self.pair_out = vec![(Vector3::zeros(), Vector3::zeros(), Vector3::zeros()); new.len()];
        // Effective properties per pair, once per build instead of every step.
        let (e, g) = (self.e_pp, self.g_pp);
        self.pair_prop = new
            .par_iter()
            .map(|&(i, j)| {
                let (i, j) = (i as usize, j as usize);
                pair_props(e, g, p.radius[i], p.radius[j], p.mass[i], p.mass[j])
            })
            .collect();
        self.pairs = new;
        self.hist = hist;
        self.inc_start = count;
        self.inc = inc;
    }

    /// Forces and torques at the present positions, seen with the
    /// velocities predicted to the full step from the last force.
    fn evaluate_forces(&mut self) {
        let h = 0.5 * self.cfg.dt;
        let rotation = self.cfg.rotation;
        {
            let p = &self.particles;
            self.v_pred
                .par_iter_mut()
                .zip(self.w_pred.par_iter_mut())
                .enumerate()
                .for_each(|(i, (vp, wp))| {
                    *vp = p.velocity[i] + p.force[i] * (h / p.mass[i]);
                    *wp = if rotation {
                        p.omega[i] + p.torque[i] * (h / p.inertia[i])
                    } else {
                        p.omega[i]
                    };
                });
        }
        let model = self.model;
        model.dispatch(Forces { dem: self });
    }

    /// Advance one step.
    pub fn step(&mut self) -> Result<(), DemError> {
        let t0 = std::time::Instant::now();
        self.last_order = None;
        let dt = self.cfg.dt;
        let h = 0.5 * dt;
        let rotation = self.cfg.rotation;
        {
            let p = &mut self.particles;
            let (x, v, w) = (&mut p.position, &mut p.velocity, &mut p.omega);
            let (f, t, m, ii) = (&p.force, &p.torque, &p.mass, &p.inertia);
            x.par_iter_mut()
                .zip(v.par_iter_mut())
                .zip(w.par_iter_mut())
                .enumerate()
                .for_each(|(i, ((x, v), w))| {
                    *v += f[i] * (h / m[i]);
                    if rotation {
                        *w += t[i] * (h / ii[i]);
                    }
                    *x += *v * dt;
                });
        }
        if self.cfg.leaving == Leaving::Remove {
            self.remove_outside();
        }
        self.check_bounds()?;
        let half_skin = 0.5 * self.cfg.skin;
        let moved = self
            .particles
            .position
            .par_iter()
            .zip(self.x_build.par_iter())
            .any(|(a, b)| (a - b).norm_squared() > half_skin * half_skin);
        let t1 = std::time::Instant::now();
        self.timing.integrate += (t1 - t0).as_secs_f64();
        if moved || self.pairs.is_empty() && self.stats.steps == 0 {
            let every = u64::from(self.cfg.sort_every);
            if every > 0 && self.stats.rebuilds.is_multiple_of(every) {
                self.sort_by_cell();
            } else {
                self.rebuild();
            }
        }
        self.timing.lists += t1.elapsed().as_secs_f64();
        self.evaluate_forces();
        let t2 = std::time::Instant::now();
        {
            let p = &mut self.particles;
            let (v, w) = (&mut p.velocity, &mut p.omega);
            let (f, t, m, ii) = (&p.force, &p.torque, &p.mass, &p.inertia);
            v.par_iter_mut()
                .zip(w.par_iter_mut())
                .enumerate()
                .for_each(|(i, (v, w))| {
                    *v += f[i] * (h / m[i]);
                    if rotation {
                        *w += t[i] * (h / ii[i]);
                    }
                });
        }
        self.time += dt;
        self.stats.steps += 1;
        self.timing.integrate += t2.elapsed().as_secs_f64();
        Ok(())
    }

    /// Run `n` steps. The loop runs on a worker of the current rayon pool,
    /// so that the parallel loops of each step do not hand work over from a
    /// non-worker thread every time (measured: 18 % of a step in context
    /// switches otherwise).
    pub fn run(&mut self, n: usize) -> Result<(), DemError> {
        rayon::scope(|_| {
            for _ in 0..n {
                self.step()?;
            }
            Ok(())
        })
    }

    /// Elastic energy stored in the normal Hertz springs of all contacts,
    /// `(2/5) k_n delta^(5/2)` with `k_n = 4/3 E* sqrt(R*)` (J); with the Hertz
    /// normal law and no tangential spring this closes the energy balance.
    pub fn hertz_elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let pairs: f64 = self
            .pairs
            .iter()
            .map(|&(i, j)| {
                let (i, j) = (i as usize, j as usize);
                let d = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
                if d > 0.0 {
                    let r = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                    0.4 * 4.0 / 3.0 * self.e_pp * r.sqrt() * d.powf(2.5)
                } else {
                    0.0
                }
            })
            .sum();
        let mut walls = 0.0;
        let mut ts: Vec<Touch> = Vec::new();
        for i in 0..p.len() {
            for wall in self.walls.walls() {
                ts.clear();
                wall.touches(&p.position[i], p.radius[i], &mut ts);
                for t in &ts {
                    let d = p.radius[i] - t.distance;
                    if d > 0.0 {
                        walls += 0.4 * 4.0 / 3.0 * self.e_pw * p.radius[i].sqrt() * d.powf(2.5);
                    }
                }
            }
        }
        pairs + walls
    }
}

/// The force evaluation, monomorphised on the contact kernel.
struct Forces<'a> {
    dem: &'a mut Dem,
}

impl KernelVisitor for Forces<'_> {
    type Output = ();
    fn visit<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(self, k: &Kernel<N, T, R>) {
        let d = self.dem;
        let t0 = std::time::Instant::now();
        let dt = d.cfg.dt;
        let p = &d.particles;
        let (vp, wp) = (&d.v_pred, &d.w_pred);
        let (e_pw, g_pw) = (d.e_pw, d.g_pw);
        let motion = |i: usize| SphereMotion {
            position: p.position[i],
            velocity: vp[i],
            omega: wp[i],
            radius: p.radius[i],
        };
        // Pairs.
        let (pairs, props) = (&d.pairs, &d.pair_prop);
        let contacts: usize = d
            .pair_out
            .par_iter_mut()
            .zip(d.hist.par_iter_mut())
            .enumerate()
            .map(|(n, (out, hist))| {
                let (i, j) = (pairs[n].0 as usize, pairs[n].1 as usize);
                // Fast path: apart by more than the half step the onset
                // impulse looks ahead (a relative speed of up to 50 m/s).
                let rsum = p.radius[i] + p.radius[j];
                let ahead = rsum + 25.0 * dt;
                if (p.position[i] - p.position[j]).norm_squared() > ahead * ahead {
                    *hist = ContactHistory::default();
                    *out = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
                    return 0;
                }
                let cf = match ContactKinematics::sphere_sphere(&motion(i), &motion(j)) {
                    Some(kin) => k.evaluate(&props[n], &kin, hist, dt),
                    None => ContactForce::default(),
                };
                *out = (cf.force, cf.torque_a, cf.torque_b);
                usize::from(cf.normal_force > 0.0)
            })
            .sum();
        let t1 = std::time::Instant::now();
        // Walls: per particle, histories matched by (wall, feature).
        let walls = &d.walls;
        let (wall_start, wall_cand) = (&d.wall_start, &d.wall_cand);
        let (tri_start, tri_cand) = (&d.tri_start, &d.tri_cand);
        let wall_contacts: usize = d
            .wall_out
            .par_iter_mut()
            .zip(d.wall_hist.par_iter_mut())
            .enumerate()
            // One touch buffer per worker, reused: no allocation per
            // particle and step.
            .map_init(Vec::<Touch>::new, |ts, (i, (out, wh))| {
                // Most particles are far from every wall: nothing to do.
                if wall_start[i] == wall_start[i + 1] && wh.is_empty() {
                    *out = (Vector3::zeros(), Vector3::zeros());
                    return 0;
                }
                let r = p.radius[i];
                let m = motion(i);
                let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
                // The last step's histories (a particle touches a few walls
                // at most), then the same buffer refilled: no allocation once
                // warm, and no copy for the many particles touching no wall.
                // (The buffer is only initialised when there is history: a
                // 448-byte fill per particle and step cost 14 % of a step.)
                let n_old = wh.len().min(8);
                let buf;
                let old: &[(u32, u32, ContactHistory)] = if n_old == 0 {
                    &[]
                } else {
                    let mut b = [(u32::MAX, 0u32, ContactHistory::default()); 8];
                    b[..n_old].copy_from_slice(&wh[..n_old]);
                    buf = b;
                    &buf[..n_old]
                };
                wh.clear();
                let pair = PairProperties {
                    r_eff: r,
                    m_eff: p.mass[i],
                    e_eff: e_pw,
                    g_eff: g_pw,
                    radius_a: r,
                    radius_b: 0.0,
                    i_roll: 1.4 * p.mass[i] * r * r,
                };
                let mut touching = 0;
                let (c0, c1) = (wall_start[i] as usize, wall_start[i + 1] as usize);
                for slot in c0..c1 {
                    let wi = wall_cand[slot] as usize;
                    let wall = &walls.walls()[wi];
                    let moving = wall.velocity != Vector3::zeros()
                        || wall.angular_velocity != Vector3::zeros();
                    let tris = &tri_cand[tri_start[slot] as usize..tri_start[slot + 1] as usize];
                    ts.clear();
                    // As for pairs: within the look-ahead of the onset
                    // impulse (the damping of the half step before first
                    // overlap), not only when overlapping.
                    if moving {
                        wall.touches(&p.position[i], r + 25.0 * dt, ts);
                    } else {
                        wall.touches_among(&p.position[i], r + 25.0 * dt, tris, ts);
                    }
                    for touch in ts.iter() {
                        let overlap = r - touch.distance;
                        let mut hist = old
                            .iter()
                            .find(|(w, fe, _)| *w == wi as u32 && *fe == touch.feature)
                            .map(|x| x.2)
                            .unwrap_or_default();
                        let kin = ContactKinematics::sphere_wall(
                            &m,
                            touch.normal,
                            overlap,
                            wall.velocity_at(&touch.point),
                        );
                        let cf = k.evaluate(&pair, &kin, &mut hist, dt);
                        f += cf.force;
                        t += cf.torque_a;
                        touching += usize::from(cf.normal_force > 0.0);
                        if overlap > 0.0 {
                            wh.push((wi as u32, touch.feature, hist));
                        }
                    }
                }
                *out = (f, t);
                touching
            })
            .sum();
        let t2 = std::time::Instant::now();
        // Accumulate in a fixed order.
        let g = d.cfg.gravity;
        let (inc_start, inc, pair_out, wall_out) = (&d.inc_start, &d.inc, &d.pair_out, &d.wall_out);
        let linear = d.linear_external;
        let vp = &d.v_pred;
        let pm = &mut d.particles;
        let (force, torque, vint) = (&mut pm.force, &mut pm.torque, &mut pm.velocity_integral);
        let (mass, ef, et, damping) = (
            &pm.mass,
            &pm.external_force,
            &pm.external_torque,
            &pm.external_damping,
        );
        force
            .par_iter_mut()
            .zip(torque.par_iter_mut())
            .zip(vint.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((f, t), vi))| {
                let mut fs = g * mass[i] + ef[i] + wall_out[i].0;
                if linear {
                    fs -= vp[i] * damping[i];
                    *vi += vp[i] * dt;
                }
                let mut ts = et[i] + wall_out[i].1;
                for &(k, is_a) in &inc[inc_start[i] as usize..inc_start[i + 1] as usize] {
                    let (pf, ta, tb) = pair_out[k as usize];
                    if is_a {
                        fs += pf;
                        ts += ta;
                    } else {
                        fs -= pf;
                        ts += tb;
                    }
                }
                *f = fs;
                *t = ts;
            });
        d.timing.pairs += (t1 - t0).as_secs_f64();
        d.timing.walls += (t2 - t1).as_secs_f64();
        d.timing.sum += t2.elapsed().as_secs_f64();
        d.stats.contacts = contacts;
        d.stats.wall_contacts = wall_contacts;
    }
}
