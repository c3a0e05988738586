//! The exact solve on the multigrid's coarsest level: a sparse Cholesky
//! factor `A = L L^T` (faer's supernodal/simplicial `Llt`, fill-reducing
//! ordering by AMD) of the level's 7-point operator over its open, linked
//! cells.
//!
//! - The unknowns are the active cells with at least one link or a fixed
//!   pressure. A closed cell (row `p_c`) and an enclosed pocket (no link)
//!   are left out; the solve returns `b_c` on a closed cell and 0 on a
//!   pocket, as the smoother does.
//! - A connected part of the level with no fixed pressure is singular (the
//!   constants are its null space). Its first cell is grounded (`x = 0`
//!   there, its row and column removed), which leaves a definite system
//!   whose solution differs from any other by a constant on that part: the
//!   conjugate gradients remove the mean afterwards. Grounding keeps the
//!   preconditioner symmetric, `x = E A_r^{-1} E^T b`.
//! - The pattern (which cells, which links) changes only when walls do, so
//!   the symbolic analysis is kept and redone only when the pattern
//!   differs; the numeric factor is redone whenever the conductances are
//!   (every gas step).
//!
//! faer is built without its `rayon` feature here, so the factor and the
//! solve run on one thread in a fixed order: the result is the same for any
//! thread count.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Side};

use crate::pressure::Level;

/// Marks a cell that is not an unknown.
const NONE: usize = usize::MAX;

/// The factor of one level, with its pattern and work array.
#[derive(Debug, Clone)]
pub(crate) struct CoarseFactor {
    /// The level cell of each unknown.
    cells: Vec<usize>,
    /// The unknown of each level cell, or `NONE`.
    unknown: Vec<usize>,
    /// Lower-triangle pattern, column by column (CSC).
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicLlt<usize>,
    llt: Llt<usize, f64>,
    rhs: Vec<f64>,
}

/// The lower-triangle pattern and values of `level` over its unknowns.
struct Assembly {
    cells: Vec<usize>,
    unknown: Vec<usize>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
}

/// The neighbours of cell `c` linked to it with a positive conductance, and
/// those conductances.
fn links(level: &Level, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
    (0..3).flat_map(move |a| {
        let up = level.up(c, a).map(|u| (u, level.g[a][c]));
        let dn = level.down(c, a).map(|m| (m, level.g[a][m]));
        [up, dn].into_iter().flatten().filter(|&(_, g)| g > 0.0)
    })
}

fn assemble(level: &Level) -> Assembly {
    let len = level.g_bc.len();
    // Candidates: active cells with a link or a fixed pressure.
    let linked: Vec<bool> = (0..len)
        .map(|c| level.active[c] && (level.g_bc[c] > 0.0 || links(level, c).next().is_some()))
        .collect();
    // Connected parts (breadth-first, in cell order); ground the first cell
    // of each part that has no fixed pressure.
    let mut part = vec![NONE; len];
    let mut grounded = vec![false; len];
    let mut queue = Vec::new();
    for start in 0..len {
        if !linked[start] || part[start] != NONE {
            continue;
        }
        part[start] = start;
        queue.clear();
        queue.push(start);
        let mut head = 0;
        let mut fixed = false;
        while head < queue.len() {
            let c = queue[head];
            head += 1;
            fixed |= level.g_bc[c] > 0.0;
            for (nb, _) in links(level, c) {
                if linked[nb] && part[nb] == NONE {
                    part[nb] = start;
                    queue.push(nb);
                }
            }
        }
        if !fixed {
            grounded[start] = true;
        }
    }
    let mut unknown = vec![NONE; len];
    let mut cells = Vec::new();
    for c in 0..len {
        if linked[c] && !grounded[c] {
            unknown[c] = cells.len();
            cells.push(c);
        }
    }
    let mut col_ptr = Vec::with_capacity(cells.len() + 1);
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    let mut column: Vec<(usize, f64)> = Vec::with_capacity(7);
    col_ptr.push(0);
    for (j, &c) in cells.iter().enumerate() {
        column.clear();
        column.push((j, level.diagonal(c)));
        for (nb, g) in links(level, c) {
            let i = unknown[nb];
            if i != NONE && i > j {
                // A periodic axis of two cells links the same pair twice.
                match column.iter_mut().find(|(r, _)| *r == i) {
                    Some(entry) => entry.1 -= g,
                    None => column.push((i, -g)),
                }
            }
        }
        column.sort_by_key(|&(r, _)| r);
        row_idx.extend(column.iter().map(|&(r, _)| r));
        values.extend(column.iter().map(|&(_, v)| v));
        col_ptr.push(row_idx.len());
    }
    Assembly {
        cells,
        unknown,
        col_ptr,
        row_idx,
        values,
    }
}

impl CoarseFactor {
    /// The factor of `level`, reusing the symbolic analysis of `previous`
    /// when the pattern is the same; `None` when the level has no unknowns
    /// or its operator is not definite (the smoother then stands in).
    pub(crate) fn new(level: &Level, previous: Option<Self>) -> Option<Self> {
        let a = assemble(level);
        let n = a.cells.len();
        if n == 0 {
            return None;
        }
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &a.col_ptr, None, &a.row_idx);
        let symbolic = match previous {
            Some(p) if p.col_ptr == a.col_ptr && p.row_idx == a.row_idx => p.symbolic,
            _ => SymbolicLlt::try_new(pattern, Side::Lower).ok()?,
        };
        let matrix = SparseColMatRef::new(pattern, &a.values);
        let llt = Llt::try_new_with_symbolic(symbolic.clone(), matrix, Side::Lower).ok()?;
        Some(Self {
            rhs: vec![0.0; n],
            cells: a.cells,
            unknown: a.unknown,
            col_ptr: a.col_ptr,
            row_idx: a.row_idx,
            symbolic,
            llt,
        })
    }

    /// Unknowns of the factored system.
    pub(crate) fn unknowns(&self) -> usize {
        self.cells.len()
    }

    /// Non-zeros of the factor's input (the lower triangle of `A`).
    pub(crate) fn nonzeros(&self) -> usize {
        self.row_idx.len()
    }

    /// `x = A^{-1} b` on the level (closed cells `x = b`, pockets and
    /// grounded cells 0).
    pub(crate) fn solve(&mut self, level: &Level, b: &[f64], x: &mut [f64]) {
        for (r, &c) in self.rhs.iter_mut().zip(&self.cells) {
            *r = b[c];
        }
        let n = self.rhs.len();
        self.llt
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut self.rhs, n, 1));
        for (c, xv) in x.iter_mut().enumerate() {
            let u = self.unknown[c];
            *xv = if u != NONE {
                self.rhs[u]
            } else if !level.active[c] {
                b[c]
            } else {
                0.0
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small level with pseudo-random conductances (a fixed LCG: the
    /// values only need to vary), a blocked cell, and a periodic axis of
    /// two cells (each pair linked twice).
    fn level(n: [usize; 3], dirichlet: bool, wall_at_z: Option<usize>) -> Level {
        let mut lv = Level::new(n, [false, true, false]);
        let len = n[0] * n[1] * n[2];
        let mut state = 12345u64;
        let mut draw = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            0.1 + (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for a in 0..3 {
            for c in 0..len {
                lv.g[a][c] = draw();
            }
        }
        for c in 0..len {
            let (i, k) = (c % n[0], c / (n[0] * n[1]));
            if i == n[0] - 1 {
                lv.g[0][c] = 0.0;
            }
            if k == n[2] - 1 || wall_at_z == Some(k) {
                lv.g[2][c] = 0.0;
            }
        }
        lv.active[len / 2] = false;
        for a in 0..3 {
            lv.g[a][len / 2] = 0.0;
            if let Some(m) = lv.down(len / 2, a) {
                lv.g[a][m] = 0.0;
            }
        }
        if dirichlet {
            lv.g_bc[0] = 0.7;
        }
        lv.finish();
        lv
    }

    fn residual(lv: &Level, x: &[f64], b: &[f64]) -> f64 {
        let mut y = vec![0.0; x.len()];
        lv.apply(x, &mut y);
        y.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    /// With a fixed pressure the factor solves the level exactly: the
    /// residual is round-off (1e-12 of a right-hand side of order 1, a
    /// condition number of a few hundred on 60 cells).
    #[test]
    fn the_factor_solves_a_definite_level() {
        let lv = level([5, 2, 6], true, None);
        let len = lv.len();
        let b: Vec<f64> = (0..len)
            .map(|c| {
                if lv.active[c] {
                    (c as f64 * 0.37).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let mut f = CoarseFactor::new(&lv, None).expect("definite");
        assert_eq!(f.unknowns(), len - 1);
        let mut x = vec![0.0; len];
        f.solve(&lv, &b, &mut x);
        assert!(residual(&lv, &x, &b) < 1e-12, "{}", residual(&lv, &x, &b));
        // The same pattern reuses the analysis and gives the same answer.
        let mut g = CoarseFactor::new(&lv, Some(f)).expect("definite");
        let mut y = vec![0.0; len];
        g.solve(&lv, &b, &mut y);
        assert_eq!(x, y);
    }

    /// Without a fixed pressure, and cut in two by a wall, each part is
    /// grounded: a right-hand side of zero mean on each part is solved to
    /// round-off.
    #[test]
    fn each_singular_part_is_grounded() {
        let n = [4, 2, 6];
        let lv = level(n, false, Some(2));
        let len = lv.len();
        let plane = n[0] * n[1];
        let mut b: Vec<f64> = (0..len)
            .map(|c| {
                if lv.active[c] {
                    (c as f64 * 0.91).cos()
                } else {
                    0.0
                }
            })
            .collect();
        for part in [0..3 * plane, 3 * plane..len] {
            let cells: Vec<usize> = part.filter(|&c| lv.active[c]).collect();
            let mean = cells.iter().map(|&c| b[c]).sum::<f64>() / cells.len() as f64;
            cells.iter().for_each(|&c| b[c] -= mean);
        }
        let mut f = CoarseFactor::new(&lv, None).expect("definite once grounded");
        assert_eq!(f.unknowns(), len - 1 - 2);
        let mut x = vec![0.0; len];
        f.solve(&lv, &b, &mut x);
        assert!(residual(&lv, &x, &b) < 1e-12, "{}", residual(&lv, &x, &b));
    }
}
