//! The Wurster coater: a draft tube of finite wall thickness standing
//! `gap` above the distributor plate, over a bottom-spray nozzle on the
//! plate's centre (optionally with its body as a wall).
//!
//! The paper (Table 1) gives the gap (15 mm = 5 d), the zone velocities
//! (11 m/s under the tube, 4 m/s under the annulus) and the flows (600 m3/h
//! fluidization, 7 m3/h atomizing air), not the GF3/GF5 dimensions; the
//! defaults of `scenes/wurster.toml` are chosen to agree with those numbers
//! (a tube of 86 mm bore over a 0.20 m plate passes 599 m3/h at those
//! velocities; the book's apparatus chapter derives them).

use granflow_walls::{End, Frame, Primitive, Rim, Wall, WallError, WallSet};
use nalgebra::Vector3;

use super::Tube;
use crate::scene::Scene;

/// Add the draft tube (and the nozzle body, if the scene gives one).
pub fn add_walls(
    scene: &Scene,
    walls: &mut WallSet,
    names: &mut Vec<&'static str>,
) -> Result<Tube, WallError> {
    let t = scene
        .apparatus
        .draft_tube
        .as_ref()
        .expect("a validated Wurster scene has a draft tube");
    let inner = 0.5 * t.inner_diameter;
    let outer = inner + t.wall_thickness;
    walls.push(Wall::primitive(Primitive::Tube {
        frame: Frame::new(Vector3::new(0.0, 0.0, t.gap), Vector3::z())?,
        inner,
        outer,
        length: t.length,
        rim: Rim::Rounded,
    })?);
    names.push("draft tube");
    let n = &scene.apparatus.nozzle;
    if n.body_diameter > 0.0 {
        let frame = Frame::new(Vector3::zeros(), Vector3::z())?;
        walls.push(Wall::primitive(Primitive::Cylinder {
            frame,
            radius: 0.5 * n.body_diameter,
            length: n.tip_height,
            side: granflow_walls::Side::Outside,
            ends: [End::Joined, End::Free],
        })?);
        names.push("nozzle body");
        walls.push(Wall::primitive(Primitive::Disk {
            frame: Frame::new(Vector3::new(0.0, 0.0, n.tip_height), Vector3::z())?,
            radius: 0.5 * n.body_diameter,
        })?);
        names.push("nozzle tip");
    }
    Ok(Tube {
        bottom: t.gap,
        top: t.gap + t.length,
        inner,
        outer,
    })
}
