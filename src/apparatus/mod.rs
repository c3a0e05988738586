//! The apparatus built from a scene's parameters, on `granflow-walls`
//! (analytic walls: the shapes are bodies of revolution) and
//! `granflow-gas` (the mesh, its blocked cells and closed faces, the
//! distributor inlet and the outlet): the walls the particles touch, the
//! gas mesh with its boundary conditions, the nozzle as a gas source, the
//! spray zone, and the region the batch is poured into.
//!
//! The shared pieces live here; [`wurster`] adds the draft tube and the
//! nozzle body, [`top_spray`] the nozzle above the bed.
//!
//! Conventions: the apparatus axis is the z axis through x = y = 0; the
//! distributor plate is the plane z = 0; the chamber's last profile height
//! is its top, a lid for the particles and the gas outlet (pressure 0).

pub mod top_spray;
pub mod wurster;

use std::f64::consts::PI;

use granflow_gas::{Boundary, Gas, Mesh, Side};
use granflow_spray::{Shape, SprayZone};
use granflow_walls::{End, Frame, GasRole, Primitive, Wall, WallSet};
use nalgebra::Vector3;

use crate::error::SceneError;
use crate::scene::{Kind, Scene, ZoneShapeKey};

/// The draft tube as the outputs need it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tube {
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
    /// Whether a point is inside the tube's bore.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        p.z > self.bottom && p.z < self.top && p.x * p.x + p.y * p.y < self.inner * self.inner
    }
}

/// One distributor zone on the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneFlow {
    /// Inner and outer radius (m).
    pub radii: (f64, f64),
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

/// The nozzle as a gas source.
#[derive(Debug, Clone, PartialEq)]
pub struct Nozzle {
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
}

/// An apparatus ready to be simulated.
#[derive(Debug, Clone)]
pub struct Apparatus {
    /// Which one.
    pub kind: Kind,
    /// The walls the particles touch, with names for the outputs.
    pub walls: WallSet,
    /// Names of the walls, in order.
    pub wall_names: Vec<&'static str>,
    /// The DEM domain (m).
    pub domain: (Vector3<f64>, Vector3<f64>),
    /// The gas mesh, cells blocked and thin walls closed.
    pub mesh: Mesh,
    /// Faces closed by thin walls.
    pub closed_faces: usize,
    /// Cells blocked by the chamber.
    pub blocked_cells: usize,
    /// Superficial speed of each inlet face at full flow (the -z side, the
    /// first other axis fastest).
    pub inlet: Vec<f64>,
    /// The distributor zones.
    pub zones: Vec<ZoneFlow>,
    /// The nozzle.
    pub nozzle: Nozzle,
    /// The spray zone.
    pub spray_zone: SprayZone,
    /// The draft tube, if any.
    pub tube: Option<Tube>,
    /// The box the batch is poured into (m); the walls cut it.
    pub fill: (Vector3<f64>, Vector3<f64>),
    /// Gas density at operating conditions (kg/m3).
    pub gas_density: f64,
}

impl Apparatus {
    /// Build the apparatus of `scene` (validated).
    pub fn build(scene: &Scene) -> Result<Self, SceneError> {
        let wall = |e| SceneError::physics("apparatus walls", e);
        let mut walls = WallSet::new();
        let mut names = Vec::new();
        chamber_walls(scene, &mut walls, &mut names).map_err(wall)?;
        let tube = match scene.scene.kind {
            Kind::Wurster => Some(wurster::add_walls(scene, &mut walls, &mut names).map_err(wall)?),
            Kind::TopSpray => {
                top_spray::add_walls(scene, &mut walls, &mut names);
                None
            }
        };
        let r_max = scene
            .apparatus
            .chamber
            .iter()
            .map(|p| 0.5 * p[1])
            .fold(0.0, f64::max);
        let top = scene.chamber_top();
        let d = scene.max_diameter();
        let domain = (
            Vector3::new(-r_max - d, -r_max - d, -d),
            Vector3::new(r_max + d, r_max + d, top + d),
        );
        let (mesh, blocked_cells, closed_faces) = build_mesh(scene, &walls, r_max)?;
        let (inlet, zones) = inlet_profile(scene, &mesh)?;
        let gas_density = gas_density(scene)?;
        let nozzle = nozzle(scene, &mesh, gas_density)?;
        let spray_zone = spray_zone(scene, &nozzle)?;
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
            nozzle,
            spray_zone,
            tube,
            fill,
            gas_density,
        })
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

    /// Put the nozzle into the gas: its flow as a volume source in the cell
    /// of the tip, its momentum as a body force spread over the cells within
    /// `momentum_radius` of its axis and `momentum_length` of the tip (a coarse cell cannot
    /// carry the jet's mass and momentum at once: 7 m3/h through 10 mm2
    /// leaves at 194 m/s; the momentum, not the speed, is what the particles
    /// take from the jet).
    pub fn install_nozzle(&self, gas: &mut Gas) -> Result<(), SceneError> {
        let n = &self.nozzle;
        if n.flow > 0.0 {
            gas.add_jet(&n.tip, 0.0, n.flow, Vector3::zeros())
                .map_err(|e| SceneError::physics("nozzle", e))?;
        }
        self.add_nozzle_momentum(gas);
        Ok(())
    }

    /// Add the nozzle's momentum to the gas's body force (part of
    /// [`Apparatus::install_nozzle`]; alone, it lets a study swap one
    /// nozzle spreading for another on a restored state).
    pub fn add_nozzle_momentum(&self, gas: &mut Gas) {
        let n = &self.nozzle;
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

    /// Whether the walls' solid holds `p` (for the gas).
    pub fn solid_at(&self, p: &Vector3<f64>) -> bool {
        self.walls.solid_at(p)
    }
}

/// The plate, the chamber's revolved profile (cylinders and cone frusta,
/// joined end to end) and the lid.
fn chamber_walls(
    scene: &Scene,
    walls: &mut WallSet,
    names: &mut Vec<&'static str>,
) -> Result<(), granflow_walls::WallError> {
    let porosity = scene
        .apparatus
        .distributor
        .zone
        .iter()
        .map(|z| z.porosity)
        .fold(f64::INFINITY, f64::min);
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })?
        .with_gas(GasRole::Porous { porosity }),
    );
    names.push("distributor plate");
    let c = &scene.apparatus.chamber;
    for w in c.windows(2) {
        let frame = Frame::new(Vector3::new(0.0, 0.0, w[0][0]), Vector3::z())?;
        let (r0, r1, length) = (0.5 * w[0][1], 0.5 * w[1][1], w[1][0] - w[0][0]);
        // Every end joins a neighbour (the plate below, the lid above, the
        // next section): no rim contacts inside the vessel.
        let ends = [End::Joined, End::Joined];
        let p = if r0 == r1 {
            Primitive::Cylinder {
                frame,
                radius: r0,
                length,
                side: granflow_walls::Side::Inside,
                ends,
            }
        } else {
            Primitive::Frustum {
                frame,
                r0,
                r1,
                length,
                side: granflow_walls::Side::Inside,
                ends,
            }
        };
        walls.push(Wall::primitive(p)?);
        names.push(if r0 == r1 {
            "chamber cylinder"
        } else {
            "chamber cone"
        });
    }
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::new(0.0, 0.0, scene.chamber_top()),
            normal: -Vector3::z(),
        })?
        .with_gas(GasRole::Transparent),
    );
    names.push("lid (gas outlet)");
    Ok(())
}

/// The mesh over the chamber's bounding box: an odd number of cells
/// across (the axis on a cell centre, so that the nozzle sits on one
/// column), the height divided into whole cells; cells more than half
/// outside the chamber blocked, faces crossing the tube wall closed.
fn build_mesh(
    scene: &Scene,
    walls: &WallSet,
    r_max: f64,
) -> Result<(Mesh, usize, usize), SceneError> {
    let h = scene.gas.cell_size;
    let odd = |span: f64, h: f64| {
        let n = (span / h).ceil() as usize;
        if n.is_multiple_of(2) { n + 1 } else { n }
    };
    let (nx, ny) = (odd(2.0 * r_max, h[0]), odd(2.0 * r_max, h[1]));
    let top = scene.chamber_top();
    let nz = (top / h[2]).round().max(1.0) as usize;
    let lo = Vector3::new(-0.5 * nx as f64 * h[0], -0.5 * ny as f64 * h[1], 0.0);
    let hi = Vector3::new(0.5 * nx as f64 * h[0], 0.5 * ny as f64 * h[1], top);
    let cells = nx * ny * nz;
    if cells > 20_000_000 {
        return Err(SceneError::value(
            "gas.cell_size",
            format!("{h:?}"),
            format!("{nx} x {ny} x {nz} = {cells} cells is more than 2e7"),
        ));
    }
    let mut mesh =
        Mesh::new(lo, hi, [nx, ny, nz]).map_err(|e| SceneError::physics("gas mesh", e))?;
    let mut blocked = mesh.block_walls(walls, 4);
    let closed = mesh.close_thin_walls(walls, 16);
    // Pockets the stair-step and the closed faces cut off from the outlet
    // (a cell inside the nozzle body's corner, say) carry no flow: blocked.
    let top: Vec<usize> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| mesh.idx(i as isize, j as isize, nz as isize - 1))
        .collect();
    let pockets = mesh.cut_off_cells(&top);
    blocked += pockets.len();
    mesh.block_cells(&pockets);
    Ok((mesh, blocked, closed))
}

/// The distributor's superficial speed per inlet face: each face (open
/// cell above it) goes to the zone its centre's radius falls in (faces
/// beyond the plate's radius, in cells less than half blocked, to the last
/// zone), and each zone's speeds are scaled by its exact area over its
/// faces' area, so that it passes `velocity * area` whatever the
/// stair-step.
fn inlet_profile(scene: &Scene, mesh: &Mesh) -> Result<(Vec<f64>, Vec<ZoneFlow>), SceneError> {
    let zones = &scene.apparatus.distributor.zone;
    let n = mesh.n();
    let hm = mesh.h();
    let face_area = hm.x * hm.y;
    let mut zone_of = vec![usize::MAX; n[0] * n[1]];
    let mut faces = vec![0usize; zones.len()];
    for j in 0..n[1] {
        for i in 0..n[0] {
            let c = mesh.idx(i as isize, j as isize, 0);
            if mesh.is_solid(c) {
                continue;
            }
            let x = mesh.centre([i as isize, j as isize, 0]);
            let rho = (x.x * x.x + x.y * x.y).sqrt();
            let z = zones
                .iter()
                .position(|z| rho < z.outer_radius)
                .unwrap_or(zones.len() - 1);
            zone_of[i + n[0] * j] = z;
            faces[z] += 1;
        }
    }
    let mut flows = Vec::new();
    let mut inner = 0.0;
    for (k, z) in zones.iter().enumerate() {
        let area = PI * (z.outer_radius.powi(2) - inner * inner);
        let fa = faces[k] as f64 * face_area;
        if faces[k] == 0 && z.velocity > 0.0 {
            return Err(SceneError::value(
                &format!("apparatus.distributor.zone[{k}].outer_radius"),
                z.outer_radius,
                format!(
                    "the zone holds no inlet face of the gas mesh (cells {:.4} x {:.4} m): make it wider or the cells smaller",
                    hm.x, hm.y
                ),
            ));
        }
        flows.push(ZoneFlow {
            radii: (inner, z.outer_radius),
            velocity: z.velocity,
            area,
            face_area: fa,
            flow: 0.0,
            porosity: z.porosity,
        });
        inner = z.outer_radius;
    }
    let inlet: Vec<f64> = zone_of
        .iter()
        .map(|&z| {
            if z == usize::MAX {
                0.0
            } else {
                let f = &flows[z];
                f.velocity * f.area / f.face_area
            }
        })
        .collect();
    for (k, f) in flows.iter_mut().enumerate() {
        f.flow = zone_of
            .iter()
            .zip(&inlet)
            .filter(|(z, _)| **z == k)
            .map(|(_, v)| v * face_area)
            .sum();
    }
    Ok((inlet, flows))
}

/// Air density at the operating temperature and pressure, dry (ideal gas,
/// `granflow-psychro`).
pub fn gas_density(scene: &Scene) -> Result<f64, SceneError> {
    let air = granflow_psychro::Psychrometrics::new(scene.gas.pressure)
        .map_err(|e| SceneError::physics("gas properties", e))?;
    air.density(scene.gas.temperature, 0.0)
        .map_err(|e| SceneError::physics("gas properties", e))
}

/// Air viscosity at the operating temperature (Pa s).
pub fn gas_viscosity(scene: &Scene) -> Result<f64, SceneError> {
    granflow_psychro::properties::moist_air_viscosity(scene.gas.temperature, 0.0)
        .map_err(|e| SceneError::physics("gas properties", e))
}

fn nozzle(scene: &Scene, mesh: &Mesh, rho: f64) -> Result<Nozzle, SceneError> {
    let n = &scene.apparatus.nozzle;
    let axis = Vector3::new(0.0, 0.0, n.direction.sign());
    let tip = Vector3::new(0.0, 0.0, n.tip_height);
    let home = mesh.cell_at(&tip).ok_or_else(|| {
        SceneError::value(
            "apparatus.nozzle.tip_height",
            n.tip_height,
            "expected the tip inside the gas mesh",
        )
    })?;
    if mesh.is_solid(home) {
        return Err(SceneError::value(
            "apparatus.nozzle.tip_height",
            n.tip_height,
            "the tip's gas cell is blocked by a wall",
        ));
    }
    // The cells within momentum_radius of the axis (at least the axis
    // column: the axis lies on cell centres).
    let reach = n.momentum_radius * (1.0 + 1e-9);
    let mut cells: Vec<usize> = mesh
        .interior_cells()
        .filter(|&c| {
            if mesh.is_solid(c) {
                return false;
            }
            let x = mesh.centre(mesh.coords(c));
            let s = (x - tip).dot(&axis);
            let rho_c = (x.x * x.x + x.y * x.y).sqrt();
            rho_c <= reach && s >= 0.0 && s <= n.momentum_length
        })
        .collect();
    if !cells.contains(&home) {
        cells.push(home);
        cells.sort_unstable();
    }
    let exit_velocity = scene.nozzle_exit_velocity();
    Ok(Nozzle {
        tip,
        axis,
        flow: n.flow_rate,
        exit_velocity,
        thrust: rho * n.flow_rate * exit_velocity,
        momentum_cells: cells,
    })
}

fn spray_zone(scene: &Scene, nozzle: &Nozzle) -> Result<SprayZone, SceneError> {
    let s = &scene.spray;
    let shape = match s.shape {
        ZoneShapeKey::Cone => Shape::Cone {
            half_angle: 0.5 * s.angle,
            length: s.length,
        },
        ZoneShapeKey::Bicone => Shape::HollowCone {
            inner: 0.5 * s.inner_angle,
            outer: 0.5 * s.angle,
            length: s.length,
        },
        ZoneShapeKey::Cylinder => Shape::Cylinder {
            radius: s.radius,
            length: s.length,
        },
    };
    SprayZone::new(nozzle.tip, nozzle.axis, shape).map_err(|e| SceneError::physics("spray zone", e))
}

/// The pressure drop over the bed (Pa): the mean pressure of the lowest
/// open cell layer, extrapolated to the plate, less the hydrostatic
/// pressure of the gas column above it.
pub fn bed_pressure_drop(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let (mut sum, mut count) = (0.0, 0usize);
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let (c0, c1) = (m.idx(i, j, 0), m.idx(i, j, 1));
            if m.is_solid(c0) || m.is_solid(c1) {
                continue;
            }
            sum += 1.5 * gas.p[c0] - 0.5 * gas.p[c1];
            count += 1;
        }
    }
    let top = m.hi().z - m.lo().z;
    let g = -gas.config().gravity.z;
    sum / count.max(1) as f64 - gas.config().density * g * top
}

/// Gas volume flow out of the top (m3/s): `eps u A` over the outlet faces.
pub fn outlet_flow(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let a = m.h().x * m.h().y;
    let k = n[2] as isize;
    let mut q = 0.0;
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let c = m.idx(i, j, k - 1);
            if m.is_solid(c) {
                continue;
            }
            q += gas.eps()[c] * gas.u[2][m.idx(i, j, k)] * a;
        }
    }
    q
}

/// Gas volume flow in through the plate (m3/s): the inlet faces' eps u A.
pub fn inlet_flow(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let a = m.h().x * m.h().y;
    let mut q = 0.0;
    if let Boundary::Inlet { velocity } = &gas.boundaries()[Side {
        axis: 2,
        high: false,
    }
    .index()]
    {
        for j in 0..n[1] {
            for i in 0..n[0] {
                q += velocity[i + n[0] * j] * a;
            }
        }
    }
    q
}
