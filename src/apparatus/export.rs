//! A scene's bodies of revolution as triangle meshes, for STL files: the
//! chamber's profile as a vessel (its normals pointing into it, open at
//! the plate and the top) and each draft tube as a closed insert (its
//! normals pointing out, rounded rims as the analytic tube's). A user
//! starts an apparatus of their own from a preset's files, and the STL
//! Wurster scene runs on the paper's geometry as meshes.
//!
//! The polygons are inscribed: a radius `r` cut into `around` segments
//! lies up to `r (1 - cos(pi / around))` inside the circle (20 um for the
//! 0.15 m chamber at 192 segments, 0.1 % of a particle's diameter).

use granflow_walls::stl::{self, TriangleSoup};
use granflow_walls::tessellate::revolve;
use granflow_walls::{MeshWall, WallError};
use nalgebra::Vector3;

use crate::scene::Scene;

/// One mesh to write: a file name and its triangles.
#[derive(Debug, Clone)]
pub struct Exported {
    /// File name (`chamber.stl`, `tube-<name>.stl`).
    pub file: String,
    /// What it is, in words.
    pub what: String,
    /// The triangles.
    pub soup: TriangleSoup,
}

/// The points of a tube's meridian with rounded rims: the stadium of the
/// analytic `Rim::Rounded` tube (a segment from `gap + h` to `gap + length
/// - h` at the mid radius, swept by a circle of radius `h`, half the wall),
/// as `(z, r)`, closed, `arc` points on each half-circle.
fn stadium(gap: f64, length: f64, inner: f64, outer: f64, arc: usize) -> Vec<(f64, f64)> {
    let h = 0.5 * (outer - inner);
    let mid = 0.5 * (outer + inner);
    let mut pts = Vec::new();
    // The lower rim from the bore round to the outside, then up.
    for k in 0..=arc {
        let a = std::f64::consts::PI * k as f64 / arc as f64;
        pts.push((gap + h - h * a.sin(), mid - h * a.cos()));
    }
    for k in 0..=arc {
        let a = std::f64::consts::PI * k as f64 / arc as f64;
        pts.push((gap + length - h + h * a.sin(), mid + h * a.cos()));
    }
    pts.push(pts[0]);
    pts
}

/// The soup as an STL file holds it: coordinates in f32, coincident
/// vertices merged (a closed meridian's first and last rings become one).
fn as_stored(soup: &TriangleSoup, name: &str) -> Result<TriangleSoup, WallError> {
    stl::parse(&stl::write_binary(soup), name)
}

/// The scene's chamber profile and tubes as meshes of `around` segments
/// and pieces at most `step` long along each meridian.
pub fn revolved(scene: &Scene, around: usize, step: f64) -> Result<Vec<Exported>, WallError> {
    let mut out = Vec::new();
    let profile: Vec<(f64, f64)> = scene
        .apparatus
        .chamber
        .iter()
        .map(|p| (p[0], 0.5 * p[1]))
        .collect();
    let mut chamber = as_stored(&revolve(&profile, around, step)?, "chamber.stl")?;
    // A vessel's normals point into it: the axis at mid-height in front.
    let probe = Vector3::new(0.0, 0.0, 0.5 * scene.chamber_top());
    if MeshWall::new("chamber", &chamber, false)?.is_behind(&probe) {
        chamber.flip();
    }
    out.push(Exported {
        file: "chamber.stl".into(),
        what: "the chamber's profile (role = \"vessel\")".into(),
        soup: chamber,
    });
    for t in scene.parts().tubes {
        let inner = 0.5 * t.inner_diameter;
        let outer = inner + t.wall_thickness;
        let mut soup = revolve(&stadium(t.gap, t.length, inner, outer, 8), around, step)?;
        let shift = Vector3::new(t.centre[0], t.centre[1], 0.0);
        for v in &mut soup.vertices {
            *v += shift;
        }
        let mut soup = as_stored(&soup, &t.name)?;
        if MeshWall::new(&t.name, &soup, true)?.signed_volume() < 0.0 {
            soup.flip();
        }
        let slug: String = t
            .name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect();
        out.push(Exported {
            file: format!("tube-{slug}.stl"),
            what: format!("the draft tube {:?} (role = \"insert\")", t.name),
            soup,
        });
    }
    Ok(out)
}
