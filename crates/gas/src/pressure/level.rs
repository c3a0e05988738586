//! One level of the pressure operator: its 7-point links, the row `(A p)_c`,
//! the red-black smoother, the coarsening to the next level, and the
//! residual restriction and prolongation between two levels.

use rayon::prelude::*;

use super::planes_per_job;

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
    pub(super) diag: Vec<f64>,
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

    pub(super) fn plane(&self) -> usize {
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
    pub(super) fn row(&self, p: &[f64], c: usize, x: [usize; 3]) -> f64 {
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
    pub(super) fn colour_sweep(&self, p: &mut [f64], b: &[f64], tmp: &mut [f64], colour: usize) {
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
    pub(super) fn coarsen(&self) -> Option<Level> {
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
    pub(super) fn restrict_residual(&self, x: &[f64], b: &[f64], coarse: &Level, out: &mut [f64]) {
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

    pub(super) fn prolong_add(&self, e: &[f64], coarse: &Level, x: &mut [f64]) {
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
