//! Rasterisation of the walls for the gas mesh: the solid fraction of an
//! axis-aligned cell and the open fraction of each of its faces, by
//! midpoint sub-sampling with `n` samples per direction. A cell cut by a
//! smooth wall gets an error of order `1 / n` in its fraction (the cut
//! surface crosses `O(n^2)` of the `n^3` samples), and the total solid volume
//! of many cells converges like `1 / n^2` or faster (errors of neighbouring
//! cells cancel); the `wall-queries` sweep measures it.

use nalgebra::Vector3;

use crate::wall::{GasRole, WallSet};

/// Solid and open fractions of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellFractions {
    /// Fraction of the cell volume inside solid walls.
    pub solid: f64,
    /// Open fraction of the faces -x, +x, -y, +y, -z, +z (porous plates
    /// lying in a face scale it by their porosity).
    pub open_faces: [f64; 6],
}

/// Fractions of the cell `[lo, hi]` with `n` samples per direction.
pub fn cell_fractions(
    walls: &WallSet,
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
    n: usize,
) -> CellFractions {
    let n = n.max(1);
    let h = (hi - lo) / n as f64;
    // The walls that are all solid or all free over the cell answer once
    // (a mesh far from the cell), the others at each sample: the same
    // fractions.
    let centre = 0.5 * (lo + hi);
    let uniform = walls.uniform_solid(&centre, 0.5 * (hi - lo).norm() * (1.0 + 1e-9));
    let at = |i: usize, k: usize| lo[k] + (i as f64 + 0.5) * h[k];
    let mut solid = 0usize;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                if walls.solid_at_given(&Vector3::new(at(i, 0), at(j, 1), at(k, 2)), &uniform) {
                    solid += 1;
                }
            }
        }
    }
    let mut open_faces = [0.0; 6];
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in 0..2 {
            let c = if side == 0 { lo[axis] } else { hi[axis] };
            let mut open = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let mut p = Vector3::zeros();
                    p[axis] = c;
                    p[u] = at(i, u);
                    p[v] = at(j, v);
                    if walls.solid_at_given(&p, &uniform) {
                        continue;
                    }
                    // A porous plate through this face point scales it.
                    let mut f = 1.0;
                    for w in walls.walls() {
                        if let GasRole::Porous { porosity } = w.gas {
                            let mut ts = Vec::new();
                            w.touches(&p, 1e-9 * (1.0 + h.norm()), &mut ts);
                            if !ts.is_empty() {
                                f *= porosity;
                            }
                        }
                    }
                    open += f;
                }
            }
            open_faces[2 * axis + side] = open / (n * n) as f64;
        }
    }
    CellFractions {
        solid: solid as f64 / (n * n * n) as f64,
        open_faces,
    }
}
