//! Scene files: what a run simulates, as a TOML file of named, nested
//! tables (serde, unknown keys refused), every value in SI units.
//!
//! A scene is parsed ([`Scene::parse`]), checked ([`Scene::validate`]: every
//! value in its range, the apparatus consistent, the time steps within the
//! contact's limits; each error names the key and the value) and echoed
//! with every default filled in ([`Scene::resolved_toml`]), which a run
//! prints at its start and writes to `scene.resolved.toml`.
//!
//! The tables: `scene` (kind, seed, duration, steps), `particles`,
//! `material`, `contact` (keys mapping to `granflow-contact`'s sub-models),
//! `gas`, `apparatus` (chamber profile, distributor zones, draft tube,
//! nozzle), `spray`, `filling`, `output`, `restart`, `limits`. Defaults are
//! the seed paper's (Table 1, `../shared/reference/paper-parameters.toml`).

mod keys;
mod validate;

pub use keys::*;

use serde::{Deserialize, Serialize};

use crate::error::SceneError;

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// What, how long, which steps.
    pub scene: SceneSection,
    /// The batch.
    pub particles: ParticlesSection,
    /// The particles' material.
    #[serde(default)]
    pub material: MaterialSection,
    /// The contact sub-models.
    #[serde(default)]
    pub contact: ContactSection,
    /// The fluidization gas.
    #[serde(default)]
    pub gas: GasSection,
    /// The apparatus geometry.
    pub apparatus: ApparatusSection,
    /// The spray zone and deposition.
    #[serde(default)]
    pub spray: SpraySection,
    /// Heat and mass transfer: films, particle temperature and moisture,
    /// gas temperature and humidity.
    #[serde(default)]
    pub heat: HeatSection,
    /// Pouring and settling the batch.
    #[serde(default)]
    pub filling: FillingSection,
    /// What is written.
    #[serde(default)]
    pub output: OutputSection,
    /// Checkpoints.
    #[serde(default)]
    pub restart: RestartSection,
    /// When a run is stopped as blown up.
    #[serde(default)]
    pub limits: LimitsSection,
}

/// `[scene]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSection {
    /// The apparatus kind.
    pub kind: Kind,
    /// A name for the outputs (default: the kind).
    #[serde(default)]
    pub name: String,
    /// Seed of the filling (results are deterministic for a seed).
    #[serde(default = "d_seed")]
    pub seed: u64,
    /// Simulated time after the start-up, over which the statistics are
    /// taken (s); 0 runs the start-up only and ends with a checkpoint at
    /// the statistics start (variants of a scene can then start from one
    /// established circulation).
    pub duration: f64,
    /// Coupled time before the statistics start (s): the circulation or
    /// bubbling establishes itself.
    #[serde(default)]
    pub startup: f64,
    /// DEM time step (s).
    #[serde(default = "d_dem_dt")]
    pub dem_dt: f64,
    /// Gas time step (s), a whole number of DEM steps.
    #[serde(default = "d_gas_dt")]
    pub gas_dt: f64,
    /// Worker threads (0: one per core).
    #[serde(default)]
    pub threads: usize,
}

/// `[particles]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSection {
    /// Number of particles.
    pub count: usize,
    /// Diameter (m) of a monodisperse batch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<f64>,
    /// Or a size list: `[[diameter (m), number fraction], ...]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sizes: Option<Vec<[f64; 2]>>,
    /// Density (kg/m3).
    #[serde(default = "d_density")]
    pub density: f64,
    /// Heat capacity (J/(kg K)).
    #[serde(default = "d_heat_capacity")]
    pub heat_capacity: f64,
    /// Integrate the rotation.
    #[serde(default = "d_true")]
    pub rotation: bool,
}

/// `[material]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    /// Shear modulus G (Pa).
    #[serde(default = "d_shear")]
    pub shear_modulus: f64,
    /// Poisson ratio.
    #[serde(default = "d_poisson")]
    pub poisson_ratio: f64,
    /// Normal coefficient of restitution.
    #[serde(default = "d_restitution")]
    pub restitution: f64,
    /// Coulomb friction coefficient.
    #[serde(default = "d_friction")]
    pub friction: f64,
    /// Rolling-resistance coefficient (used by `contact.rolling`).
    #[serde(default)]
    pub rolling_friction: f64,
}

impl Default for MaterialSection {
    fn default() -> Self {
        Self {
            shear_modulus: d_shear(),
            poisson_ratio: d_poisson(),
            restitution: d_restitution(),
            friction: d_friction(),
            rolling_friction: 0.0,
        }
    }
}

/// `[contact]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSection {
    /// Normal elastic law.
    #[serde(default)]
    pub normal: NormalKey,
    /// Tangential law.
    #[serde(default)]
    pub tangential: TangentialKey,
    /// Restitution to damping mapping.
    #[serde(default)]
    pub damping: DampingKey,
    /// How the damping force of a step is sampled.
    #[serde(default)]
    pub damping_quadrature: QuadratureKey,
    /// Rolling resistance.
    #[serde(default)]
    pub rolling: RollingKey,
    /// Wall material.
    #[serde(default)]
    pub walls: WallKey,
    /// Verlet skin (m).
    #[serde(default = "d_skin")]
    pub skin: f64,
    /// Re-sort particles in memory every this many list builds (0: never).
    #[serde(default = "d_sort_every")]
    pub sort_every: u32,
}

impl Default for ContactSection {
    fn default() -> Self {
        Self {
            normal: NormalKey::default(),
            tangential: TangentialKey::default(),
            damping: DampingKey::default(),
            damping_quadrature: QuadratureKey::default(),
            rolling: RollingKey::default(),
            walls: WallKey::default(),
            skin: d_skin(),
            sort_every: d_sort_every(),
        }
    }
}

/// `[gas]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSection {
    /// Solve the gas (off: a DEM-only scene, the bed at rest under gravity).
    #[serde(default = "d_true")]
    pub enabled: bool,
    /// Inlet air temperature (K).
    #[serde(default = "d_temperature")]
    pub temperature: f64,
    /// Operating pressure (Pa).
    #[serde(default = "d_pressure")]
    pub pressure: f64,
    /// Fluidization air flow (m3/s), at the conditions below; checked
    /// against what the distributor zones pass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow_rate: Option<f64>,
    /// Whether `flow_rate` is at operating or at normal conditions.
    #[serde(default)]
    pub flow_conditions: FlowConditions,
    /// Drag law.
    #[serde(default)]
    pub drag: DragKey,
    /// Evaluate the drag law every DEM step, or once per gas step with the
    /// force following the particle's velocity.
    #[serde(default)]
    pub drag_update: DragUpdateKey,
    /// The drag on the gas semi-implicit (the implicit coefficient from the
    /// particles, stable for jets into packed beds), or as the interval's
    /// explicit impulses (momentum exchanged to round-off).
    #[serde(default = "d_true")]
    pub implicit_drag: bool,
    /// Model A or B.
    #[serde(default)]
    pub model: ModelKey,
    /// Particle volume to gas fraction.
    #[serde(default)]
    pub void_fraction: VoidFractionKey,
    /// Lower clamp of the gas fraction.
    #[serde(default = "d_eps_min")]
    pub eps_min: f64,
    /// Cell size per axis (m).
    #[serde(default = "d_cell_size")]
    pub cell_size: [f64; 3],
    /// Sub-steps a gas step may take where the CFL number asks for it.
    #[serde(default = "d_substeps")]
    pub max_substeps: u32,
    /// Relative tolerance of the pressure solve (default 1e-6; what it
    /// was chosen on is at its default function, `d_ptol`).
    #[serde(default = "d_ptol")]
    pub pressure_tolerance: f64,
    /// Absolute tolerance of the pressure solve (RMS continuity, 1/s).
    #[serde(default = "d_dtol")]
    pub divergence_tolerance: f64,
    /// Over-relaxation factor of the pressure multigrid's smoother, in
    /// (0, 2) (default 1, Gauss-Seidel; the full Wurster takes 1.25,
    /// measured in the gas chapter).
    #[serde(default = "d_prelax")]
    pub pressure_relaxation: f64,
    /// How the pressure multigrid builds its coarse levels: `"blocks"`
    /// (the default) or `"connected"` (each block's parts apart where a
    /// thin wall splits it; the full Wurster takes it, measured in the gas
    /// chapter).
    #[serde(default)]
    pub pressure_coarsening: CoarseningKey,
    /// The inlet velocities ramp linearly from zero over this time (s).
    #[serde(default = "d_ramp")]
    pub ramp_time: f64,
}

impl Default for GasSection {
    fn default() -> Self {
        Self {
            enabled: true,
            temperature: d_temperature(),
            pressure: d_pressure(),
            flow_rate: None,
            flow_conditions: FlowConditions::default(),
            drag: DragKey::default(),
            drag_update: DragUpdateKey::default(),
            implicit_drag: true,
            model: ModelKey::default(),
            void_fraction: VoidFractionKey::default(),
            eps_min: d_eps_min(),
            cell_size: d_cell_size(),
            max_substeps: d_substeps(),
            pressure_tolerance: d_ptol(),
            divergence_tolerance: d_dtol(),
            pressure_relaxation: d_prelax(),
            pressure_coarsening: CoarseningKey::default(),
            ramp_time: d_ramp(),
        }
    }
}

/// `[apparatus]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApparatusSection {
    /// The chamber's revolved profile: `[[height (m), diameter (m)], ...]`
    /// from the distributor plate (height 0) up; the last height is the top,
    /// where the gas leaves.
    pub chamber: Vec<[f64; 2]>,
    /// The distributor plate.
    pub distributor: DistributorSection,
    /// The Wurster draft tube (Wurster scenes only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draft_tube: Option<DraftTubeSection>,
    /// The two-fluid nozzle.
    pub nozzle: NozzleSection,
}

/// `[apparatus.distributor]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributorSection {
    /// Concentric zones from the axis out, each with its superficial
    /// velocity (`[[apparatus.distributor.zone]]`).
    pub zone: Vec<ZoneSection>,
}

/// One `[[apparatus.distributor.zone]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneSection {
    /// Outer radius of the zone (m); the last zone's is the plate's.
    pub outer_radius: f64,
    /// Superficial gas velocity through the zone (m/s), at operating
    /// conditions.
    pub velocity: f64,
    /// Open area fraction of the plate in the zone (recorded; the gas
    /// enters at the superficial velocity whatever it is).
    #[serde(default = "d_porosity")]
    pub porosity: f64,
}

/// `[apparatus.draft_tube]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DraftTubeSection {
    /// Inner diameter (m).
    pub inner_diameter: f64,
    /// Wall thickness (m).
    pub wall_thickness: f64,
    /// Length (m).
    pub length: f64,
    /// Gap between the plate and the tube's lower rim (m).
    pub gap: f64,
}

/// `[apparatus.nozzle]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NozzleSection {
    /// Height of the tip above the plate, on the axis (m).
    pub tip_height: f64,
    /// Spray direction.
    pub direction: Direction,
    /// Atomizing gas flow (m3/s, operating conditions).
    #[serde(default = "d_nozzle_flow")]
    pub flow_rate: f64,
    /// Exit area of the atomizing gas (m2): the jet leaves at
    /// `flow_rate / exit_area`.
    #[serde(default = "d_exit_area")]
    pub exit_area: f64,
    /// Axial length over which the jet's momentum enters the gas (m).
    #[serde(default = "d_momentum_length")]
    pub momentum_length: f64,
    /// Radius about the axis of the cells the jet's momentum enters (m):
    /// a free jet is 10-15 mm wide at 20-40 mm from the tip (spreading
    /// half-angle about 12 deg); the cells whose centres lie within it.
    #[serde(default = "d_momentum_radius")]
    pub momentum_radius: f64,
    /// Diameter of the nozzle body standing on the plate (m; bottom spray
    /// only; 0: no body).
    #[serde(default)]
    pub body_diameter: f64,
}

/// `[spray]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpraySection {
    /// Track the spray zone and deposit suspension.
    #[serde(default = "d_true")]
    pub enabled: bool,
    /// Zone shape.
    #[serde(default)]
    pub shape: ZoneShapeKey,
    /// Full cone angle (rad; the outer one of a bicone).
    #[serde(default = "d_angle")]
    pub angle: f64,
    /// Inner full angle of a bicone (rad).
    #[serde(default)]
    pub inner_angle: f64,
    /// Radius of a cylindrical zone (m).
    #[serde(default)]
    pub radius: f64,
    /// Axial length of the zone from the tip (m).
    #[serde(default = "d_spray_length")]
    pub length: f64,
    /// Deposition levels (Eq. 6-7).
    #[serde(default = "d_levels")]
    pub levels: usize,
    /// Suspension spray rate (kg/s).
    #[serde(default = "d_suspension")]
    pub suspension_rate: f64,
    /// Membership by centre or by overlap.
    #[serde(default)]
    pub membership: MembershipKey,
    /// Sample the zone every this many DEM steps.
    #[serde(default = "d_sample_every")]
    pub sample_every: usize,
}

impl Default for SpraySection {
    fn default() -> Self {
        Self {
            enabled: true,
            shape: ZoneShapeKey::default(),
            angle: d_angle(),
            inner_angle: 0.0,
            radius: 0.0,
            length: d_spray_length(),
            levels: d_levels(),
            suspension_rate: d_suspension(),
            membership: MembershipKey::default(),
            sample_every: d_sample_every(),
        }
    }
}

/// `[heat]`: the liquid film on each particle (Eq. 8-11 of the seed
/// paper, `granflow-psychro`'s film model), each particle's temperature
/// and moisture, and the gas temperature and humidity as transported
/// fields. Temperatures in K; humidities as moisture content Y (kg vapour
/// per kg dry air).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatSection {
    /// Model heat and mass transfer.
    #[serde(default)]
    pub enabled: bool,
    /// Moisture content of the fluidization air at the plate (kg/kg).
    #[serde(default = "d_humidity")]
    pub humidity: f64,
    /// Temperature of the nozzle's atomizing air (K; default the
    /// fluidization air's, `gas.temperature`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nozzle_temperature: Option<f64>,
    /// Moisture content of the atomizing air (kg/kg; default `humidity`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nozzle_humidity: Option<f64>,
    /// Temperature of the batch when the gas starts (K; default the air's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle_temperature: Option<f64>,
    /// Film thickness L (m; the paper's 0.1 mm): the film spreads at this
    /// thickness; a particle covered whole takes no more liquid.
    #[serde(default = "d_film")]
    pub film_thickness: f64,
    /// Solids mass fraction of the suspension (0: water).
    #[serde(default)]
    pub solids_fraction: f64,
    /// Temperature of the sprayed suspension (K).
    #[serde(default = "d_suspension_temperature")]
    pub suspension_temperature: f64,
    /// Heat and mass transfer correlation.
    #[serde(default)]
    pub correlation: CorrelationKey,
    /// Exchange every this many gas steps.
    #[serde(default = "d_one")]
    pub exchange_every: usize,
    /// Times (s of statistics time) of the moisture histograms.
    #[serde(default = "d_moisture_times")]
    pub moisture_times: Vec<f64>,
    /// Bins of the moisture histograms.
    #[serde(default = "d_moisture_bins")]
    pub moisture_bins: usize,
    /// Heat transfer coefficient between the gas and the walls
    /// (W/(m2 K)); 0: adiabatic walls (the default).
    #[serde(default)]
    pub wall_coefficient: f64,
    /// Wall temperature (K) for a non-zero `wall_coefficient` (default
    /// the inlet air's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_temperature: Option<f64>,
}

impl Default for HeatSection {
    fn default() -> Self {
        Self {
            enabled: false,
            humidity: d_humidity(),
            nozzle_temperature: None,
            nozzle_humidity: None,
            particle_temperature: None,
            film_thickness: d_film(),
            solids_fraction: 0.0,
            suspension_temperature: d_suspension_temperature(),
            correlation: CorrelationKey::default(),
            exchange_every: 1,
            moisture_times: d_moisture_times(),
            moisture_bins: d_moisture_bins(),
            wall_coefficient: 0.0,
            wall_temperature: None,
        }
    }
}

fn d_humidity() -> f64 {
    0.005
}
fn d_film() -> f64 {
    1.0e-4
}
fn d_suspension_temperature() -> f64 {
    293.15
}
fn d_one() -> usize {
    1
}
fn d_moisture_times() -> Vec<f64> {
    vec![5.0, 10.0, 20.0, 30.0]
}
fn d_moisture_bins() -> usize {
    40
}

/// `[filling]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillingSection {
    /// Top of the region the batch is inserted into at random (m; default:
    /// from the batch volume at 30 % solids over the plate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// The bed counts as settled below this RMS speed (m/s).
    #[serde(default = "d_settle_rms")]
    pub settle_rms: f64,
    /// Settle at least this long (s).
    #[serde(default = "d_settle_min")]
    pub min_time: f64,
    /// And at most this long (s).
    #[serde(default = "d_settle_max")]
    pub max_time: f64,
}

impl Default for FillingSection {
    fn default() -> Self {
        Self {
            height: None,
            settle_rms: d_settle_rms(),
            min_time: d_settle_min(),
            max_time: d_settle_max(),
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Time-series sampling interval (s).
    #[serde(default = "d_series_every")]
    pub every: f64,
    /// VTK files every this many simulated seconds (0: none).
    #[serde(default = "d_vtk_every")]
    pub vtk_every: f64,
    /// PNG plots at the end.
    #[serde(default = "d_true")]
    pub plots: bool,
    /// Bins of the residence-time histogram.
    #[serde(default = "d_bins")]
    pub rtd_bins: usize,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self {
            every: d_series_every(),
            vtk_every: d_vtk_every(),
            plots: true,
            rtd_bins: d_bins(),
        }
    }
}

/// `[restart]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartSection {
    /// Checkpoint every this many simulated seconds (0: only at the end and
    /// on a stop).
    #[serde(default = "d_checkpoint_every")]
    pub every: f64,
}

impl Default for RestartSection {
    fn default() -> Self {
        Self {
            every: d_checkpoint_every(),
        }
    }
}

/// `[limits]`: a run that passes one stops as blown up, keeping its last
/// good checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Largest particle speed (m/s).
    #[serde(default = "d_max_speed")]
    pub max_speed: f64,
    /// Largest share of the particle volume the eps clamp may hold.
    #[serde(default = "d_clamp_share")]
    pub max_clamp_share: f64,
}

impl Default for LimitsSection {
    fn default() -> Self {
        Self {
            max_speed: d_max_speed(),
            max_clamp_share: d_clamp_share(),
        }
    }
}

fn d_seed() -> u64 {
    1
}
fn d_dem_dt() -> f64 {
    2.0e-6
}
fn d_gas_dt() -> f64 {
    2.0e-4
}
fn d_density() -> f64 {
    1500.0
}
fn d_heat_capacity() -> f64 {
    900.0
}
fn d_true() -> bool {
    true
}
fn d_shear() -> f64 {
    1.0e8
}
fn d_poisson() -> f64 {
    0.25
}
fn d_restitution() -> f64 {
    0.8
}
fn d_friction() -> f64 {
    0.1
}
fn d_skin() -> f64 {
    6.0e-4
}
fn d_sort_every() -> u32 {
    20
}
fn d_temperature() -> f64 {
    348.15
}
fn d_pressure() -> f64 {
    101_325.0
}
fn d_eps_min() -> f64 {
    0.3
}
fn d_cell_size() -> [f64; 3] {
    [0.01, 0.01, 0.0075]
}
fn d_substeps() -> u32 {
    8
}
/// 1e-6, a quarter fewer CG iterations than the 1e-8 of the scenes until
/// 2026-12-17 (the full Wurster: 14.9 against 20.0 a gas step). Against
/// 1e-8 it moved the fluidization curve's u_mf by 3e-8 of its value and
/// the coupled packed bed's pressure gradient by at most 8.5e-9 (`granflow
/// verify fluidization-curve packed-bed-coupled`, both ways), the face
/// velocities after five Wurster gas steps by 1.5e-8 of the largest speed,
/// and a 0.1 s window forked from the full Wurster at 5.5 s by less than
/// the next window of the same run (the book's gas and paper-results
/// chapters).
fn d_ptol() -> f64 {
    1e-6
}
fn d_prelax() -> f64 {
    1.0
}
fn d_dtol() -> f64 {
    1e-9
}
fn d_ramp() -> f64 {
    0.05
}
fn d_porosity() -> f64 {
    1.0
}
fn d_nozzle_flow() -> f64 {
    7.0 / 3600.0
}
fn d_exit_area() -> f64 {
    1.0e-5
}
fn d_momentum_length() -> f64 {
    0.02
}
fn d_momentum_radius() -> f64 {
    0.01
}
fn d_angle() -> f64 {
    40f64.to_radians()
}
fn d_spray_length() -> f64 {
    0.05
}
fn d_levels() -> usize {
    10
}
fn d_suspension() -> f64 {
    5.0e-5
}
fn d_sample_every() -> usize {
    10
}
fn d_settle_rms() -> f64 {
    1e-3
}
fn d_settle_min() -> f64 {
    0.05
}
fn d_settle_max() -> f64 {
    0.5
}
fn d_series_every() -> f64 {
    0.005
}
fn d_vtk_every() -> f64 {
    0.05
}
fn d_bins() -> usize {
    60
}
fn d_checkpoint_every() -> f64 {
    0.5
}
fn d_max_speed() -> f64 {
    60.0
}
fn d_clamp_share() -> f64 {
    0.02
}

impl Scene {
    /// Parse a scene from TOML text; `file` names it in errors. Unknown
    /// keys, missing required keys and wrong types are refused with the
    /// key; the values are not checked here ([`Scene::validate`]).
    pub fn parse(text: &str, file: &str) -> Result<Self, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        if scene.scene.name.is_empty() {
            scene.scene.name = scene.scene.kind.name().to_string();
        }
        Ok(scene)
    }

    /// Parse and validate.
    pub fn load(text: &str, file: &str) -> Result<Self, SceneError> {
        let s = Self::parse(text, file)?;
        s.validate()?;
        Ok(s)
    }

    /// Read, parse and validate a scene file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::load(&text, &path.display().to_string())
    }

    /// The scene with every default filled in, as TOML.
    pub fn resolved_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# could not echo the scene: {e}\n"))
    }

    /// The particle diameters and number fractions.
    pub fn sizes(&self) -> Vec<[f64; 2]> {
        match (&self.particles.sizes, self.particles.diameter) {
            (Some(s), _) => s.clone(),
            (None, Some(d)) => vec![[d, 1.0]],
            (None, None) => Vec::new(),
        }
    }

    /// The largest particle diameter (m).
    pub fn max_diameter(&self) -> f64 {
        self.sizes().iter().map(|s| s[0]).fold(0.0, f64::max)
    }

    /// The number-mean particle volume (m3).
    pub fn mean_particle_volume(&self) -> f64 {
        let sizes = self.sizes();
        let total: f64 = sizes.iter().map(|s| s[1]).sum();
        sizes
            .iter()
            .map(|s| s[1] / total * std::f64::consts::PI / 6.0 * s[0].powi(3))
            .sum()
    }

    /// Batch mass (kg).
    pub fn batch_mass(&self) -> f64 {
        self.particles.count as f64 * self.mean_particle_volume() * self.particles.density
    }

    /// DEM steps per gas step.
    pub fn interval(&self) -> usize {
        (self.scene.gas_dt / self.scene.dem_dt).round() as usize
    }

    /// The same scene shortened for a quick check of the whole pipeline
    /// (`granflow run --quick`): the start-up and the statistics run
    /// `seconds` each at most, the filling settles at most 0.1 s, output and
    /// checkpoints fall within it.
    pub fn quick(&self, seconds: f64) -> Self {
        let mut s = self.clone();
        s.scene.startup = s.scene.startup.min(seconds);
        s.scene.duration = s.scene.duration.min(seconds);
        s.filling.max_time = s.filling.max_time.min(0.1);
        s.filling.min_time = s.filling.min_time.min(s.filling.max_time);
        s.output.every = s.output.every.min(seconds / 4.0);
        if s.output.vtk_every > 0.0 {
            s.output.vtk_every = s.output.vtk_every.min(seconds);
        }
        s.restart.every = 0.0;
        s
    }
}
