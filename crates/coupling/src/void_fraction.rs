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

/// The 32 sub-volume centres of the unit sphere.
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
        VoidFraction::Divided => {
            let start = out.len();
            let mut moved = 0.0;
            for p in unit_points() {
                let c = mesh
                    .cell_at(&(x + p * r))
                    .filter(|&c| !mesh.is_solid(c))
                    .unwrap_or_else(|| {
                        moved += 1.0 / 32.0;
                        home
                    });
                match out[start..].iter_mut().find(|e| e.0 == c as u32) {
                    Some(e) => e.1 += 1.0 / 32.0,
                    None => out.push((c as u32, 1.0 / 32.0)),
                }
            }
            Some(moved)
        }
    }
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

/// Weights of every particle (flat, with offsets) and the field.
pub(crate) fn compute(
    method: VoidFraction,
    mesh: &Mesh,
    positions: &[Vector3<f64>],
    radii: &[f64],
    eps_min: f64,
    weights: &mut Vec<(u32, f64)>,
    offsets: &mut Vec<u32>,
) -> Result<VoidFractionField, CouplingError> {
    weights.clear();
    offsets.clear();
    offsets.push(0);
    let mut solid = vec![0.0; mesh.len()];
    let mut redistributed = 0.0;
    for (i, (x, &r)) in positions.iter().zip(radii).enumerate() {
        let v = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let start = weights.len();
        let moved =
            particle_cells(method, mesh, x, r, weights).ok_or(CouplingError::OutsideMesh {
                index: i,
                position: [x.x, x.y, x.z],
            })?;
        redistributed += moved * v;
        for &(c, w) in &weights[start..] {
            solid[c as usize] += w * v;
        }
        offsets.push(weights.len() as u32);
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
