//! Particle volume to gas fraction.
//!
//! - [`VoidFraction::Centre`]: all of a particle's volume in the cell that
//!   holds its centre (cheap; eps jumps as a particle crosses a face, rough
//!   when cells are 2 diameters wide);
//! - [`VoidFraction::Divided`]: the volume divided among the cells its
//!   32 sub-volumes fall in (a 4 x 4 x 4 lattice of the bounding cube, the
//!   32 points inside the sphere, equal weights; the idea of CFDEM's
//!   "divided" model), smooth as a particle crosses a face.
//!
//! Sub-volumes in blocked cells or outside the mesh go to the centre cell
//! (counted as `redistributed_volume`); a particle whose centre is in a
//! blocked cell (the stair-step of a curved vessel wall blocks cells that
//! are more than half outside it) goes whole to its nearest open
//! neighbour, also counted. A cell whose solids fraction would
//! exceed `1 - eps_min` is clamped to `eps_min` and the excess is counted in
//! `clamped_volume`: the clamp never loses volume silently.

use std::str::FromStr;

use granflow_gas::Mesh;
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::CouplingError;

/// How particle volume is assigned to cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VoidFraction {
    /// The cell of the centre.
    Centre,
    /// Divided among the cells the particle covers.
    #[default]
    Divided,
}

impl FromStr for VoidFraction {
    type Err = CouplingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "centre" | "center" => Ok(Self::Centre),
            "divided" => Ok(Self::Divided),
            _ => Err(CouplingError::UnknownModel {
                what: "void-fraction method",
                name: s.to_string(),
                expected: "centre, divided",
            }),
        }
    }
}

/// The lattice offsets of the sub-volume centres along each axis (in
/// radii).
const OFFSETS: [f64; 4] = [-0.75, -0.25, 0.25, 0.75];

/// The 32 sub-volume centres of the unit sphere as indices into
/// [`OFFSETS`] per axis, in the order of [`unit_points`] (z outermost).
const POINTS: [[u8; 3]; 32] = unit_point_indices();

const fn unit_point_indices() -> [[u8; 3]; 32] {
    let mut out = [[0u8; 3]; 32];
    let mut k = 0;
    let mut z: i32 = 0;
    while z < 4 {
        let mut y: i32 = 0;
        while y < 4 {
            let mut x: i32 = 0;
            while x < 4 {
                // (2i - 3) / 4 is the offset of index i: inside the unit
                // sphere when the sum of squares of 2i - 3 is below 16.
                let (a, b, c) = (2 * x - 3, 2 * y - 3, 2 * z - 3);
                if a * a + b * b + c * c < 16 {
                    out[k] = [x as u8, y as u8, z as u8];
                    k += 1;
                }
                x += 1;
            }
            y += 1;
        }
        z += 1;
    }
    out
}

/// The 32 sub-volume centres of the unit sphere.
#[cfg(test)]
fn unit_points() -> [Vector3<f64>; 32] {
    let mut out = [Vector3::zeros(); 32];
    let mut k = 0;
    let c = [-0.75, -0.25, 0.25, 0.75];
    for &z in &c {
        for &y in &c {
            for &x in &c {
                let p = Vector3::new(x, y, z);
                if p.norm_squared() < 1.0 {
                    out[k] = p;
                    k += 1;
                }
            }
        }
    }
    debug_assert_eq!(k, 32);
    out
}

/// The cells of one particle and the fraction of its volume in each
/// (summing to 1), appended to `out`; `None` if its centre is outside the
/// mesh or in a blocked cell.
pub fn particle_cells(
    method: VoidFraction,
    mesh: &Mesh,
    x: &Vector3<f64>,
    r: f64,
    out: &mut Vec<(u32, f64)>,
) -> Option<f64> {
    if method == VoidFraction::Divided && divided_two_per_axis(mesh, x, r, out) {
        // (Its cells are open and hold the centre's: the home cell is
        // open, not displaced.)
        return Some(0.0);
    }
    let (home, displaced) = home_cell(mesh, x)?;
    if displaced {
        // A centre in a stair-stepped wall cell: the whole volume to the
        // nearest open neighbour.
        out.push((home as u32, 1.0));
        return Some(1.0);
    }
    match method {
        VoidFraction::Centre => {
            out.push((home as u32, 1.0));
            Some(0.0)
        }
        VoidFraction::Divided => Some(divided_any(mesh, x, r, home, out)),
    }
}

/// The divided rule where the four lattice offsets fall in at most two
/// cells along each axis, all inside the mesh and open (every particle
/// whose cells are at least 1.5 radii wide, away from walls): each of the
/// up-to-eight cells' weight from the table of [`SPLITS`], in the order
/// of first appearance that the point-by-point rule gives. Weights are
/// counts of 1/32, so the same bits as adding 1/32 per point. `false`
/// (nothing appended) where this does not apply.
///
/// The cells include the centre's: along each axis its cell lies between
/// those of the offsets -1/4 and +1/4 (each rounding is monotone), and
/// the eight points with those offsets are all inside the sphere.
fn divided_two_per_axis(mesh: &Mesh, x: &Vector3<f64>, r: f64, out: &mut Vec<(u32, f64)>) -> bool {
    let (lo, h, n) = (mesh.lo(), mesh.h(), mesh.n());
    let mut low = [0isize; 3];
    let mut split = [0usize; 3];
    for a in 0..3 {
        // The cell coordinate of each offset, as `Mesh::cell_at` computes
        // it for the point `x + o r`: non-decreasing in the offset (each
        // rounding is monotone), so the ends bound the rest; inside the
        // mesh exactly when the ends' quotients are in [0, n), and there
        // the truncating cast is the floor.
        let q = [
            (x[a] + OFFSETS[0] * r - lo[a]) / h[a],
            (x[a] + OFFSETS[1] * r - lo[a]) / h[a],
            (x[a] + OFFSETS[2] * r - lo[a]) / h[a],
            (x[a] + OFFSETS[3] * r - lo[a]) / h[a],
        ];
        if !(q[0] >= 0.0 && q[3] < n[a] as f64) {
            return false;
        }
        let f = [q[0] as usize, q[1] as usize, q[2] as usize, q[3] as usize];
        // (A radius below zero would reverse the order: then only the
        // case of one cell passes, where order does not matter.)
        if !(f[0] <= f[3] && f[3] - f[0] <= 1) {
            return false;
        }
        low[a] = f[0] as isize;
        split[a] = f.iter().filter(|&&v| v == f[0]).count();
    }
    let table = &SPLITS[split[0] - 1][split[1] - 1][split[2] - 1];
    let start = out.len();
    for &(bin, count) in &table.bins[..table.len as usize] {
        let c = mesh.idx(
            low[0] + isize::from(bin & 1),
            low[1] + isize::from((bin >> 1) & 1),
            low[2] + isize::from((bin >> 2) & 1),
        );
        if mesh.is_solid(c) {
            out.truncate(start);
            return false;
        }
        out.push((c as u32, f64::from(count) / 32.0));
    }
    true
}

/// The divided rule in general (cells narrower than 1.5 radii, or the
/// particle partly outside the mesh or over blocked cells, whose
/// sub-volumes go to `home`): the returned fraction moved.
fn divided_any(
    mesh: &Mesh,
    x: &Vector3<f64>,
    r: f64,
    home: usize,
    out: &mut Vec<(u32, f64)>,
) -> f64 {
    // The cell coordinate of each lattice offset per axis (the point's
    // cell is the combination: 12 floors instead of 96), as
    // `Mesh::cell_at` computes it for the point `x + p r`.
    let (lo, h, n) = (mesh.lo(), mesh.h(), mesh.n());
    let mut at = [[None::<isize>; 4]; 3];
    for a in 0..3 {
        for (k, &o) in OFFSETS.iter().enumerate() {
            let f = ((x[a] + o * r - lo[a]) / h[a]).floor();
            if f >= 0.0 && f < n[a] as f64 {
                at[a][k] = Some(f as isize);
            }
        }
    }
    let start = out.len();
    let mut moved = 0.0;
    for ix in POINTS {
        let cell = match (
            at[0][ix[0] as usize],
            at[1][ix[1] as usize],
            at[2][ix[2] as usize],
        ) {
            (Some(i), Some(j), Some(k)) => Some(mesh.idx(i, j, k)),
            _ => None,
        };
        let c = cell.filter(|&c| !mesh.is_solid(c)).unwrap_or_else(|| {
            moved += 1.0 / 32.0;
            home
        });
        match out[start..].iter_mut().find(|e| e.0 == c as u32) {
            Some(e) => e.1 += 1.0 / 32.0,
            None => out.push((c as u32, 1.0 / 32.0)),
        }
    }
    moved
}

/// The cells of one split of the lattice along each axis: `bins[..len]`
/// as (bin, points), bin bit `a` set for the upper of the two cells along
/// axis `a`, in the order the points of [`POINTS`] first reach them.
#[derive(Clone, Copy)]
struct Split {
    len: u8,
    bins: [(u8, u8); 8],
}

/// [`Split`] for each split `[sx - 1][sy - 1][sz - 1]`: along axis `a`
/// the offsets with index below `s_a` in the lower cell (4: all of them).
const SPLITS: [[[Split; 4]; 4]; 4] = split_tables();

const fn split_tables() -> [[[Split; 4]; 4]; 4] {
    let empty = Split {
        len: 0,
        bins: [(0, 0); 8],
    };
    let mut out = [[[empty; 4]; 4]; 4];
    let mut s = 0;
    while s < 64 {
        let sp = [s % 4 + 1, (s / 4) % 4 + 1, s / 16 + 1];
        let mut t = empty;
        let mut p = 0;
        while p < 32 {
            let ix = POINTS[p];
            let mut bin = 0u8;
            let mut a = 0;
            while a < 3 {
                if ix[a] as usize >= sp[a] {
                    bin |= 1 << a;
                }
                a += 1;
            }
            let mut k = 0;
            while k < t.len as usize && t.bins[k].0 != bin {
                k += 1;
            }
            if k == t.len as usize {
                t.bins[k] = (bin, 1);
                t.len += 1;
            } else {
                t.bins[k].1 += 1;
            }
            p += 1;
        }
        out[sp[0] - 1][sp[1] - 1][sp[2] - 1] = t;
        s += 1;
    }
    out
}

/// The open cell a particle at `x` belongs to: the cell of its centre, or,
/// where the stair-step of a curved wall blocks that cell although the
/// particle is inside the wall (a cell more than half outside the vessel),
/// the open one of its 26 neighbours whose centre is nearest (`true`:
/// displaced). `None` outside the mesh or with no open neighbour.
pub fn home_cell(mesh: &Mesh, x: &Vector3<f64>) -> Option<(usize, bool)> {
    let c = mesh.cell_at(x)?;
    if !mesh.is_solid(c) {
        return Some((c, false));
    }
    let at = mesh.coords(c);
    let mut best: Option<(f64, usize)> = None;
    for dz in -1..=1 {
        for dy in -1..=1 {
            for dx in -1..=1 {
                let q = [at[0] + dx, at[1] + dy, at[2] + dz];
                if !mesh.interior(q) {
                    continue;
                }
                let n = mesh.idx(q[0], q[1], q[2]);
                if mesh.is_solid(n) {
                    continue;
                }
                let d = (mesh.centre(q) - x).norm_squared();
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, n));
                }
            }
        }
    }
    best.map(|b| (b.1, true))
}

/// The gas fraction of every cell and what the clamp did.
#[derive(Debug, Clone, PartialEq)]
pub struct VoidFractionField {
    /// eps per cell (mesh array; 1 outside the particles' cells).
    pub eps: Vec<f64>,
    /// Particle volume above `1 - eps_min` of its cells, not represented in
    /// `eps` (m3).
    pub clamped_volume: f64,
    /// Particle volume moved from blocked or outside cells to the centre
    /// cell (m3).
    pub redistributed_volume: f64,
    /// The smallest eps before the clamp.
    pub min_eps_unclamped: f64,
}

/// One block of particles' cells: the flat weights, each particle's end in
/// them, and each particle's redistributed fraction.
type Block = (Vec<(u32, f64)>, Vec<u32>, Vec<f64>);

/// How particle volume becomes gas fraction: the method, the divided
/// rule's sphere in particle radii, and the lower clamp.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rule {
    pub method: VoidFraction,
    pub spread: f64,
    pub eps_min: f64,
}

/// Weights of every particle (flat, with offsets) and the field.
pub(crate) fn compute(
    rule: Rule,
    mesh: &Mesh,
    positions: &[Vector3<f64>],
    radii: &[f64],
    weights: &mut Vec<(u32, f64)>,
    offsets: &mut Vec<u32>,
) -> Result<VoidFractionField, CouplingError> {
    let Rule {
        method,
        spread,
        eps_min,
    } = rule;
    weights.clear();
    offsets.clear();
    offsets.push(0);
    let mut solid = vec![0.0; mesh.len()];
    let mut redistributed = 0.0;
    // Each particle's cells in parallel, in blocks that keep the flat
    // list's order; then the volumes summed into the cells in particle
    // order (the same sums, in the same order, for any thread count).
    const BLOCK: usize = 256;
    let blocks: Vec<Result<Block, usize>> = positions
        .par_chunks(BLOCK)
        .zip(radii.par_chunks(BLOCK))
        .enumerate()
        .map(|(b, (xs, rs))| {
            let mut w = Vec::with_capacity(8 * xs.len());
            let mut ends = Vec::with_capacity(xs.len());
            let mut moved = Vec::with_capacity(xs.len());
            for (k, (x, &r)) in xs.iter().zip(rs).enumerate() {
                // (At a spread of 1, `1.0 * r` is `r`: the same bits.)
                moved.push(
                    particle_cells(method, mesh, x, spread * r, &mut w).ok_or(b * BLOCK + k)?,
                );
                ends.push(w.len() as u32);
            }
            Ok((w, ends, moved))
        })
        .collect();
    for (b, block) in blocks.into_iter().enumerate() {
        let (w, ends, moved) = block.map_err(|i| CouplingError::OutsideMesh {
            index: i,
            position: [positions[i].x, positions[i].y, positions[i].z],
        })?;
        let base = weights.len() as u32;
        let mut start = 0;
        for (k, (&end, m)) in ends.iter().zip(&moved).enumerate() {
            let r = radii[b * BLOCK + k];
            let v = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
            redistributed += m * v;
            for &(c, wt) in &w[start..end as usize] {
                solid[c as usize] += wt * v;
            }
            offsets.push(base + end);
            start = end as usize;
        }
        weights.extend_from_slice(&w);
    }
    let vc = mesh.cell_volume();
    let mut eps = vec![1.0; mesh.len()];
    let mut clamped = 0.0;
    let mut min_eps = 1.0f64;
    for c in mesh.interior_cells() {
        let e = 1.0 - solid[c] / vc;
        min_eps = min_eps.min(e);
        if e < eps_min {
            clamped += (eps_min - e) * vc;
            eps[c] = eps_min;
        } else {
            eps[c] = e;
        }
    }
    Ok(VoidFractionField {
        eps,
        clamped_volume: clamped,
        redistributed_volume: redistributed,
        min_eps_unclamped: min_eps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The sub-volume rule as written: each of the 32 points located with
    /// `Mesh::cell_at`.
    fn reference(mesh: &Mesh, x: &Vector3<f64>, r: f64, out: &mut Vec<(u32, f64)>) -> Option<f64> {
        let (home, displaced) = home_cell(mesh, x)?;
        if displaced {
            out.push((home as u32, 1.0));
            return Some(1.0);
        }
        let mut moved = 0.0;
        for p in unit_points() {
            let c = mesh
                .cell_at(&(x + p * r))
                .filter(|&c| !mesh.is_solid(c))
                .unwrap_or_else(|| {
                    moved += 1.0 / 32.0;
                    home
                });
            match out.iter_mut().find(|e| e.0 == c as u32) {
                Some(e) => e.1 += 1.0 / 32.0,
                None => out.push((c as u32, 1.0 / 32.0)),
            }
        }
        Some(moved)
    }

    #[test]
    fn the_point_table_is_the_lattice_inside_the_sphere() {
        for (ix, p) in POINTS.iter().zip(unit_points()) {
            let q = Vector3::new(
                OFFSETS[ix[0] as usize],
                OFFSETS[ix[1] as usize],
                OFFSETS[ix[2] as usize],
            );
            assert_eq!(q, p);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The per-axis lookup and the table of splits give the cells,
        /// weights and order of the point-by-point rule exactly, anywhere
        /// (inside, across faces and edges, partly outside the mesh, over
        /// blocked cells, cells from 0.6 to 12 radii: both paths).
        #[test]
        fn divided_cells_match_the_point_by_point_rule(
            x in -0.002..0.026f64, y in -0.002..0.026f64, z in -0.002..0.050f64,
            r in 0.5e-3..5e-3f64, blocked in proptest::bool::ANY,
        ) {
            let mut mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.024, 0.024, 0.048), [4, 4, 8]).unwrap();
            if blocked {
                // A stair-step: the corner column and a cell inside.
                mesh.block(|c| (c.x > 0.018 && c.y > 0.012) || (c.x < 0.012 && c.x > 0.006 && c.z > 0.03 && c.z < 0.036));
            }
            let p = Vector3::new(x, y, z);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let fa = particle_cells(VoidFraction::Divided, &mesh, &p, r, &mut a);
            let fb = reference(&mesh, &p, r, &mut b);
            prop_assert_eq!(fa, fb);
            prop_assert_eq!(a, b);
        }
    }
}
