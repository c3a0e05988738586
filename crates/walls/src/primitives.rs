//! Analytic wall primitives. The axisymmetric ones are handled in their
//! meridional half-plane `(s, rho)` (axial coordinate from the base, distance
//! from the axis): distances there are exact in 3-D for bodies of
//! revolution.

use nalgebra::Vector3;

use crate::error::{WallError, positive, unit};
use crate::meridian::{closest_on_segment, dist};

/// The closest point of a wall to a sphere centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Signed distance from the centre to the wall surface (m); negative
    /// when the centre is behind a one-sided wall or inside a solid one.
    pub distance: f64,
    /// Unit normal from the wall towards the centre's side.
    pub normal: Vector3<f64>,
    /// Closest point of the wall surface (m).
    pub point: Vector3<f64>,
    /// Which part of the wall (face, edge, rim...), stable per wall, so that
    /// a DEM can keep tangential history per wall contact.
    pub feature: u32,
}

/// Which side of a shell the particles are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Inside (rho smaller than the shell's radius): a vessel wall.
    Inside,
    /// Outside.
    Outside,
}

/// Whether a shell's end edge takes contacts (a free end) or leaves them to
/// the wall it joins (a joined end, e.g. a cylinder on a cone).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum End {
    /// The rim circle is a contact feature.
    #[default]
    Free,
    /// No contact beyond this end: the neighbouring wall continues the surface.
    Joined,
}

/// Rim shape of a tube of finite thickness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rim {
    /// Flat ends with square corners.
    Square,
    /// Semicircular (full round) ends of radius thickness / 2.
    Rounded,
}

/// A body-of-revolution frame: base centre and unit axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Base centre (m).
    pub origin: Vector3<f64>,
    /// Unit axis.
    pub axis: Vector3<f64>,
}

impl Frame {
    /// A frame; the axis is normalised (zero is an error).
    pub fn new(origin: Vector3<f64>, axis: Vector3<f64>) -> Result<Self, WallError> {
        if !origin.iter().all(|x| x.is_finite()) {
            return Err(WallError::InvalidParameter {
                name: "origin",
                value: origin.norm(),
                expected: "finite",
            });
        }
        Ok(Self {
            origin,
            axis: unit("axis", axis)?,
        })
    }

    /// `(s, rho, radial unit)`; on the axis the radial unit is an arbitrary
    /// perpendicular.
    #[inline]
    pub fn meridional(&self, p: &Vector3<f64>) -> (f64, f64, Vector3<f64>) {
        let d = p - self.origin;
        let s = d.dot(&self.axis);
        let r = d - self.axis * s;
        let rho = r.norm();
        let e = if rho > 0.0 {
            r / rho
        } else {
            let t = if self.axis.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            (t - self.axis * t.dot(&self.axis)).normalize()
        };
        (s, rho, e)
    }

    #[inline]
    fn lift(&self, q: (f64, f64), n: (f64, f64), e: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (
            self.origin + self.axis * q.0 + e * q.1,
            self.axis * n.0 + e * n.1,
        )
    }
}

/// An analytic wall shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Infinite plane, solid behind `normal` (a half-space): a distributor
    /// plate or a lid.
    Plane {
        /// A point of the plane.
        point: Vector3<f64>,
        /// Unit normal towards the particles.
        normal: Vector3<f64>,
    },
    /// Thin disk, two-sided, normal along the frame axis; features: 0 face, 1 rim.
    Disk {
        /// Centre and normal.
        frame: Frame,
        /// Radius (m).
        radius: f64,
    },
    /// Thin annulus, two-sided; features: 0 face, 1 inner rim, 2 outer rim.
    Annulus {
        /// Centre and normal.
        frame: Frame,
        /// Inner radius (m).
        inner: f64,
        /// Outer radius (m).
        outer: f64,
    },
    /// Cylindrical shell from the frame's base along its axis; one-sided;
    /// features: 0 face, 1 base edge, 2 top edge.
    Cylinder {
        /// Base centre and axis.
        frame: Frame,
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
        /// Particle side.
        side: Side,
        /// Base and top ends.
        ends: [End; 2],
    },
    /// Cone frustum shell, radius `r0` at the base and `r1` at `length`;
    /// one-sided; features as the cylinder's.
    Frustum {
        /// Base centre and axis.
        frame: Frame,
        /// Radius at the base (m).
        r0: f64,
        /// Radius at the top (m).
        r1: f64,
        /// Length (m).
        length: f64,
        /// Particle side.
        side: Side,
        /// Base and top ends.
        ends: [End; 2],
    },
    /// Solid tube of finite wall thickness (the Wurster draft tube): inner
    /// face, outer face and both rims are contact surfaces. Features:
    /// 0 inner face, 1 outer face, 2 base rim, 3 top rim (and, square rims,
    /// 4-7 the corners base-inner, base-outer, top-inner, top-outer).
    Tube {
        /// Base centre and axis.
        frame: Frame,
        /// Inner radius (m).
        inner: f64,
        /// Outer radius (m).
        outer: f64,
        /// Length (m).
        length: f64,
        /// Rim shape.
        rim: Rim,
    },
}

impl Primitive {
    /// Check the dimensions.
    pub fn validate(&self) -> Result<(), WallError> {
        match *self {
            Self::Plane { point, normal } => {
                unit("normal", normal)?;
                if !point.iter().all(|x| x.is_finite()) {
                    return Err(WallError::InvalidParameter {
                        name: "point",
                        value: point.norm(),
                        expected: "finite",
                    });
                }
            }
            Self::Disk { radius, .. } => {
                positive("radius", radius)?;
            }
            Self::Annulus { inner, outer, .. } => {
                positive("inner", inner)?;
                if !(outer > inner && outer.is_finite()) {
                    return Err(WallError::InvalidParameter {
                        name: "outer",
                        value: outer,
                        expected: "finite and larger than inner",
                    });
                }
            }
            Self::Cylinder { radius, length, .. } => {
                positive("radius", radius)?;
                positive("length", length)?;
            }
            Self::Frustum { r0, r1, length, .. } => {
                crate::error::non_negative("r0", r0)?;
                crate::error::non_negative("r1", r1)?;
                if r0 == 0.0 && r1 == 0.0 {
                    return Err(WallError::InvalidParameter {
                        name: "r1",
                        value: r1,
                        expected: "> 0 when r0 = 0",
                    });
                }
                positive("length", length)?;
            }
            Self::Tube {
                inner,
                outer,
                length,
                rim,
                ..
            } => {
                if !(inner > 0.0 && inner.is_finite()) {
                    return Err(WallError::InvalidParameter {
                        name: "inner",
                        value: inner,
                        expected: "> 0 (a tube thicker than its radius has no bore)",
                    });
                }
                if !(outer > inner && outer.is_finite()) {
                    return Err(WallError::InvalidParameter {
                        name: "outer",
                        value: outer,
                        expected: "finite and larger than inner",
                    });
                }
                positive("length", length)?;
                if rim == Rim::Rounded && length <= outer - inner {
                    return Err(WallError::InvalidParameter {
                        name: "length",
                        value: length,
                        expected: "longer than the wall thickness for rounded rims",
                    });
                }
            }
        }
        Ok(())
    }

    /// Closest point of the wall to `p`, or `None` where the wall leaves the
    /// point to a neighbour (beyond a joined end).
    ///
    /// # Examples
    /// A draft tube of 2 mm wall 15 mm above the distributor (the paper's
    /// Wurster gap), rounded rims; a 3 mm particle just under its rim:
    /// ```
    /// use granflow_walls::{Frame, Primitive, Rim};
    /// use nalgebra::Vector3;
    /// let tube = Primitive::Tube {
    ///     frame: Frame::new(Vector3::new(0.0, 0.0, 0.015), Vector3::z()).unwrap(),
    ///     inner: 0.025, outer: 0.027, length: 0.2, rim: Rim::Rounded,
    /// };
    /// // Centre on the rim's mid radius, 1.4 mm below the tube's base:
    /// // the rim's half-round of 1 mm radius is centred 1 mm above the base.
    /// let t = tube.touch(&Vector3::new(0.026, 0.0, 0.0136)).unwrap();
    /// assert!((t.distance - 1.4e-3).abs() < 1e-12);
    /// assert!((t.normal - -Vector3::z()).norm() < 1e-12);
    /// assert_eq!(t.feature, 2); // base rim
    /// ```
    pub fn touch(&self, p: &Vector3<f64>) -> Option<Touch> {
        match *self {
            Self::Plane { point, normal } => {
                let d = (p - point).dot(&normal);
                Some(Touch {
                    distance: d,
                    normal,
                    point: p - normal * d,
                    feature: 0,
                })
            }
            Self::Disk { frame, radius } => {
                Some(thin(&frame, p, (0.0, 0.0), (0.0, radius), [0, u32::MAX, 1]))
            }
            Self::Annulus {
                frame,
                inner,
                outer,
            } => Some(thin(&frame, p, (0.0, inner), (0.0, outer), [0, 1, 2])),
            Self::Cylinder { .. } | Self::Frustum { .. } => {
                let (frame, a, b, side, ends) = self.as_shell()?;
                shell(&frame, p, a, b, side, ends)
            }
            Self::Tube {
                frame,
                inner,
                outer,
                length,
                rim,
            } => Some(tube(&frame, p, inner, outer, length, rim)),
        }
    }
}

impl Primitive {
    /// The distance from `p` to the wall's surface with its joined ends
    /// included: what [`Primitive::touch`] reports, but beyond a joined end
    /// the distance to that end's rim instead of no touch. No touch of this
    /// wall is nearer than it less the distance `p` moves (on the
    /// particles' side it is the distance to a closed set), which is what a
    /// DEM's candidate list needs: a particle beyond a joined end may cross
    /// it and touch this wall next.
    ///
    /// # Examples
    /// A vessel's cylinder of 40 mm radius on a cone (joined below): a
    /// centre 1 mm below the joint, 2 mm in from the wall, is 2.24 mm from
    /// the cylinder's bottom rim though the cylinder gives it no touch:
    /// ```
    /// use granflow_walls::{End, Frame, Primitive, Side};
    /// use nalgebra::Vector3;
    /// let cyl = Primitive::Cylinder {
    ///     frame: Frame::new(Vector3::zeros(), Vector3::z()).unwrap(),
    ///     radius: 0.04, length: 0.04, side: Side::Inside,
    ///     ends: [End::Joined, End::Free],
    /// };
    /// let p = Vector3::new(0.038, 0.0, -0.001);
    /// assert!(cyl.touch(&p).is_none());
    /// assert!((cyl.candidate_distance(&p) - 5f64.sqrt() * 1e-3).abs() < 1e-15);
    /// ```
    pub fn candidate_distance(&self, p: &Vector3<f64>) -> f64 {
        let t = match self.as_shell() {
            Some((frame, a, b, side, _)) => shell(&frame, p, a, b, side, [End::Free; 2]),
            None => self.touch(p),
        };
        // Only a shell's joined end gives no touch, and free ends give one.
        t.map_or(f64::INFINITY, |t| t.distance)
    }

    /// A cylinder or frustum as its meridian segment: frame, the ends
    /// `(s, rho)`, side and end kinds.
    #[allow(clippy::type_complexity)]
    fn as_shell(&self) -> Option<(Frame, (f64, f64), (f64, f64), Side, [End; 2])> {
        match *self {
            Self::Cylinder {
                frame,
                radius,
                length,
                side,
                ends,
            } => Some((frame, (0.0, radius), (length, radius), side, ends)),
            Self::Frustum {
                frame,
                r0,
                r1,
                length,
                side,
                ends,
            } => Some((frame, (0.0, r0), (length, r1), side, ends)),
            _ => None,
        }
    }
}

/// A two-sided thin surface of revolution: segment `a`-`b` in the meridian.
/// `features` = [face, feature at a, feature at b] (u32::MAX: the axis, no edge).
fn thin(
    frame: &Frame,
    p: &Vector3<f64>,
    a: (f64, f64),
    b: (f64, f64),
    features: [u32; 3],
) -> Touch {
    let (s, rho, e) = frame.meridional(p);
    let (q, t) = closest_on_segment((s, rho), a, b);
    let d = dist((s, rho), q);
    let n = if d > 0.0 {
        ((s - q.0) / d, (rho - q.1) / d)
    } else {
        (if s >= 0.0 { 1.0 } else { -1.0 }, 0.0)
    };
    let (point, normal) = frame.lift(q, n, &e);
    let feature = if t <= 0.0 && features[1] != u32::MAX {
        features[1]
    } else if t >= 1.0 {
        features[2]
    } else {
        features[0]
    };
    Touch {
        distance: d,
        normal,
        point,
        feature,
    }
}

/// A one-sided shell: segment `a`-`b` (increasing s), particles on `side`.
fn shell(
    frame: &Frame,
    p: &Vector3<f64>,
    a: (f64, f64),
    b: (f64, f64),
    side: Side,
    ends: [End; 2],
) -> Option<Touch> {
    let (s, rho, e) = frame.meridional(p);
    let (q, t) = closest_on_segment((s, rho), a, b);
    // Outward meridional normal of the segment (towards larger rho).
    let (ex, ey) = (b.0 - a.0, b.1 - a.1);
    let l = (ex * ex + ey * ey).sqrt();
    let out = (-ey / l, ex / l);
    let m = match side {
        Side::Inside => (-out.0, -out.1),
        Side::Outside => out,
    };
    if t > 0.0 && t < 1.0 {
        let d = (s - q.0) * m.0 + (rho - q.1) * m.1;
        let (point, normal) = frame.lift(q, m, &e);
        return Some(Touch {
            distance: d,
            normal,
            point,
            feature: 0,
        });
    }
    let end = if t <= 0.0 { 0 } else { 1 };
    if ends[end] == End::Joined {
        return None;
    }
    let d = dist((s, rho), q);
    let n = if d > 0.0 {
        ((s - q.0) / d, (rho - q.1) / d)
    } else {
        m
    };
    let (point, normal) = frame.lift(q, n, &e);
    Some(Touch {
        distance: d,
        normal,
        point,
        feature: 1 + end as u32,
    })
}

/// Signed distance to a solid tube, exact in the meridian.
fn tube(frame: &Frame, p: &Vector3<f64>, inner: f64, outer: f64, length: f64, rim: Rim) -> Touch {
    let (s, rho, e) = frame.meridional(p);
    let half = 0.5 * (outer - inner);
    let mid = 0.5 * (outer + inner);
    match rim {
        Rim::Rounded => {
            let (c, t) = closest_on_segment((s, rho), (half, mid), (length - half, mid));
            let dc = dist((s, rho), c);
            let n = if dc > 0.0 {
                ((s - c.0) / dc, (rho - c.1) / dc)
            } else {
                (0.0, 1.0)
            };
            let q = (c.0 + n.0 * half, c.1 + n.1 * half);
            let (point, normal) = frame.lift(q, n, &e);
            let feature = if t <= 0.0 {
                2
            } else if t >= 1.0 {
                3
            } else if rho < mid {
                0
            } else {
                1
            };
            Touch {
                distance: dc - half,
                normal,
                point,
                feature,
            }
        }
        Rim::Square => {
            let (qs, qr) = (s.clamp(0.0, length), rho.clamp(inner, outer));
            let inside = s > 0.0 && s < length && rho > inner && rho < outer;
            if !inside {
                let d = dist((s, rho), (qs, qr));
                let n = if d > 0.0 {
                    ((s - qs) / d, (rho - qr) / d)
                } else {
                    (0.0, 1.0)
                };
                let (point, normal) = frame.lift((qs, qr), n, &e);
                let on_s = s > 0.0 && s < length;
                let on_r = rho > inner && rho < outer;
                let feature = match (on_s, on_r) {
                    (true, _) => {
                        if rho <= inner {
                            0
                        } else {
                            1
                        }
                    }
                    (false, true) => {
                        if s <= 0.0 {
                            2
                        } else {
                            3
                        }
                    }
                    (false, false) => 4 + 2 * u32::from(s >= length) + u32::from(rho >= outer),
                };
                return Touch {
                    distance: d,
                    normal,
                    point,
                    feature,
                };
            }
            // Inside the solid: the nearest face.
            let cands = [
                (rho - inner, (0.0, -1.0), (s, inner), 0),
                (outer - rho, (0.0, 1.0), (s, outer), 1),
                (s, (-1.0, 0.0), (0.0, rho), 2),
                (length - s, (1.0, 0.0), (length, rho), 3),
            ];
            let best = cands
                .iter()
                .fold(cands[0], |b, c| if c.0 < b.0 { *c } else { b });
            let (point, normal) = frame.lift(best.2, best.1, &e);
            Touch {
                distance: -best.0,
                normal,
                point,
                feature: best.3,
            }
        }
    }
}
