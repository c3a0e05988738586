//! Range and consistency checks of a scene's apparatus and spray zone:
//! the chamber profile, the distributor zones, the draft tube, the nozzle
//! (its exit below the speed of sound) and the zone; each error names the
//! key, the value and what was expected.

use std::f64::consts::PI;

use super::validate::{above, range};
use super::{Kind, Scene};
use crate::error::SceneError;

impl Scene {
    pub(super) fn validate_apparatus(&self) -> Result<(), SceneError> {
        let a = &self.apparatus;
        let d = self.max_diameter();
        if a.chamber.len() < 2 {
            return Err(SceneError::value(
                "apparatus.chamber",
                format!("{} points", a.chamber.len()),
                "expected at least two [height, diameter] points",
            ));
        }
        if a.chamber[0][0] != 0.0 {
            return Err(SceneError::value(
                "apparatus.chamber[0][0]",
                a.chamber[0][0],
                "expected the profile to start at the plate, height 0",
            ));
        }
        for (k, p) in a.chamber.iter().enumerate() {
            range(&format!("apparatus.chamber[{k}][0]"), p[0], 0.0, 20.0, "m")?;
            range(
                &format!("apparatus.chamber[{k}][1]"),
                p[1],
                4.0 * d,
                20.0,
                "m (at least 4 particle diameters)",
            )?;
            if k > 0 && p[0] <= a.chamber[k - 1][0] {
                return Err(SceneError::value(
                    &format!("apparatus.chamber[{k}][0]"),
                    p[0],
                    "expected heights increasing up the profile",
                ));
            }
        }
        let zones = &a.distributor.zone;
        if zones.is_empty() {
            return Err(SceneError::value(
                "apparatus.distributor.zone",
                "[]",
                "expected at least one zone",
            ));
        }
        let plate = 0.5 * a.chamber[0][1];
        let mut inner = 0.0;
        let mut last_ring = None;
        for (k, z) in zones.iter().enumerate() {
            range(
                &format!("apparatus.distributor.zone[{k}].velocity"),
                z.velocity,
                0.0,
                200.0,
                "m/s",
            )?;
            above(
                &format!("apparatus.distributor.zone[{k}].porosity"),
                z.porosity,
                0.0,
                1.0,
                "",
            )?;
            if z.is_patch() {
                self.validate_patch(k, plate)?;
                continue;
            }
            let key = format!("apparatus.distributor.zone[{k}].outer_radius");
            if !(z.outer_radius > inner && z.outer_radius <= plate * (1.0 + 1e-9)) {
                return Err(SceneError::value(
                    &key,
                    z.outer_radius,
                    format!(
                        "expected a radius above the previous zone's ({inner} m) and at most the plate's ({plate} m)"
                    ),
                ));
            }
            inner = z.outer_radius;
            last_ring = Some(k);
        }
        let Some(last_ring) = last_ring else {
            return Err(SceneError::value(
                "apparatus.distributor.zone",
                format!("{} patches", zones.len()),
                "expected at least one ring zone (outer_radius, no centre or polygon) reaching the plate's edge",
            ));
        };
        if (inner - plate).abs() > 1e-9 * plate {
            return Err(SceneError::value(
                &format!("apparatus.distributor.zone[{last_ring}].outer_radius"),
                inner,
                format!(
                    "expected the last zone to reach the plate's edge, radius {plate} m (apparatus.chamber[0][1] / 2)"
                ),
            ));
        }
        // Patches apart from each other (their holding circles).
        for (i, z) in zones.iter().enumerate().filter(|(_, z)| z.is_patch()) {
            let (c, r) = z.patch_circle();
            for (j, y) in zones[..i].iter().enumerate().filter(|(_, y)| y.is_patch()) {
                let (cy, ry) = y.patch_circle();
                let dist = ((c[0] - cy[0]).powi(2) + (c[1] - cy[1]).powi(2)).sqrt();
                if dist < r + ry {
                    return Err(SceneError::value(
                        &format!("apparatus.distributor.zone[{i}]"),
                        format!("a patch about ({:.4}, {:.4})", c[0], c[1]),
                        format!(
                            "it overlaps zone[{j}] (circles of {r:.4} and {ry:.4} m about centres {dist:.4} m apart): patches may not overlap"
                        ),
                    ));
                }
            }
        }
        if let Some(q) = self.operating_flow_rate() {
            let zq = self.distributor_flow();
            if (zq - q).abs() > 0.01 * q {
                return Err(SceneError::value(
                    "gas.flow_rate",
                    q,
                    format!(
                        "the distributor zones pass {zq:.5} m3/s at operating conditions; expected them to agree within 1 %"
                    ),
                ));
            }
        }
        let top = self.chamber_top();
        match (self.scene.kind, &a.draft_tube) {
            (Kind::Wurster, None) => {
                return Err(SceneError::value(
                    "apparatus.draft_tube",
                    "(missing)",
                    "a Wurster scene needs a draft tube",
                ));
            }
            (Kind::TopSpray, Some(_)) => {
                return Err(SceneError::value(
                    "apparatus.draft_tube",
                    "(given)",
                    "a top-spray scene has no draft tube (scene.kind = \"wurster\" has one)",
                ));
            }
            (Kind::Wurster, Some(t)) => {
                range(
                    "apparatus.draft_tube.inner_diameter",
                    t.inner_diameter,
                    3.0 * d,
                    10.0,
                    "m (at least 3 particle diameters)",
                )?;
                above(
                    "apparatus.draft_tube.wall_thickness",
                    t.wall_thickness,
                    0.0,
                    0.1,
                    "m",
                )?;
                above("apparatus.draft_tube.length", t.length, 0.0, 20.0, "m")?;
                range(
                    "apparatus.draft_tube.gap",
                    t.gap,
                    1.5 * d,
                    10.0,
                    "m (particles must pass under the tube: at least 1.5 diameters)",
                )?;
                let outer = 0.5 * t.inner_diameter + t.wall_thickness;
                let room = (0..=20)
                    .map(|k| self.chamber_radius(t.gap + t.length * k as f64 / 20.0))
                    .fold(f64::INFINITY, f64::min);
                if outer + 1.5 * d > room {
                    return Err(SceneError::value(
                        "apparatus.draft_tube.inner_diameter",
                        t.inner_diameter,
                        format!(
                            "the tube (outer radius {outer} m) does not fit the chamber (radius {room} m along the tube) with an annulus of 1.5 particle diameters"
                        ),
                    ));
                }
                if t.gap + t.length >= top {
                    return Err(SceneError::value(
                        "apparatus.draft_tube.length",
                        t.length,
                        format!(
                            "the tube's top ({} m) is above the chamber's top ({top} m)",
                            t.gap + t.length
                        ),
                    ));
                }
            }
            (Kind::TopSpray | Kind::Custom, None) | (Kind::Custom, Some(_)) => {}
        }
        let Some(n) = &a.nozzle else {
            return Ok(());
        };
        if !(n.tip_height > 0.0 && n.tip_height < top) {
            return Err(SceneError::value(
                "apparatus.nozzle.tip_height",
                n.tip_height,
                format!(
                    "expected the tip inside the chamber and the gas mesh, above the plate and below the top ({top} m)"
                ),
            ));
        }
        range("apparatus.nozzle.flow_rate", n.flow_rate, 0.0, 10.0, "m3/s")?;
        above("apparatus.nozzle.exit_area", n.exit_area, 0.0, 1.0, "m2")?;
        // The jet enters as an incompressible momentum source: an exit
        // faster than sound at the nozzle's gas state is no such jet.
        let (u, c) = (self.nozzle_exit_velocity(), self.nozzle_sound_speed());
        if u > c {
            return Err(SceneError::value(
                "apparatus.nozzle.exit_area",
                n.exit_area,
                format!(
                    "apparatus.nozzle.flow_rate / exit_area = {:e} / {:e} = {u:.4e} m/s, above the speed of sound at the nozzle ({c:.1} m/s at {:.2} K): Mach {:.2}; expected an exit of at least {:.3e} m2",
                    n.flow_rate,
                    n.exit_area,
                    self.nozzle_gas_temperature(),
                    u / c,
                    n.flow_rate / c
                ),
            ));
        }
        above(
            "apparatus.nozzle.momentum_radius",
            n.momentum_radius,
            0.0,
            self.chamber_radius(n.tip_height),
            "m (inside the chamber at the tip's height)",
        )?;
        above(
            "apparatus.nozzle.momentum_length",
            n.momentum_length,
            0.0,
            top,
            "m",
        )?;
        range(
            "apparatus.nozzle.body_diameter",
            n.body_diameter,
            0.0,
            1.0,
            "m",
        )?;
        if n.body_diameter > 0.0 {
            if n.direction != super::Direction::Up {
                return Err(SceneError::value(
                    "apparatus.nozzle.body_diameter",
                    n.body_diameter,
                    "a nozzle body standing on the plate needs direction = \"up\"",
                ));
            }
            let limit = a
                .draft_tube
                .as_ref()
                .map_or(plate, |t| 0.5 * t.inner_diameter);
            if 0.5 * n.body_diameter >= limit {
                return Err(SceneError::value(
                    "apparatus.nozzle.body_diameter",
                    n.body_diameter,
                    format!("expected a body narrower than the tube or plate (radius {limit} m)"),
                ));
            }
        }
        Ok(())
    }

    /// A disk or polygon patch of the plate: inside it, of positive area.
    fn validate_patch(&self, k: usize, plate: f64) -> Result<(), SceneError> {
        let z = &self.apparatus.distributor.zone[k];
        let key = |s: &str| format!("apparatus.distributor.zone[{k}].{s}");
        match (&z.centre, &z.polygon) {
            (Some(_), Some(_)) => Err(SceneError::value(
                &key("polygon"),
                "(given with a centre)",
                "expected a disk (centre and outer_radius) or a polygon, not both",
            )),
            (Some(c), None) => {
                if !c.iter().all(|x| x.is_finite()) {
                    return Err(SceneError::value(
                        &key("centre"),
                        format!("{c:?}"),
                        "expected finite components",
                    ));
                }
                above(&key("outer_radius"), z.outer_radius, 0.0, plate, "m")?;
                let off = (c[0] * c[0] + c[1] * c[1]).sqrt();
                if off + z.outer_radius > plate * (1.0 + 1e-9) {
                    return Err(SceneError::value(
                        &key("centre"),
                        format!("{c:?}"),
                        format!(
                            "the disk (radius {} m, {off:.4} m off the axis) reaches past the plate's edge ({plate} m)",
                            z.outer_radius
                        ),
                    ));
                }
                Ok(())
            }
            (None, Some(p)) => {
                if p.len() < 3 {
                    return Err(SceneError::value(
                        &key("polygon"),
                        format!("{} vertices", p.len()),
                        "expected at least 3 vertices",
                    ));
                }
                if let Some(v) = p
                    .iter()
                    .find(|v| !(v.iter().all(|x| x.is_finite()) && v[0].hypot(v[1]) <= plate))
                {
                    return Err(SceneError::value(
                        &key("polygon"),
                        format!("{v:?}"),
                        format!("expected every vertex on the plate (radius {plate} m)"),
                    ));
                }
                if z.patch_area() <= 0.0 {
                    return Err(SceneError::value(
                        &key("polygon"),
                        format!("{p:?}"),
                        "expected a polygon of positive area",
                    ));
                }
                Ok(())
            }
            (None, None) => Ok(()),
        }
    }

    pub(super) fn validate_spray(&self) -> Result<(), SceneError> {
        let s = &self.spray;
        above("spray.angle", s.angle, 0.0, PI * 0.999, "rad (full angle)")?;
        above(
            "spray.length",
            s.length,
            0.0,
            self.chamber_top(),
            "m (inside the chamber)",
        )?;
        if s.levels == 0 || s.levels > 10_000 {
            return Err(SceneError::value(
                "spray.levels",
                s.levels,
                "expected 1 to 10,000",
            ));
        }
        range(
            "spray.suspension_rate",
            s.suspension_rate,
            0.0,
            10.0,
            "kg/s",
        )?;
        if s.sample_every == 0 || s.sample_every > self.interval().max(1) * 100 {
            return Err(SceneError::value(
                "spray.sample_every",
                s.sample_every,
                "expected 1 DEM step or more, at most 100 gas steps",
            ));
        }
        // The other shapes' keys are not used, but a value no zone could
        // take is still a mistake in the file.
        if s.shape != super::ZoneShapeKey::Bicone {
            range("spray.inner_angle", s.inner_angle, 0.0, PI, "rad")?;
        }
        if s.shape != super::ZoneShapeKey::Cylinder {
            range("spray.radius", s.radius, 0.0, 10.0, "m (0: unused)")?;
        }
        match s.shape {
            super::ZoneShapeKey::Bicone => {
                if !(s.inner_angle >= 0.0 && s.inner_angle < s.angle) {
                    return Err(SceneError::value(
                        "spray.inner_angle",
                        s.inner_angle,
                        format!("expected a value in [0, spray.angle = {})", s.angle),
                    ));
                }
            }
            super::ZoneShapeKey::Cylinder => {
                above("spray.radius", s.radius, 0.0, 10.0, "m")?;
            }
            super::ZoneShapeKey::Cone => {}
        }
        Ok(())
    }
}
