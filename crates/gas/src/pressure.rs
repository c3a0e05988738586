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
//! factor from faer (`coarse.rs`; 20 sweeps where it is not definite). Every
//! loop is parallel over z-planes and every reduction is summed in plane
//! order, so the result is bit-identical for any thread count.

use rayon::prelude::*;

use crate::coarse::CoarseFactor;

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

/// One level of the operator.
#[derive(Debug, Clone)]
pub struct Level {
    /// Cells per axis.
    pub n: [usize; 3],
    /// Periodic axes.
    pub periodic: [bool; 3],
    /// Conductance of the link from cell c to its + neighbour, per axis
    /// (zero where there is none).
    pub g: [Vec<f64>; 3],
    /// Conductance to fixed-pressure boundaries (the diagonal's extra part).
    pub g_bc: Vec<f64>,
    /// Whether a cell is solved for (blocked cells are not).
    pub active: Vec<bool>,
    diag: Vec<f64>,
    /// `1 / diag` (the smoother multiplies).
    inv_diag: Vec<f64>,
}

impl Level {
    /// A level of `n` cells with no links yet.
    pub fn new(n: [usize; 3], periodic: [bool; 3]) -> Self {
        let len = n[0] * n[1] * n[2];
        Self {
            n,
            periodic,
            g: [vec![0.0; len], vec![0.0; len], vec![0.0; len]],
            g_bc: vec![0.0; len],
            active: vec![true; len],
            diag: vec![1.0; len],
            inv_diag: vec![1.0; len],
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    fn plane(&self) -> usize {
        self.n[0] * self.n[1]
    }

    fn stride(&self, a: usize) -> usize {
        match a {
            0 => 1,
            1 => self.n[0],
            _ => self.n[0] * self.n[1],
        }
    }

    #[inline]
    fn coord(&self, c: usize, a: usize) -> usize {
        (c / self.stride(a)) % self.n[a]
    }

    #[inline]
    fn coords(&self, c: usize) -> [usize; 3] {
        [
            c % self.n[0],
            (c / self.n[0]) % self.n[1],
            c / (self.n[0] * self.n[1]),
        ]
    }

    /// The + neighbour along `a` of cell `c` at coordinate `x` on that axis,
    /// with the wrap of a periodic axis.
    #[inline]
    fn up_at(&self, c: usize, a: usize, x: usize) -> Option<usize> {
        if x + 1 < self.n[a] {
            Some(c + self.stride(a))
        } else if self.periodic[a] && self.n[a] > 1 {
            Some(c - x * self.stride(a))
        } else {
            None
        }
    }

    /// The - neighbour along `a`.
    #[inline]
    fn down_at(&self, c: usize, a: usize, x: usize) -> Option<usize> {
        if x > 0 {
            Some(c - self.stride(a))
        } else if self.periodic[a] && self.n[a] > 1 {
            Some(c + (self.n[a] - 1) * self.stride(a))
        } else {
            None
        }
    }

    #[inline]
    pub(crate) fn up(&self, c: usize, a: usize) -> Option<usize> {
        self.up_at(c, a, self.coord(c, a))
    }

    #[inline]
    pub(crate) fn down(&self, c: usize, a: usize) -> Option<usize> {
        self.down_at(c, a, self.coord(c, a))
    }

    /// Diagonals from the links; call after setting them.
    pub fn finish(&mut self) {
        let len = self.len();
        let mut diag = vec![0.0; len];
        for (c, d) in diag.iter_mut().enumerate() {
            if !self.active[c] {
                *d = 1.0;
                continue;
            }
            let mut s = self.g_bc[c];
            for a in 0..3 {
                s += self.g[a][c];
                if let Some(m) = self.down(c, a) {
                    s += self.g[a][m];
                }
            }
            // An open cell with no links (an enclosed pocket) is decoupled.
            *d = if s > 0.0 { s } else { 1.0 };
        }
        self.inv_diag = diag.iter().map(|d| 1.0 / d).collect();
        self.diag = diag;
    }

    /// The diagonal of cell `c`'s row (1 for a closed cell or a pocket).
    pub(crate) fn diagonal(&self, c: usize) -> f64 {
        self.diag[c]
    }

    /// Whether some cell is tied to a fixed pressure (else the operator is
    /// singular, with the constants as null space).
    pub fn has_dirichlet(&self) -> bool {
        self.g_bc.iter().any(|&g| g > 0.0)
    }

    /// `(A p)_c` for one cell at coordinates `x` (inlined into the sweeps:
    /// called out of line it took 18 % of a one-thread gas step in a
    /// profile).
    #[inline(always)]
    fn row(&self, p: &[f64], c: usize, x: [usize; 3]) -> f64 {
        if !self.active[c] {
            return p[c];
        }
        let pc = p[c];
        let n = self.n;
        if x[0] > 0 && x[0] + 1 < n[0] && x[1] > 0 && x[1] + 1 < n[1] && x[2] > 0 && x[2] + 1 < n[2]
        {
            // Away from the box's faces: the neighbours at fixed strides
            // (the same sums in the same order as the general path).
            let (s1, s2) = (n[0], n[0] * n[1]);
            let mut s = self.g_bc[c] * pc;
            s += self.g[0][c] * (pc - p[c + 1]) + self.g[0][c - 1] * (pc - p[c - 1]);
            s += self.g[1][c] * (pc - p[c + s1]) + self.g[1][c - s1] * (pc - p[c - s1]);
            s += self.g[2][c] * (pc - p[c + s2]) + self.g[2][c - s2] * (pc - p[c - s2]);
            return s;
        }
        let mut s = self.g_bc[c] * pc;
        for a in 0..3 {
            // A missing neighbour has zero conductance: any index will do.
            let up = self.up_at(c, a, x[a]).unwrap_or(c);
            let (dn, gm) = self
                .down_at(c, a, x[a])
                .map_or((c, 0.0), |m| (m, self.g[a][m]));
            s += self.g[a][c] * (pc - p[up]) + gm * (pc - p[dn]);
        }
        s
    }

    /// `sum_f G_f p_nb` over the links of active cell `c` at coordinates
    /// `x`: what the neighbours contribute to the row (the smoother's
    /// update is `(b_c + this) / diag_c`).
    #[inline(always)]
    fn neighbour_sum(&self, p: &[f64], c: usize, x: [usize; 3]) -> f64 {
        let n = self.n;
        if x[0] > 0 && x[0] + 1 < n[0] && x[1] > 0 && x[1] + 1 < n[1] && x[2] > 0 && x[2] + 1 < n[2]
        {
            let (s1, s2) = (n[0], n[0] * n[1]);
            return self.g[0][c] * p[c + 1]
                + self.g[0][c - 1] * p[c - 1]
                + (self.g[1][c] * p[c + s1] + self.g[1][c - s1] * p[c - s1])
                + (self.g[2][c] * p[c + s2] + self.g[2][c - s2] * p[c - s2]);
        }
        let mut s = 0.0;
        for a in 0..3 {
            if let Some(u) = self.up_at(c, a, x[a]) {
                s += self.g[a][c] * p[u];
            }
            if let Some(m) = self.down_at(c, a, x[a]) {
                s += self.g[a][m] * p[m];
            }
        }
        s
    }

    /// `y = A p`.
    pub fn apply(&self, p: &[f64], y: &mut [f64]) {
        let plane = self.plane();
        let n0 = self.n[0];
        y.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, ys)| {
                for (o, yv) in ys.iter_mut().enumerate() {
                    *yv = self.row(p, k * plane + o, [o % n0, o / n0, k]);
                }
            });
    }

    /// One Gauss-Seidel pass over the cells of one colour (`(i+j+k) % 2`),
    /// computed from the present values into `tmp` and copied back.
    fn colour_sweep(&self, p: &mut [f64], b: &[f64], tmp: &mut [f64], colour: usize) {
        let plane = self.plane();
        let n = self.n;
        // The cells of one colour read only cells of the other: all of them
        // are updated from the present values, in parallel, into `tmp`, and
        // copied back (only those cells are touched in either pass).
        {
            let p_ro: &[f64] = p;
            tmp.par_chunks_mut(plane)
                .with_min_len(planes_per_job(plane))
                .enumerate()
                .for_each(|(k, ts)| {
                    for j in 0..n[1] {
                        let first = (colour + j + k) % 2;
                        for i in (first..n[0]).step_by(2) {
                            let o = i + n[0] * j;
                            let c = k * plane + o;
                            if !self.active[c] {
                                ts[o] = p_ro[c];
                                continue;
                            }
                            // p_c = (b + sum G p_nb) / diag
                            let r = b[c] + self.neighbour_sum(p_ro, c, [i, j, k]);
                            ts[o] = r * self.inv_diag[c];
                        }
                    }
                });
        }
        p.par_chunks_mut(plane)
            .zip(tmp.par_chunks(plane))
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, (ps, ts))| {
                for j in 0..n[1] {
                    let first = (colour + j + k) % 2;
                    for i in (first..n[0]).step_by(2) {
                        let o = i + n[0] * j;
                        ps[o] = ts[o];
                    }
                }
            });
    }

    /// The next coarser level, or `None` if no axis can be coarsened.
    fn coarsen(&self) -> Option<Level> {
        let cn = self.n.map(|m| m.div_ceil(2));
        if cn == self.n {
            return None;
        }
        let mut lv = Level::new(cn, self.periodic);
        lv.active.iter_mut().for_each(|a| *a = false);
        let cs = [1, cn[0], cn[0] * cn[1]];
        let coarse = |c: usize| -> usize {
            let x = self.coords(c);
            x[0] / 2 * cs[0] + x[1] / 2 * cs[1] + x[2] / 2 * cs[2]
        };
        for c in 0..self.len() {
            let cc = coarse(c);
            lv.active[cc] |= self.active[c];
            lv.g_bc[cc] += 0.5 * self.g_bc[c];
            for a in 0..3 {
                let g = self.g[a][c];
                if g == 0.0 {
                    continue;
                }
                // A fine link that crosses a coarse face (not inside one
                // coarse cell).
                if let Some(u) = self.up(c, a).filter(|&u| coarse(u) != cc) {
                    let _ = u;
                    let f = if self.n[a] > 1 && cn[a] < self.n[a] {
                        0.5
                    } else {
                        1.0
                    };
                    lv.g[a][cc] += f * g;
                }
            }
        }
        lv.finish();
        Some(lv)
    }

    /// The residual `b - A x` summed into the cells of `coarse` (each
    /// coarse cell the sum over its fine cells, in the fine cells' order),
    /// in parallel over the coarse z-planes: one pass, with no fine
    /// residual array.
    fn restrict_residual(&self, x: &[f64], b: &[f64], coarse: &Level, out: &mut [f64]) {
        let cn = coarse.n;
        let (n0, n1, n2) = (self.n[0], self.n[1], self.n[2]);
        let plane = self.plane();
        out.par_chunks_mut(coarse.plane())
            .with_min_len(planes_per_job(2 * plane))
            .enumerate()
            .for_each(|(kc, os)| {
                os.iter_mut().for_each(|v| *v = 0.0);
                for k in (2 * kc)..(2 * kc + 2).min(n2) {
                    for j in 0..n1 {
                        let row_start = k * plane + j * n0;
                        let coarse_row = &mut os[j / 2 * cn[0]..];
                        for i in 0..n0 {
                            let c = row_start + i;
                            coarse_row[i / 2] += b[c] - self.row(x, c, [i, j, k]);
                        }
                    }
                }
            });
    }

    fn prolong_add(&self, e: &[f64], coarse: &Level, x: &mut [f64]) {
        let cn = coarse.n;
        let cs = [1, cn[0], cn[0] * cn[1]];
        let plane = self.plane();
        let n0 = self.n[0];
        x.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, xs)| {
                for (o, xv) in xs.iter_mut().enumerate() {
                    let c = k * plane + o;
                    if self.active[c] {
                        let (i, j) = (o % n0, o / n0);
                        *xv += e[i / 2 * cs[0] + j / 2 * cs[1] + k / 2 * cs[2]];
                    }
                }
            });
    }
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
fn planes_per_job(plane: usize) -> usize {
    CELLS_PER_JOB.div_ceil(plane.max(1))
}

/// Sum in a fixed order (per z-plane, then the planes in order).
fn dot(a: &[f64], b: &[f64], plane: usize) -> f64 {
    let parts: Vec<f64> = a
        .par_chunks(plane)
        .zip(b.par_chunks(plane))
        .with_min_len(planes_per_job(plane))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum())
        .collect();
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
    /// The hierarchy coarsens while a level has more cells than this; the
    /// coarsest level is solved exactly by a sparse Cholesky factor.
    /// Takes effect at the next [`PressureSolver::rebuild_hierarchy`].
    pub direct_cells: usize,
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
            preconditioner: Preconditioner::Multigrid,
            tolerance: 1e-8,
            absolute_tolerance: 0.0,
            max_iterations: 500,
            sweeps: 2,
            direct_cells: DIRECT_CELLS,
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
    pub fn rebuild_hierarchy(&mut self) {
        self.levels.truncate(1);
        self.levels[0].finish();
        while self.levels.last().expect("a level").len() > self.direct_cells.max(1) {
            match self.levels.last().expect("a level").coarsen() {
                Some(c) => self.levels.push(c),
                None => break,
            }
        }
        let previous = self.coarse.take();
        self.coarse = CoarseFactor::new(self.levels.last().expect("a level"), previous);
        self.work = self
            .levels
            .iter()
            .map(|l| [vec![0.0; l.len()], vec![0.0; l.len()], vec![0.0; l.len()]])
            .collect();
        let n = self.levels[0].len();
        for v in [&mut self.r, &mut self.z, &mut self.d, &mut self.q] {
            v.clear();
            v.resize(n, 0.0);
        }
    }

    /// Levels in the hierarchy.
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// Cells of each level, finest first.
    pub fn level_cells(&self) -> Vec<usize> {
        self.levels.iter().map(Level::len).collect()
    }

    /// The unknowns and the lower-triangle non-zeros of the coarsest
    /// level's factor (`None` when the smoother stands in for it).
    pub fn direct_size(&self) -> Option<(usize, usize)> {
        self.coarse.as_ref().map(|f| (f.unknowns(), f.nonzeros()))
    }

    fn vcycle(&mut self, level: usize) {
        // work[level] = [x, b, tmp]
        let last = level + 1 == self.levels.len();
        let (left, right) = self.work.split_at_mut(level + 1);
        let [x, b, tmp] = &mut left[level];
        let lv = &self.levels[level];
        x.iter_mut().for_each(|v| *v = 0.0);
        if last {
            if let Some(factor) = &mut self.coarse {
                factor.solve(lv, b, x);
                return;
            }
            for _ in 0..10 {
                lv.colour_sweep(x, b, tmp, 0);
                lv.colour_sweep(x, b, tmp, 1);
            }
            for _ in 0..10 {
                lv.colour_sweep(x, b, tmp, 1);
                lv.colour_sweep(x, b, tmp, 0);
            }
            return;
        }
        for _ in 0..self.sweeps {
            lv.colour_sweep(x, b, tmp, 0);
            lv.colour_sweep(x, b, tmp, 1);
        }
        let coarse = &self.levels[level + 1];
        lv.restrict_residual(x, b, coarse, &mut right[0][1]);
        self.vcycle(level + 1);
        let (left, right) = self.work.split_at_mut(level + 1);
        let [x, b, tmp] = &mut left[level];
        let lv = &self.levels[level];
        lv.prolong_add(&right[0][0], &self.levels[level + 1], x);
        for _ in 0..self.sweeps {
            lv.colour_sweep(x, b, tmp, 1);
            lv.colour_sweep(x, b, tmp, 0);
        }
    }

    fn precondition(&mut self) {
        match self.preconditioner {
            Preconditioner::Jacobi => {
                let d = &self.levels[0].diag;
                self.z
                    .par_iter_mut()
                    .zip(self.r.par_iter())
                    .zip(d.par_iter())
                    .with_min_len(CELLS_PER_JOB)
                    .for_each(|((z, r), d)| *z = r / d);
            }
            Preconditioner::Multigrid => {
                self.work[0][1].copy_from_slice(&self.r);
                self.vcycle(0);
                self.z.copy_from_slice(&self.work[0][0]);
            }
        }
    }

    /// Solve `A x = b` from the initial guess in `x` (a warm start).
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> SolveReport {
        let lv = &self.levels[0];
        let plane = lv.plane();
        let n_active = lv.active.iter().filter(|a| **a).count().max(1) as f64;
        let singular = !lv.has_dirichlet();
        let mut bb = b.to_vec();
        for (c, v) in bb.iter_mut().enumerate() {
            if !lv.active[c] {
                *v = 0.0;
            }
        }
        if singular {
            remove_mean(&mut bb, &lv.active);
        }
        for (c, v) in x.iter_mut().enumerate() {
            if !lv.active[c] {
                *v = 0.0;
            }
        }
        let bnorm = dot(&bb, &bb, plane).sqrt();
        lv.apply(x, &mut self.q);
        let mut r = std::mem::take(&mut self.r);
        r.iter_mut()
            .zip(bb.iter().zip(self.q.iter()))
            .for_each(|(r, (b, q))| *r = b - q);
        self.r = r;
        let target = (self.tolerance * bnorm).max(self.absolute_tolerance * n_active.sqrt());
        let mut rnorm = dot(&self.r, &self.r, plane).sqrt();
        let mut it = 0;
        if rnorm > target {
            self.precondition();
            if singular {
                remove_mean(&mut self.z, &self.levels[0].active);
            }
            self.d.copy_from_slice(&self.z);
            let mut rz = dot(&self.r, &self.z, plane);
            while it < self.max_iterations {
                it += 1;
                self.levels[0].apply(&self.d, &mut self.q);
                let dq = dot(&self.d, &self.q, plane);
                if dq <= 0.0 {
                    break;
                }
                let alpha = rz / dq;
                x.par_iter_mut()
                    .zip(self.d.par_iter())
                    .with_min_len(CELLS_PER_JOB)
                    .for_each(|(x, d)| *x += alpha * d);
                self.r
                    .par_iter_mut()
                    .zip(self.q.par_iter())
                    .with_min_len(CELLS_PER_JOB)
                    .for_each(|(r, q)| *r -= alpha * q);
                rnorm = dot(&self.r, &self.r, plane).sqrt();
                if rnorm <= target {
                    break;
                }
                self.precondition();
                if singular {
                    remove_mean(&mut self.z, &self.levels[0].active);
                }
                let rz_new = dot(&self.r, &self.z, plane);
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
