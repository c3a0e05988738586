//! Heat and mass transfer in the granulator: the liquid film on each
//! particle (the seed paper's Eq. 8-11, `granflow-psychro`'s film model),
//! each particle's temperature and moisture, and the gas temperature and
//! humidity as two transported scalars of `granflow-gas`.
//!
//! # Model
//! - Gas: `theta = T - T_0` (K, `T_0 = 273.15 K`) and the moisture content
//!   `Y` (kg vapour per kg gas) are transported with the gas; the plate
//!   brings `heat.humidity` at `gas.temperature`, the nozzle its own air.
//!   The gas enthalpy per kg is `c_h theta + h_0 Y` with a constant humid
//!   heat `c_h` (moist air at the inlet state) and `h_0 = h_fg(T_0)`; the
//!   gas density of the flow and the balances is constant (the
//!   projection's, dry air at `gas.temperature`), while the drag law sees
//!   each cell's own moist-air density and viscosity
//!   ([`Heat::drag_properties`], given to the coupling every interval).
//!   The walls are adiabatic, or with `heat.wall_coefficient` exchange
//!   `h A (T_w - T)` with the gas of the cells beside them (blocked cells,
//!   thin walls, wall sides of the mesh).
//! - Particles: each carries a film (the psychro crate's [`WetParticle`]);
//!   suspension deposited by the spray zone (Eq. 6-7) feeds it (water to
//!   the film, solids to the particle, what a covered particle cannot take
//!   is refused and leaves), and a covered particle refuses further
//!   liquid in the level model, which passes it on to the next level.
//! - Exchange, every `heat.exchange_every` gas steps: the gas temperature
//!   and humidity at each particle (its cells, with the weights of its
//!   eps and drag), the transfer coefficients from the interstitial slip
//!   and the gas properties at that temperature and humidity
//!   (Ranz-Marshall by default), one film step (Eq. 8-11, implicit and
//!   conservative); the sensible heat and the vapour (with its enthalpy)
//!   go back to the same cells as sources of the next gas steps.
//!
//! # Balances
//! The film step conserves the particle's water and enthalpy to rounding,
//! the gas transport conserves `sum eps phi V` with its budget
//! ([`granflow_gas::ScalarBudget`]) to rounding, and the sources are what
//! the particles gave; so the water and energy balances of
//! [`Heat::water_balance`] and [`Heat::energy_balance`] close to rounding
//! within this model. What the model leaves out: the density's and humid
//! heat's change with temperature and humidity (75 C to 40 C is 11 % in
//! density; `Y` rising by 0.01 changes `c_h` by 1.9 %), heat conducted
//! through the walls (only a coefficient to a wall temperature).

mod balance;
mod persist;
pub mod records;
mod wall_faces;

use wall_faces::wall_faces;

use granflow_coupling::CellProperties;
use granflow_gas::{Gas, ScalarBudget};
use granflow_psychro::film::{self, FilmParams, GasSources, Surroundings, Suspension, T_REF};
use granflow_psychro::{
    GasProperties, NusseltCorrelation, Psychrometrics, SaturationCurve, TransferCoefficients,
    WetParticle, properties,
};
use rayon::prelude::*;

use crate::error::SceneError;
use crate::scene::Scene;
pub use balance::Balance;
pub use records::{HeatRow, Records};

/// Walls exchanging heat: `(theta_wall, coefficient, [(cell, wall area)])`.
type WallExchange = (f64, f64, Vec<(u32, f64)>);

/// Names of the gas scalars.
pub const TEMPERATURE: &str = "temperature (T - 273.15 K)";
/// The moisture content's.
pub const HUMIDITY: &str = "moisture content (kg/kg)";

/// Cumulative exchange totals since the gas started (kg, J).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeatTotals {
    /// Suspension handed to the films (kg).
    pub suspension_taken: f64,
    /// Water into films (kg).
    pub water_to_films: f64,
    /// Suspension refused by covered films (kg).
    pub refused: f64,
    /// Evaporated from the films (kg).
    pub evaporated: f64,
    /// Enthalpy the deposited suspension brought (J).
    pub deposited_enthalpy: f64,
    /// Enthalpy the particles gave the gas: sensible heat plus vapour (J).
    pub to_gas: f64,
    /// Heat the walls gave the gas (J; negative: the walls took it).
    pub wall_heat: f64,
    /// The gas budget of `Y` (kg: rho times the scalar budget).
    pub vapour: [f64; 3],
    /// The gas budget of `theta` (J: rho c_h times it).
    pub sensible: [f64; 3],
    /// Water in the films when the gas started (kg).
    pub films_0: f64,
    /// Enthalpy of particles and films then (J).
    pub particles_0: f64,
    /// Vapour in the gas then (kg).
    pub vapour_0: f64,
    /// Gas enthalpy then (J).
    pub gas_0: f64,
}

/// The rates of the last exchange.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeatRates {
    /// Evaporation (kg/s).
    pub evaporation: f64,
    /// Sensible heat from the gas to the particles (W).
    pub heat_to_particles: f64,
    /// Transfer coefficients clamped to the correlation's gas-fraction
    /// range (0.2 to 1) in the last exchange.
    pub clamped: usize,
}

/// The heat and moisture state of a run.
#[derive(Debug, Clone)]
pub struct Heat {
    /// Film parameters.
    pub film: FilmParams,
    /// The correlation.
    pub correlation: NusseltCorrelation,
    /// Each particle with its film, by id: for a coarse-grained scene one
    /// real particle of each parcel (its real diameter and dry mass), which
    /// stands for all `multiplicity` of them.
    pub particles: Vec<WetParticle>,
    /// Real particles per entry of `particles` (`k^3`; 1 for real
    /// particles): the films' exchanges with the gas and the totals count
    /// each film this many times.
    pub multiplicity: f64,
    /// Suspension already handed to each film (kg), by id.
    pub taken: Vec<f64>,
    /// Totals.
    pub totals: HeatTotals,
    /// The last exchange.
    pub last: HeatRates,
    /// What is recorded for the outputs.
    pub records: Records,
    /// Gas properties at the inlet state (the scalars' diffusivities; the
    /// transfer coefficients take the local state's).
    pub gas: GasProperties,
    /// Gas density of the balances (kg/m3).
    pub density: f64,
    /// Humid heat `c_h` (J/(kg K)).
    pub humid_heat: f64,
    /// Latent heat at `T_0` (J/kg).
    pub h0: f64,
    suspension: (f64, f64),
    pressure: f64,
    curve: SaturationCurve,
    inlet: (f64, f64),
    nozzle: (f64, f64),
    indices: Option<(usize, usize)>,
    exchanges: u64,
    at: Vec<(f64, f64, f64, f64)>,
    out: Vec<(GasSources, bool)>,
    next: Vec<WetParticle>,
    source_t: Vec<f64>,
    source_y: Vec<f64>,
    /// `(theta_wall, coefficient, [(cell, wall area)])`, with wall heat.
    wall: Option<WallExchange>,
}

impl Heat {
    /// The heat state of a scene's batch (`dry_masses` and `diameters` by
    /// id), every particle dry at `heat.particle_temperature`; `None` for a
    /// scene without heat.
    pub fn new(
        scene: &Scene,
        diameters: &[f64],
        dry_masses: &[f64],
        gas_density: f64,
    ) -> Result<Option<Self>, SceneError> {
        let h = &scene.heat;
        if !h.enabled {
            return Ok(None);
        }
        let e = |e| SceneError::physics("heat", e);
        let t_in = scene.gas.temperature;
        let y_in = h.humidity;
        let tp = h.particle_temperature.unwrap_or(t_in);
        let mut film = FilmParams::paper();
        film.film_thickness = h.film_thickness;
        film.film_particle_conductance = 2.0 * 0.63 / h.film_thickness;
        film.solid_heat_capacity = scene.particles.heat_capacity;
        film.validate().map_err(e)?;
        let particles = diameters
            .iter()
            .zip(dry_masses)
            .map(|(&d, &m)| WetParticle::dry(d, m, tp))
            .collect::<Result<Vec<_>, _>>()
            .map_err(e)?;
        let p = scene.gas.pressure;
        let gas = GasProperties {
            density: gas_density,
            viscosity: properties::moist_air_viscosity(t_in, y_in).map_err(e)?,
            conductivity: properties::moist_air_conductivity(t_in, y_in).map_err(e)?,
            heat_capacity: properties::moist_air_cp(t_in, y_in).map_err(e)?,
            diffusivity: properties::vapour_diffusivity(t_in, p).map_err(e)?,
        };
        let air = Psychrometrics::new(p).map_err(e)?;
        let n = particles.len();
        Ok(Some(Self {
            film,
            correlation: h.correlation.correlation(),
            particles,
            multiplicity: scene.parcel_multiplicity(),
            taken: vec![0.0; n],
            totals: HeatTotals::default(),
            last: HeatRates::default(),
            records: Records::default(),
            humid_heat: gas.heat_capacity,
            gas,
            density: gas_density,
            h0: properties::latent_heat_unchecked(T_REF),
            suspension: (h.solids_fraction, h.suspension_temperature),
            pressure: p,
            curve: air.curve(),
            inlet: (t_in, y_in),
            nozzle: (
                h.nozzle_temperature.unwrap_or(t_in),
                h.nozzle_humidity.unwrap_or(y_in),
            ),
            indices: None,
            exchanges: 0,
            at: Vec::new(),
            out: Vec::new(),
            next: Vec::new(),
            source_t: Vec::new(),
            source_y: Vec::new(),
            wall: (h.wall_coefficient > 0.0).then(|| {
                (
                    h.wall_temperature.unwrap_or(t_in) - T_REF,
                    h.wall_coefficient,
                    Vec::new(),
                )
            }),
        }))
    }

    /// Add the temperature and humidity scalars to a new gas (uniform at
    /// the inlet state) and the inlet and nozzle values.
    pub fn install(&mut self, gas: &mut Gas) {
        let (t, y) = self.inlet;
        let a = self.gas.conductivity / (self.gas.density * self.gas.heat_capacity);
        let kt = gas.add_scalar(TEMPERATURE, t - T_REF, a, t - T_REF);
        let ky = gas.add_scalar(HUMIDITY, y, self.gas.diffusivity, y);
        gas.scalars[kt].volume_value = Some(self.nozzle.0 - T_REF);
        gas.scalars[ky].volume_value = Some(self.nozzle.1);
        self.indices = Some((kt, ky));
        if let Some((_, _, faces)) = &mut self.wall {
            *faces = wall_faces(gas);
        }
    }

    /// The scalar indices (temperature, humidity) once installed.
    pub fn indices(&self) -> Option<(usize, usize)> {
        self.indices
    }

    /// Record the starting contents (when the gas starts).
    pub fn start(&mut self, gas: &Gas) {
        self.totals.films_0 = self.film_water();
        self.totals.particles_0 = self.particle_enthalpy();
        self.totals.vapour_0 = self.gas_vapour(gas);
        self.totals.gas_0 = self.gas_enthalpy(gas);
    }

    /// The gas density and viscosity of every interior cell at its own
    /// temperature and humidity (ideal moist air; the moist-air viscosity
    /// of the transfer coefficients), for the drag law; the other cells
    /// (ghosts) keep `fallback` (the gas configuration's density and
    /// viscosity).
    pub fn drag_properties(
        &self,
        gas: &Gas,
        fallback: (f64, f64),
    ) -> Result<CellProperties, SceneError> {
        let len = gas.mesh().len();
        let mut out = CellProperties {
            density: vec![fallback.0; len],
            viscosity: vec![fallback.1; len],
        };
        let Some((kt, ky)) = self.indices else {
            return Ok(out);
        };
        let air = Psychrometrics::with_curve(self.pressure, self.curve)
            .map_err(|e| SceneError::physics("heat", e))?;
        let (th, y) = (&gas.scalars[kt].values, &gas.scalars[ky].values);
        let values = gas
            .cells()
            .par_iter()
            .map(|&c| {
                let (t, w) = (th[c] + T_REF, y[c].max(0.0));
                let props = || -> Result<(f64, f64), granflow_psychro::PsychroError> {
                    Ok((air.density(t, w)?, properties::moist_air_viscosity(t, w)?))
                };
                props().map_err(|e| {
                    SceneError::physics(
                        "gas properties for the drag",
                        format!("cell {c} at {t:.2} K, Y {w:.5}: {e}"),
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (&c, (rho, mu)) in gas.cells().iter().zip(values) {
            out.density[c] = rho;
            out.viscosity[c] = mu;
        }
        Ok(out)
    }

    /// Whether an exchange falls after gas step `step` (counted from 1).
    pub fn exchange_due(&self, step: u64) -> bool {
        step.is_multiple_of(self.exchange_every())
    }

    fn exchange_every(&self) -> u64 {
        self.records.exchange_every.max(1)
    }

    /// Whether particle `id`'s film covers it whole (it refuses liquid).
    pub fn covered(&self, id: usize) -> bool {
        let p = &self.particles[id];
        p.film_mass >= p.full_cover_mass(&self.film) * (1.0 - 1e-12)
    }

    /// Hand the suspension deposited since the last exchange to the films
    /// (`deposited` by id, cumulative).
    pub fn feed_films(&mut self, deposited: &[f64]) -> Result<(), SceneError> {
        let (x, ts) = self.suspension;
        let k3 = self.multiplicity;
        for (id, p) in self.particles.iter_mut().enumerate() {
            // A parcel's deposit is its real particles' together; each
            // film takes its share (exact at k = 1: x / 1 = x).
            let m = (deposited[id] - self.taken[id]) / k3;
            if m <= 0.0 {
                continue;
            }
            let d = film::deposit(
                p,
                &self.film,
                &Suspension {
                    mass: m,
                    solids_fraction: x,
                    temperature: ts,
                },
            )
            .map_err(|e| {
                SceneError::physics("deposition on a film", format!("particle {id}: {e}"))
            })?;
            self.taken[id] = deposited[id];
            self.totals.suspension_taken += m * k3;
            self.totals.water_to_films += d.water * k3;
            self.totals.refused += d.returned_mass * k3;
            self.totals.deposited_enthalpy += (d.offered_enthalpy - d.returned_enthalpy) * k3;
        }
        Ok(())
    }

    /// One exchange of `dt` seconds: every particle's film against the gas
    /// at its cells; the sources for the gas's next steps into this
    /// state's buffers ([`Heat::apply_sources`] sets them on the gas).
    /// `cells(i)` gives particle `i`'s (memory order) cells and weights,
    /// `state(i)` its id, gas fraction and slip speed. A film step that
    /// fails leaves that particle as it was and names it.
    pub fn exchange<'a>(
        &mut self,
        gas: &Gas,
        n: usize,
        cells: impl Fn(usize) -> &'a [(u32, f64)],
        state: impl Fn(usize) -> (usize, f64, f64),
        dt: f64,
    ) -> Result<(), SceneError> {
        let Some((kt, ky)) = self.indices else {
            return Ok(());
        };
        // The gas at each particle, by id.
        let np = self.particles.len();
        self.at.resize(np, (0.0, 0.0, 0.0, 0.0));
        {
            let (th, y) = (&gas.scalars[kt].values, &gas.scalars[ky].values);
            for i in 0..n {
                let (id, eps, slip) = state(i);
                let (mut t, mut w) = (0.0, 0.0);
                for &(c, f) in cells(i) {
                    t += f * th[c as usize];
                    w += f * y[c as usize];
                }
                self.at[id] = (t + T_REF, w.max(0.0), eps, slip);
            }
        }
        let (corr, fp) = (self.correlation, self.film);
        let (p, curve) = (self.pressure, self.curve);
        let air =
            Psychrometrics::with_curve(p, curve).map_err(|e| SceneError::physics("heat", e))?;
        self.out.resize(np, (GasSources::default(), false));
        // Every film steps in a copy; the films are written only when all
        // steps succeeded (a failed step leaves the whole bed as it was).
        self.next.clear();
        self.next.extend_from_slice(&self.particles);
        self.next
            .par_iter_mut()
            .zip(self.at.par_iter())
            .zip(self.out.par_iter_mut())
            .enumerate()
            .try_for_each(|(id, ((next, &(ta, ya, eps, slip)), out))| {
                let clamped = !(0.2..=1.0).contains(&eps);
                // The gas's properties at the particle's own temperature and
                // humidity (ideal gas; moist-air viscosity, conductivity and
                // heat capacity; vapour diffusivity).
                let local = || -> Result<GasProperties, granflow_psychro::PsychroError> {
                    Ok(GasProperties {
                        density: air.density(ta, ya)?,
                        viscosity: properties::moist_air_viscosity(ta, ya)?,
                        conductivity: properties::moist_air_conductivity(ta, ya)?,
                        heat_capacity: properties::moist_air_cp(ta, ya)?,
                        diffusivity: properties::vapour_diffusivity(ta, p)?,
                    })
                };
                let props = local().map_err(|e| {
                    SceneError::physics(
                        "gas properties at a particle",
                        format!("particle {id} in gas at {ta:.2} K, Y {ya:.5}: {e}"),
                    )
                })?;
                let c = TransferCoefficients::new(
                    corr,
                    &props,
                    next.diameter,
                    slip,
                    eps.clamp(0.2, 1.0),
                )
                .map_err(|e| {
                    SceneError::physics("transfer coefficients", format!("particle {id}: {e}"))
                })?;
                let s = Surroundings {
                    temperature: ta,
                    humidity_ratio: ya,
                    pressure: p,
                    alpha: c.alpha,
                    beta_mass: c.beta_mass,
                    curve,
                };
                let src = film::dry(next, &fp, &s, dt).map_err(|e| {
                    SceneError::physics(
                        "film step",
                        format!(
                            "particle {id} in gas at {ta:.2} K, Y {ya:.5} (the step is not written): {e}"
                        ),
                    )
                })?;
                *out = (src, clamped);
                Ok::<(), SceneError>(())
            })?;
        std::mem::swap(&mut self.particles, &mut self.next);
        // Sources per unit volume and second for the next gas steps.
        let len = gas.mesh().len();
        let rate = 1.0 / (gas.mesh().cell_volume() * dt);
        let (rho, ch, h0) = (self.density, self.humid_heat, self.h0);
        for b in [&mut self.source_t, &mut self.source_y] {
            b.clear();
            b.resize(len, 0.0);
        }
        let (mut evap, mut sensible, mut clamped, mut to_gas) = (0.0, 0.0, 0, 0.0);
        let k3 = self.multiplicity;
        for i in 0..n {
            let (id, _, _) = state(i);
            let (s, cl) = self.out[id];
            // The film stands for k^3 real particles (exact at k = 1).
            let s = GasSources {
                vapour_mass: s.vapour_mass * k3,
                vapour_enthalpy: s.vapour_enthalpy * k3,
                sensible_heat: s.sensible_heat * k3,
            };
            clamped += usize::from(cl);
            let energy = s.sensible_heat + s.vapour_enthalpy;
            evap += s.vapour_mass;
            sensible += s.sensible_heat;
            to_gas += energy;
            let st = (energy - s.vapour_mass * h0) / (rho * ch) * rate;
            let sy = s.vapour_mass / rho * rate;
            for &(c, f) in cells(i) {
                self.source_t[c as usize] += f * st;
                self.source_y[c as usize] += f * sy;
            }
        }
        // Heat from the walls, explicit over the interval (h A dt / (rho c
        // eps V) is ~1e-6 for a gas step: far from any stability limit).
        if let Some((tw, hw, faces)) = &self.wall {
            let th = &gas.scalars[kt].values;
            let mut q = 0.0;
            for &(c, area) in faces {
                let heat = hw * area * (tw - th[c as usize]) * dt;
                q += heat;
                self.source_t[c as usize] += heat / (rho * ch) * rate;
            }
            self.totals.wall_heat += q;
        }
        self.totals.evaporated += evap;
        self.totals.to_gas += to_gas;
        self.last = HeatRates {
            evaporation: evap / dt,
            heat_to_particles: -sensible / dt,
            clamped,
        };
        self.exchanges += 1;
        Ok(())
    }

    /// Set the last exchange's sources on the gas.
    pub fn apply_sources(&self, gas: &mut Gas) {
        if let Some((kt, ky)) = self.indices
            && self.source_t.len() == gas.mesh().len()
            && self.source_y.len() == gas.mesh().len()
        {
            gas.scalars[kt].source.copy_from_slice(&self.source_t);
            gas.scalars[ky].source.copy_from_slice(&self.source_y);
        }
    }

    /// Take the gas step's scalar budgets into the totals (after every
    /// gas step), and clear them: each step's budget is added once, as it
    /// is (not as the difference of two growing cumulative sums, which
    /// would lose digits as the run goes on), and a run continued from a
    /// checkpoint, whose gas starts its budgets at zero, adds the same
    /// numbers as one that was not stopped.
    pub fn after_gas_step(&mut self, gas: &mut Gas) {
        let Some((kt, ky)) = self.indices else {
            return;
        };
        let parts = |b: ScalarBudget| [b.boundary, b.source, b.volume];
        let (dt, dy) = (parts(gas.scalars[kt].budget), parts(gas.scalars[ky].budget));
        for k in 0..3 {
            self.totals.sensible[k] += self.density * self.humid_heat * dt[k];
            self.totals.vapour[k] += self.density * dy[k];
        }
        gas.scalars[kt].budget = ScalarBudget::default();
        gas.scalars[ky].budget = ScalarBudget::default();
    }

    /// The scene's exchange interval in gas steps.
    pub fn set_exchange_every(&mut self, k: usize) {
        self.records.exchange_every = k as u64;
    }

    /// Exchanges done.
    pub fn exchanges(&self) -> u64 {
        self.exchanges
    }

    /// Restore the counters of a checkpoint.
    pub fn set_exchanges(&mut self, k: u64) {
        self.exchanges = k;
    }
}
