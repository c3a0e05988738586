//! The parts of an apparatus: draft tubes (a tube of finite wall with
//! rounded rims standing `gap` above the plate), nozzle bodies standing on
//! the plate, the nozzles as gas sources, the spray zones and probes at
//! their nozzles' tips, and the `[[walls]]` parts (STL meshes, placed by
//! their units, scale, rotation and translation, checked for closure and
//! normals against their role; or analytic primitives).

use granflow_gas::Mesh;
use granflow_spray::{Shape, SprayZone};
use granflow_walls::stl::{self, TriangleSoup};
use granflow_walls::{
    End, Frame, GasRole, Geometry, MeshSolid, MeshWall, Primitive, Rim, Wall, WallError, WallSet,
};
use nalgebra::{Rotation3, Vector3};

use super::{Nozzle, Tube, Zone};
use crate::error::SceneError;
use crate::scene::{
    NozzleSpec, Parts, PrimitiveKey, Scene, ShellSide, WallPart, WallRole, ZoneShapeKey,
};

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The draft tubes, with the walls of those that build their own.
pub(super) fn tubes(
    spec: &Parts,
    walls: &mut WallSet,
    names: &mut Vec<String>,
) -> Result<Vec<Tube>, WallError> {
    let mut out = Vec::new();
    for t in &spec.tubes {
        let inner = 0.5 * t.inner_diameter;
        let outer = inner + t.wall_thickness;
        if t.walls {
            walls.push(Wall::primitive(Primitive::Tube {
                frame: Frame::new(Vector3::new(t.centre[0], t.centre[1], t.gap), Vector3::z())?,
                inner,
                outer,
                length: t.length,
                rim: Rim::Rounded,
            })?);
            names.push(t.name.clone());
        }
        out.push(Tube {
            name: t.name.clone(),
            centre: (t.centre[0], t.centre[1]),
            bottom: t.gap,
            top: t.gap + t.length,
            inner,
            outer,
        });
    }
    Ok(out)
}

/// The bodies of the nozzles that stand on the plate: a cylinder from the
/// plate to the tip, closed by a disk at the tip.
pub(super) fn nozzle_bodies(
    spec: &Parts,
    walls: &mut WallSet,
    names: &mut Vec<String>,
) -> Result<(), WallError> {
    for n in spec.nozzles.iter().filter(|n| n.body_diameter > 0.0) {
        let base = Vector3::new(n.tip[0], n.tip[1], 0.0);
        walls.push(Wall::primitive(Primitive::Cylinder {
            frame: Frame::new(base, Vector3::z())?,
            radius: 0.5 * n.body_diameter,
            length: n.tip[2],
            side: granflow_walls::Side::Outside,
            ends: [End::Joined, End::Free],
        })?);
        walls.push(Wall::primitive(Primitive::Disk {
            frame: Frame::new(v3(n.tip), Vector3::z())?,
            radius: 0.5 * n.body_diameter,
        })?);
        if n.key == "apparatus.nozzle" {
            names.push("nozzle body".into());
            names.push("nozzle tip".into());
        } else {
            names.push(format!("{} body", n.name));
            names.push(format!("{} tip", n.name));
        }
    }
    Ok(())
}

/// A nozzle as a gas source: its tip's cell open and outside every wall,
/// its momentum cells those whose centres lie within `momentum_radius` of
/// its axis and `momentum_length` of its tip, downstream (at least the
/// tip's own cell).
pub(super) fn nozzle(
    scene: &Scene,
    n: &NozzleSpec,
    walls: &WallSet,
    mesh: &Mesh,
    rho: f64,
) -> Result<Nozzle, SceneError> {
    let d = v3(n.direction);
    let axis = d / d.norm();
    let tip = v3(n.tip);
    let preset = n.key == "apparatus.nozzle";
    let (key, value) = if preset {
        (
            "apparatus.nozzle.tip_height".to_string(),
            n.tip[2].to_string(),
        )
    } else {
        (format!("{}.tip", n.key), format!("{:?}", n.tip))
    };
    let home = mesh
        .cell_at(&tip)
        .ok_or_else(|| SceneError::value(&key, &value, "expected the tip inside the gas mesh"))?;
    if mesh.is_solid(home) || (!preset && walls.solid_at(&tip)) {
        return Err(SceneError::value(
            &key,
            &value,
            "the tip is inside a wall (its gas cell is blocked or a wall's solid holds it)",
        ));
    }
    let reach = n.momentum_radius * (1.0 + 1e-9);
    let mut cells: Vec<usize> = mesh
        .interior_cells()
        .filter(|&c| {
            if mesh.is_solid(c) {
                return false;
            }
            let x = mesh.centre(mesh.coords(c));
            let s = (x - tip).dot(&axis);
            let off = ((x - tip) - axis * s).norm();
            off <= reach && s >= 0.0 && s <= n.momentum_length
        })
        .collect();
    if !cells.contains(&home) {
        cells.push(home);
        cells.sort_unstable();
    }
    let exit_velocity = if preset {
        scene.nozzle_exit_velocity()
    } else {
        n.exit_velocity()
    };
    Ok(Nozzle {
        name: n.name.clone(),
        tip,
        axis,
        flow: n.flow_rate,
        exit_velocity,
        thrust: rho * n.flow_rate * exit_velocity,
        momentum_cells: cells,
        suspension_rate: n.suspension_rate,
    })
}

/// The spray zones and probes at their nozzles' tips.
pub(super) fn zones(spec: &Parts, nozzles: &[Nozzle]) -> Result<Vec<Zone>, SceneError> {
    spec.zones
        .iter()
        .map(|z| {
            let shape = match z.shape {
                ZoneShapeKey::Cone => Shape::Cone {
                    half_angle: 0.5 * z.angle,
                    length: z.length,
                },
                ZoneShapeKey::Bicone => Shape::HollowCone {
                    inner: 0.5 * z.inner_angle,
                    outer: 0.5 * z.angle,
                    length: z.length,
                },
                ZoneShapeKey::Cylinder => Shape::Cylinder {
                    radius: z.radius,
                    length: z.length,
                },
            };
            let n = &nozzles[z.nozzle];
            let zone = SprayZone::new(n.tip, n.axis, shape)
                .map_err(|e| SceneError::value(&z.key, &z.name, e.to_string()))?;
            Ok(Zone {
                name: z.name.clone(),
                zone,
                deposit: z.deposit,
                levels: z.levels,
                nozzle: z.nozzle,
            })
        })
        .collect()
}

/// The `[[walls]]` parts, appended; returns the STL triangles added.
pub(super) fn wall_parts(
    scene: &Scene,
    r_max: f64,
    walls: &mut WallSet,
    names: &mut Vec<String>,
) -> Result<usize, SceneError> {
    let mut triangles = 0;
    for (k, w) in scene.walls.iter().enumerate() {
        let wall = match (&w.stl, w.primitive) {
            (Some(file), _) => {
                let m = stl_wall(scene, k, w, file, r_max)?;
                triangles += m.len();
                Wall::fixed(Geometry::Mesh(Box::new(m)))
            }
            (None, Some(p)) => primitive_wall(w, p).map_err(|e| {
                SceneError::value(
                    &format!("walls[{k}]"),
                    format!("{:?}", w.name),
                    e.to_string(),
                )
            })?,
            (None, None) => unreachable!("a validated wall part has a source"),
        };
        walls.push(wall);
        names.push(w.name.clone());
    }
    Ok(triangles)
}

fn primitive_wall(w: &WallPart, p: PrimitiveKey) -> Result<Wall, WallError> {
    let frame = Frame::new(v3(w.origin), v3(w.axis))?;
    let side = match w.side {
        ShellSide::Inside => granflow_walls::Side::Inside,
        ShellSide::Outside => granflow_walls::Side::Outside,
    };
    let ends = [End::Free, End::Free];
    let prim = match p {
        PrimitiveKey::Cylinder => Primitive::Cylinder {
            frame,
            radius: w.radius,
            length: w.length,
            side,
            ends,
        },
        PrimitiveKey::Frustum => Primitive::Frustum {
            frame,
            r0: w.radius,
            r1: w.top_radius,
            length: w.length,
            side,
            ends,
        },
        PrimitiveKey::Tube => Primitive::Tube {
            frame,
            inner: w.inner_radius,
            outer: w.outer_radius,
            length: w.length,
            rim: Rim::Rounded,
        },
        PrimitiveKey::Disk => Primitive::Disk {
            frame,
            radius: w.radius,
        },
        PrimitiveKey::Annulus => Primitive::Annulus {
            frame,
            inner: w.inner_radius,
            outer: w.outer_radius,
        },
    };
    let gas = if w.blocks_gas && w.role != WallRole::Surface {
        GasRole::Solid
    } else {
        GasRole::Transparent
    };
    Ok(Wall::primitive(prim)?.with_gas(gas))
}

/// Read, place and check one STL part.
fn stl_wall(
    scene: &Scene,
    k: usize,
    w: &WallPart,
    file: &str,
    r_max: f64,
) -> Result<MeshWall, SceneError> {
    let path = scene.stl_path(file);
    let shown = path.display().to_string();
    let key = format!("walls[{k}].stl");
    let bad = |why: String| SceneError::value(&key, &shown, why);
    let bytes = std::fs::read(&path).map_err(|e| bad(format!("cannot read the file: {e}")))?;
    let mut soup: TriangleSoup = stl::parse(&bytes, &shown).map_err(|e| bad(e.to_string()))?;
    let rot = Rotation3::from_euler_angles(w.rotate[0], w.rotate[1], w.rotate[2]);
    soup.transform(w.units.metres() * w.scale, &rot, &v3(w.translate));
    if w.flip {
        soup.flip();
    }
    // Inside the gas mesh's box, within a particle diameter.
    let (lo, hi) = soup.bounds();
    let d = scene.max_diameter();
    let top = scene.chamber_top();
    let reach = r_max + d;
    if lo.x < -reach || lo.y < -reach || hi.x > reach || hi.y > reach || lo.z < -d || hi.z > top + d
    {
        return Err(bad(format!(
            "the part (placed: x {:.4}..{:.4}, y {:.4}..{:.4}, z {:.4}..{:.4} m) reaches outside the gas mesh (|x|, |y| <= {r_max:.4} m, z 0..{top:.4} m, the chamber's envelope): check units = \"{}\", scale and translate",
            lo.x,
            hi.x,
            lo.y,
            hi.y,
            lo.z,
            hi.z,
            match w.units {
                crate::scene::LengthUnit::M => "m",
                crate::scene::LengthUnit::Cm => "cm",
                crate::scene::LengthUnit::Mm => "mm",
                crate::scene::LengthUnit::In => "in",
            }
        )));
    }
    let insert = w.role == WallRole::Insert;
    let mesh = MeshWall::new(&shown, &soup, insert).map_err(|e| {
        bad(match e {
            WallError::Mesh { message, .. } if message.starts_with("not watertight") => format!(
                "{message}: an insert must be closed (role = \"surface\" for a sheet, \"vessel\" for the chamber's wall)"
            ),
            e => e.to_string(),
        })
    })?;
    if w.role != WallRole::Surface
        && let Some((a, b)) = mesh.inconsistent_edge()
    {
        return Err(bad(format!(
            "the triangles are not consistently oriented: two run along the edge {a}-{b} the same way, so their normals disagree about the solid side"
        )));
    }
    match w.role {
        WallRole::Insert => {
            let v = mesh.signed_volume();
            if v <= 0.0 {
                return Err(bad(format!(
                    "inverted normals: the closed mesh's signed volume is {v:.4e} m3 (its normals point in); an insert's point out (flip = true turns them over)"
                )));
            }
        }
        WallRole::Vessel => {
            // The chamber's axis at half the filling's height is in the
            // vessel: it must lie in front of the surface.
            let probe = Vector3::new(0.0, 0.0, 0.5 * scene.fill_height().min(top));
            if mesh.is_behind(&probe) {
                return Err(bad(format!(
                    "inverted normals: the chamber's axis at z = {:.4} m lies behind the vessel's surface; a vessel's normals point into it (flip = true turns them over)",
                    probe.z
                )));
            }
        }
        WallRole::Surface => {}
    }
    let solid = if w.blocks_gas && w.role != WallRole::Surface {
        MeshSolid::Behind
    } else {
        MeshSolid::None
    };
    Ok(mesh.with_solid(solid))
}
