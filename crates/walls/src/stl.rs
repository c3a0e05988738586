//! STL reading (binary and ASCII) into vertex and triangle lists, with
//! exact-coordinate vertex merging. Errors name the file and the line or
//! byte offset; a truncated file is an error, never a panic.

use std::collections::HashMap;

use nalgebra::{Rotation3, Vector3};

use crate::error::WallError;

/// Vertices and triangles (indices into the vertices).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleSoup {
    /// Merged vertices (m).
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleSoup {
    /// Scale about the origin, then rotate, then translate every vertex:
    /// `x' = R (s x) + t` (a negative scale mirrors the mesh and turns
    /// its windings over; it is refused by the callers that care).
    pub fn transform(&mut self, scale: f64, rotation: &Rotation3<f64>, translation: &Vector3<f64>) {
        for v in &mut self.vertices {
            *v = rotation * (*v * scale) + translation;
        }
    }

    /// Reverse every triangle's winding (its normal turns over).
    pub fn flip(&mut self) {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
    }

    /// Append another soup (its vertices are not merged with these).
    pub fn append(&mut self, other: &TriangleSoup) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// Bounds of the vertices (min, max); infinite when empty.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        (lo, hi)
    }
}

fn err(file: &str, location: String, message: impl Into<String>) -> WallError {
    WallError::Stl {
        file: file.to_string(),
        location,
        message: message.into(),
    }
}

struct Merger {
    soup: TriangleSoup,
    index: HashMap<[u64; 3], u32>,
}

impl Merger {
    fn new() -> Self {
        Self {
            soup: TriangleSoup::default(),
            index: HashMap::new(),
        }
    }
    fn vertex(&mut self, v: Vector3<f64>) -> u32 {
        let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        let n = self.soup.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.soup.vertices.push(v);
            n
        })
    }
    fn triangle(&mut self, file: &str, loc: String, t: [Vector3<f64>; 3]) -> Result<(), WallError> {
        if !t.iter().all(|v| v.iter().all(|x| x.is_finite())) {
            return Err(err(file, loc, "vertex coordinate is not finite"));
        }
        let area2 = (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
        let scale = (t[1] - t[0])
            .norm()
            .max((t[2] - t[0]).norm())
            .max(f64::MIN_POSITIVE);
        if area2 <= 1e-12 * scale * scale {
            return Err(err(file, loc, "degenerate triangle (zero area)"));
        }
        let ids = [self.vertex(t[0]), self.vertex(t[1]), self.vertex(t[2])];
        self.soup.triangles.push(ids);
        Ok(())
    }
}

/// Parse STL bytes; `file` names them in errors.
///
/// # Examples
/// ```
/// use granflow_walls::stl::parse;
/// let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
/// let soup = parse(ascii, "t.stl").unwrap();
/// assert_eq!(soup.triangles.len(), 1);
/// assert!(parse(b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0", "bad.stl").is_err());
/// ```
pub fn parse(bytes: &[u8], file: &str) -> Result<TriangleSoup, WallError> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            return parse_binary(bytes, file);
        }
    }
    if bytes.trim_ascii_start().starts_with(b"solid") {
        return parse_ascii(bytes, file);
    }
    if bytes.len() < 84 {
        return Err(err(
            file,
            format!("byte {}", bytes.len()),
            "too short for a binary STL header (84 bytes) and not ASCII",
        ));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    Err(err(
        file,
        format!("byte {}", bytes.len()),
        format!(
            "binary STL declares {n} triangles ({} bytes) but has {} bytes",
            84 + 50 * n,
            bytes.len()
        ),
    ))
}

fn parse_binary(bytes: &[u8], file: &str) -> Result<TriangleSoup, WallError> {
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    if n == 0 {
        return Err(err(file, "byte 80".into(), "empty: no triangles"));
    }
    let mut m = Merger::new();
    for k in 0..n {
        let base = 84 + 50 * k + 12;
        let f = |i: usize| {
            let o = base + 4 * i;
            f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
        };
        let t = [
            Vector3::new(f(0), f(1), f(2)),
            Vector3::new(f(3), f(4), f(5)),
            Vector3::new(f(6), f(7), f(8)),
        ];
        m.triangle(file, format!("triangle {k} (byte {})", base - 12), t)?;
    }
    Ok(m.soup)
}

fn parse_ascii(bytes: &[u8], file: &str) -> Result<TriangleSoup, WallError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        err(
            file,
            format!("byte {}", e.valid_up_to()),
            "ASCII STL is not valid UTF-8",
        )
    })?;
    let mut m = Merger::new();
    let mut verts: Vec<Vector3<f64>> = Vec::new();
    let mut facet_line = 0;
    let mut in_facet = false;
    let mut last_line = 0;
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        last_line = ln;
        let mut tok = line.split_whitespace();
        match tok.next() {
            Some("facet") => {
                if in_facet {
                    return Err(err(file, format!("line {ln}"), "facet inside a facet"));
                }
                in_facet = true;
                facet_line = ln;
                verts.clear();
            }
            Some("vertex") => {
                if !in_facet {
                    return Err(err(file, format!("line {ln}"), "vertex outside a facet"));
                }
                let c: Vec<f64> = tok
                    .map(|t| t.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| {
                        err(
                            file,
                            format!("line {ln}"),
                            format!("bad vertex coordinate: {e}"),
                        )
                    })?;
                if c.len() != 3 {
                    return Err(err(
                        file,
                        format!("line {ln}"),
                        format!("vertex has {} coordinates, expected 3", c.len()),
                    ));
                }
                verts.push(Vector3::new(c[0], c[1], c[2]));
            }
            Some("endfacet") => {
                if verts.len() != 3 {
                    return Err(err(
                        file,
                        format!("line {ln}"),
                        format!("facet has {} vertices, expected 3", verts.len()),
                    ));
                }
                m.triangle(
                    file,
                    format!("line {facet_line}"),
                    [verts[0], verts[1], verts[2]],
                )?;
                in_facet = false;
            }
            _ => {}
        }
    }
    if in_facet {
        return Err(err(
            file,
            format!("line {last_line}"),
            "file ends inside a facet (truncated)",
        ));
    }
    if m.soup.triangles.is_empty() {
        return Err(err(file, format!("line {last_line}"), "empty: no facets"));
    }
    Ok(m.soup)
}

/// Write a binary STL (for tests and for exporting generated geometry).
pub fn write_binary(soup: &TriangleSoup) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(soup.triangles.len() as u32).to_le_bytes());
    for t in &soup.triangles {
        let [a, b, c] = t.map(|i| soup.vertices[i as usize]);
        let n = (b - a).cross(&(c - a)).normalize();
        for v in [n, a, b, c] {
            for k in 0..3 {
                out.extend_from_slice(&(v[k] as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}
