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
//!
//! The passes are fused where the data allow: step 1 with the velocity
//! prediction and the rebuild and bounds criteria (one sweep), step 4 with
//! the second half kick.
//!
//! The passes by file: `checks.rs` (the state's checks), `order.rs`
//! (memory order), `lists.rs` (pair and wall lists), `integrate.rs` (the
//! step's first sweep), `forces.rs` (the force passes); this file has the
//! types, construction and the step.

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

mod checks;
mod force_sum;
mod forces;
mod integrate;
mod lists;
mod order;
mod replace;
mod stepping;
mod wet;

pub use wet::{FILM_FIELD, PairLiquid, Solidify, WallBridge, WetStats, Wetting};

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
    /// Pairs with a non-zero output (force or torque) in the last step.
    pub acting_pairs: usize,
    /// Particle-wall contacts in the last step.
    pub wall_contacts: usize,
    /// Particles removed on leaving the domain ([`Leaving::Remove`]).
    pub removed: u64,
    /// Memory re-sorts by cell.
    pub sorts: u64,
    /// Particles with at least one wall candidate at the last list build.
    pub wall_particles: usize,
    /// Particle-wall candidates at the last list build.
    pub wall_candidates: usize,
    /// Particle-triangle candidates (of mesh walls) at the last list build.
    pub triangle_candidates: usize,
}

type PairOut = (Vector3<f64>, Vector3<f64>, Vector3<f64>);
/// The tangential histories of one particle's wall contacts, by (wall,
/// feature).
pub type WallHist = Vec<(u32, u32, ContactHistory)>;

/// How the force sum adds the pairs' outputs (see [`Dem::set_force_sum`]).
/// Both ways add the same terms in the same order: the results are the
/// same bits, and only the cost differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForceSum {
    /// The sparse sum while few pairs act for the threads at hand, the
    /// gathering sum otherwise.
    #[default]
    Auto,
    /// Per particle in parallel, every listed pair's output through the
    /// incidence lists (a pair that does not act holds zeros).
    Gather,
    /// The outputs of the pairs that act alone, added serially.
    Sparse,
}

/// Wall time of the engine by pass (s), summed over the steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DemTiming {
    /// The first half kick and drift with the velocity prediction, the
    /// bounds check and the rebuild criterion.
    pub integrate: f64,
    /// Neighbour-list builds, wall candidates and memory re-sorts.
    pub lists: f64,
    /// The pair kernel.
    pub pairs: f64,
    /// The wall kernel.
    pub walls: f64,
    /// Summing the forces per particle, with the second half kick.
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
    hist: Vec<ContactHistory>,
    pair_out: Vec<PairOut>,
    /// Per pair: its output or history may be non-zero. A pair that is
    /// not has both at zero, so the pair pass need not write them again
    /// (see `forces.rs`).
    pair_live: Vec<bool>,
    /// The indices of the pairs that act (a non-zero output) by run of
    /// the pair pass, ascending: run `c`'s are the first `run_acting[c]`
    /// of its part.
    acting: Vec<u32>,
    run_acting: Vec<u32>,
    /// How the force sum is taken.
    force_sum: ForceSum,
    /// The last step's second half kick is still to be added (inside
    /// [`Dem::run`] only; see [`Dem::advance`]).
    kick_pending: bool,
    /// The incidence lists (see `lists.rs`), and whether they are older
    /// than the pair list.
    incidence_stale: bool,
    inc_start: Vec<u32>,
    inc: Vec<u32>,
    own_start: Vec<u32>,
    wall_hist: Vec<WallHist>,
    wall_out: Vec<(Vector3<f64>, Vector3<f64>)>,
    x_build: Vec<Vector3<f64>>,
    wall_start: Vec<u32>,
    wall_cand: Vec<u32>,
    tri_start: Vec<u32>,
    tri_cand: Vec<u32>,
    x_wall: Vec<Vector3<f64>>,
    /// The particles with wall candidates, ascending; by their slot in it:
    /// the clearance's point and size, and flags.
    wall_ids: Vec<u32>,
    slot_x: Vec<Vector3<f64>>,
    slot_clear: Vec<f64>,
    slot_flags: Vec<u8>,
    wall_lists_stale: bool,
    /// The particles were stepped elsewhere since the lists were made
    /// ([`Dem::adopt_steps`]): the next step builds them anew.
    lists_foreign: bool,
    linear_external: bool,
    v_pred: Vec<Vector3<f64>>,
    w_pred: Vec<Vector3<f64>>,
    stats: Stats,
    time: f64,
    last_order: Option<Vec<usize>>,
    timing: DemTiming,
    /// The wet contacts, when on (`wet.rs`).
    wet: Option<wet::WetState>,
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
            hist: Vec::new(),
            pair_out: Vec::new(),
            pair_live: Vec::new(),
            acting: Vec::new(),
            run_acting: Vec::new(),
            force_sum: ForceSum::Auto,
            kick_pending: false,
            incidence_stale: true,
            inc_start: Vec::new(),
            inc: Vec::new(),
            own_start: Vec::new(),
            wall_hist: vec![Vec::new(); n],
            wall_out: vec![(Vector3::zeros(), Vector3::zeros()); n],
            x_build: Vec::new(),
            wall_start: Vec::new(),
            wall_cand: Vec::new(),
            tri_start: Vec::new(),
            tri_cand: Vec::new(),
            x_wall: Vec::new(),
            wall_ids: Vec::new(),
            slot_x: Vec::new(),
            slot_clear: Vec::new(),
            slot_flags: Vec::new(),
            wall_lists_stale: true,
            lists_foreign: false,
            linear_external: false,
            v_pred: vec![Vector3::zeros(); n],
            w_pred: vec![Vector3::zeros(); n],
            stats: Stats::default(),
            time: 0.0,
            last_order: None,
            timing: DemTiming::default(),
            wet: None,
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
        dem.predict();
        dem.evaluate_forces(false);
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

    /// Choose how the force sum adds the pairs' outputs ([`ForceSum`]):
    /// the same bits either way, for comparing their costs and testing
    /// that they agree. [`ForceSum::Auto`] is the default.
    pub fn set_force_sum(&mut self, how: ForceSum) {
        self.force_sum = how;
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
}
