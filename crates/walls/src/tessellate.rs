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
