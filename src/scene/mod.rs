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
//! nozzle), `spray`, `filling`, `output`, `restart`, `limits`, and the
//! parts `[[walls]]`, `[[nozzle]]`, `[[tube]]`, `[[zone]]` (see
//! [`parts`](Scene::parts)). Defaults are the seed paper's (Table 1,
//! `../shared/reference/paper-parameters.toml`).

mod apparatus;
mod binder;
mod derived;
mod keys;
mod parts;
mod physics;
mod sections;
mod validate;
mod validate_apparatus;
mod validate_coarse;
mod validate_heat;
mod validate_parts;

pub use apparatus::*;
pub use binder::*;
pub use keys::*;
pub use parts::*;
pub use physics::*;
pub use sections::*;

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
    /// The films' liquid as a binder: wet contacts, bonds (`[binder]`;
    /// absent: dry contacts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub binder: Option<BinderSection>,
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
    /// Wall parts: STL files or primitives (`[[walls]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<WallPart>,
    /// Nozzles beside the preset's (`[[nozzle]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub nozzle: Vec<NozzlePart>,
    /// Draft tubes beside the preset's (`[[tube]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tube: Vec<TubePart>,
    /// Spray zones and probes beside the preset's (`[[zone]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub zone: Vec<ZonePart>,
    /// The folder of the scene file (STL paths are relative to it).
    #[serde(skip)]
    pub base_dir: Option<std::path::PathBuf>,
}

/// The dotted key whose value stands at byte `offset` of a scene's text:
/// the last `[table]` or `[[table]]` header before it and the key on its
/// line (`None` where the line holds no `key =`). The parser's own message
/// names only the line; a scene's keys repeat across tables (`velocity`,
/// `temperature`).
fn key_at(text: &str, offset: usize) -> Option<String> {
    let before = text.get(..offset.min(text.len()))?;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = &text[line_start..];
    let line = line.split('\n').next().unwrap_or("");
    let (leaf, _) = line.split_once('=')?;
    let leaf = leaf.trim().trim_matches('"');
    if leaf.is_empty() || leaf.starts_with('[') {
        return None;
    }
    let table = before[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{leaf}"),
        _ => leaf.to_string(),
    })
}

impl Scene {
    /// Parse a scene from TOML text; `file` names it in errors. Unknown
    /// keys, missing required keys and wrong types are refused with the
    /// key; the values are not checked here ([`Scene::validate`]).
    pub fn parse(text: &str, file: &str) -> Result<Self, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: file.to_string(),
            message: match e.span().and_then(|s| key_at(text, s.start)) {
                Some(key) => format!("key {key}: {e}"),
                None => e.to_string(),
            },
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
        let mut s = Self::parse(&text, &path.display().to_string())?;
        s.base_dir = path.parent().map(|d| d.to_path_buf());
        s.validate()?;
        Ok(s)
    }

    /// The scene with every default filled in, as TOML; a scene with parts
    /// beside its preset's ends with them listed as comments.
    pub fn resolved_toml(&self) -> String {
        let mut t =
            toml::to_string(self).unwrap_or_else(|e| format!("# could not echo the scene: {e}\n"));
        if self.has_listed_parts() || self.scene.kind == Kind::Custom {
            t.push_str(&self.parts_comment());
        }
        t
    }

    /// Whether the scene lists parts of its own (`[[walls]]`, `[[nozzle]]`,
    /// `[[tube]]`, `[[zone]]`).
    pub fn has_listed_parts(&self) -> bool {
        !(self.walls.is_empty()
            && self.nozzle.is_empty()
            && self.tube.is_empty()
            && self.zone.is_empty())
    }

    /// The real particles' diameters and number fractions, as the scene
    /// names them.
    pub fn real_sizes(&self) -> Vec<[f64; 2]> {
        match (&self.particles.sizes, self.particles.diameter) {
            (Some(s), _) => s.clone(),
            (None, Some(d)) => vec![[d, 1.0]],
            (None, None) => Vec::new(),
        }
    }

    /// The coarse-graining factor `k` (1: the real particles).
    pub fn coarse_grain(&self) -> f64 {
        self.particles.coarse_grain
    }

    /// How many real particles a parcel stands for, `k^3`.
    pub fn parcel_multiplicity(&self) -> f64 {
        self.coarse_grain().powi(3)
    }

    /// The diameters and number fractions of what the DEM moves: the
    /// parcels, `k` times the real diameters (the real ones at `k = 1`).
    pub fn sizes(&self) -> Vec<[f64; 2]> {
        let k = self.coarse_grain();
        self.real_sizes()
            .into_iter()
            .map(|[d, f]| [k * d, f])
            .collect()
    }

    /// The number of parcels the DEM moves: the real count over `k^3`,
    /// rounded, at least one (the real count at `k = 1`).
    pub fn parcel_count(&self) -> usize {
        if self.coarse_grain() == 1.0 {
            return self.particles.count;
        }
        ((self.particles.count as f64 / self.parcel_multiplicity()).round() as usize).max(1)
    }

    /// The largest diameter the DEM moves (m): a parcel's.
    pub fn max_diameter(&self) -> f64 {
        self.sizes().iter().map(|s| s[0]).fold(0.0, f64::max)
    }

    /// The number-mean volume of what the DEM moves (m3): a parcel's.
    pub fn mean_particle_volume(&self) -> f64 {
        let sizes = self.sizes();
        let total: f64 = sizes.iter().map(|s| s[1]).sum();
        sizes
            .iter()
            .map(|s| s[1] / total * std::f64::consts::PI / 6.0 * s[0].powi(3))
            .sum()
    }

    /// Batch mass (kg): the parcels' (the real batch's, to the rounding of
    /// the parcel count).
    pub fn batch_mass(&self) -> f64 {
        self.parcel_count() as f64 * self.mean_particle_volume() * self.particles.density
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
