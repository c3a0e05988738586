//! The coupled state of a granulator and its step.
//!
//! [`Simulation::step`] is the one place where the whole data path reads
//! top to bottom, one named, timed stage per line (the model is rapier's
//! `PhysicsPipeline::step` and Lethe's `CFDDEMSolver::solve`):
//!
//! 1. `gas at particles`: the gas frozen at each particle for the interval;
//! 2. per DEM step: `gas forces` (drag and pressure force), `dem` (one
//!    step), and every `spray.sample_every` steps `spray zone` (residence,
//!    passes, tube entries) and `deposition` (Eq. 6-7);
//! 3. `sources to gas`: eps and the drag impulses as momentum sources;
//! 4. `heat and vapour` (scenes with `[heat]`): the suspension deposited
//!    since the last exchange into the films, then each particle's film,
//!    temperature and moisture against the gas at its cells, the heat and
//!    vapour back to those cells (see [`crate::heat`]);
//! 5. `gas`: one gas step (momentum, pressure, temperature, humidity).
//!
//! A scene without gas runs only the DEM and spray stages; one without a
//! spray skips those; a stage that is not in the scene costs nothing.
//!
//! Before the coupled run the batch is poured into the apparatus and
//! settled under gravity with the gas off ([`Simulation::settle`]).

use std::time::Instant;

use granflow_contact::{ContactModel, Material, WallMaterial};
use granflow_coupling::{Coupling, CouplingConfig};
use granflow_dem::fill::random_fill;
use granflow_dem::{Dem, DemConfig, Leaving, Particles};
use granflow_drag::DragModel;
use granflow_gas::{Gas, GasConfig, Side};
use granflow_spray::{
    DepositSummary, LevelDeposition, Levels, Membership, Refusal, ResidenceTracker, Shape,
    SprayZone,
};
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::apparatus::{self, Apparatus};
use crate::error::SceneError;
use crate::heat::Heat;
use crate::scene::{Scene, WallKey};

/// Wall time per stage (s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StageTimes {
    /// Freezing the gas at the particles.
    pub gas_at_particles: f64,
    /// Drag and pressure forces, every DEM step.
    pub gas_forces: f64,
    /// DEM steps.
    pub dem: f64,
    /// Spray-zone (and draft-tube) residence sampling.
    pub spray_zone: f64,
    /// Level deposition.
    pub deposition: f64,
    /// eps and momentum sources to the gas.
    pub sources_to_gas: f64,
    /// Heat and vapour exchange (films, particle temperature and moisture).
    pub heat: f64,
    /// Gas steps.
    pub gas: f64,
}

impl StageTimes {
    /// `(name, seconds)` of every stage, in step order.
    pub fn list(&self) -> [(&'static str, f64); 8] {
        [
            ("gas at particles", self.gas_at_particles),
            ("gas forces", self.gas_forces),
            ("dem", self.dem),
            ("spray zone", self.spray_zone),
            ("deposition", self.deposition),
            ("sources to gas", self.sources_to_gas),
            ("gas", self.gas),
            ("heat and vapour", self.heat),
        ]
    }

    /// The sum (s).
    pub fn total(&self) -> f64 {
        self.list().iter().map(|s| s.1).sum()
    }
}

/// Cumulative liquid bookkeeping (kg of suspension).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LiquidTotals {
    /// Sprayed, `rate * time` with statistics on.
    pub sprayed: f64,
    /// On particles.
    pub deposited: f64,
    /// Past the last level.
    pub overspray: f64,
    /// Lost on refusing particles.
    pub refused_lost: f64,
}

impl LiquidTotals {
    fn add(&mut self, s: &DepositSummary) {
        self.sprayed += s.sprayed;
        self.deposited += s.deposited;
        self.overspray += s.overspray;
        self.refused_lost += s.refused_lost;
    }

    /// `sprayed - deposited - overspray - refused_lost`.
    pub fn imbalance(&self) -> f64 {
        self.sprayed - self.deposited - self.overspray - self.refused_lost
    }
}

/// The spray zone's state, per particle id.
#[derive(Debug, Clone)]
pub struct Spray {
    /// The zone.
    pub zone: SprayZone,
    /// Residence in the zone, indexed by particle id.
    pub tracker: ResidenceTracker,
    /// The level model.
    pub levels: LevelDeposition,
    /// Suspension deposited on each particle (kg), by id.
    pub deposited: Vec<f64>,
    /// Liquid totals.
    pub totals: LiquidTotals,
    /// Particles in the zone at the last sample.
    pub in_zone: usize,
    /// Particles that refuse liquid (covered films), by id.
    pub(crate) refuses: Vec<bool>,
}

/// The gas balance of the last gas step (m3/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GasBalance {
    /// Through the plate.
    pub plate: f64,
    /// From the nozzle.
    pub nozzle: f64,
    /// Out of the top.
    pub outlet: f64,
    /// Rate of change of the gas volume in the mesh.
    pub accumulation: f64,
}

impl GasBalance {
    /// `plate + nozzle - outlet - accumulation`, relative to the inflow.
    pub fn relative_residual(&self) -> f64 {
        let inflow = self.plate + self.nozzle;
        if inflow > 0.0 {
            (inflow - self.outlet - self.accumulation) / inflow
        } else {
            0.0
        }
    }
}

/// What the run loop needs to know of the last interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntervalState {
    /// Particle volume the eps clamp held (m3).
    pub clamped_volume: f64,
    /// The gas balance.
    pub gas: GasBalance,
    /// Gas sub-steps taken.
    pub substeps: u32,
    /// Pressure iterations.
    pub pressure_iterations: usize,
}

/// The engine: DEM alone (settling, or a scene without gas) or coupled.
#[allow(clippy::large_enum_variant)]
pub enum Engine {
    /// DEM only.
    Dem(Dem),
    /// DEM-CFD.
    Coupled(Box<Coupling>),
}

impl Engine {
    /// The DEM.
    pub fn dem(&self) -> &Dem {
        match self {
            Engine::Dem(d) => d,
            Engine::Coupled(c) => &c.dem,
        }
    }
    /// The DEM, mutable.
    pub fn dem_mut(&mut self) -> &mut Dem {
        match self {
            Engine::Dem(d) => d,
            Engine::Coupled(c) => &mut c.dem,
        }
    }
    /// The gas, if coupled.
    pub fn gas(&self) -> Option<&Gas> {
        match self {
            Engine::Dem(_) => None,
            Engine::Coupled(c) => Some(&c.gas),
        }
    }
    /// The gas, if coupled, mutable (to change its solver's settings).
    pub fn gas_mut(&mut self) -> Option<&mut Gas> {
        match self {
            Engine::Dem(_) => None,
            Engine::Coupled(c) => Some(&mut c.gas),
        }
    }
}

/// The coupled state of a granulator run.
pub struct Simulation {
    /// The scene (validated).
    pub scene: Scene,
    /// The apparatus.
    pub apparatus: Apparatus,
    /// DEM, or DEM-CFD.
    pub engine: Engine,
    /// The spray zone, if the scene sprays.
    pub spray: Option<Spray>,
    /// Entries into the draft tube (Wurster), by particle id.
    pub tube_tracker: Option<ResidenceTracker>,
    /// Films, particle temperature and moisture, if the scene has heat.
    pub heat: Option<Heat>,
    /// Wall time per stage.
    pub timers: StageTimes,
    /// Coupled time since the gas started (s).
    pub time: f64,
    /// Settling time before it (s).
    pub settle_time: f64,
    /// Wall time the settling took (s).
    pub settle_wall_s: f64,
    /// DEM steps since the gas started.
    pub dem_steps: u64,
    /// Gas steps since it started.
    pub intervals: u64,
    /// The last interval.
    pub last: IntervalState,
    pos_by_id: Vec<Vector3<f64>>,
    radius_by_id: Vec<f64>,
    /// Each particle id's slot in the engine's order at the last gather
    /// (`u32::MAX`: none).
    slot_by_id: Vec<u32>,
}

/// The DEM configuration of a scene.
pub fn dem_config(scene: &Scene, app: &Apparatus) -> Result<DemConfig, SceneError> {
    let m = &scene.material;
    let material = Material::from_shear_modulus(m.shear_modulus, m.poisson_ratio)
        .map_err(|e| SceneError::physics("material", e))?;
    let mut cfg = DemConfig::new(
        scene.scene.dem_dt,
        scene.contact.skin,
        app.domain.0,
        app.domain.1,
        material,
    );
    cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    cfg.wall = match scene.contact.walls {
        WallKey::Rigid => WallMaterial::Rigid,
        WallKey::ParticleMaterial => WallMaterial::Elastic(material),
    };
    cfg.leaving = Leaving::Error;
    cfg.sort_every = scene.contact.sort_every;
    cfg.rotation = scene.particles.rotation;
    Ok(cfg)
}

/// The contact model of a scene.
pub fn contact_model(scene: &Scene) -> Result<ContactModel, SceneError> {
    ContactModel::new(scene.contact.spec(&scene.material))
        .map_err(|e| SceneError::physics("contact model", e))
}

/// The batch poured at random into the apparatus's fill region, clear of
/// the walls (deterministic for the scene's seed).
pub fn pour(scene: &Scene, app: &Apparatus) -> Result<Particles, SceneError> {
    let sizes = scene.sizes();
    let total: f64 = sizes.iter().map(|s| s[1]).sum();
    let mut cumulative = Vec::new();
    let mut acc = 0.0;
    for s in &sizes {
        acc += s[1] / total;
        cumulative.push((acc, 0.5 * s[0]));
    }
    let mut p = Particles::new();
    let gap = 0.02 * scene.max_diameter();
    random_fill(
        &mut p,
        &app.walls,
        app.fill.0,
        app.fill.1,
        scene.particles.count,
        |rng| {
            let u = rng.next_f64();
            cumulative
                .iter()
                .find(|c| u < c.0)
                .map_or(cumulative[cumulative.len() - 1].1, |c| c.1)
        },
        scene.particles.density,
        gap,
        scene.scene.seed,
    )
    .map_err(|e| SceneError::value("particles.count", scene.particles.count, format!("the batch does not fit the fill region ({e}); raise filling.height or lower the count")))?;
    Ok(p)
}

fn spray_state(scene: &Scene, app: &Apparatus, n: usize) -> Result<Option<Spray>, SceneError> {
    if !scene.spray.enabled {
        return Ok(None);
    }
    let e = |e| SceneError::physics("spray", e);
    let membership = scene.spray.membership.membership();
    let tracker = ResidenceTracker::new(n, membership, 1).map_err(e)?;
    let levels = LevelDeposition::new(
        app.spray_zone.clone(),
        Levels::Count(scene.spray.levels),
        Refusal::PassOn,
    )
    .map_err(e)?;
    Ok(Some(Spray {
        zone: app.spray_zone.clone(),
        tracker,
        levels,
        deposited: vec![0.0; n],
        totals: LiquidTotals::default(),
        in_zone: 0,
        refuses: vec![false; n],
    }))
}

/// The draft tube's bore as a zone (a cylinder from its lower rim up), to
/// count entries into the tube and the cycle times between them.
pub fn tube_zone(app: &Apparatus) -> Option<SprayZone> {
    app.tube.map(|t| {
        SprayZone::new(
            Vector3::new(0.0, 0.0, t.bottom),
            Vector3::z(),
            Shape::Cylinder {
                radius: t.inner,
                length: t.top - t.bottom,
            },
        )
        .expect("a validated tube makes a valid zone")
    })
}

impl Simulation {
    /// Build the apparatus, pour the batch and set up a DEM-only engine
    /// (the gas starts with [`Simulation::start_gas`]).
    pub fn new(scene: Scene) -> Result<Self, SceneError> {
        let apparatus = Apparatus::build(&scene)?;
        let particles = pour(&scene, &apparatus)?;
        let dem = Dem::new(
            particles,
            apparatus.walls.clone(),
            contact_model(&scene)?,
            dem_config(&scene, &apparatus)?,
        )
        .map_err(|e| SceneError::physics("dem", e))?;
        Self::from_dem(scene, apparatus, dem)
    }

    /// A simulation around an existing DEM (a restored or settled one).
    pub fn from_dem(scene: Scene, apparatus: Apparatus, dem: Dem) -> Result<Self, SceneError> {
        let n = dem.particles.len();
        let spray = spray_state(&scene, &apparatus, n)?;
        let tube_tracker = tube_zone(&apparatus)
            .map(|_| ResidenceTracker::new(n, Membership::Centre, 1))
            .transpose()
            .map_err(|e| SceneError::physics("draft tube tracker", e))?;
        let p = &dem.particles;
        let (mut d, mut m) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let id = p.id[i] as usize;
            if id >= n {
                return Err(SceneError::physics(
                    "heat",
                    format!("particle id {id} beyond the batch of {n}"),
                ));
            }
            d[id] = 2.0 * p.radius[i];
            m[id] = p.mass[i];
        }
        let mut heat = Heat::new(&scene, &d, &m, apparatus.gas_density)?;
        if let Some(h) = &mut heat {
            h.set_exchange_every(scene.heat.exchange_every);
        }
        Ok(Self {
            scene,
            apparatus,
            engine: Engine::Dem(dem),
            spray,
            tube_tracker,
            heat,
            timers: StageTimes::default(),
            time: 0.0,
            settle_time: 0.0,
            settle_wall_s: 0.0,
            dem_steps: 0,
            intervals: 0,
            last: IntervalState::default(),
            pos_by_id: vec![Vector3::zeros(); n],
            radius_by_id: vec![0.0; n],
            slot_by_id: Vec::new(),
        })
    }

    /// The DEM.
    pub fn dem(&self) -> &Dem {
        self.engine.dem()
    }

    /// The gas, once started.
    pub fn gas(&self) -> Option<&Gas> {
        self.engine.gas()
    }

    /// Whether the gas runs (started, and the scene has one).
    pub fn coupled(&self) -> bool {
        matches!(self.engine, Engine::Coupled(_))
    }

    /// RMS particle speed (m/s).
    pub fn rms_speed(&self) -> f64 {
        let v = &self.dem().particles.velocity;
        (v.iter().map(|v| v.norm_squared()).sum::<f64>() / v.len().max(1) as f64).sqrt()
    }

    /// Settle the poured batch under gravity with the gas off: until the
    /// RMS speed is below `filling.settle_rms` after at least
    /// `filling.min_time`, or `filling.max_time`. Returns the settling
    /// time (s).
    pub fn settle(&mut self, mut progress: impl FnMut(f64, f64) + Send) -> Result<f64, SceneError> {
        let f = &self.scene.filling;
        let (min, max, rms) = (f.min_time, f.max_time, f.settle_rms);
        let dt = self.scene.scene.dem_dt;
        let chunk = (1e-3 / dt).round().max(1.0) as usize;
        let mut t = self.settle_time;
        let dem = self.engine.dem_mut();
        rayon::scope(|_| -> Result<(), SceneError> {
            loop {
                let speed = {
                    let v = &dem.particles.velocity;
                    (v.iter().map(|v| v.norm_squared()).sum::<f64>() / v.len().max(1) as f64).sqrt()
                };
                progress(t, speed);
                if t >= max - 0.5 * dt || (t >= min - 0.5 * dt && speed < rms) {
                    return Ok(());
                }
                let steps = chunk.min(((max - t) / dt).round().max(1.0) as usize);
                let t0 = Instant::now();
                dem.run(steps)
                    .map_err(|e| SceneError::physics("dem (settling)", e))?;
                self.timers.dem += t0.elapsed().as_secs_f64();
                t += steps as f64 * dt;
            }
        })?;
        self.settle_time = t;
        Ok(t)
    }

    /// The gas configuration of the scene.
    pub fn gas_config(&self) -> Result<GasConfig, SceneError> {
        let mut g = GasConfig::air_75c(self.scene.scene.gas_dt);
        g.density = self.apparatus.gas_density;
        g.viscosity = apparatus::gas_viscosity(&self.scene)?;
        g.gravity = Vector3::new(0.0, 0.0, -9.81);
        g.model = self.scene.gas.model.form();
        g.max_substeps = self.scene.gas.max_substeps;
        g.pressure_tolerance = self.scene.gas.pressure_tolerance;
        g.divergence_tolerance = self.scene.gas.divergence_tolerance;
        g.pressure_relaxation = self.scene.gas.pressure_relaxation;
        g.pressure_coarsening = self.scene.gas.pressure_coarsening.coarsening();
        Ok(g)
    }

    /// Build the gas on the apparatus's mesh (inlet at the ramp's start)
    /// with the nozzle installed.
    pub fn build_gas(&mut self) -> Result<Gas, SceneError> {
        let frac = self.ramp_fraction(self.time + self.scene.scene.gas_dt);
        let mut gas = Gas::new(
            self.apparatus.mesh.clone(),
            self.apparatus.boundaries(frac),
            self.gas_config()?,
        )
        .map_err(|e| SceneError::physics("gas", e))?;
        self.apparatus.install_nozzle(&mut gas)?;
        if let Some(h) = &mut self.heat {
            h.install(&mut gas);
        }
        Ok(gas)
    }

    /// The coupling configuration of the scene.
    pub fn coupling_config(&self) -> CouplingConfig {
        CouplingConfig {
            drag: DragModel::new(self.scene.gas.drag.law()),
            model: self.scene.gas.model.form(),
            void_fraction: self.scene.gas.void_fraction.method(),
            eps_min: self.scene.gas.eps_min,
            interval: self.scene.interval(),
            drag_update: self.scene.gas.drag_update.update(),
            implicit_drag: self.scene.gas.implicit_drag,
        }
    }

    /// Start the gas (scenes with gas): the coupled run begins.
    pub fn start_gas(&mut self) -> Result<(), SceneError> {
        if !self.scene.gas.enabled || self.coupled() {
            return Ok(());
        }
        let gas = self.build_gas()?;
        let cfg = self.coupling_config();
        let placeholder = Engine::Dem(self.placeholder_dem()?);
        let Engine::Dem(dem) = std::mem::replace(&mut self.engine, placeholder) else {
            unreachable!("checked: not coupled");
        };
        let c = Coupling::new(dem, gas, cfg).map_err(|e| SceneError::physics("coupling", e))?;
        if let Some(h) = &mut self.heat {
            h.start(&c.gas);
        }
        self.engine = Engine::Coupled(Box::new(c));
        // The stage timers count the coupled run; the settling is apart.
        self.settle_wall_s += self.timers.dem;
        self.timers = StageTimes::default();
        Ok(())
    }

    /// A one-particle DEM that stands in while the engine changes hands.
    pub(crate) fn placeholder_dem(&self) -> Result<Dem, SceneError> {
        let mut p = Particles::new();
        let centre = 0.5 * (self.apparatus.domain.0 + self.apparatus.domain.1);
        p.push(centre, 1e-3, 1000.0)
            .map_err(|e| SceneError::physics("dem", e))?;
        Dem::new(
            p,
            granflow_walls::WallSet::new(),
            contact_model(&self.scene)?,
            dem_config(&self.scene, &self.apparatus)?,
        )
        .map_err(|e| SceneError::physics("dem", e))
    }

    /// Fraction of full flow at coupled time `t` (the start-up ramp).
    pub fn ramp_fraction(&self, t: f64) -> f64 {
        let r = self.scene.gas.ramp_time;
        if r <= 0.0 { 1.0 } else { (t / r).min(1.0) }
    }

    /// Whether the statistics (residence, deposition) are on.
    pub fn statistics_on(&self) -> bool {
        self.time >= self.scene.scene.startup - 0.5 * self.scene.scene.dem_dt
    }

    /// One interval: `gas_dt / dem_dt` DEM steps and, with gas, one gas
    /// step; each stage timed.
    pub fn step(&mut self) -> Result<(), SceneError> {
        let interval = self.scene.interval();
        let every = self.scene.spray.sample_every as u64;
        let coupled = self.coupled();
        let tracking = self.spray.is_some() || self.tube_tracker.is_some();
        if coupled {
            self.ramp_inlet()?;
            let t = Instant::now();
            self.freeze_gas()?;
            self.timers.gas_at_particles += t.elapsed().as_secs_f64();
        }
        // The DEM steps in runs up to the next sample (or the interval's
        // end), one at a time only where gas forces are due before each.
        let one_by_one = match &self.engine {
            Engine::Coupled(c) => c.forces_each_step(),
            Engine::Dem(_) => false,
        };
        let mut taken = 0;
        while taken < interval {
            let to_sample = if tracking {
                every - self.dem_steps % every
            } else {
                u64::MAX
            };
            let k = if one_by_one {
                1
            } else {
                to_sample.min((interval - taken) as u64) as usize
            };
            if one_by_one {
                let t = Instant::now();
                self.gas_forces()?;
                self.timers.gas_forces += t.elapsed().as_secs_f64();
            }
            let t = Instant::now();
            self.dem_run(k)?;
            self.timers.dem += t.elapsed().as_secs_f64();
            taken += k;
            if tracking && self.dem_steps.is_multiple_of(every) && self.statistics_on() {
                let t = Instant::now();
                self.sample_zones()?;
                self.timers.spray_zone += t.elapsed().as_secs_f64();
                if self.spray.is_some() {
                    let t = Instant::now();
                    self.deposit()?;
                    self.timers.deposition += t.elapsed().as_secs_f64();
                }
            }
        }
        if coupled {
            let t = Instant::now();
            self.sources_to_gas()?;
            self.timers.sources_to_gas += t.elapsed().as_secs_f64();
            if self.heat.is_some() {
                let t = Instant::now();
                self.heat_and_vapour()?;
                self.timers.heat += t.elapsed().as_secs_f64();
            }
            let t = Instant::now();
            self.gas_step()?;
            self.timers.gas += t.elapsed().as_secs_f64();
        }
        self.intervals += 1;
        Ok(())
    }

    fn coupling(&mut self) -> &mut Coupling {
        match &mut self.engine {
            Engine::Coupled(c) => c,
            Engine::Dem(_) => unreachable!("a coupled stage runs only when coupled"),
        }
    }

    fn ramp_inlet(&mut self) -> Result<(), SceneError> {
        let r = self.scene.gas.ramp_time;
        if r <= 0.0 || self.time > r + 1.5 * self.scene.scene.gas_dt {
            return Ok(());
        }
        let frac = self.ramp_fraction(self.time + self.scene.scene.gas_dt);
        let b = self.apparatus.inlet_at(frac);
        self.coupling()
            .gas
            .set_boundary(
                Side {
                    axis: 2,
                    high: false,
                },
                b,
            )
            .map_err(|e| SceneError::physics("gas inlet ramp", e))
    }

    fn freeze_gas(&mut self) -> Result<(), SceneError> {
        // With heat on, the drag law sees each cell's own density and
        // viscosity (from the gas temperature and humidity; the gas solver
        // keeps its constant density).
        if let (Some(h), Engine::Coupled(c)) = (&self.heat, &mut self.engine) {
            let gc = c.gas.config();
            let props = h.drag_properties(&c.gas, (gc.density, gc.viscosity))?;
            c.set_cell_properties(Some(props))
                .map_err(|e| SceneError::physics("coupling", e))?;
        }
        self.coupling().begin_interval();
        Ok(())
    }

    fn gas_forces(&mut self) -> Result<(), SceneError> {
        self.coupling()
            .gas_forces()
            .map_err(|e| SceneError::physics("gas forces", e))
    }

    /// `k` DEM steps at once (see [`Dem::run`]); the steps taken are
    /// counted also when one fails.
    fn dem_run(&mut self, k: usize) -> Result<(), SceneError> {
        let before = self.engine.dem().stats().steps;
        let done = match &mut self.engine {
            Engine::Dem(d) => d.run(k).map_err(|e| SceneError::physics("dem", e)),
            Engine::Coupled(c) => c.dem_run(k).map_err(|e| SceneError::physics("dem", e)),
        };
        self.dem_steps += self.engine.dem().stats().steps - before;
        self.time = self.dem_steps as f64 * self.scene.scene.dem_dt;
        done
    }

    /// Positions and radii in particle-id order (the trackers' order).
    ///
    /// The engine re-orders its particles only at a memory re-sort (one
    /// list build in 20) or a removal, so the slots of the last gather
    /// usually still hold: each is checked by its id while the gather
    /// reads it, in parallel, and only where one does not hold (or the
    /// count changed) are they made again, in one serial pass over the
    /// engine's order. Both give the same arrays.
    fn gather_by_id(&mut self) -> Result<(), SceneError> {
        let p = &self.engine.dem().particles;
        let n = self.pos_by_id.len();
        let slots = &self.slot_by_id;
        let held = p.len() == n
            && slots.len() == n
            && self
                .pos_by_id
                .par_iter_mut()
                .zip(self.radius_by_id.par_iter_mut())
                .zip(slots.par_iter())
                .enumerate()
                .all(|(id, ((x, r), &slot))| {
                    let slot = slot as usize;
                    let holds = p.id.get(slot) == Some(&(id as u64));
                    if holds {
                        *x = p.position[slot];
                        *r = p.radius[slot];
                    }
                    holds
                });
        if held {
            return Ok(());
        }
        self.slot_by_id.clear();
        self.slot_by_id.resize(n, u32::MAX);
        for i in 0..p.len() {
            let id = p.id[i] as usize;
            if id >= n {
                return Err(SceneError::physics(
                    "spray",
                    format!("particle id {id} beyond the batch of {n}"),
                ));
            }
            self.pos_by_id[id] = p.position[i];
            self.radius_by_id[id] = p.radius[i];
            self.slot_by_id[id] = i as u32;
        }
        Ok(())
    }

    /// The spray zone's and the draft tube's residence trackers, side by
    /// side on the pool (each is a serial pass over the particles, and
    /// neither reads the other).
    fn sample_zones(&mut self) -> Result<(), SceneError> {
        if self.spray.is_none() && self.tube_tracker.is_none() {
            return Ok(());
        }
        self.gather_by_id()?;
        let dt = self.scene.spray.sample_every as f64 * self.scene.scene.dem_dt;
        let t = self.time;
        let e = |e| SceneError::physics("spray zone", e);
        let (x, r) = (&self.pos_by_id, &self.radius_by_id);
        let tube = tube_zone(&self.apparatus);
        let (spray, tube) = rayon::join(
            || {
                self.spray.as_mut().map_or(Ok(()), |s| {
                    s.tracker.record(&s.zone, t, dt, x, r)?;
                    s.in_zone = s.tracker.inside().iter().filter(|&&b| b).count();
                    Ok(())
                })
            },
            || match (self.tube_tracker.as_mut(), tube) {
                (Some(tr), Some(zone)) => tr.record(&zone, t, dt, x, r),
                _ => Ok(()),
            },
        );
        spray.map_err(e)?;
        tube.map_err(e)
    }

    fn deposit(&mut self) -> Result<(), SceneError> {
        let dt = self.scene.spray.sample_every as f64 * self.scene.scene.dem_dt;
        let rate = self.scene.spray.suspension_rate;
        if let Some(s) = &mut self.spray {
            let summary = s
                .levels
                .deposit(
                    &self.pos_by_id,
                    &self.radius_by_id,
                    &s.refuses,
                    rate,
                    dt,
                    &mut s.deposited,
                )
                .map_err(|e| SceneError::physics("deposition", e))?;
            s.totals.add(&summary);
        }
        Ok(())
    }

    fn sources_to_gas(&mut self) -> Result<(), SceneError> {
        self.coupling()
            .end_interval()
            .map_err(|e| SceneError::physics("sources to gas", e))
    }

    /// The exchange of heat and vapour, when due: deposited suspension to
    /// the films, each film against the gas, the sources onto the gas.
    fn heat_and_vapour(&mut self) -> Result<(), SceneError> {
        let gas_dt = self.scene.scene.gas_dt;
        let Engine::Coupled(c) = &mut self.engine else {
            return Ok(());
        };
        let Some(h) = &mut self.heat else {
            return Ok(());
        };
        if !h.exchange_due(self.intervals + 1) {
            return Ok(());
        }
        if let Some(s) = &mut self.spray {
            h.feed_films(&s.deposited)?;
        }
        let dt = self.scene.heat.exchange_every as f64 * gas_dt;
        let p = &c.dem.particles;
        let (ids, v) = (&p.id, &p.velocity);
        let coupling: &Coupling = c;
        h.exchange(
            &coupling.gas,
            p.len(),
            |i| coupling.particle_cells(i),
            |i| {
                let (eps, u) = coupling.frozen_gas(i);
                (ids[i] as usize, eps, (u - v[i]).norm())
            },
            dt,
        )?;
        h.apply_sources(&mut c.gas);
        if let Some(s) = &mut self.spray {
            for (id, r) in s.refuses.iter_mut().enumerate() {
                *r = h.covered(id);
            }
        }
        Ok(())
    }

    fn gas_step(&mut self) -> Result<(), SceneError> {
        let nozzle = self.apparatus.nozzle.flow;
        let Engine::Coupled(c) = &mut self.engine else {
            unreachable!("a coupled stage runs only when coupled")
        };
        let before = c.gas.gas_volume();
        let report = c.gas_step().map_err(|e| SceneError::physics("gas", e))?;
        let dt = c.gas.config().dt;
        let balance = GasBalance {
            plate: apparatus::inlet_flow(&c.gas),
            nozzle,
            outlet: apparatus::outlet_flow(&c.gas),
            accumulation: (c.gas.gas_volume() - before) / dt,
        };
        if let Some(h) = &mut self.heat {
            h.after_gas_step(&mut c.gas);
        }
        self.last = IntervalState {
            clamped_volume: report.clamped_volume,
            gas: balance,
            substeps: report.gas.substeps,
            pressure_iterations: report.gas.pressure.iterations,
        };
        Ok(())
    }

    /// The spray's suspension totals for the heat balances: (sprayed,
    /// overspray and lost, deposited but not yet in a film) (kg).
    pub fn suspension_totals(&self) -> (f64, f64, f64) {
        match (&self.spray, &self.heat) {
            (Some(s), Some(h)) => {
                let pending: f64 = s.deposited.iter().zip(&h.taken).map(|(d, t)| d - t).sum();
                (
                    s.totals.sprayed,
                    s.totals.overspray + s.totals.refused_lost,
                    pending,
                )
            }
            _ => (0.0, 0.0, 0.0),
        }
    }

    /// Record the heat outputs now (at each time-series row).
    pub fn record_heat(&mut self) {
        let spray = self.suspension_totals();
        let stats = self.time - self.scene.scene.startup;
        let mut times = self.scene.heat.moisture_times.clone();
        times.sort_by(f64::total_cmp);
        if let (Some(h), Engine::Coupled(c)) = (&mut self.heat, &self.engine) {
            h.record(&c.gas, self.time, stats, &times, spray);
        }
    }

    /// Particle-steps done since the gas started.
    pub fn particle_steps(&self) -> f64 {
        self.dem_steps as f64 * self.dem().particles.len() as f64
    }
}
