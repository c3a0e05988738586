//! The physics tables of a scene: `[particles]`, `[material]`, `[contact]`,
//! `[gas]` and `[heat]`, each with its defaults (the seed paper's Table 1).

use serde::{Deserialize, Serialize};

use super::*;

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
    /// Coarse-graining factor `k` (>= 1): the run moves `count / k^3`
    /// parcels of diameter `k d`, each standing for `k^3` of the particles
    /// above (the count, diameters and density name the real particles).
    #[serde(default = "d_grain", skip_serializing_if = "is_real_grain")]
    pub coarse_grain: f64,
}

fn d_grain() -> f64 {
    1.0
}

fn is_real_grain(k: &f64) -> bool {
    *k == 1.0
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
    /// The sphere a particle's volume is divided over, in its radii (1:
    /// the particle itself; `divided` only). For parcels: see the
    /// coarse-graining chapter.
    #[serde(default = "d_spread", skip_serializing_if = "is_unit_spread")]
    pub void_fraction_spread: f64,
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
            void_fraction_spread: d_spread(),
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

fn d_density() -> f64 {
    1500.0
}

fn d_heat_capacity() -> f64 {
    900.0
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

fn d_spread() -> f64 {
    1.0
}

fn is_unit_spread(s: &f64) -> bool {
    *s == 1.0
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

/// 1e-6, a quarter fewer CG iterations than 1e-8 (the full Wurster: 14.9
/// against 20.0 a gas step). Against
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
