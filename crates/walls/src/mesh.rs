//! Triangle-mesh walls on parry3d-f64's `TriMesh` (its BVH is the broad
//! phase), with exact closest points per triangle and one contact per
//! touched surface point: a sphere over a flat or convex edge is found by
//! both triangles at the same edge point, and counted once.

use nalgebra::Vector3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use crate::error::WallError;
use crate::primitives::Touch;
use crate::stl::TriangleSoup;

fn to_p(v: &Vector3<f64>) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

/// A uniform grid of the triangles' bounding boxes: each cell lists the
/// triangles whose box overlaps it. A point query reads the few cells
/// around the point (constant time, memory in order), where the BVH walks
/// a tree; the DEM's per-particle candidate lists are made with it.
#[derive(Clone)]
struct TriangleGrid {
    lo: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl TriangleGrid {
    fn new(tris: &[[Vector3<f64>; 3]]) -> Self {
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        let mut extent = 0.0;
        for t in tris {
            let (tl, th) = (t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2]));
            lo = lo.inf(&tl);
            hi = hi.sup(&th);
            extent += (th - tl).max();
        }
        let span = (hi - lo).sup(&Vector3::repeat(1e-12));
        // Cells about a triangle across, and at most a few per triangle.
        let volume = span.x * span.y * span.z;
        let cell = (extent / tris.len().max(1) as f64)
            .max((volume / (4.0 * tris.len().max(1) as f64)).cbrt())
            .max(1e-9);
        let dims = [0, 1, 2].map(|k| ((span[k] / cell).ceil() as usize).max(1));
        let at =
            |x: f64, k: usize| (((x - lo[k]) / cell).floor().max(0.0) as usize).min(dims[k] - 1);
        let index = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        let mut count = vec![0u32; dims[0] * dims[1] * dims[2] + 1];
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (id, t) in tris.iter().enumerate() {
            let (tl, th) = (t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2]));
            for z in at(tl.z, 2)..=at(th.z, 2) {
                for y in at(tl.y, 1)..=at(th.y, 1) {
                    for x in at(tl.x, 0)..=at(th.x, 0) {
                        let c = index([x, y, z]);
                        pairs.push((c as u32, id as u32));
                        count[c + 1] += 1;
                    }
                }
            }
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let mut fill = count.clone();
        let mut ids = vec![0u32; pairs.len()];
        for (c, id) in pairs {
            ids[fill[c as usize] as usize] = id;
            fill[c as usize] += 1;
        }
        Self {
            lo,
            cell,
            dims,
            start: count,
            ids,
        }
    }

    /// Triangle ids whose boxes overlap the cells of the box `p +- reach`
    /// (with repeats), appended to `out`.
    fn query(&self, p: &Vector3<f64>, reach: f64, out: &mut Vec<u32>) {
        let mut range = [(0usize, 0usize); 3];
        for k in 0..3 {
            let a = ((p[k] - reach - self.lo[k]) / self.cell).floor();
            let b = ((p[k] + reach - self.lo[k]) / self.cell).floor();
            if b < 0.0 || a >= self.dims[k] as f64 || a.is_nan() || b.is_nan() {
                return;
            }
            range[k] = (a.max(0.0) as usize, (b as usize).min(self.dims[k] - 1));
        }
        for z in range[2].0..=range[2].1 {
            for y in range[1].0..=range[1].1 {
                for x in range[0].0..=range[0].1 {
                    let c = (z * self.dims[1] + y) * self.dims[0] + x;
                    out.extend_from_slice(
                        &self.ids[self.start[c] as usize..self.start[c + 1] as usize],
                    );
                }
            }
        }
    }
}

/// Which side of a mesh is solid (for the gas: the cells it blocks).
///
/// A triangle's normal (right-handed winding `a -> b -> c`) points away
/// from the solid, into the space the particles and the gas fill: out of a
/// closed insert, into a vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MeshSolid {
    /// No volume: the mesh is a surface only (the gas does not see it).
    #[default]
    None,
    /// The points behind the surface, against its normals: inside a closed
    /// insert whose normals point out (a draft tube's wall, a rotor).
    Behind,
    /// The points in front of it: a vessel's surface whose normals point
    /// into it is solid on its outside when this is chosen, so that the
    /// gas fills the side the normals point away from. Rarely wanted; a
    /// vessel usually is [`MeshSolid::Behind`] with its normals pointing in.
    InFront,
}

/// A triangle-mesh wall.
#[derive(Clone)]
pub struct MeshWall {
    name: String,
    mesh: TriMesh,
    tris: Vec<[Vector3<f64>; 3]>,
    grid: TriangleGrid,
    closed: bool,
    inconsistent_edge: Option<(u32, u32)>,
    solid: MeshSolid,
}

impl std::fmt::Debug for MeshWall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MeshWall({}, {} triangles)", self.name, self.tris.len())
    }
}

/// Where on a triangle the closest point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Region {
    Face,
    Edge,
    Vertex,
}

/// Closest point on triangle `abc` to `p` (Ericson, *Real-Time Collision
/// Detection*, §5.1.5), and its region.
fn closest_on_triangle(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> (Vector3<f64>, Region) {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, Region::Vertex);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, Region::Vertex);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), Region::Edge);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, Region::Vertex);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), Region::Edge);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return (
            b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))),
            Region::Edge,
        );
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), Region::Face)
}

impl MeshWall {
    /// A mesh wall from a triangle soup; `watertight` demands that every
    /// edge is shared by exactly two triangles.
    pub fn new(name: &str, soup: &TriangleSoup, watertight: bool) -> Result<Self, WallError> {
        let mesh_err = |m: String| WallError::Mesh {
            name: name.to_string(),
            message: m,
        };
        if soup.triangles.is_empty() {
            return Err(mesh_err("no triangles".into()));
        }
        let nv = soup.vertices.len() as u32;
        for (k, t) in soup.triangles.iter().enumerate() {
            if t.iter().any(|&i| i >= nv) {
                return Err(mesh_err(format!(
                    "triangle {k} refers to a vertex that does not exist"
                )));
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(mesh_err(format!(
                    "triangle {k} is degenerate (repeated vertex)"
                )));
            }
        }
        // Edges as sorted keys (faster than hashing for 1e6 triangles): a
        // directed edge a -> b is `a << 32 | b`.
        let (open_edge, same_way) = {
            let mut directed: Vec<u64> = Vec::with_capacity(3 * soup.triangles.len());
            for t in &soup.triangles {
                for k in 0..3 {
                    let (a, b) = (t[k] as u64, t[(k + 1) % 3] as u64);
                    directed.push(a << 32 | b);
                }
            }
            directed.sort_unstable();
            // Two triangles that run along an edge the same way have
            // opposite windings: their normals do not agree on a side. The
            // lowest such edge, so that the message does not depend on the
            // input's order.
            let split = |k: u64| ((k >> 32) as u32, k as u32);
            let same_way = directed
                .windows(2)
                .find(|w| w[0] == w[1])
                .map(|w| split(w[0]));
            let mut undirected: Vec<u64> = directed
                .iter()
                .map(|&k| {
                    let (a, b) = split(k);
                    (a.min(b) as u64) << 32 | a.max(b) as u64
                })
                .collect();
            undirected.sort_unstable();
            let mut open_edge = None;
            let mut i = 0;
            while i < undirected.len() {
                let mut j = i + 1;
                while j < undirected.len() && undirected[j] == undirected[i] {
                    j += 1;
                }
                if j - i != 2 {
                    open_edge = Some((split(undirected[i]), (j - i) as u32));
                    break;
                }
                i = j;
            }
            (open_edge, same_way)
        };
        if let (true, Some((e, n))) = (watertight, open_edge) {
            return Err(mesh_err(format!(
                "not watertight: edge {}-{} is shared by {n} triangles",
                e.0, e.1
            )));
        }
        let verts: Vec<PVec> = soup.vertices.iter().map(to_p).collect();
        // Oriented: parry keeps the angle-weighted pseudo-normals of the
        // edges and vertices, which decide the side of a point exactly
        // (Baerentzen and Aanaes 2005) for `is_behind`.
        let mesh = TriMesh::with_flags(verts, soup.triangles.clone(), TriMeshFlags::ORIENTED)
            .map_err(|e| mesh_err(format!("{e:?}")))?;
        let tris: Vec<[Vector3<f64>; 3]> = soup
            .triangles
            .iter()
            .map(|t| t.map(|i| soup.vertices[i as usize]))
            .collect();
        let grid = TriangleGrid::new(&tris);
        Ok(Self {
            name: name.to_string(),
            mesh,
            tris,
            grid,
            closed: open_edge.is_none(),
            inconsistent_edge: same_way,
            solid: MeshSolid::None,
        })
    }

    /// With a solid side for the gas.
    pub fn with_solid(mut self, solid: MeshSolid) -> Self {
        self.solid = solid;
        self
    }

    /// Its solid side.
    pub fn solid(&self) -> MeshSolid {
        self.solid
    }

    /// The mesh's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether every edge is shared by exactly two triangles.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// An edge that two triangles run along in the same direction (their
    /// windings, hence their normals, disagree about the side), the lowest
    /// such; `None` when the triangles are consistently oriented.
    pub fn inconsistent_edge(&self) -> Option<(u32, u32)> {
        self.inconsistent_edge
    }

    /// The signed volume the triangles enclose, `sum a . (b x c) / 6`
    /// (m3): positive for a closed mesh whose normals point out, negative
    /// when they point in (for an open mesh, the volume of the cone from
    /// the origin: it depends on the origin).
    pub fn signed_volume(&self) -> f64 {
        self.tris
            .iter()
            .map(|[a, b, c]| a.dot(&b.cross(c)))
            .sum::<f64>()
            / 6.0
    }

    /// Whether `p` lies behind the surface: against the pseudo-normal at
    /// its closest point (the face normal on a face, the sum of the two
    /// faces' normals on an edge, the angle-weighted sum at a vertex). For
    /// a closed mesh with outward normals, whether it is inside; for an
    /// open one, the side of its nearest surface point.
    pub fn is_behind(&self, p: &Vector3<f64>) -> bool {
        self.mesh
            .project_local_point_and_get_location(to_p(p), false)
            .0
            .is_inside
    }

    /// Whether every point within `r` of `c` is on one side of the
    /// surface, and which: `Some(solid)` when no triangle comes within `r`
    /// (the ball does not cross the surface, so each of its points has the
    /// side of its centre), `None` when one does. Rasterising a cell of
    /// the gas mesh this way asks the surface once, not once per sample.
    pub fn uniform_solid(&self, c: &Vector3<f64>, r: f64) -> Option<bool> {
        let mut near = Vec::new();
        match self.candidates(c, r, &mut near) {
            None => Some(self.solid_at(c)),
            Some(_) => None,
        }
    }

    /// Whether `p` is in the solid (see [`MeshSolid`]).
    pub fn solid_at(&self, p: &Vector3<f64>) -> bool {
        match self.solid {
            MeshSolid::None => false,
            MeshSolid::Behind => self.is_behind(p),
            MeshSolid::InFront => !self.is_behind(p),
        }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether it has no triangle (never true for a built mesh).
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Bounds (min, max).
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for t in &self.tris {
            for v in t {
                lo = lo.inf(v);
                hi = hi.sup(v);
            }
        }
        (lo, hi)
    }

    /// Every touched surface point within `reach` of `p`, once each
    /// (appended to `out`). An edge or vertex point is dropped when it lies
    /// on a triangle that the sphere touches on its face (a flat or convex
    /// edge next to a face contact: the face is the contact); coincident
    /// points from neighbouring triangles are merged. The feature is the
    /// lowest index of the triangles that report the point.
    pub fn touches(&self, p: &Vector3<f64>, reach: f64, out: &mut Vec<Touch>) {
        // One query: parry's BVH finds the triangles near the point.
        let aabb = Aabb::new(
            to_p(&(p - Vector3::repeat(reach))),
            to_p(&(p + Vector3::repeat(reach))),
        );
        let mut cands: Vec<u32> = self.mesh.bvh().intersect_aabb(&aabb).collect();
        cands.sort_unstable();
        self.touches_among(p, reach, &cands, out);
    }

    /// The triangles within `reach` of `p` (a uniform grid of the
    /// triangles' boxes, built once, then the exact distance; faster than
    /// the BVH for the many queries of a list build), appended to `out` in
    /// increasing index order: a
    /// DEM keeps them per particle between neighbour-list builds and asks
    /// [`MeshWall::touches_among`] each step. Returns the distance to the
    /// nearest of them (`None` if there is none): no point of the mesh is
    /// nearer than the smaller of it and `reach`.
    pub fn candidates(&self, p: &Vector3<f64>, reach: f64, out: &mut Vec<u32>) -> Option<f64> {
        let start = out.len();
        let mut nearest: Option<f64> = None;
        // The grid's cells, then the exact distance to each triangle: long
        // thin facets have boxes far larger than themselves.
        self.grid.query(p, reach, out);
        out[start..].sort_unstable();
        let mut keep = start;
        for k in start..out.len() {
            let id = out[k];
            if k > start && out[k - 1] == id {
                continue;
            }
            let [a, b, c] = &self.tris[id as usize];
            let d2 = (closest_on_triangle(p, a, b, c).0 - p).norm_squared();
            if d2 <= reach * reach {
                out[keep] = id;
                keep += 1;
                let d = d2.sqrt();
                nearest = Some(nearest.map_or(d, |n| n.min(d)));
            }
        }
        out.truncate(keep);
        nearest
    }

    /// [`MeshWall::touches`] among the triangles `cands` only (indices from
    /// [`MeshWall::candidates`] with a reach at least this one); the same
    /// touches as a full query when `cands` holds every triangle in reach.
    /// Returns the distance to the nearest of `cands`, in reach or not
    /// (infinity if there is none).
    pub fn touches_among(
        &self,
        p: &Vector3<f64>,
        reach: f64,
        cands: &[u32],
        out: &mut Vec<Touch>,
    ) -> f64 {
        let mut nearest = f64::INFINITY;
        // Merged points keep the lowest triangle index, so the result does
        // not depend on the candidates' order.
        let start = out.len();
        let mut regions: [Region; 16] = [Region::Face; 16];
        let mut spill: Vec<Region> = Vec::new();
        let mut count = 0usize;
        for &id in cands {
            let Some([a, b, c]) = self.tris.get(id as usize) else {
                continue;
            };
            let (q, region) = closest_on_triangle(p, a, b, c);
            let d = (p - q).norm();
            nearest = nearest.min(d);
            if d > reach {
                continue;
            }
            let tol = 1e-9 * (1.0 + q.norm());
            if let Some(k) = out[start..]
                .iter()
                .position(|t| (t.point - q).norm() <= tol)
            {
                let t = &mut out[start + k];
                t.feature = t.feature.min(id);
                if region == Region::Face {
                    if k < 16 {
                        regions[k] = Region::Face
                    } else {
                        spill[k - 16] = Region::Face
                    }
                }
                continue;
            }
            let normal = if d > 0.0 {
                (p - q) / d
            } else {
                (b - a).cross(&(c - a)).normalize()
            };
            out.push(Touch {
                distance: d,
                normal,
                point: q,
                feature: id,
            });
            if count < 16 {
                regions[count] = region
            } else {
                spill.push(region)
            }
            count += 1;
        }
        let region = |k: usize| if k < 16 { regions[k] } else { spill[k - 16] };
        // Drop edge and vertex points that lie on a triangle touched on its
        // face: mark them first (only face entries are read), then compact.
        for k in 0..count {
            if region(k) == Region::Face {
                continue;
            }
            let pt = out[start + k].point;
            let tol = 1e-9 * (1.0 + pt.norm());
            let on_face = (0..count).any(|j| {
                region(j) == Region::Face && {
                    let [a, b, c] = &self.tris[out[start + j].feature as usize];
                    (closest_on_triangle(&pt, a, b, c).0 - pt).norm() <= tol
                }
            });
            if on_face {
                out[start + k].feature = u32::MAX;
            }
        }
        let mut keep = start;
        for k in start..out.len() {
            if out[k].feature != u32::MAX {
                out[keep] = out[k];
                keep += 1;
            }
        }
        out.truncate(keep);
        nearest
    }
}
