//! Spray-zone shapes: a cone from the nozzle tip, a hollow cone (bicone) and
//! a cylinder, all bodies of revolution about the nozzle axis.
//!
//! Each shape is its meridional section, a convex polygon in the
//! `(s, rho)` half-plane (`s` along the axis from the tip, `rho` the distance
//! from the axis). A particle is in the zone by its centre (`rho <= R(s)`,
//! `0 <= s <= L`) or by any overlap (the distance from its centre to the
//! solid of revolution is at most its radius: the 2-D distance to the
//! meridional polygon, exact for bodies of revolution).

use nalgebra::Vector3;

use crate::error::{SprayError, positive};

/// How a particle counts as inside the zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Membership {
    /// Its centre is inside (the paper's convention).
    #[default]
    Centre,
    /// Any part of it overlaps the zone.
    Overlap,
}

/// The meridional shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Full cone of half-angle `half_angle` (rad) and axial length `length`.
    Cone {
        /// Half-angle (rad), in (0, pi/2).
        half_angle: f64,
        /// Axial length (m).
        length: f64,
    },
    /// Hollow cone between the half-angles `inner` and `outer` (rad): the
    /// spray sheet of a pressure-swirl nozzle.
    HollowCone {
        /// Inner half-angle (rad), in [0, outer).
        inner: f64,
        /// Outer half-angle (rad), in (inner, pi/2).
        outer: f64,
        /// Axial length (m).
        length: f64,
    },
    /// Cylinder of `radius` and `length`.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Axial length (m).
        length: f64,
    },
}

/// A spray zone: a shape placed at the nozzle tip along a unit axis.
///
/// # Examples
/// A 20 deg half-angle, 45 mm cone (the paper's injection depth) pointing up:
/// ```
/// use granflow_spray::{Membership, Shape, SprayZone};
/// use nalgebra::Vector3;
/// let z = SprayZone::new(Vector3::zeros(), Vector3::z(),
///     Shape::Cone { half_angle: 20f64.to_radians(), length: 0.045 }).unwrap();
/// assert!(z.contains(&Vector3::new(0.0, 0.0, 0.02), 1.5e-3, Membership::Centre));
/// assert!(!z.contains(&Vector3::new(0.02, 0.0, 0.02), 1.5e-3, Membership::Centre));
/// // Cross-section 30 mm from the tip: pi (0.03 tan 20 deg)^2.
/// let a = z.cross_section_area(0.03);
/// assert!((a - std::f64::consts::PI * (0.03 * 20f64.to_radians().tan()).powi(2)).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SprayZone {
    apex: Vector3<f64>,
    axis: Vector3<f64>,
    shape: Shape,
    polygon: Vec<(f64, f64)>,
}

/// Check an angle in `(0, pi/2)` (or `[0, pi/2)` with `zero_ok`).
fn angle(name: &'static str, a: f64, zero_ok: bool) -> Result<f64, SprayError> {
    let low_ok = if zero_ok { a >= 0.0 } else { a > 0.0 };
    if a.is_finite() && low_ok && a < std::f64::consts::FRAC_PI_2 {
        Ok(a)
    } else {
        Err(SprayError::InvalidParameter {
            name,
            value: a,
            expected: if zero_ok {
                "an angle in [0, pi/2) rad"
            } else {
                "an angle in (0, pi/2) rad"
            },
        })
    }
}

impl SprayZone {
    /// A zone with its tip at `apex` along `axis` (normalised; must not be zero).
    pub fn new(apex: Vector3<f64>, axis: Vector3<f64>, shape: Shape) -> Result<Self, SprayError> {
        let n = axis.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(SprayError::InvalidParameter {
                name: "axis",
                value: n,
                expected: "a vector of non-zero, finite length",
            });
        }
        if !apex.iter().all(|x| x.is_finite()) {
            return Err(SprayError::InvalidParameter {
                name: "apex",
                value: apex.norm(),
                expected: "finite",
            });
        }
        let polygon = match shape {
            Shape::Cone { half_angle, length } => {
                let a = angle("half_angle", half_angle, false)?;
                let l = positive("length", length)?;
                vec![(0.0, 0.0), (l, 0.0), (l, l * a.tan())]
            }
            Shape::HollowCone {
                inner,
                outer,
                length,
            } => {
                let o = angle("outer", outer, false)?;
                let i = angle("inner", inner, true)?;
                if i >= o {
                    return Err(SprayError::InvalidParameter {
                        name: "inner",
                        value: inner,
                        expected: "smaller than outer",
                    });
                }
                let l = positive("length", length)?;
                vec![(0.0, 0.0), (l, l * i.tan()), (l, l * o.tan())]
            }
            Shape::Cylinder { radius, length } => {
                let r = positive("radius", radius)?;
                let l = positive("length", length)?;
                vec![(0.0, 0.0), (l, 0.0), (l, r), (0.0, r)]
            }
        };
        Ok(Self {
            apex,
            axis: axis / n,
            shape,
            polygon,
        })
    }

    /// Nozzle tip.
    pub fn apex(&self) -> Vector3<f64> {
        self.apex
    }

    /// Unit axis.
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }

    /// The shape.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Axial length (m).
    pub fn length(&self) -> f64 {
        match self.shape {
            Shape::Cone { length, .. }
            | Shape::HollowCone { length, .. }
            | Shape::Cylinder { length, .. } => length,
        }
    }

    /// `(s, rho)`: axial distance from the tip and distance from the axis.
    #[inline]
    pub fn meridional(&self, p: &Vector3<f64>) -> (f64, f64) {
        let d = p - self.apex;
        let s = d.dot(&self.axis);
        let rho2 = (d.norm_squared() - s * s).max(0.0);
        (s, rho2.sqrt())
    }

    /// Inner and outer radius of the zone at axial distance `s` (zero
    /// outside `[0, L]`).
    pub fn radii_at(&self, s: f64) -> (f64, f64) {
        if !(0.0..=self.length()).contains(&s) {
            return (0.0, 0.0);
        }
        match self.shape {
            Shape::Cone { half_angle, .. } => (0.0, s * half_angle.tan()),
            Shape::HollowCone { inner, outer, .. } => (s * inner.tan(), s * outer.tan()),
            Shape::Cylinder { radius, .. } => (0.0, radius),
        }
    }

    /// Cross-section area at axial distance `s` (m2).
    pub fn cross_section_area(&self, s: f64) -> f64 {
        let (ri, ro) = self.radii_at(s);
        std::f64::consts::PI * (ro * ro - ri * ri)
    }

    /// Mean cross-section area over `[s1, s2]` inside the zone (m2): the
    /// area a deposition level of that span presents to the spray.
    pub fn mean_area(&self, s1: f64, s2: f64) -> f64 {
        let l = self.length();
        let (a, b) = (s1.clamp(0.0, l), s2.clamp(0.0, l));
        if b <= a {
            return self.cross_section_area(a);
        }
        let pi = std::f64::consts::PI;
        let cube = |t: f64| (b.powi(3) - a.powi(3)) * t * t / (3.0 * (b - a));
        match self.shape {
            Shape::Cone { half_angle, .. } => pi * cube(half_angle.tan()),
            Shape::HollowCone { inner, outer, .. } => pi * (cube(outer.tan()) - cube(inner.tan())),
            Shape::Cylinder { radius, .. } => pi * radius * radius,
        }
    }

    /// Whether the meridional point `(s, rho)` lies in the section.
    #[inline]
    fn inside_section(&self, s: f64, rho: f64) -> bool {
        let (ri, ro) = self.radii_at(s);
        (0.0..=self.length()).contains(&s) && rho >= ri && rho <= ro
    }

    /// Distance from the meridional point to the section (0 inside).
    fn distance_to_section(&self, s: f64, rho: f64) -> f64 {
        if self.inside_section(s, rho) {
            return 0.0;
        }
        let n = self.polygon.len();
        let mut best = f64::INFINITY;
        for k in 0..n {
            let (a, b) = (self.polygon[k], self.polygon[(k + 1) % n]);
            let (ex, ey) = (b.0 - a.0, b.1 - a.1);
            let t = (((s - a.0) * ex + (rho - a.1) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
            let (dx, dy) = (s - a.0 - t * ex, rho - a.1 - t * ey);
            best = best.min((dx * dx + dy * dy).sqrt());
        }
        best
    }

    /// Whether a sphere of `radius` centred at `p` is in the zone.
    #[inline]
    pub fn contains(&self, p: &Vector3<f64>, radius: f64, m: Membership) -> bool {
        let (s, rho) = self.meridional(p);
        match m {
            Membership::Centre => self.inside_section(s, rho),
            Membership::Overlap => self.distance_to_section(s, rho) <= radius,
        }
    }

    /// An axis-aligned box containing the zone grown by `margin` (m): the
    /// cheap test that skips particles far from it.
    pub fn bounding_box(&self, margin: f64) -> (Vector3<f64>, Vector3<f64>) {
        let l = self.length();
        let (_, r_end) = self.radii_at(l);
        let r_start = self.radii_at(0.0).1;
        let tip = self.apex;
        let end = self.apex + self.axis * l;
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for (c, r) in [(tip, r_start), (end, r_end)] {
            for k in 0..3 {
                // A disc of radius r normal to the axis spans r sqrt(1 - a_k^2) along k.
                let ext = r * (1.0 - self.axis[k] * self.axis[k]).max(0.0).sqrt() + margin;
                lo[k] = lo[k].min(c[k] - ext);
                hi[k] = hi[k].max(c[k] + ext);
            }
        }
        (lo, hi)
    }
}
