//! Walls placed in the world, possibly moving, and the contact query.

use nalgebra::{Rotation3, Unit, Vector3};

use crate::mesh::MeshWall;
use crate::primitives::{Primitive, Touch};

/// What a wall is to the gas.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum GasRole {
    /// It blocks the gas where it is solid.
    #[default]
    Solid,
    /// A porous plate (the distributor): a wall for particles, for the gas a
    /// flow boundary that is open by the given fraction.
    Porous {
        /// Open area fraction in (0, 1].
        porosity: f64,
    },
    /// Invisible to the gas.
    Transparent,
}

/// The shape of a wall, in its own frame.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// An analytic primitive.
    Primitive(Primitive),
    /// A triangle mesh.
    Mesh(Box<MeshWall>),
}

/// One sphere-wall contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    /// Overlap `radius - distance` (m), > 0.
    pub overlap: f64,
    /// Unit normal from the wall to the sphere centre.
    pub normal: Vector3<f64>,
    /// Contact point on the wall surface (m).
    pub point: Vector3<f64>,
    /// The touched feature (stable per wall).
    pub feature: u32,
    /// Velocity of the wall at the contact point (m/s).
    pub wall_velocity: Vector3<f64>,
}

/// A wall: geometry, pose, rigid motion and gas role.
#[derive(Debug, Clone)]
pub struct Wall {
    /// Shape in the wall's frame.
    pub geometry: Geometry,
    /// Rotation of the wall frame.
    pub rotation: Rotation3<f64>,
    /// Position of the wall frame's origin (m).
    pub translation: Vector3<f64>,
    /// Velocity of the frame origin (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity about the frame origin (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Role for the gas.
    pub gas: GasRole,
}

impl Wall {
    /// A fixed wall.
    pub fn fixed(geometry: Geometry) -> Self {
        Self {
            geometry,
            rotation: Rotation3::identity(),
            translation: Vector3::zeros(),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            gas: GasRole::Solid,
        }
    }

    /// A fixed primitive (validated).
    pub fn primitive(p: Primitive) -> Result<Self, crate::WallError> {
        p.validate()?;
        Ok(Self::fixed(Geometry::Primitive(p)))
    }

    /// With a gas role.
    pub fn with_gas(mut self, gas: GasRole) -> Self {
        self.gas = gas;
        self
    }

    /// Velocity of the wall material at world point `q`.
    #[inline]
    pub fn velocity_at(&self, q: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.angular_velocity.cross(&(q - self.translation))
    }

    /// Move the wall by its velocities over `dt` (rotation about its origin).
    pub fn advance(&mut self, dt: f64) {
        self.translation += self.velocity * dt;
        let w = self.angular_velocity * dt;
        if w.norm() > 0.0 {
            self.rotation =
                Rotation3::from_axis_angle(&Unit::new_normalize(w), w.norm()) * self.rotation;
        }
    }

    fn to_world(&self, t: Touch) -> Touch {
        Touch {
            distance: t.distance,
            normal: self.rotation * t.normal,
            point: self.rotation * t.point + self.translation,
            feature: t.feature,
        }
    }

    /// Closest points of the wall within `reach` of world point `p`
    /// (appended to `out`, in world coordinates).
    pub fn touches(&self, p: &Vector3<f64>, reach: f64, out: &mut Vec<Touch>) {
        let local = self.rotation.inverse() * (p - self.translation);
        match &self.geometry {
            Geometry::Primitive(g) => {
                if let Some(t) = g.touch(&local).filter(|t| t.distance <= reach) {
                    out.push(self.to_world(t));
                }
            }
            Geometry::Mesh(m) => {
                let start = out.len();
                m.touches(&local, reach, out);
                for t in &mut out[start..] {
                    *t = self.to_world(*t);
                }
            }
        }
    }

    /// Whether the wall comes within `reach` of world point `p`, as the
    /// distance of its nearest part (`None` beyond reach); for a mesh, the
    /// triangles that may (appended to `tris`, see
    /// [`MeshWall::candidates`]). The distance is that of the wall's
    /// surface with its joined ends (see [`Primitive::candidate_distance`]):
    /// no touch [`Wall::touches`] reports after `p` moves by `delta` is
    /// nearer than it less `delta`, so a DEM may keep the candidates of a
    /// reach `r + skin` while a particle moves less than the skin, and skip
    /// a candidate whose distance, less what the particle moved since, is
    /// beyond its contact reach.
    pub fn candidates(&self, p: &Vector3<f64>, reach: f64, tris: &mut Vec<u32>) -> Option<f64> {
        let local = self.rotation.inverse() * (p - self.translation);
        match &self.geometry {
            Geometry::Primitive(g) => Some(g.candidate_distance(&local)).filter(|d| *d <= reach),
            Geometry::Mesh(m) => m.candidates(&local, reach, tris),
        }
    }

    /// [`Wall::touches`] restricted, for a mesh, to the triangles `tris`
    /// (from [`Wall::candidates`]); a primitive ignores them. Returns the
    /// candidate distance (as [`Wall::candidates`] measures it) of the
    /// nearest of them, in reach or not: a DEM can renew its bound on when
    /// the particle may next come within reach.
    pub fn touches_among(
        &self,
        p: &Vector3<f64>,
        reach: f64,
        tris: &[u32],
        out: &mut Vec<Touch>,
    ) -> f64 {
        let local = self.rotation.inverse() * (p - self.translation);
        match &self.geometry {
            Geometry::Primitive(g) => match g.touch(&local) {
                Some(t) => {
                    if t.distance <= reach {
                        out.push(self.to_world(t));
                    }
                    t.distance
                }
                // Beyond a joined end: no touch, but the rim is this near.
                None => g.candidate_distance(&local),
            },
            Geometry::Mesh(m) => {
                let start = out.len();
                let nearest = m.touches_among(&local, reach, tris, out);
                for t in &mut out[start..] {
                    *t = self.to_world(*t);
                }
                nearest
            }
        }
    }

    /// The contacts of a sphere of `radius` at `centre` (appended to `out`).
    pub fn contacts(&self, centre: &Vector3<f64>, radius: f64, out: &mut Vec<WallContact>) {
        let mut ts = Vec::with_capacity(4);
        self.touches(centre, radius, &mut ts);
        for t in ts {
            let overlap = radius - t.distance;
            if overlap > 0.0 {
                out.push(WallContact {
                    overlap,
                    normal: t.normal,
                    point: t.point,
                    feature: t.feature,
                    wall_velocity: self.velocity_at(&t.point),
                });
            }
        }
    }

    /// Whether world point `p` is inside the wall's solid (for the gas):
    /// behind a plane or a one-sided shell (within its length), inside a
    /// tube's wall, on a mesh's solid side ([`crate::MeshSolid`]). Thin
    /// disks and annuli have no volume.
    pub fn solid_at(&self, p: &Vector3<f64>) -> bool {
        let local = self.rotation.inverse() * (p - self.translation);
        match &self.geometry {
            Geometry::Primitive(g) => match g {
                Primitive::Disk { .. } | Primitive::Annulus { .. } => false,
                Primitive::Cylinder { .. } | Primitive::Frustum { .. } => g
                    .touch(&local)
                    .is_some_and(|t| t.distance < 0.0 && t.feature == 0),
                _ => g.touch(&local).is_some_and(|t| t.distance < 0.0),
            },
            Geometry::Mesh(m) => m.solid_at(&local),
        }
    }
}

impl Wall {
    /// Whether the ball of radius `r` about world point `c` is all solid
    /// (`Some(true)`) or all free (`Some(false)`) for the gas as far as this
    /// wall goes, or `None` where that needs the points themselves: a mesh
    /// no triangle of which comes within `r`, a wall the gas does not see;
    /// a primitive always answers `None` (its own test is cheap).
    pub fn uniform_solid(&self, c: &Vector3<f64>, r: f64) -> Option<bool> {
        if self.gas != GasRole::Solid {
            return Some(false);
        }
        match &self.geometry {
            Geometry::Mesh(m) => {
                let local = self.rotation.inverse() * (c - self.translation);
                m.uniform_solid(&local, r)
            }
            Geometry::Primitive(_) => None,
        }
    }
}

/// A set of walls with a broad phase: the walls whose bounds are near a
/// point (planes and infinite walls are always near).
#[derive(Debug, Clone, Default)]
pub struct WallSet {
    walls: Vec<Wall>,
    scratch: Vec<Touch>,
}

impl WallSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a wall; its index.
    pub fn push(&mut self, w: Wall) -> usize {
        self.walls.push(w);
        self.walls.len() - 1
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Mutable walls (to move them).
    pub fn walls_mut(&mut self) -> &mut [Wall] {
        &mut self.walls
    }

    /// All contacts of a sphere, tagged with the wall index (appended).
    pub fn contacts(
        &mut self,
        centre: &Vector3<f64>,
        radius: f64,
        out: &mut Vec<(usize, WallContact)>,
    ) {
        for (i, w) in self.walls.iter().enumerate() {
            self.scratch.clear();
            w.touches(centre, radius, &mut self.scratch);
            for t in &self.scratch {
                let overlap = radius - t.distance;
                if overlap > 0.0 {
                    out.push((
                        i,
                        WallContact {
                            overlap,
                            normal: t.normal,
                            point: t.point,
                            feature: t.feature,
                            wall_velocity: w.velocity_at(&t.point),
                        },
                    ));
                }
            }
        }
    }

    /// Whether `p` is inside any wall that is solid for the gas.
    pub fn solid_at(&self, p: &Vector3<f64>) -> bool {
        self.walls
            .iter()
            .any(|w| w.gas == GasRole::Solid && w.solid_at(p))
    }

    /// Each wall's [`Wall::uniform_solid`] over the ball of radius `r`
    /// about `c`, for [`WallSet::solid_at_given`].
    pub fn uniform_solid(&self, c: &Vector3<f64>, r: f64) -> Vec<Option<bool>> {
        self.walls.iter().map(|w| w.uniform_solid(c, r)).collect()
    }

    /// [`WallSet::solid_at`] for a point in a ball whose walls' answers
    /// `uniform` holds (from [`WallSet::uniform_solid`]): the same result,
    /// asking only the walls that did not answer for the whole ball.
    pub fn solid_at_given(&self, p: &Vector3<f64>, uniform: &[Option<bool>]) -> bool {
        self.walls.iter().zip(uniform).any(|(w, u)| match u {
            Some(s) => *s,
            None => w.gas == GasRole::Solid && w.solid_at(p),
        })
    }
}
