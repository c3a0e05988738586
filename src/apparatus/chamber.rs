//! The chamber: the distributor plate (porous for the gas), the revolved
//! profile's cylinders and cone frusta, the lid (the gas outlet), the gas
//! mesh over the profile's bounding box with the walls' cells blocked and
//! thin walls' faces closed, and the distributor zones' inlet speeds.

use granflow_gas::Mesh;
use granflow_walls::{End, Frame, GasRole, Primitive, Wall, WallSet};
use nalgebra::Vector3;

use super::ZoneFlow;
use crate::error::SceneError;
use crate::scene::Scene;

/// The plate, the chamber's revolved profile (cylinders and cone frusta,
/// joined end to end; none with `apparatus.chamber_walls = false`) and the
/// lid.
pub(super) fn chamber_walls(
    scene: &Scene,
    walls: &mut WallSet,
    names: &mut Vec<String>,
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
    names.push("distributor plate".into());
    let c = &scene.apparatus.chamber;
    let profile: &[[f64; 2]] = if scene.apparatus.chamber_walls {
        c
    } else {
        &[]
    };
    for w in profile.windows(2) {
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
            "chamber cylinder".into()
        } else {
            "chamber cone".into()
        });
    }
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::new(0.0, 0.0, scene.chamber_top()),
            normal: -Vector3::z(),
        })?
        .with_gas(GasRole::Transparent),
    );
    names.push("lid (gas outlet)".into());
    Ok(())
}

/// The mesh over the chamber's bounding box: an odd number of cells
/// across (the axis on a cell centre, so that the nozzle sits on one
/// column), the height divided into whole cells; cells more than half
/// outside the chamber blocked, faces crossing the tube wall closed.
/// Returns the mesh, the blocked cells, the closed faces and each interior
/// cell's open volume fraction (0 where blocked).
pub(super) fn build_mesh(
    scene: &Scene,
    walls: &WallSet,
    r_max: f64,
) -> Result<(Mesh, usize, usize, Vec<f64>), SceneError> {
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
    // Stair-step blocking, as `Mesh::block_walls`: a cell more than half
    // inside the walls' solid (4 samples per direction) is blocked; the
    // open fractions are kept for the VTK output.
    let interior: Vec<usize> = mesh.interior_cells().collect();
    let mut open = Vec::with_capacity(interior.len());
    let mut solid_cells = Vec::new();
    for &c in &interior {
        let lo = mesh.centre(mesh.coords(c)) - 0.5 * mesh.h();
        let hi = lo + mesh.h();
        let f = granflow_walls::raster::cell_fractions(walls, &lo, &hi, 4);
        if f.solid > 0.5 {
            solid_cells.push(c);
        }
        open.push(1.0 - f.solid);
    }
    mesh.block_cells(&solid_cells);
    let mut blocked = solid_cells.len();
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
    for (o, &c) in open.iter_mut().zip(&interior) {
        if mesh.is_solid(c) {
            *o = 0.0;
        }
    }
    Ok((mesh, blocked, closed, open))
}

/// The distributor's superficial speed per inlet face: each face (open
/// cell above it) goes to the zone its centre's radius falls in (faces
/// beyond the plate's radius, in cells less than half blocked, to the last
/// zone), and each zone's speeds are scaled by its exact area over its
/// faces' area, so that it passes `velocity * area` whatever the
/// stair-step.
pub(super) fn inlet_profile(
    scene: &Scene,
    mesh: &Mesh,
) -> Result<(Vec<f64>, Vec<ZoneFlow>), SceneError> {
    let zones = &scene.apparatus.distributor.zone;
    let rings: Vec<usize> = (0..zones.len()).filter(|&k| !zones[k].is_patch()).collect();
    let last_ring = *rings
        .last()
        .expect("a validated plate has a ring reaching its edge");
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
            let z = match zones.iter().position(|z| z.patch_holds(x.x, x.y)) {
                Some(p) => p,
                None => {
                    let rho = (x.x * x.x + x.y * x.y).sqrt();
                    rings
                        .iter()
                        .copied()
                        .find(|&k| rho < zones[k].outer_radius)
                        .unwrap_or(last_ring)
                }
            };
            zone_of[i + n[0] * j] = z;
            faces[z] += 1;
        }
    }
    let areas = scene.distributor_areas();
    let mut flows = Vec::new();
    let mut inner = 0.0;
    for (k, z) in zones.iter().enumerate() {
        let fa = faces[k] as f64 * face_area;
        let key = if z.polygon.is_some() {
            format!("apparatus.distributor.zone[{k}].polygon")
        } else {
            format!("apparatus.distributor.zone[{k}].outer_radius")
        };
        if faces[k] == 0 && z.velocity > 0.0 {
            return Err(SceneError::value(
                &key,
                if z.polygon.is_some() {
                    format!("{:?}", z.polygon)
                } else {
                    z.outer_radius.to_string()
                },
                format!(
                    "the zone holds no inlet face of the gas mesh (cells {:.4} x {:.4} m): make it wider or the cells smaller",
                    hm.x, hm.y
                ),
            ));
        }
        let (radii, label) = match (&z.centre, &z.polygon) {
            (Some(c), _) => (
                (0.0, z.outer_radius),
                format!(
                    "disk r {:.4} m about ({:.4}, {:.4})",
                    z.outer_radius, c[0], c[1]
                ),
            ),
            (None, Some(p)) => (
                (0.0, z.patch_circle().1),
                format!("polygon of {} vertices", p.len()),
            ),
            (None, None) => {
                let r = (inner, z.outer_radius);
                inner = z.outer_radius;
                (r, format!("r {:.4}-{:.4} m", r.0, r.1))
            }
        };
        flows.push(ZoneFlow {
            radii,
            label,
            velocity: z.velocity,
            area: areas[k],
            face_area: fa,
            flow: 0.0,
            porosity: z.porosity,
        });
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
