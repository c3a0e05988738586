//! The pressure equation `sum_f G_f (p_c - p_nb) + G_bc p_c = b_c` on the
//! open cells (a symmetric positive (semi-)definite 7-point operator whose
//! face conductances `G_f` carry the gas fraction and the implicit drag), and
//! its solvers: conjugate gradients preconditioned by a geometric multigrid
//! V-cycle (the default) or by the diagonal (Jacobi), for the comparison.
//!
//! Multigrid: cell-centred, coarsening by 2 per axis (an axis of one cell
//! is not coarsened), coarse conductances the sum of the fine ones across a
//! coarse face, halved along a coarsened axis (the path doubles), restriction
//! by summation, piecewise-constant prolongation (the transpose), red-black
//! Gauss-Seidel smoothing (red then black before, black then red after, so
//! the preconditioner is symmetric), and an exact solve of the coarsest level
//! (at most [`PressureSolver::direct_cells`] cells) by a sparse Cholesky
//! factor from faer (`coarse.rs`; 20 sweeps where it is not definite). The
//! coarse levels are structured grids of 2 x 2 x 2 blocks by default; with
//! [`Coarsening::Connected`] each block gives one coarse unknown per
//! connected part (`aggregate.rs`), so that a thin wall through a block
//! keeps its two sides apart. Every loop over a structured level is
//! parallel over z-planes and every reduction is summed in plane order;
//! the aggregated levels' passes compute each value in a fixed order: the
//! result is bit-identical for any thread count.

use rayon::prelude::*;

use crate::coarse::CoarseFactor;

mod aggregate;
mod level;
pub use level::Level;

/// The default [`PressureSolver::direct_cells`].
pub const DIRECT_CELLS: usize = 64;

/// Which preconditioner the CG uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preconditioner {
    /// Diagonal scaling.
    Jacobi,
    /// One multigrid V-cycle.
    #[default]
    Multigrid,
}

/// The fewest cells a parallel job of the solver takes: a pass over a few
/// thousand cells takes a few microseconds, about what handing a rayon job
/// to another thread costs, so the coarse levels of the V-cycle (2,025
/// and 325 cells in the 16,200-cell bubbling bed) run on the calling
/// thread. With the inlined `row`, `gas_bed_timing` on 16,200 cells went
/// from 11.7-13.8 to 9.1-10.1 ms per gas step on one thread; on two
/// threads it was unchanged within this machine's noise.
const CELLS_PER_JOB: usize = 4096;

/// The fewest z-planes of `plane` cells one parallel job takes (a level
/// smaller than that runs on the calling thread).
pub(crate) fn planes_per_job(plane: usize) -> usize {
    CELLS_PER_JOB.div_ceil(plane.max(1))
}

/// Sum in a fixed order (per z-plane, then the planes in order), whatever
/// the thread count. The per-plane sums go into `parts`, a kept buffer
/// (rayon's `collect_into_vec` reuses its capacity): no allocation per call.
fn dot(a: &[f64], b: &[f64], plane: usize, parts: &mut Vec<f64>) -> f64 {
    a.par_chunks(plane)
        .zip(b.par_chunks(plane))
        .with_min_len(planes_per_job(plane))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum())
        .collect_into_vec(parts);
    parts.iter().sum()
}

/// `x += alpha d` and `r -= alpha q` in one pass, and the new `r . r`,
/// summed as [`dot`] sums (per z-plane in cell order, then the planes in
/// order): the same bits as the three passes.
fn step_and_norm(
    alpha: f64,
    [x, r]: [&mut [f64]; 2],
    [d, q]: [&[f64]; 2],
    plane: usize,
    parts: &mut Vec<f64>,
) -> f64 {
    x.par_chunks_mut(plane)
        .zip(r.par_chunks_mut(plane))
        .zip(d.par_chunks(plane).zip(q.par_chunks(plane)))
        .with_min_len(planes_per_job(plane))
        .map(|((xs, rs), (ds, qs))| {
            xs.iter_mut().zip(ds).for_each(|(x, d)| *x += alpha * d);
            rs.iter_mut().zip(qs).for_each(|(r, q)| *r -= alpha * q);
            rs.iter().map(|r| r * r).sum::<f64>()
        })
        .collect_into_vec(parts);
    parts.iter().sum()
}

/// Remove the mean over the active cells.
fn remove_mean(v: &mut [f64], active: &[bool]) {
    let (s, n) = v
        .iter()
        .zip(active)
        .filter(|(_, a)| **a)
        .fold((0.0, 0usize), |(s, n), (x, _)| (s + x, n + 1));
    if n > 0 {
        let m = s / n as f64;
        v.iter_mut()
            .zip(active)
            .filter(|(_, a)| **a)
            .for_each(|(x, _)| *x -= m);
    }
}

/// How the multigrid builds its coarse levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coarsening {
    /// Each coarse cell a 2 x 2 x 2 block of fine cells, on a structured
    /// grid (the default).
    #[default]
    Blocks,
    /// Each coarse unknown one connected part of such a block, through its
    /// open links (`aggregate.rs`): a block split by a thin wall gives one
    /// unknown per side. For meshes with thin walls (the Wurster's draft
    /// tube: 6.9 CG iterations a gas step against 13.0); on a mesh without
    /// them it builds the blocks' levels again, at the same cost per
    /// iteration or up to a third more (the top spray's).
    Connected,
}

/// `sweeps` red-black sweeps of `lv` on `x` (right-hand side `b`, scratch
/// `tmp`), each the colours in `order`, over-relaxed by `w`.
fn smooth(lv: &Level, [x, b, tmp]: [&mut Vec<f64>; 3], sweeps: usize, order: [usize; 2], w: f64) {
    for _ in 0..sweeps {
        lv.colour_sweep(x, b, tmp, order[0], w);
        lv.colour_sweep(x, b, tmp, order[1], w);
    }
}

/// [`smooth`] from `x = 0` (whatever `x` holds): the first pass by
/// [`Level::colour_sweep_from_zero`], which reads neither `x` nor the
/// links, with the same bits as zeroing `x` and smoothing.
fn smooth_from_zero(
    lv: &Level,
    [x, b, tmp]: [&mut Vec<f64>; 3],
    sweeps: usize,
    order: [usize; 2],
    w: f64,
) {
    if sweeps == 0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    lv.colour_sweep_from_zero(x, b, order[0], w);
    lv.colour_sweep(x, b, tmp, order[1], w);
    smooth(lv, [x, b, tmp], sweeps - 1, order, w);
}

/// [`smooth`] of at least one sweep, and `b . x` after it: its last pass
/// by [`Level::colour_sweep_dot`], the same bits as smoothing and then
/// taking the solver's `dot`.
fn smooth_dot(
    lv: &Level,
    [x, b, tmp]: [&mut Vec<f64>; 3],
    sweeps: usize,
    order: [usize; 2],
    w: f64,
    parts: &mut Vec<f64>,
) -> f64 {
    smooth(lv, [x, b, tmp], sweeps - 1, order, w);
    lv.colour_sweep(x, b, tmp, order[0], w);
    lv.colour_sweep_dot([x, tmp], b, order[1], w, parts)
}

/// What a solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveReport {
    /// CG iterations.
    pub iterations: usize,
    /// Final residual norm over the right-hand side's norm.
    pub relative_residual: f64,
    /// Final root-mean-square residual (units of b).
    pub rms_residual: f64,
    /// Whether the tolerance was met within the iteration cap.
    pub converged: bool,
}

/// The operator with its multigrid hierarchy and work arrays.
#[derive(Debug, Clone)]
pub struct PressureSolver {
    levels: Vec<Level>,
    coarse: Option<CoarseFactor>,
    work: Vec<[Vec<f64>; 3]>,
    r: Vec<f64>,
    z: Vec<f64>,
    d: Vec<f64>,
    q: Vec<f64>,
    /// The per-plane partial sums of [`dot`].
    parts: Vec<f64>,
    /// The preconditioner.
    pub preconditioner: Preconditioner,
    /// Relative tolerance on the residual norm.
    pub tolerance: f64,
    /// Absolute tolerance on the RMS residual (units of b).
    pub absolute_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Red-black Gauss-Seidel sweeps before and after the coarse
    /// correction on each level of the V-cycle.
    pub sweeps: usize,
    /// The sweeps' over-relaxation factor `omega` in (0, 2): each cell
    /// goes to `p + omega (p_GS - p)`, with `p_GS` its Gauss-Seidel value
    /// (1, the default, is Gauss-Seidel itself, with the same bits as
    /// before the factor existed). The same factor before and after the
    /// coarse correction, the sweeps' colours reversed after it, keeps
    /// the V-cycle a symmetric preconditioner.
    pub relaxation: f64,
    /// The hierarchy coarsens while a level has more cells than this; the
    /// coarsest level is solved exactly by a sparse Cholesky factor.
    /// Takes effect at the next [`PressureSolver::rebuild_hierarchy`].
    pub direct_cells: usize,
    /// How the coarse levels are built. Takes effect at the next
    /// [`PressureSolver::rebuild_hierarchy`].
    pub coarsening: Coarsening,
    /// The coarse levels with [`Coarsening::Connected`].
    agg: aggregate::Aggregation,
}

impl PressureSolver {
    /// A solver for the operator `fine` (links set, [`Level::finish`] done).
    pub fn new(fine: Level) -> Self {
        let mut s = Self {
            levels: vec![fine],
            coarse: None,
            work: Vec::new(),
            r: Vec::new(),
            z: Vec::new(),
            d: Vec::new(),
            q: Vec::new(),
            parts: Vec::new(),
            preconditioner: Preconditioner::Multigrid,
            tolerance: 1e-8,
            absolute_tolerance: 0.0,
            max_iterations: 500,
            sweeps: 2,
            relaxation: 1.0,
            direct_cells: DIRECT_CELLS,
            coarsening: Coarsening::Blocks,
            agg: aggregate::Aggregation::default(),
        };
        s.rebuild_hierarchy();
        s
    }

    /// The finest level (to update the conductances in place; call
    /// [`PressureSolver::rebuild_hierarchy`] after).
    pub fn fine_mut(&mut self) -> &mut Level {
        &mut self.levels[0]
    }

    /// Recompute the diagonal and the coarse levels from the finest level.
    /// Levels and work arrays of the sizes already held are overwritten in
    /// place (a gas step's rebuild allocates nothing).
    pub fn rebuild_hierarchy(&mut self) {
        self.levels[0].finish();
        let mut depth = 1;
        if self.coarsening == Coarsening::Connected {
            self.agg.update(&self.levels[0], self.direct_cells.max(1));
        } else {
            self.agg = aggregate::Aggregation::default();
        }
        let aggregated = !self.agg.is_empty();
        while !aggregated && self.levels[depth - 1].len() > self.direct_cells.max(1) {
            let Some(size) = self.levels[depth - 1].coarse_size() else {
                break;
            };
            if self.levels.get(depth).is_some_and(|l| l.n == size) {
                let (fine, coarse) = self.levels.split_at_mut(depth);
                fine[depth - 1].coarsen_into(&mut coarse[0]);
            } else {
                self.levels.truncate(depth);
                let fine = &self.levels[depth - 1];
                let mut next = Level::new(size, fine.periodic);
                fine.coarsen_into(&mut next);
                self.levels.push(next);
            }
            depth += 1;
        }
        self.levels.truncate(depth);
        let previous = self.coarse.take();
        self.coarse = if aggregated {
            None
        } else {
            CoarseFactor::new(self.levels.last().expect("a level"), previous)
        };
        let sizes_held = self.work.len() == self.levels.len()
            && self
                .work
                .iter()
                .zip(&self.levels)
                .all(|(w, l)| w[0].len() == l.len());
        if !sizes_held {
            self.work = self
                .levels
                .iter()
                .map(|l| [vec![0.0; l.len()], vec![0.0; l.len()], vec![0.0; l.len()]])
                .collect();
        }
        // Each of these is written whole before it is read (the solve's
        // setup writes `r`, the preconditioner `z`, `d` is copied from `z`,
        // `apply` writes every entry of `q`): sized, not zeroed, per step.
        let n = self.levels[0].len();
        for v in [&mut self.r, &mut self.z, &mut self.d, &mut self.q] {
            if v.len() != n {
                v.clear();
                v.resize(n, 0.0);
            }
        }
    }

    /// Levels in the hierarchy.
    pub fn depth(&self) -> usize {
        self.level_cells().len()
    }

    /// Cells (unknowns, on aggregated levels) of each level, finest first.
    pub fn level_cells(&self) -> Vec<usize> {
        let mut cells: Vec<usize> = self.levels.iter().map(Level::len).collect();
        cells.extend(self.agg.sizes());
        cells
    }

    /// The unknowns and the lower-triangle non-zeros of the coarsest
    /// level's factor (`None` when the smoother stands in for it).
    pub fn direct_size(&self) -> Option<(usize, usize)> {
        if !self.agg.is_empty() {
            return self.agg.direct_size();
        }
        self.coarse.as_ref().map(|f| (f.unknowns(), f.nonzeros()))
    }

    /// One V-cycle on `level` from zero. With `dot` (asked of the finest
    /// level only), its last pass also gives `b . x`, which is returned;
    /// `None` where that pass is not a sweep (a direct coarsest level, no
    /// sweeps) or the product was not asked for.
    fn vcycle(&mut self, level: usize, dot: bool) -> Option<f64> {
        // work[level] = [x, b, tmp]
        let w = self.relaxation;
        // The aggregated levels stand below the finest one, which is then
        // the only structured level.
        let aggregated = level == 0 && !self.agg.is_empty();
        {
            let [x, b, tmp] = &mut self.work[level];
            let lv = &self.levels[level];
            if level + 1 == self.levels.len() && !aggregated {
                if let Some(factor) = &mut self.coarse {
                    x.iter_mut().for_each(|v| *v = 0.0);
                    factor.solve(lv, b, x);
                } else {
                    smooth_from_zero(lv, [x, b, tmp], 10, [0, 1], w);
                    smooth(lv, [x, b, tmp], 10, [1, 0], w);
                }
                return None;
            }
            smooth_from_zero(lv, [x, b, tmp], self.sweeps, [0, 1], w);
        }
        if aggregated {
            // The aggregated levels' correction of the fine residual.
            let [x, b, tmp] = &mut self.work[0];
            self.levels[0].apply(x, tmp);
            self.agg.correct(b, tmp, x, self.sweeps, w);
        } else {
            let (left, right) = self.work.split_at_mut(level + 1);
            let [x, b, _] = &mut left[level];
            let coarse = &self.levels[level + 1];
            self.levels[level].restrict_residual(x, b, coarse, &mut right[0][1]);
            self.vcycle(level + 1, false);
            let (left, right) = self.work.split_at_mut(level + 1);
            let coarse = &self.levels[level + 1];
            self.levels[level].prolong_add(&right[0][0], coarse, &mut left[level][0]);
        }
        let [x, b, tmp] = &mut self.work[level];
        let lv = &self.levels[level];
        if dot && self.sweeps > 0 {
            return Some(smooth_dot(
                lv,
                [x, b, tmp],
                self.sweeps,
                [1, 0],
                w,
                &mut self.parts,
            ));
        }
        smooth(lv, [x, b, tmp], self.sweeps, [1, 0], w);
        None
    }

    /// `z = M^-1 r`; with `dot`, also `r . z` where the multigrid's last
    /// pass gives it (the same bits as [`dot`] after), else `None`.
    fn precondition(&mut self, dot: bool) -> Option<f64> {
        match self.preconditioner {
            Preconditioner::Jacobi => {
                let d = &self.levels[0].diag;
                self.z
                    .par_iter_mut()
                    .zip(self.r.par_iter())
                    .zip(d.par_iter())
                    .with_min_len(CELLS_PER_JOB)
                    .for_each(|((z, r), d)| *z = r / d);
                None
            }
            Preconditioner::Multigrid => {
                // The residual is the finest level's right-hand side and
                // its correction becomes z: the arrays swap, none is
                // copied (the V-cycle reads its right-hand side only and
                // starts from zero).
                std::mem::swap(&mut self.work[0][1], &mut self.r);
                let rz = self.vcycle(0, dot);
                std::mem::swap(&mut self.work[0][1], &mut self.r);
                std::mem::swap(&mut self.work[0][0], &mut self.z);
                rz
            }
        }
    }

    /// `z = M^-1 r`: the preconditioner applied once, as each CG iteration
    /// applies it (for tests of its symmetry and definiteness, and for
    /// comparisons). `r` and `z` have the finest level's length.
    pub fn apply_preconditioner(&mut self, r: &[f64], z: &mut [f64]) {
        self.r.copy_from_slice(r);
        self.precondition(false);
        z.copy_from_slice(&self.z);
    }

    /// `z = M^-1 r` (its mean removed where the operator is `singular`)
    /// and `r . z`: from the V-cycle's last pass where it gives it, else
    /// by [`dot`] after (the same bits either way).
    fn precondition_dot(&mut self, singular: bool) -> f64 {
        if let Some(rz) = self.precondition(!singular) {
            return rz;
        }
        if singular {
            remove_mean(&mut self.z, &self.levels[0].active);
        }
        let plane = self.levels[0].plane();
        dot(&self.r, &self.z, plane, &mut self.parts)
    }

    /// Solve `A x = b` from the initial guess in `x` (a warm start).
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> SolveReport {
        let lv = &self.levels[0];
        let plane = lv.plane();
        let n_active = lv.active.iter().filter(|a| **a).count().max(1) as f64;
        let singular = !lv.has_dirichlet();
        // The right-hand side on the open cells (its mean removed where no
        // pressure is fixed) is built in the residual's array, which then
        // becomes `b - A x`: no copy of `b` allocated per solve.
        // Each pass below is element by element: in parallel, the same
        // bits as on one thread.
        let mut r = std::mem::take(&mut self.r);
        r.par_iter_mut()
            .zip(b.par_iter())
            .zip(x.par_iter_mut())
            .zip(lv.active.par_iter())
            .with_min_len(CELLS_PER_JOB)
            .for_each(|(((r, b), x), &open)| {
                *r = if open { *b } else { 0.0 };
                if !open {
                    *x = 0.0;
                }
            });
        if singular {
            remove_mean(&mut r, &lv.active);
        }
        let bnorm = dot(&r, &r, plane, &mut self.parts).sqrt();
        lv.apply(x, &mut self.q);
        r.par_iter_mut()
            .zip(self.q.par_iter())
            .with_min_len(CELLS_PER_JOB)
            .for_each(|(r, q)| *r -= q);
        self.r = r;
        let target = (self.tolerance * bnorm).max(self.absolute_tolerance * n_active.sqrt());
        let mut rnorm = dot(&self.r, &self.r, plane, &mut self.parts).sqrt();
        let mut it = 0;
        if rnorm > target {
            let mut rz = self.precondition_dot(singular);
            self.d.copy_from_slice(&self.z);
            while it < self.max_iterations {
                it += 1;
                let dq = self.levels[0].apply_dot(&self.d, &mut self.q, &mut self.parts);
                if dq <= 0.0 {
                    break;
                }
                let alpha = rz / dq;
                rnorm = step_and_norm(
                    alpha,
                    [x, &mut self.r],
                    [&self.d, &self.q],
                    plane,
                    &mut self.parts,
                )
                .sqrt();
                if rnorm <= target {
                    break;
                }
                let rz_new = self.precondition_dot(singular);
                let beta = rz_new / rz;
                rz = rz_new;
                self.d
                    .par_iter_mut()
                    .zip(self.z.par_iter())
                    .with_min_len(CELLS_PER_JOB)
                    .for_each(|(d, z)| *d = z + beta * *d);
            }
        }
        SolveReport {
            iterations: it,
            relative_residual: if bnorm > 0.0 { rnorm / bnorm } else { 0.0 },
            rms_residual: rnorm / n_active.sqrt(),
            converged: rnorm <= target,
        }
    }
}
