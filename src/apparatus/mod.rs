//! The apparatus built from a scene's parts, on `granflow-walls` (analytic
//! walls and STL meshes) and `granflow-gas` (the mesh, its blocked cells
//! and closed faces, the distributor inlet and the outlet): the walls the
//! particles touch, the gas mesh with its boundary conditions, the nozzles
//! as gas sources, the draft tubes, the spray zones and probes, and the
//! region the batch is poured into.
//!
//! A preset (`scene.kind = "wurster"` or `"top-spray"`) is a scene whose
//! `[apparatus]` nozzle, draft tube and `[spray]` zone [`Scene::parts`]
//! expands into one nozzle, at most one tube and one deposit zone; the
//! parts a scene lists (`[[walls]]`, `[[nozzle]]`, `[[tube]]`, `[[zone]]`)
//! follow. [`chamber`] builds the plate, the profile and the lid, the gas
//! mesh and the inlet; [`parts`] the tubes, nozzles, zones and wall parts.
//!
//! Conventions: the chamber's axis is the z axis through x = y = 0; the
//! distributor plate is the plane z = 0; the chamber's last profile height
//! is its top, a lid for the particles and the gas outlet (pressure 0).
//! Walls are in the order plate, profile, lid, tubes, nozzle bodies, wall
//! parts.

pub mod chamber;
pub mod export;
pub mod flows;
pub mod parts;

pub use flows::{bed_pressure_drop, gas_density, gas_viscosity, inlet_flow, outlet_flow};

use granflow_gas::{Boundary, Gas, Mesh};
use granflow_spray::SprayZone;
use granflow_walls::WallSet;
use nalgebra::Vector3;

use crate::error::SceneError;
use crate::scene::{Kind, Scene};

/// A draft tube as the outputs need it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tube {
    /// Its name.
    pub name: String,
    /// Its axis's position on the plate, `(x, y)` (m).
    pub centre: (f64, f64),
    /// Height of the lower rim (m).
    pub bottom: f64,
    /// Height of the upper rim (m).
    pub top: f64,
    /// Inner radius (m).
    pub inner: f64,
    /// Outer radius (m).
    pub outer: f64,
}

impl Tube {
    /// Squared distance of `p` from the tube's axis (m2).
    pub fn axis_distance2(&self, p: &Vector3<f64>) -> f64 {
        let (x, y) = (p.x - self.centre.0, p.y - self.centre.1);
        x * x + y * y
    }

    /// Whether a point is inside the tube's bore.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        p.z > self.bottom && p.z < self.top && self.axis_distance2(p) < self.inner * self.inner
    }
}

/// One distributor zone on the mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneFlow {
    /// Inner and outer radius (m): a ring's, or a patch's (0 and the
    /// radius of a circle about its centre that holds it).
    pub radii: (f64, f64),
    /// The zone in words (`r 0.0000-0.0430 m`, `disk r ... about ...`).
    pub label: String,
    /// Superficial velocity asked for (m/s).
    pub velocity: f64,
    /// Exact annulus area (m2).
    pub area: f64,
    /// Area of the mesh faces given to the zone (m2).
    pub face_area: f64,
    /// Flow through the zone's faces at full speed (m3/s): `velocity * area`
    /// to round-off (the faces' speeds are scaled by `area / face_area`).
    pub flow: f64,
    /// Open area fraction recorded for the zone.
    pub porosity: f64,
}

/// A nozzle as a gas source and a spray.
#[derive(Debug, Clone, PartialEq)]
pub struct Nozzle {
    /// Its name.
    pub name: String,
    /// Tip (m).
    pub tip: Vector3<f64>,
    /// Unit spray direction.
    pub axis: Vector3<f64>,
    /// Atomizing gas flow (m3/s).
    pub flow: f64,
    /// Exit velocity `flow / exit_area` (m/s).
    pub exit_velocity: f64,
    /// Momentum flow of the jet, `rho flow exit_velocity` (N).
    pub thrust: f64,
    /// The cells (mesh array indices) its momentum goes to.
    pub momentum_cells: Vec<usize>,
    /// Suspension it sprays (kg/s).
    pub suspension_rate: f64,
}

/// A spray zone (deposits) or a probe (residence only).
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Its name.
    pub name: String,
    /// The shape at its nozzle's tip.
    pub zone: SprayZone,
    /// Whether it deposits its nozzle's suspension.
    pub deposit: bool,
    /// Deposition levels.
    pub levels: usize,
    /// Index of its nozzle.
    pub nozzle: usize,
}

/// An apparatus ready to be simulated.
#[derive(Debug, Clone)]
pub struct Apparatus {
    /// Which kind of scene built it.
    pub kind: Kind,
    /// The walls the particles touch.
    pub walls: WallSet,
    /// Names of the walls, in order.
    pub wall_names: Vec<String>,
    /// The DEM domain (m).
    pub domain: (Vector3<f64>, Vector3<f64>),
    /// The gas mesh, cells blocked and thin walls closed.
    pub mesh: Mesh,
    /// Faces closed by thin walls.
    pub closed_faces: usize,
    /// Cells blocked by the walls (and pockets cut off from the outlet).
    pub blocked_cells: usize,
    /// Superficial speed of each inlet face at full flow (the -z side, the
    /// first other axis fastest).
    pub inlet: Vec<f64>,
    /// The distributor zones.
    pub zones: Vec<ZoneFlow>,
    /// The nozzles (a preset's first).
    pub nozzles: Vec<Nozzle>,
    /// The spray zones and probes (a preset's spray zone first).
    pub spray_zones: Vec<Zone>,
    /// The draft tubes (a preset's first).
    pub tubes: Vec<Tube>,
    /// Triangles of the STL walls.
    pub triangles: usize,
    /// Each interior gas cell's open volume fraction (1 - the walls' solid
    /// fraction, 0 where blocked), in the mesh's interior order.
    pub open_fraction: Vec<f64>,
    /// The box the batch is poured into (m); the walls cut it.
    pub fill: (Vector3<f64>, Vector3<f64>),
    /// Gas density at operating conditions (kg/m3).
    pub gas_density: f64,
}

impl Apparatus {
    /// Build the apparatus of `scene` (validated). An STL that cannot be
    /// read, is not closed where its role needs it, has its normals the
    /// wrong way or reaches outside the gas mesh, and a nozzle tip inside
    /// a wall, are refused with the part's key and the file.
    pub fn build(scene: &Scene) -> Result<Self, SceneError> {
        let wall = |e| SceneError::physics("apparatus walls", e);
        let spec = scene.parts();
        let mut walls = WallSet::new();
        let mut names = Vec::new();
        chamber::chamber_walls(scene, &mut walls, &mut names).map_err(wall)?;
        let tubes = parts::tubes(&spec, &mut walls, &mut names).map_err(wall)?;
        parts::nozzle_bodies(&spec, &mut walls, &mut names).map_err(wall)?;
        let r_max = scene
            .apparatus
            .chamber
            .iter()
            .map(|p| 0.5 * p[1])
            .fold(0.0, f64::max);
        let top = scene.chamber_top();
        let d = scene.max_diameter();
        let triangles = parts::wall_parts(scene, r_max, &mut walls, &mut names)?;
        let domain = (
            Vector3::new(-r_max - d, -r_max - d, -d),
            Vector3::new(r_max + d, r_max + d, top + d),
        );
        let (mesh, blocked_cells, closed_faces, open_fraction) =
            chamber::build_mesh(scene, &walls, r_max)?;
        let (inlet, zones) = chamber::inlet_profile(scene, &mesh)?;
        let gas_density = gas_density(scene)?;
        let nozzles = spec
            .nozzles
            .iter()
            .map(|n| parts::nozzle(scene, n, &walls, &mesh, gas_density))
            .collect::<Result<Vec<_>, _>>()?;
        let spray_zones = parts::zones(&spec, &nozzles)?;
        let r_fill = scene.chamber_radius(0.0) - 0.5 * d;
        let fill = (
            Vector3::new(-r_fill, -r_fill, 0.0),
            Vector3::new(r_fill, r_fill, scene.fill_height()),
        );
        Ok(Self {
            kind: scene.scene.kind,
            walls,
            wall_names: names,
            domain,
            mesh,
            closed_faces,
            blocked_cells,
            inlet,
            zones,
            nozzles,
            spray_zones,
            tubes,
            triangles,
            open_fraction,
            fill,
            gas_density,
        })
    }

    /// The first draft tube (a Wurster preset's), if any.
    pub fn tube(&self) -> Option<&Tube> {
        self.tubes.first()
    }

    /// The first nozzle (a preset's), if any.
    pub fn nozzle(&self) -> Option<&Nozzle> {
        self.nozzles.first()
    }

    /// Atomizing gas of all nozzles (m3/s).
    pub fn nozzle_flow(&self) -> f64 {
        self.nozzles.iter().map(|n| n.flow).sum()
    }

    /// The six boundary conditions with the inlet at `fraction` of full
    /// flow (the start-up ramp).
    pub fn boundaries(&self, fraction: f64) -> [Boundary; 6] {
        [
            Boundary::wall(),
            Boundary::wall(),
            Boundary::wall(),
            Boundary::wall(),
            self.inlet_at(fraction),
            Boundary::Outlet { pressure: 0.0 },
        ]
    }

    /// The distributor inlet at `fraction` of full flow.
    pub fn inlet_at(&self, fraction: f64) -> Boundary {
        Boundary::Inlet {
            velocity: self.inlet.iter().map(|v| v * fraction).collect(),
        }
    }

    /// Flow through the distributor at full speed (m3/s).
    pub fn plate_flow(&self) -> f64 {
        self.zones.iter().map(|z| z.flow).sum()
    }

    /// Put the nozzles into the gas: each one's flow as a volume source in
    /// the cell of its tip, its momentum as a body force spread over the
    /// cells within `momentum_radius` of its axis and `momentum_length` of
    /// the tip (a coarse cell cannot carry the jet's mass and momentum at
    /// once: 7 m3/h through 10 mm2 leaves at 194 m/s; the momentum, not the
    /// speed, is what the particles take from the jet).
    pub fn install_nozzle(&self, gas: &mut Gas) -> Result<(), SceneError> {
        for n in &self.nozzles {
            if n.flow > 0.0 {
                gas.add_jet(&n.tip, 0.0, n.flow, Vector3::zeros())
                    .map_err(|e| SceneError::physics("nozzle", format!("{:?}: {e}", n.name)))?;
            }
        }
        self.add_nozzle_momentum(gas);
        Ok(())
    }

    /// Add the nozzles' momentum to the gas's body force (part of
    /// [`Apparatus::install_nozzle`]; alone, it lets a study swap one
    /// nozzle spreading for another on a restored state).
    pub fn add_nozzle_momentum(&self, gas: &mut Gas) {
        for n in &self.nozzles {
            let cells = n.momentum_cells.len() as f64;
            if n.thrust > 0.0 && cells > 0.0 {
                let f = n.thrust / (cells * gas.mesh().cell_volume());
                for &c in &n.momentum_cells {
                    for a in 0..3 {
                        gas.body_force[a][c] += f * n.axis[a];
                    }
                }
            }
        }
    }

    /// Whether the walls' solid holds `p` (for the gas).
    pub fn solid_at(&self, p: &Vector3<f64>) -> bool {
        self.walls.solid_at(p)
    }
}
