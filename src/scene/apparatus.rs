//! The apparatus tables of a scene: `[apparatus]` (chamber profile,
//! distributor zones, draft tube, nozzle) and `[spray]`, each with its
//! defaults.

use serde::{Deserialize, Serialize};

use super::*;

/// `[apparatus]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApparatusSection {
    /// The chamber's revolved profile: `[[height (m), diameter (m)], ...]`
    /// from the distributor plate (height 0) up; the last height is the top,
    /// where the gas leaves. It bounds the gas mesh and the filling, and
    /// its first diameter is the plate's.
    pub chamber: Vec<[f64; 2]>,
    /// Whether the profile is also the chamber's wall (false: a
    /// `[[walls]]` part of role `vessel`, an STL say, is the wall and the
    /// profile its envelope).
    #[serde(default = "d_true", skip_serializing_if = "is_true")]
    pub chamber_walls: bool,
    /// The distributor plate.
    pub distributor: DistributorSection,
    /// The Wurster draft tube (Wurster scenes only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draft_tube: Option<DraftTubeSection>,
    /// The two-fluid nozzle (the presets; a custom scene lists
    /// `[[nozzle]]` parts instead).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nozzle: Option<NozzleSection>,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl ZoneSection {
    /// Whether the zone is a patch (a disk about a centre, or a polygon).
    pub fn is_patch(&self) -> bool {
        self.centre.is_some() || self.polygon.is_some()
    }

    /// Whether a patch holds the plate point `(x, y)` (false for a ring).
    pub fn patch_holds(&self, x: f64, y: f64) -> bool {
        if let Some(c) = self.centre {
            let (dx, dy) = (x - c[0], y - c[1]);
            return dx * dx + dy * dy < self.outer_radius * self.outer_radius;
        }
        let Some(p) = &self.polygon else {
            return false;
        };
        // Crossings of a ray in +x (even-odd rule).
        let mut inside = false;
        for k in 0..p.len() {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            if (a[1] > y) != (b[1] > y) {
                let xc = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x < xc {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// A patch's area (m2; 0 for a ring): pi r^2 or the polygon's
    /// (shoelace formula).
    pub fn patch_area(&self) -> f64 {
        if self.centre.is_some() {
            return std::f64::consts::PI * self.outer_radius * self.outer_radius;
        }
        self.polygon.as_ref().map_or(0.0, |p| {
            0.5 * (0..p.len())
                .map(|k| {
                    let (a, b) = (p[k], p[(k + 1) % p.len()]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum::<f64>()
                .abs()
        })
    }

    /// A patch's centre (the disk's, the polygon's vertex mean) and the
    /// radius of a circle about it that holds the patch (m).
    pub fn patch_circle(&self) -> ([f64; 2], f64) {
        if let Some(c) = self.centre {
            return (c, self.outer_radius);
        }
        let p = self.polygon.as_deref().unwrap_or(&[]);
        let n = p.len().max(1) as f64;
        let c = [
            p.iter().map(|v| v[0]).sum::<f64>() / n,
            p.iter().map(|v| v[1]).sum::<f64>() / n,
        ];
        let r = p
            .iter()
            .map(|v| ((v[0] - c[0]).powi(2) + (v[1] - c[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        (c, r)
    }
}

/// `[apparatus.distributor]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributorSection {
    /// Concentric zones from the axis out, each with its superficial
    /// velocity (`[[apparatus.distributor.zone]]`).
    pub zone: Vec<ZoneSection>,
}

/// One `[[apparatus.distributor.zone]]`: a ring about the chamber's axis
/// (the rings in order from the axis out, the last one reaching the
/// plate's edge), or a patch: a disk about `centre` of radius
/// `outer_radius`, or a `polygon`, which takes the faces under it from the
/// rings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneSection {
    /// Outer radius of the zone (m): a ring's (the last ring's is the
    /// plate's), or a disk patch's about its centre.
    #[serde(default)]
    pub outer_radius: f64,
    /// A disk patch's centre in the plate's plane, `[x, y]` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<[f64; 2]>,
    /// A polygon patch's vertices in the plate's plane, `[[x, y], ...]` (m),
    /// in order around it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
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

pub(super) fn d_porosity() -> f64 {
    1.0
}

pub(super) fn d_nozzle_flow() -> f64 {
    7.0 / 3600.0
}

pub(super) fn d_exit_area() -> f64 {
    1.0e-5
}

pub(super) fn d_momentum_length() -> f64 {
    0.02
}

pub(super) fn d_momentum_radius() -> f64 {
    0.01
}

pub(super) fn d_angle() -> f64 {
    40f64.to_radians()
}

pub(super) fn d_spray_length() -> f64 {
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
