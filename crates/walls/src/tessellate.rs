//! Triangle meshes of analytic shapes, to compare mesh walls with the
//! primitives they approximate (and to export geometry as STL).

use nalgebra::Vector3;

use crate::error::WallError;
use crate::stl::TriangleSoup;

/// An open cylinder of `radius` and `length` along z from the origin, with
/// `around` segments (vertices on the circle: the facets lie inside it by
/// up to the sagitta `R (1 - cos(pi / around))`) and `along` rings.
pub fn cylinder(
    radius: f64,
    length: f64,
    around: usize,
    along: usize,
) -> Result<TriangleSoup, WallError> {
    crate::error::positive("radius", radius)?;
    crate::error::positive("length", length)?;
    if around < 3 || along < 1 {
        return Err(WallError::InvalidParameter {
            name: "around",
            value: around as f64,
            expected: "at least 3 segments around and 1 along",
        });
    }
    let mut vertices = Vec::with_capacity(around * (along + 1));
    for j in 0..=along {
        let z = length * j as f64 / along as f64;
        for i in 0..around {
            let a = std::f64::consts::TAU * i as f64 / around as f64;
            vertices.push(Vector3::new(radius * a.cos(), radius * a.sin(), z));
        }
    }
    let id = |i: usize, j: usize| (j * around + i % around) as u32;
    let mut triangles = Vec::with_capacity(2 * around * along);
    for j in 0..along {
        for i in 0..around {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Ok(TriangleSoup {
        vertices,
        triangles,
    })
}

/// The largest distance between the facets of [`cylinder`] and the true
/// surface: the sagitta `R (1 - cos(pi / around))`.
pub fn cylinder_sagitta(radius: f64, around: usize) -> f64 {
    radius * (1.0 - (std::f64::consts::PI / around as f64).cos())
}

/// The surface of revolution about the z axis through the profile
/// `(z, r)` (m), with `around` segments and each profile segment cut into
/// pieces no longer than `step` (m); a profile point on the axis (`r = 0`)
/// is a pole. Vertices lie on the true surface; facets inside it by up to
/// the sagitta of the segment.
///
/// ```
/// // A closed draft tube of 86 mm bore and 2 mm wall, 0.2 m long, 15 mm up.
/// let (g, ri, ro, l) = (0.015, 0.043, 0.045, 0.2);
/// let tube = granflow_walls::tessellate::revolve(
///     &[(g, ri), (g + l, ri), (g + l, ro), (g, ro), (g, ri)], 64, 0.01).unwrap();
/// assert_eq!(tube.triangles.len(), 2 * 64 * (20 + 1 + 20 + 1));
/// ```
pub fn revolve(
    profile: &[(f64, f64)],
    around: usize,
    step: f64,
) -> Result<TriangleSoup, WallError> {
    crate::error::positive("step", step)?;
    if around < 3 || profile.len() < 2 {
        return Err(WallError::InvalidParameter {
            name: "profile",
            value: profile.len() as f64,
            expected: "at least two (z, r) points and 3 segments around",
        });
    }
    if let Some(p) = profile
        .iter()
        .find(|p| !(p.0.is_finite() && p.1 >= 0.0 && p.1.is_finite()))
    {
        return Err(WallError::InvalidParameter {
            name: "profile radius",
            value: p.1,
            expected: "finite points with r >= 0",
        });
    }
    // The profile cut into short pieces.
    let mut pts: Vec<(f64, f64)> = vec![profile[0]];
    for w in profile.windows(2) {
        let len = ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt();
        let k = (len / step).ceil().max(1.0) as usize;
        for j in 1..=k {
            let t = j as f64 / k as f64;
            pts.push((
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            ));
        }
    }
    let mut vertices = Vec::new();
    let mut ring: Vec<Vec<u32>> = Vec::new();
    for &(z, r) in &pts {
        let mut ids = Vec::new();
        if r == 0.0 {
            ids.push(vertices.len() as u32);
            vertices.push(Vector3::new(0.0, 0.0, z));
        } else {
            for i in 0..around {
                let a = std::f64::consts::TAU * i as f64 / around as f64;
                ids.push(vertices.len() as u32);
                vertices.push(Vector3::new(r * a.cos(), r * a.sin(), z));
            }
        }
        ring.push(ids);
    }
    let mut triangles = Vec::new();
    for j in 0..pts.len() - 1 {
        let (a, b) = (&ring[j], &ring[j + 1]);
        for i in 0..around {
            let at = |v: &Vec<u32>, k: usize| if v.len() == 1 { v[0] } else { v[k % around] };
            let (a0, a1, b0, b1) = (at(a, i), at(a, i + 1), at(b, i), at(b, i + 1));
            if a0 != a1 {
                triangles.push([a0, a1, b1]);
            }
            if b0 != b1 {
                triangles.push([a0, b1, b0]);
            }
        }
    }
    // Drop the degenerate triangles of a segment along the axis.
    triangles.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    Ok(TriangleSoup {
        vertices,
        triangles,
    })
}
