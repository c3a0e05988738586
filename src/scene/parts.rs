//! The named parts of a scene: `[[walls]]` (STL files or analytic
//! primitives), `[[nozzle]]`, `[[tube]]` and `[[zone]]`, any number of
//! each, and [`Scene::parts`], which expands a preset (`scene.kind =
//! "wurster"` or `"top-spray"`: the `[apparatus]` nozzle, draft tube and
//! `[spray]` zone) into the same parts and appends the listed ones.
//!
//! Conventions: positions in the apparatus frame (the plate is z = 0, the
//! chamber's axis is the z axis), directions any non-zero vector
//! (normalised), angles full angles in rad, an STL's path relative to the
//! scene file's folder and its coordinates in `units`.

use serde::{Deserialize, Serialize};

use super::*;

/// Length units of an STL file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LengthUnit {
    /// Metres.
    #[default]
    M,
    /// Centimetres.
    Cm,
    /// Millimetres (what most CAD programs write).
    Mm,
    /// Inches.
    In,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn metres(&self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 0.01,
            LengthUnit::Mm => 0.001,
            LengthUnit::In => 0.0254,
        }
    }
}

/// What a wall part is to the apparatus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallRole {
    /// A solid body inside the chamber (a tube wall, a rotor, a baffle of
    /// some thickness): an STL must be closed with its normals pointing
    /// out; the gas cells inside it are blocked.
    #[default]
    Insert,
    /// The vessel's own wall, around the gas and the particles: its normals
    /// point into the vessel (it may be open at the plate and the top,
    /// which the apparatus closes); the gas cells outside it are blocked.
    Vessel,
    /// A surface without volume (a sheet): particles bounce off it, the gas
    /// does not see it.
    Surface,
}

/// An analytic primitive of `granflow-walls` as a wall part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PrimitiveKey {
    /// A cylindrical shell (`radius`, `length`, `side`).
    Cylinder,
    /// A cone-frustum shell (`radius` at the origin, `top_radius` at
    /// `length` along the axis, `side`).
    Frustum,
    /// A tube of finite wall (`inner_radius`, `outer_radius`, `length`),
    /// rounded rims.
    Tube,
    /// A thin disk (`radius`).
    Disk,
    /// A thin annulus (`inner_radius`, `outer_radius`).
    Annulus,
}

/// Which side of a shell the particles are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShellSide {
    /// Inside (a vessel's wall).
    #[default]
    Inside,
    /// Outside (a post, a nozzle body).
    Outside,
}

/// One `[[walls]]`: an STL file or a primitive, placed by a transform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallPart {
    /// A name for the outputs and the messages.
    pub name: String,
    /// An STL file (ASCII or binary), relative to the scene file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stl: Option<String>,
    /// The STL's length unit.
    #[serde(default)]
    pub units: LengthUnit,
    /// Or an analytic primitive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primitive: Option<PrimitiveKey>,
    /// The primitive's origin (m): its base on its axis.
    #[serde(default)]
    pub origin: [f64; 3],
    /// The primitive's axis.
    #[serde(default = "d_axis")]
    pub axis: [f64; 3],
    /// Radius (m; cylinder, frustum at the origin, disk).
    #[serde(default)]
    pub radius: f64,
    /// Radius at the far end (m; frustum).
    #[serde(default)]
    pub top_radius: f64,
    /// Inner radius (m; tube, annulus).
    #[serde(default)]
    pub inner_radius: f64,
    /// Outer radius (m; tube, annulus).
    #[serde(default)]
    pub outer_radius: f64,
    /// Length along the axis (m; cylinder, frustum, tube).
    #[serde(default)]
    pub length: f64,
    /// The particles' side of a shell (cylinder, frustum).
    #[serde(default)]
    pub side: ShellSide,
    /// What the part is (insert, vessel, surface).
    #[serde(default)]
    pub role: WallRole,
    /// Whether its solid blocks gas cells (inserts and vessels).
    #[serde(default = "d_true")]
    pub blocks_gas: bool,
    /// Turn the STL's triangles over (a file whose normals point the other
    /// way than the role asks).
    #[serde(default)]
    pub flip: bool,
    /// Scale applied first (after the units).
    #[serde(default = "d_scale")]
    pub scale: f64,
    /// Rotation (rad) about the fixed x, then y, then z axis, applied
    /// after the scale.
    #[serde(default)]
    pub rotate: [f64; 3],
    /// Translation (m), applied last.
    #[serde(default)]
    pub translate: [f64; 3],
}

/// One `[[nozzle]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NozzlePart {
    /// A name the zones refer to.
    pub name: String,
    /// The tip (m).
    pub tip: [f64; 3],
    /// The spray direction (any non-zero vector).
    pub direction: [f64; 3],
    /// Atomizing gas flow (m3/s, operating conditions).
    #[serde(default = "d_nozzle_flow")]
    pub flow_rate: f64,
    /// Exit area of the atomizing gas (m2).
    #[serde(default = "d_exit_area")]
    pub exit_area: f64,
    /// Length along the direction over which the jet's momentum enters the
    /// gas (m).
    #[serde(default = "d_momentum_length")]
    pub momentum_length: f64,
    /// Radius about the jet's axis of the cells its momentum enters (m).
    #[serde(default = "d_momentum_radius")]
    pub momentum_radius: f64,
    /// Suspension it sprays (kg/s), into its deposit zone.
    #[serde(default)]
    pub suspension_rate: f64,
    /// Diameter of a body standing on the plate under the tip (m; a
    /// nozzle spraying straight up only; 0: none).
    #[serde(default)]
    pub body_diameter: f64,
}

/// One `[[tube]]`: a vertical draft tube over the plate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubePart {
    /// A name for the outputs.
    pub name: String,
    /// Its axis's position on the plate, `[x, y]` (m).
    #[serde(default)]
    pub centre: [f64; 2],
    /// Bore (m).
    pub inner_diameter: f64,
    /// Wall thickness (m).
    pub wall_thickness: f64,
    /// Length (m).
    pub length: f64,
    /// Gap between the plate and the lower rim (m).
    pub gap: f64,
    /// Whether the part adds the tube's wall (false: a `[[walls]]` part,
    /// an STL say, is the wall, and this part tracks the bore).
    #[serde(default = "d_true")]
    pub walls: bool,
}

/// One `[[zone]]`: a spray zone that deposits, or a probe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZonePart {
    /// A name for the outputs.
    pub name: String,
    /// The nozzle whose tip and direction it hangs from (default: the
    /// scene's first nozzle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nozzle: Option<String>,
    /// Shape.
    #[serde(default)]
    pub shape: ZoneShapeKey,
    /// Full (outer) cone angle (rad).
    #[serde(default = "d_angle")]
    pub angle: f64,
    /// Inner full angle of a hollow cone (rad).
    #[serde(default)]
    pub inner_angle: f64,
    /// Radius of a cylinder (m).
    #[serde(default)]
    pub radius: f64,
    /// Axial length from the tip (m).
    #[serde(default = "d_spray_length")]
    pub length: f64,
    /// Whether the level model gives it its nozzle's suspension (false: a
    /// probe that records residence, passes and the RTD only).
    #[serde(default)]
    pub deposit: bool,
    /// Deposition levels (Eq. 6-7; default `spray.levels`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub levels: Option<usize>,
}

fn d_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

fn d_scale() -> f64 {
    1.0
}

/// A nozzle, preset or listed, in one form.
#[derive(Debug, Clone, PartialEq)]
pub struct NozzleSpec {
    /// The key its values sit under (`apparatus.nozzle`, `nozzle[2]`).
    pub key: String,
    /// Its name.
    pub name: String,
    /// Tip (m).
    pub tip: [f64; 3],
    /// Direction (as given).
    pub direction: [f64; 3],
    /// Atomizing flow (m3/s).
    pub flow_rate: f64,
    /// Exit area (m2).
    pub exit_area: f64,
    /// Momentum length (m).
    pub momentum_length: f64,
    /// Momentum radius (m).
    pub momentum_radius: f64,
    /// Suspension (kg/s).
    pub suspension_rate: f64,
    /// Body diameter (m).
    pub body_diameter: f64,
}

impl NozzleSpec {
    /// `flow_rate / exit_area` (m/s).
    pub fn exit_velocity(&self) -> f64 {
        self.flow_rate / self.exit_area
    }
}

/// A draft tube, preset or listed.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeSpec {
    /// The key its values sit under.
    pub key: String,
    /// Its name.
    pub name: String,
    /// Axis position `[x, y]` (m).
    pub centre: [f64; 2],
    /// Bore (m).
    pub inner_diameter: f64,
    /// Wall (m).
    pub wall_thickness: f64,
    /// Length (m).
    pub length: f64,
    /// Gap (m).
    pub gap: f64,
    /// Whether its wall is built from these values.
    pub walls: bool,
}

/// A spray zone or probe, preset or listed.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneSpec {
    /// The key its values sit under.
    pub key: String,
    /// Its name.
    pub name: String,
    /// Index of its nozzle in [`Parts::nozzles`].
    pub nozzle: usize,
    /// Shape.
    pub shape: ZoneShapeKey,
    /// Full angle (rad).
    pub angle: f64,
    /// Inner full angle (rad).
    pub inner_angle: f64,
    /// Cylinder radius (m).
    pub radius: f64,
    /// Length (m).
    pub length: f64,
    /// Deposits (true) or probes (false).
    pub deposit: bool,
    /// Levels.
    pub levels: usize,
}

/// Every nozzle, tube and zone of a scene: the preset's first, then the
/// listed ones, in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parts {
    /// Nozzles.
    pub nozzles: Vec<NozzleSpec>,
    /// Draft tubes.
    pub tubes: Vec<TubeSpec>,
    /// Spray zones and probes.
    pub zones: Vec<ZoneSpec>,
}

impl Scene {
    /// The scene's nozzles, tubes and zones (see [`Parts`]). A zone whose
    /// `nozzle` names no nozzle gets index `usize::MAX` (refused by the
    /// validation).
    pub fn parts(&self) -> Parts {
        let mut p = Parts::default();
        let a = &self.apparatus;
        if let Some(n) = &a.nozzle {
            p.nozzles.push(NozzleSpec {
                key: "apparatus.nozzle".into(),
                name: "nozzle".into(),
                tip: [0.0, 0.0, n.tip_height],
                direction: [0.0, 0.0, n.direction.sign()],
                flow_rate: n.flow_rate,
                exit_area: n.exit_area,
                momentum_length: n.momentum_length,
                momentum_radius: n.momentum_radius,
                suspension_rate: self.spray.suspension_rate,
                body_diameter: n.body_diameter,
            });
        }
        for (k, n) in self.nozzle.iter().enumerate() {
            p.nozzles.push(NozzleSpec {
                key: format!("nozzle[{k}]"),
                name: n.name.clone(),
                tip: n.tip,
                direction: n.direction,
                flow_rate: n.flow_rate,
                exit_area: n.exit_area,
                momentum_length: n.momentum_length,
                momentum_radius: n.momentum_radius,
                suspension_rate: n.suspension_rate,
                body_diameter: n.body_diameter,
            });
        }
        if let Some(t) = &a.draft_tube {
            p.tubes.push(TubeSpec {
                key: "apparatus.draft_tube".into(),
                name: "draft tube".into(),
                centre: [0.0, 0.0],
                inner_diameter: t.inner_diameter,
                wall_thickness: t.wall_thickness,
                length: t.length,
                gap: t.gap,
                walls: true,
            });
        }
        for (k, t) in self.tube.iter().enumerate() {
            p.tubes.push(TubeSpec {
                key: format!("tube[{k}]"),
                name: t.name.clone(),
                centre: t.centre,
                inner_diameter: t.inner_diameter,
                wall_thickness: t.wall_thickness,
                length: t.length,
                gap: t.gap,
                walls: t.walls,
            });
        }
        let s = &self.spray;
        if a.nozzle.is_some() && s.enabled {
            p.zones.push(ZoneSpec {
                key: "spray".into(),
                name: "spray zone".into(),
                nozzle: 0,
                shape: s.shape,
                angle: s.angle,
                inner_angle: s.inner_angle,
                radius: s.radius,
                length: s.length,
                deposit: true,
                levels: s.levels,
            });
        }
        for (k, z) in self.zone.iter().enumerate() {
            let nozzle = match &z.nozzle {
                None => 0,
                Some(name) => p
                    .nozzles
                    .iter()
                    .position(|n| &n.name == name)
                    .unwrap_or(usize::MAX),
            };
            p.zones.push(ZoneSpec {
                key: format!("zone[{k}]"),
                name: z.name.clone(),
                nozzle,
                shape: z.shape,
                angle: z.angle,
                inner_angle: z.inner_angle,
                radius: z.radius,
                length: z.length,
                deposit: z.deposit,
                levels: z.levels.unwrap_or(s.levels),
            });
        }
        p
    }

    /// The path of a wall part's STL file: relative to the scene file's
    /// folder (the working folder for a scene read from text).
    pub fn stl_path(&self, stl: &str) -> std::path::PathBuf {
        let p = std::path::Path::new(stl);
        match (&self.base_dir, p.is_absolute()) {
            (Some(base), false) => base.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// The expanded parts as TOML comment lines, for the resolved echo: what
    /// a preset and the listed parts build.
    pub fn parts_comment(&self) -> String {
        use std::fmt::Write;
        let p = self.parts();
        let mut out = String::from(
            "\n# The parts this scene builds (the preset's first, then the listed ones):\n",
        );
        for n in &p.nozzles {
            let _ = writeln!(
                out,
                "#   nozzle {:?} ({}): tip {:?} m, direction {:?}, {:.4e} m3/s through {:.3e} m2, suspension {:.3e} kg/s",
                n.name, n.key, n.tip, n.direction, n.flow_rate, n.exit_area, n.suspension_rate
            );
        }
        for t in &p.tubes {
            let _ = writeln!(
                out,
                "#   tube {:?} ({}): axis at {:?} m, bore {} m, wall {} m, {} m long, {} m above the plate{}",
                t.name,
                t.key,
                t.centre,
                t.inner_diameter,
                t.wall_thickness,
                t.length,
                t.gap,
                if t.walls {
                    ""
                } else {
                    " (its wall from [[walls]])"
                }
            );
        }
        for z in &p.zones {
            let nozzle = p
                .nozzles
                .get(z.nozzle)
                .map_or("(none)", |n| n.name.as_str());
            let _ = writeln!(
                out,
                "#   zone {:?} ({}): {:?} from nozzle {:?}, angle {:.4} rad, length {} m, {}",
                z.name,
                z.key,
                z.shape,
                nozzle,
                z.angle,
                z.length,
                if z.deposit {
                    format!("deposits on {} levels", z.levels)
                } else {
                    "probe".into()
                }
            );
        }
        for w in &self.walls {
            let _ = writeln!(
                out,
                "#   wall {:?}: {} ({:?})",
                w.name,
                w.stl
                    .as_deref()
                    .map(|s| format!("STL {s}"))
                    .or(w.primitive.map(|p| format!("{p:?}")))
                    .unwrap_or_default(),
                w.role
            );
        }
        out
    }
}
