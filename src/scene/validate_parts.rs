//! Range and consistency checks of a scene's parts (`[[walls]]`,
//! `[[nozzle]]`, `[[tube]]`, `[[zone]]`) and of which parts a kind has:
//! each error names the part's key (`nozzle[1].tip`), the value and what
//! was expected. What needs the geometry built (an STL's file, closure and
//! normals, a tip inside a wall, a part outside the gas mesh) is checked
//! where the apparatus is built.

use std::f64::consts::PI;

use super::validate::{above, range};
use super::{Kind, PrimitiveKey, Scene, ZoneShapeKey};
use crate::error::SceneError;

/// A direction's components finite and not all zero.
fn direction(key: &str, v: [f64; 3]) -> Result<(), SceneError> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if v.iter().all(|x| x.is_finite()) && n > 0.0 {
        Ok(())
    } else {
        Err(SceneError::value(
            key,
            format!("{v:?}"),
            "expected a finite, non-zero vector",
        ))
    }
}

fn finite3(key: &str, v: [f64; 3]) -> Result<(), SceneError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SceneError::value(
            key,
            format!("{v:?}"),
            "expected finite components",
        ))
    }
}

fn unique<'a>(list: &str, names: impl Iterator<Item = &'a str>) -> Result<(), SceneError> {
    let mut seen: Vec<&str> = Vec::new();
    for (k, n) in names.enumerate() {
        if n.is_empty() || n.len() > 100 {
            return Err(SceneError::value(
                &format!("{list}[{k}].name"),
                format!("{n:?}"),
                "expected a name of 1 to 100 characters",
            ));
        }
        if seen.contains(&n) {
            return Err(SceneError::value(
                &format!("{list}[{k}].name"),
                format!("{n:?}"),
                format!("expected names unique among the {list} parts"),
            ));
        }
        seen.push(n);
    }
    Ok(())
}

impl Scene {
    /// Which parts the kind has, then each listed part's values.
    pub(super) fn validate_parts(&self) -> Result<(), SceneError> {
        let a = &self.apparatus;
        match self.scene.kind {
            Kind::Custom => {
                if a.nozzle.is_some() {
                    return Err(SceneError::value(
                        "apparatus.nozzle",
                        "(given)",
                        "a custom scene lists its nozzles as [[nozzle]] parts",
                    ));
                }
                if a.draft_tube.is_some() {
                    return Err(SceneError::value(
                        "apparatus.draft_tube",
                        "(given)",
                        "a custom scene lists its draft tubes as [[tube]] parts",
                    ));
                }
            }
            Kind::Wurster | Kind::TopSpray => {
                if a.nozzle.is_none() {
                    return Err(SceneError::value(
                        "apparatus.nozzle",
                        "(missing)",
                        format!(
                            "a {} scene needs its nozzle (scene.kind = \"custom\" lists [[nozzle]] parts instead)",
                            self.scene.kind.name()
                        ),
                    ));
                }
            }
        }
        unique("walls", self.walls.iter().map(|w| w.name.as_str()))?;
        unique("nozzle", self.nozzle.iter().map(|w| w.name.as_str()))?;
        unique("tube", self.tube.iter().map(|w| w.name.as_str()))?;
        unique("zone", self.zone.iter().map(|w| w.name.as_str()))?;
        if let Some(k) = self.nozzle.iter().position(|n| n.name == "nozzle")
            && a.nozzle.is_some()
        {
            return Err(SceneError::value(
                &format!("nozzle[{k}].name"),
                "\"nozzle\"",
                "the preset's nozzle is called \"nozzle\": expected another name",
            ));
        }
        for k in 0..self.walls.len() {
            self.validate_wall(k)?;
        }
        let parts = self.parts();
        for n in parts
            .nozzles
            .iter()
            .filter(|n| n.key.starts_with("nozzle["))
        {
            self.validate_nozzle(n)?;
        }
        for t in parts.tubes.iter().filter(|t| t.key.starts_with("tube[")) {
            self.validate_tube(t)?;
        }
        // Tubes side by side: room for particles between their walls.
        let d = self.max_diameter();
        for (i, t) in parts.tubes.iter().enumerate() {
            for u in &parts.tubes[..i] {
                let gap = ((t.centre[0] - u.centre[0]).powi(2)
                    + (t.centre[1] - u.centre[1]).powi(2))
                .sqrt()
                    - (0.5 * t.inner_diameter + t.wall_thickness)
                    - (0.5 * u.inner_diameter + u.wall_thickness);
                if gap < 1.5 * d {
                    return Err(SceneError::value(
                        &format!("{}.centre", t.key),
                        format!("{:?}", t.centre),
                        format!(
                            "the tube {:?} overlaps or nearly touches the tube {:?}: {gap:.4} m between their walls, expected at least 1.5 particle diameters",
                            t.name, u.name
                        ),
                    ));
                }
            }
        }
        let mut fed: Vec<usize> = Vec::new();
        for z in parts.zones.iter() {
            if z.key.starts_with("zone[") {
                self.validate_zone(z, parts.nozzles.len())?;
            }
            if z.deposit {
                if fed.contains(&z.nozzle) {
                    return Err(SceneError::value(
                        &format!("{}.deposit", z.key),
                        "true",
                        format!(
                            "the nozzle {:?} already feeds a deposit zone: each nozzle's suspension goes to one zone (make this one a probe, deposit = false)",
                            parts.nozzles[z.nozzle].name
                        ),
                    ));
                }
                fed.push(z.nozzle);
            }
        }
        Ok(())
    }

    fn validate_wall(&self, k: usize) -> Result<(), SceneError> {
        let w = &self.walls[k];
        let key = |s: &str| format!("walls[{k}].{s}");
        match (&w.stl, w.primitive) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(SceneError::value(
                    &format!("walls[{k}]"),
                    format!("{:?}", w.name),
                    "expected exactly one of stl = \"FILE\" and primitive = \"...\"",
                ));
            }
            (Some(f), None) if f.is_empty() => {
                return Err(SceneError::value(
                    &key("stl"),
                    "\"\"",
                    "expected a file name",
                ));
            }
            _ => {}
        }
        above(&key("scale"), w.scale, 0.0, 1e6, "")?;
        finite3(&key("rotate"), w.rotate)?;
        finite3(&key("translate"), w.translate)?;
        if let Some(p) = w.primitive {
            finite3(&key("origin"), w.origin)?;
            direction(&key("axis"), w.axis)?;
            let positive = |name: &str, v: f64| above(&key(name), v, 0.0, 20.0, "m");
            match p {
                PrimitiveKey::Cylinder => {
                    positive("radius", w.radius)?;
                    positive("length", w.length)?;
                }
                PrimitiveKey::Frustum => {
                    range(&key("radius"), w.radius, 0.0, 20.0, "m")?;
                    range(&key("top_radius"), w.top_radius, 0.0, 20.0, "m")?;
                    if w.radius == w.top_radius {
                        return Err(SceneError::value(
                            &key("top_radius"),
                            w.top_radius,
                            "expected a radius other than `radius` (equal radii: primitive = \"cylinder\")",
                        ));
                    }
                    positive("length", w.length)?;
                }
                PrimitiveKey::Tube | PrimitiveKey::Annulus => {
                    range(&key("inner_radius"), w.inner_radius, 0.0, 20.0, "m")?;
                    if !(w.outer_radius > w.inner_radius && w.outer_radius <= 20.0) {
                        return Err(SceneError::value(
                            &key("outer_radius"),
                            w.outer_radius,
                            format!(
                                "expected a radius above inner_radius = {} m",
                                w.inner_radius
                            ),
                        ));
                    }
                    if p == PrimitiveKey::Tube {
                        positive("length", w.length)?;
                    }
                }
                PrimitiveKey::Disk => positive("radius", w.radius)?,
            }
        }
        Ok(())
    }

    fn validate_nozzle(&self, n: &super::NozzleSpec) -> Result<(), SceneError> {
        let key = |s: &str| format!("{}.{s}", n.key);
        let top = self.chamber_top();
        finite3(&key("tip"), n.tip)?;
        direction(&key("direction"), n.direction)?;
        let rho = (n.tip[0] * n.tip[0] + n.tip[1] * n.tip[1]).sqrt();
        if !(n.tip[2] > 0.0 && n.tip[2] < top && rho < self.chamber_radius(n.tip[2])) {
            return Err(SceneError::value(
                &key("tip"),
                format!("{:?}", n.tip),
                format!(
                    "expected the tip inside the chamber's envelope: above the plate, below the top ({top} m), within its radius ({} m at that height)",
                    self.chamber_radius(n.tip[2].clamp(0.0, top))
                ),
            ));
        }
        range(&key("flow_rate"), n.flow_rate, 0.0, 10.0, "m3/s")?;
        above(&key("exit_area"), n.exit_area, 0.0, 1.0, "m2")?;
        let (u, c) = (n.exit_velocity(), self.nozzle_sound_speed());
        if u > c {
            return Err(SceneError::value(
                &key("exit_area"),
                n.exit_area,
                format!(
                    "flow_rate / exit_area = {u:.4e} m/s, above the speed of sound at the nozzle ({c:.1} m/s): Mach {:.2}; expected an exit of at least {:.3e} m2",
                    u / c,
                    n.flow_rate / c
                ),
            ));
        }
        above(
            &key("momentum_radius"),
            n.momentum_radius,
            0.0,
            self.chamber_radius(n.tip[2]),
            "m (inside the chamber at the tip's height)",
        )?;
        above(&key("momentum_length"), n.momentum_length, 0.0, top, "m")?;
        range(
            &key("suspension_rate"),
            n.suspension_rate,
            0.0,
            10.0,
            "kg/s",
        )?;
        range(&key("body_diameter"), n.body_diameter, 0.0, 1.0, "m")?;
        if n.body_diameter > 0.0
            && !(n.direction[0] == 0.0 && n.direction[1] == 0.0 && n.direction[2] > 0.0)
        {
            return Err(SceneError::value(
                &key("body_diameter"),
                n.body_diameter,
                "a nozzle body standing on the plate needs the nozzle to spray straight up, direction = [0, 0, 1]",
            ));
        }
        Ok(())
    }

    fn validate_tube(&self, t: &super::TubeSpec) -> Result<(), SceneError> {
        let key = |s: &str| format!("{}.{s}", t.key);
        let d = self.max_diameter();
        let top = self.chamber_top();
        if !t.centre.iter().all(|x| x.is_finite()) {
            return Err(SceneError::value(
                &key("centre"),
                format!("{:?}", t.centre),
                "expected finite components",
            ));
        }
        range(
            &key("inner_diameter"),
            t.inner_diameter,
            3.0 * d,
            10.0,
            "m (at least 3 particle diameters)",
        )?;
        above(&key("wall_thickness"), t.wall_thickness, 0.0, 0.1, "m")?;
        above(&key("length"), t.length, 0.0, 20.0, "m")?;
        range(
            &key("gap"),
            t.gap,
            2.0 * d,
            10.0,
            "m (particles must pass under the tube: at least 2 particle diameters)",
        )?;
        if t.gap + t.length >= top {
            return Err(SceneError::value(
                &key("length"),
                t.length,
                format!(
                    "the tube's top ({} m) is above the chamber's top ({top} m)",
                    t.gap + t.length
                ),
            ));
        }
        let outer = 0.5 * t.inner_diameter + t.wall_thickness;
        let off = (t.centre[0] * t.centre[0] + t.centre[1] * t.centre[1]).sqrt();
        let room = (0..=20)
            .map(|k| self.chamber_radius(t.gap + t.length * k as f64 / 20.0))
            .fold(f64::INFINITY, f64::min);
        if off + outer + 1.5 * d > room {
            return Err(SceneError::value(
                &key("centre"),
                format!("{:?}", t.centre),
                format!(
                    "the tube (outer radius {outer} m, axis {off:.4} m off the chamber's) does not fit the chamber (radius {room} m along the tube) with 1.5 particle diameters to spare"
                ),
            ));
        }
        Ok(())
    }

    fn validate_zone(&self, z: &super::ZoneSpec, nozzles: usize) -> Result<(), SceneError> {
        let key = |s: &str| format!("{}.{s}", z.key);
        if z.nozzle >= nozzles {
            let k: usize = z.key[5..z.key.len() - 1].parse().unwrap_or(0);
            return Err(SceneError::value(
                &key("nozzle"),
                format!(
                    "{:?}",
                    self.zone
                        .get(k)
                        .and_then(|p| p.nozzle.clone())
                        .unwrap_or_default()
                ),
                if nozzles == 0 {
                    "the scene has no nozzle to hang the zone from".to_string()
                } else {
                    "expected the name of one of the scene's nozzles (\"nozzle\" is a preset's)"
                        .to_string()
                },
            ));
        }
        if z.deposit && !self.spray.enabled {
            return Err(SceneError::value(
                &key("deposit"),
                "true",
                "spray.enabled = false: no zone deposits (make it a probe, deposit = false)",
            ));
        }
        above(&key("angle"), z.angle, 0.0, PI * 0.999, "rad (full angle)")?;
        above(&key("length"), z.length, 0.0, self.chamber_top(), "m")?;
        if z.levels == 0 || z.levels > 10_000 {
            return Err(SceneError::value(
                &key("levels"),
                z.levels,
                "expected 1 to 10,000",
            ));
        }
        match z.shape {
            ZoneShapeKey::Bicone => {
                if !(z.inner_angle >= 0.0 && z.inner_angle < z.angle) {
                    return Err(SceneError::value(
                        &key("inner_angle"),
                        z.inner_angle,
                        format!("expected a value in [0, angle = {})", z.angle),
                    ));
                }
            }
            ZoneShapeKey::Cylinder => above(&key("radius"), z.radius, 0.0, 10.0, "m")?,
            ZoneShapeKey::Cone => {}
        }
        if z.shape != ZoneShapeKey::Bicone {
            range(&key("inner_angle"), z.inner_angle, 0.0, PI, "rad")?;
        }
        if z.shape != ZoneShapeKey::Cylinder {
            range(&key("radius"), z.radius, 0.0, 10.0, "m (0: unused)")?;
        }
        Ok(())
    }
}
