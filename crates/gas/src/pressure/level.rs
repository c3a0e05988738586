//! One level of the pressure operator: its 7-point links, the row `(A p)_c`,
//! the red-black smoother, the coarsening to the next level, and the
//! residual restriction and prolongation between two levels.
//!
//! One file, above 600 lines with its tests: the links' layout, the row
//! views that walk it without bounds checks and the passes over those rows
//! are one data structure and its kernels, and each kernel relies on the
//! layout's invariants stated here.

use rayon::prelude::*;

use super::planes_per_job;

/// One x-row of a level away from the box's y and z faces: the row's
/// values and those of its four y/z neighbour rows, each cut to the row's
/// length, so the interior cells (`1..len - 1`) are read with no bounds
/// check and no test of the cell's position. The cells on the box's faces
/// (the face rows, and each row's first and last cell) go by the general
/// path, [`Level::row`] and [`Level::neighbour_sum`]; every other cell by
/// this view. Its row is the general path's term for term; its neighbour
/// sum groups the y and z pairs, as the stride path it replaced did.
struct RowView<'a> {
    p: &'a [f64],
    p_ym: &'a [f64],
    p_yp: &'a [f64],
    p_zm: &'a [f64],
    p_zp: &'a [f64],
    g0: &'a [f64],
    g1: &'a [f64],
    g1m: &'a [f64],
    g2: &'a [f64],
    g2m: &'a [f64],
}

impl<'a> RowView<'a> {
    /// The row that starts at cell `base` (its y and z neighbours must
    /// exist: `0 < j < n1 - 1`, `0 < k < n2 - 1`).
    #[inline(always)]
    fn new(lv: &'a Level, p: &'a [f64], base: usize) -> Self {
        let len = lv.n[0];
        let (s1, s2) = (lv.n[0], lv.plane());
        let cut = |v: &'a [f64], start: usize| &v[start..start + len];
        Self {
            p: cut(p, base),
            p_ym: cut(p, base - s1),
            p_yp: cut(p, base + s1),
            p_zm: cut(p, base - s2),
            p_zp: cut(p, base + s2),
            g0: cut(&lv.g[0], base),
            g1: cut(&lv.g[1], base),
            g1m: cut(&lv.g[1], base - s1),
            g2: cut(&lv.g[2], base),
            g2m: cut(&lv.g[2], base - s2),
        }
    }

    /// [`Level::neighbour_sum`] of interior cell `i` (`0 < i < len - 1`).
    #[inline(always)]
    fn neighbour_sum(&self, i: usize) -> f64 {
        self.g0[i] * self.p[i + 1]
            + self.g0[i - 1] * self.p[i - 1]
            + (self.g1[i] * self.p_yp[i] + self.g1m[i] * self.p_ym[i])
            + (self.g2[i] * self.p_zp[i] + self.g2m[i] * self.p_zm[i])
    }

    /// [`Level::row`] of active interior cell `i`, with its boundary
    /// conductance `g_bc`.
    #[inline(always)]
    fn row(&self, i: usize, g_bc: f64) -> f64 {
        let pc = self.p[i];
        let mut s = g_bc * pc;
        s += self.g0[i] * (pc - self.p[i + 1]) + self.g0[i - 1] * (pc - self.p[i - 1]);
        s += self.g1[i] * (pc - self.p_yp[i]) + self.g1m[i] * (pc - self.p_ym[i]);
        s += self.g2[i] * (pc - self.p_zp[i]) + self.g2m[i] * (pc - self.p_zm[i]);
        s
    }
}

/// A smoothed cell's new value from its old one `p` and its Gauss-Seidel
/// value `gs`: `p + w (gs - p)`, or `gs` itself where `GS` (`w = 1`: the
/// same bits as before the factor existed, not `p + (gs - p)`).
#[inline(always)]
fn relaxed<const GS: bool>(p: f64, gs: f64, w: f64) -> f64 {
    if GS { gs } else { p + w * (gs - p) }
}

/// [`relaxed`] with the choice made from `w` itself.
#[inline(always)]
fn relaxed_any(p: f64, gs: f64, w: f64) -> f64 {
    if w == 1.0 {
        relaxed::<true>(p, gs, w)
    } else {
        relaxed::<false>(p, gs, w)
    }
}

/// The cells per axis and the periodic axes of a level: its neighbours'
/// indices, apart from the link arrays (so that a pass may read them while
/// it writes the level's other arrays).
#[derive(Debug, Clone, Copy)]
struct LinkGeometry {
    n: [usize; 3],
    periodic: [bool; 3],
}

impl LinkGeometry {
    fn stride(&self, a: usize) -> usize {
        match a {
            0 => 1,
            1 => self.n[0],
            _ => self.n[0] * self.n[1],
        }
    }

    /// The + neighbour along `a` of cell `c` at coordinate `x` on that
    /// axis, with the wrap of a periodic axis.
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
        self.geometry().stride(a)
    }

    #[inline]
    fn coord(&self, c: usize, a: usize) -> usize {
        (c / self.stride(a)) % self.n[a]
    }

    fn geometry(&self) -> LinkGeometry {
        LinkGeometry {
            n: self.n,
            periodic: self.periodic,
        }
    }

    /// The + neighbour along `a` of cell `c` at coordinate `x` on that axis,
    /// with the wrap of a periodic axis.
    #[inline]
    fn up_at(&self, c: usize, a: usize, x: usize) -> Option<usize> {
        self.geometry().up_at(c, a, x)
    }

    /// The - neighbour along `a`.
    #[inline]
    fn down_at(&self, c: usize, a: usize, x: usize) -> Option<usize> {
        self.geometry().down_at(c, a, x)
    }

    #[inline]
    pub(crate) fn up(&self, c: usize, a: usize) -> Option<usize> {
        self.up_at(c, a, self.coord(c, a))
    }

    #[inline]
    pub(crate) fn down(&self, c: usize, a: usize) -> Option<usize> {
        self.down_at(c, a, self.coord(c, a))
    }

    /// Diagonals from the links; call after setting them. In place and in
    /// parallel over the z-planes (each cell's sum in the same order as
    /// one cell at a time: `g_bc`, then per axis the + and - links).
    pub fn finish(&mut self) {
        let plane = self.plane();
        let n = self.n;
        let geometry = self.geometry();
        let (g, g_bc, active) = (&self.g, &self.g_bc, &self.active);
        self.diag
            .par_chunks_mut(plane)
            .zip(self.inv_diag.par_chunks_mut(plane))
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, (ds, is))| {
                for (o, (d, inv)) in ds.iter_mut().zip(is.iter_mut()).enumerate() {
                    let c = k * plane + o;
                    let x = [o % n[0], o / n[0], k];
                    *d = if active[c] {
                        let mut s = g_bc[c];
                        for a in 0..3 {
                            s += g[a][c];
                            if let Some(m) = geometry.down_at(c, a, x[a]) {
                                s += g[a][m];
                            }
                        }
                        // An open cell with no links (an enclosed pocket)
                        // is decoupled.
                        if s > 0.0 { s } else { 1.0 }
                    } else {
                        1.0
                    };
                    *inv = 1.0 / *d;
                }
            });
    }

    /// Whether x-row `j` of z-plane `k` has neighbour rows on all four
    /// sides and interior cells (a [`RowView`] applies).
    #[inline]
    fn interior_row(&self, j: usize, k: usize) -> bool {
        let n = self.n;
        n[0] > 2 && j > 0 && j + 1 < n[1] && k > 0 && k + 1 < n[2]
    }

    /// `(A p)` over one x-row starting at cell `base` (row `j` of plane
    /// `k`) into `y` (the row's length): [`RowView`] on the interior cells
    /// of an interior row, [`Level::row`] elsewhere.
    #[inline(always)]
    fn row_values(
        &self,
        p: &[f64],
        base: usize,
        j: usize,
        k: usize,
        mut y: impl FnMut(usize, f64),
    ) {
        let len = self.n[0];
        if !self.interior_row(j, k) {
            for i in 0..len {
                y(i, self.row(p, base + i, [i, j, k]));
            }
            return;
        }
        let v = RowView::new(self, p, base);
        let act = &self.active[base..base + len];
        let g_bc = &self.g_bc[base..base + len];
        y(0, self.row(p, base, [0, j, k]));
        for i in 1..len - 1 {
            y(i, if act[i] { v.row(i, g_bc[i]) } else { v.p[i] });
        }
        y(len - 1, self.row(p, base + len - 1, [len - 1, j, k]));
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
        y.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, ys)| self.apply_plane(p, k, ys));
    }

    /// `y = A p` and the product `p . y`, summed as the solver's `dot`
    /// sums (per z-plane in cell order, each plane's sum taken as soon as
    /// its rows are written, then the planes in order): the same bits as
    /// [`Level::apply`] followed by that `dot`, with one pass over `p` and
    /// `y` fewer. `parts` is a kept buffer for the per-plane sums.
    pub(super) fn apply_dot(&self, p: &[f64], y: &mut [f64], parts: &mut Vec<f64>) -> f64 {
        let plane = self.plane();
        y.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .map(|(k, ys)| {
                self.apply_plane(p, k, ys);
                let ps = &p[k * plane..k * plane + ys.len()];
                ps.iter().zip(ys.iter()).map(|(a, b)| a * b).sum::<f64>()
            })
            .collect_into_vec(parts);
        parts.iter().sum()
    }

    /// `(A p)` over z-plane `k` into `ys` (that plane of `y`).
    #[inline(always)]
    fn apply_plane(&self, p: &[f64], k: usize, ys: &mut [f64]) {
        let (plane, n0) = (self.plane(), self.n[0]);
        for (j, yr) in ys.chunks_exact_mut(n0).enumerate() {
            self.row_values(p, k * plane + j * n0, j, k, |i, v| yr[i] = v);
        }
    }

    /// One Gauss-Seidel pass over the cells of one colour (`(i+j+k) % 2`),
    /// over-relaxed by `w` (see [`relaxed`]): the colour's cells computed
    /// from the present values in `p`, the other cells copied, all into
    /// `tmp`, which then becomes `p` (the two arrays swap). The other
    /// colour's cells are copied a row at a time while the row is in the
    /// cache, so no second pass over the arrays copies the new values
    /// back.
    pub(super) fn colour_sweep(
        &self,
        p: &mut Vec<f64>,
        b: &[f64],
        tmp: &mut Vec<f64>,
        colour: usize,
        w: f64,
    ) {
        self.colour_pass(p, b, tmp, colour, w, None);
    }

    /// The pass of [`Level::colour_sweep`] into `tmp`, then the arrays
    /// swapped, with each plane's `b . p` into `parts` if given; the choice
    /// of update made once a pass, not once a cell.
    fn colour_pass(
        &self,
        p: &mut Vec<f64>,
        b: &[f64],
        tmp: &mut Vec<f64>,
        colour: usize,
        w: f64,
        parts: Option<&mut Vec<f64>>,
    ) {
        if w == 1.0 {
            self.colour_sweep_as::<true>(p, b, tmp, colour, w, parts);
        } else {
            self.colour_sweep_as::<false>(p, b, tmp, colour, w, parts);
        }
        std::mem::swap(p, tmp);
    }

    /// [`Level::colour_sweep`], and the product `b . p` of the right-hand
    /// side with the swept values, summed as the solver's `dot` sums (per
    /// z-plane in cell order, each plane's sum taken as soon as it is
    /// swept, then the planes in order): the same bits as the sweep
    /// followed by that `dot`, with one pass over both arrays fewer (the
    /// V-cycle's last pass, whose `b` is the CG's residual). `parts` is a
    /// kept buffer for the per-plane sums.
    pub(super) fn colour_sweep_dot(
        &self,
        [p, tmp]: [&mut Vec<f64>; 2],
        b: &[f64],
        colour: usize,
        w: f64,
        parts: &mut Vec<f64>,
    ) -> f64 {
        self.colour_pass(p, b, tmp, colour, w, Some(&mut *parts));
        parts.iter().sum()
    }

    /// [`Level::colour_sweep`] from `p = 0` into `p`, which need not be
    /// zeroed: each cell of the colour goes to its Gauss-Seidel value from
    /// zero neighbours, `relaxed(0, (b_c + 0) / diag_c, w)`, and every other
    /// cell to zero. The same bits as zeroing `p` and sweeping (a sum of
    /// products of non-negative conductances with `+0` is `+0`), and it
    /// reads only `b`, the diagonal and the open cells: the V-cycle's first
    /// pass on each level.
    pub(super) fn colour_sweep_from_zero(&self, p: &mut [f64], b: &[f64], colour: usize, w: f64) {
        let plane = self.plane();
        let n0 = self.n[0];
        p.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, ps)| {
                for (j, pr) in ps.chunks_exact_mut(n0).enumerate() {
                    let first = (colour + j + k) % 2;
                    let base = k * plane + j * n0;
                    pr.iter_mut().for_each(|v| *v = 0.0);
                    for i in (first..n0).step_by(2) {
                        let c = base + i;
                        if self.active[c] {
                            pr[i] = relaxed_any(0.0, (b[c] + 0.0) * self.inv_diag[c], w);
                        }
                    }
                }
            });
    }

    /// [`Level::colour_sweep`] with Gauss-Seidel's update (`GS`) or the
    /// over-relaxed one, into `tmp`.
    /// With `parts`, each plane's `b . tmp` goes into it, in plane order.
    fn colour_sweep_as<const GS: bool>(
        &self,
        p: &[f64],
        b: &[f64],
        tmp: &mut [f64],
        colour: usize,
        w: f64,
        parts: Option<&mut Vec<f64>>,
    ) {
        let plane = self.plane();
        let n = self.n;
        // The cells of one colour read only cells of the other: all of them
        // are updated from the present values, in parallel.
        let pass = |k: usize, ts: &mut [f64]| {
            let len = n[0];
            // p_c = (b + sum G p_nb) / diag
            let update = |c: usize, i: usize, j: usize| {
                if self.active[c] {
                    let gs = (b[c] + self.neighbour_sum(p, c, [i, j, k])) * self.inv_diag[c];
                    relaxed::<GS>(p[c], gs, w)
                } else {
                    p[c]
                }
            };
            for (j, tr) in ts.chunks_exact_mut(len).enumerate() {
                let first = (colour + j + k) % 2;
                let base = k * plane + j * len;
                tr.copy_from_slice(&p[base..base + len]);
                if !self.interior_row(j, k) {
                    for i in (first..len).step_by(2) {
                        tr[i] = update(base + i, i, j);
                    }
                    continue;
                }
                // The faces' cells by the general path, the
                // interior's by the row view.
                if first == 0 {
                    tr[0] = update(base, 0, j);
                }
                if (len - 1) % 2 == first {
                    tr[len - 1] = update(base + len - 1, len - 1, j);
                }
                let v = RowView::new(self, p, base);
                let act = &self.active[base..base + len];
                let br = &b[base..base + len];
                let inv = &self.inv_diag[base..base + len];
                let mut i = 2 - first;
                while i + 1 < len {
                    if act[i] {
                        tr[i] = relaxed::<GS>(v.p[i], (br[i] + v.neighbour_sum(i)) * inv[i], w);
                    }
                    i += 2;
                }
            }
        };
        let jobs = tmp
            .par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate();
        match parts {
            None => jobs.for_each(|(k, ts)| pass(k, ts)),
            Some(parts) => jobs
                .map(|(k, ts)| {
                    pass(k, ts);
                    let bs = &b[k * plane..k * plane + ts.len()];
                    bs.iter().zip(ts.iter()).map(|(r, z)| r * z).sum::<f64>()
                })
                .collect_into_vec(parts),
        }
    }

    /// The cells per axis of the next coarser level, or `None` if no axis
    /// can be coarsened.
    pub(super) fn coarse_size(&self) -> Option<[usize; 3]> {
        let cn = self.n.map(|m| m.div_ceil(2));
        (cn != self.n).then_some(cn)
    }

    /// The next coarser level made afresh, or `None` if no axis can be
    /// coarsened: the tests' reference for [`Level::coarsen_into`] (the
    /// solver coarsens into levels it holds or has just sized).
    #[cfg(test)]
    pub(super) fn coarsen(&self) -> Option<Level> {
        let mut lv = Level::new(self.coarse_size()?, self.periodic);
        self.coarsen_into(&mut lv);
        Some(lv)
    }

    /// This level's coarsening into `lv` (of [`Level::coarse_size`]'s
    /// size), overwritten in place, in parallel over the coarse z-planes:
    /// a coarse cell is open where one of its fine cells is; its link
    /// along an axis sums the fine links that cross its + face, halved
    /// where the axis is coarsened (the path doubles), and its boundary
    /// conductance half the sum of its fine cells'. Each coarse sum takes
    /// its fine cells in ascending order, the order of one pass over the
    /// fine cells.
    pub(super) fn coarsen_into(&self, lv: &mut Level) {
        let cn = lv.n;
        debug_assert_eq!(Some(cn), self.coarse_size());
        let n = self.n;
        let plane = self.plane();
        let cplane = lv.plane();
        let half = [0, 1, 2].map(|a| if n[a] > 1 && cn[a] < n[a] { 0.5 } else { 1.0 });
        let geometry = self.geometry();
        let [g0, g1, g2] = &mut lv.g;
        g0.par_chunks_mut(cplane)
            .zip(g1.par_chunks_mut(cplane))
            .zip(g2.par_chunks_mut(cplane))
            .zip(lv.g_bc.par_chunks_mut(cplane))
            .zip(lv.active.par_chunks_mut(cplane))
            .with_min_len(planes_per_job(8 * cplane))
            .enumerate()
            .for_each(|(kc, ((((c0, c1), c2), cbc), cact))| {
                for o in 0..cplane {
                    let (ic, jc) = (o % cn[0], o / cn[0]);
                    let (mut links, mut bc, mut open) = ([0.0; 3], 0.0, false);
                    for k in 2 * kc..(2 * kc + 2).min(n[2]) {
                        for j in 2 * jc..(2 * jc + 2).min(n[1]) {
                            for i in 2 * ic..(2 * ic + 2).min(n[0]) {
                                let x = [i, j, k];
                                let c = k * plane + j * n[0] + i;
                                open |= self.active[c];
                                bc += 0.5 * self.g_bc[c];
                                for a in 0..3 {
                                    let g = self.g[a][c];
                                    if g == 0.0 || geometry.up_at(c, a, x[a]).is_none() {
                                        continue;
                                    }
                                    // The + neighbour's coordinate on this
                                    // axis (0 where a periodic axis wraps).
                                    let xu = if x[a] + 1 < n[a] { x[a] + 1 } else { 0 };
                                    if xu / 2 != x[a] / 2 {
                                        links[a] += half[a] * g;
                                    }
                                }
                            }
                        }
                    }
                    c0[o] = links[0];
                    c1[o] = links[1];
                    c2[o] = links[2];
                    cbc[o] = bc;
                    cact[o] = open;
                }
            });
        lv.finish();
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
                        let br = &b[row_start..row_start + n0];
                        self.row_values(x, row_start, j, k, |i, v| coarse_row[i / 2] += br[i] - v);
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

#[cfg(test)]
mod tests {
    use super::Level;
    use proptest::prelude::*;

    /// A level of `n` cells with random links (zero where a non-periodic
    /// axis has no + neighbour, the operator's convention), boundary
    /// conductances and blocked cells, from `seed`.
    fn random_level(n: [usize; 3], periodic: [bool; 3], seed: u64) -> Level {
        let mut state = seed | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut lv = Level::new(n, periodic);
        let len = lv.len();
        for c in 0..len {
            let x = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
            for a in 0..3 {
                let has_up = x[a] + 1 < n[a] || (periodic[a] && n[a] > 1);
                lv.g[a][c] = if has_up { 0.1 + next() } else { 0.0 };
            }
            lv.g_bc[c] = if next() < 0.2 { next() } else { 0.0 };
            lv.active[c] = next() > 0.15;
        }
        lv.finish();
        lv
    }

    /// Two fields from another random level's arrays: the values `p` and
    /// the right-hand side `b` the tests pass.
    fn fields(other: &Level) -> (Vec<f64>, Vec<f64>) {
        let p = other
            .g_bc
            .iter()
            .zip(&other.g[0])
            .map(|(a, b)| a - b)
            .collect();
        let b = other.g[1]
            .iter()
            .zip(&other.g[2])
            .map(|(a, b)| a - b)
            .collect();
        (p, b)
    }

    /// The bits of each value, to compare arrays exactly.
    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// The neighbours of cell `c` with their link conductances, by the
    /// definition (each link stored at its lower cell, periodic wraps).
    fn links(lv: &Level, c: usize) -> Vec<(usize, f64)> {
        let mut out = Vec::new();
        for a in 0..3 {
            if let Some(u) = lv.up(c, a) {
                out.push((u, lv.g[a][c]));
            }
            if let Some(m) = lv.down(c, a) {
                out.push((m, lv.g[a][m]));
            }
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The row passes (the interior rows' views and the general path of
        /// the cells on the box's faces) give the operator and the smoother
        /// of the definition, on every size from one cell per axis up,
        /// periodic or not, with blocked cells: the same sums in another
        /// grouping, so to a few ulps (1e-13 of the sum of the magnitudes).
        #[test]
        fn rows_are_the_definition(
            n0 in 1usize..7, n1 in 1usize..7, n2 in 1usize..7,
            periodic in proptest::array::uniform3(any::<bool>()),
            seed in any::<u64>(),
            colour in 0usize..2,
            w in prop_oneof![Just(1.0), 0.5f64..1.9],
        ) {
            let n = [n0, n1, n2];
            let lv = random_level(n, periodic, seed);
            let len = lv.len();
            let other = random_level(n, [false; 3], seed ^ 0x5555);
            let (p, b) = fields(&other);
            let mut y = vec![0.0; len];
            lv.apply(&p, &mut y);
            for c in 0..len {
                let (want, scale) = if lv.active[c] {
                    links(&lv, c).iter().fold(
                        (lv.g_bc[c] * p[c], (lv.g_bc[c] * p[c]).abs()),
                        |(s, m), &(u, g)| (s + g * (p[c] - p[u]), m + (g * (p[c] - p[u])).abs()),
                    )
                } else {
                    (p[c], p[c].abs())
                };
                prop_assert!((y[c] - want).abs() <= 1e-13 * scale.max(1e-300), "A p at {}: {} against {}", c, y[c], want);
            }
            let mut swept = p.clone();
            let mut tmp = vec![0.0; len];
            lv.colour_sweep(&mut swept, &b, &mut tmp, colour, w);
            for c in 0..len {
                let x = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
                let (want, scale) = if (x[0] + x[1] + x[2]) % 2 != colour || !lv.active[c] {
                    (p[c], 0.0)
                } else {
                    let (s, m) = links(&lv, c).iter().fold((b[c], b[c].abs()), |(s, m), &(u, g)| {
                        (s + g * p[u], m + (g * p[u]).abs())
                    });
                    // Over-relaxed: p + w (gs - p); the scale bounds each
                    // term's magnitude.
                    let gs = s / lv.diag[c];
                    (p[c] + w * (gs - p[c]), p[c].abs() + w * (m / lv.diag[c] + p[c].abs()))
                };
                prop_assert!((swept[c] - want).abs() <= 1e-13 * scale, "sweep at {}: {} against {}", c, swept[c], want);
            }
        }

        /// The first pass from zero is the sweep of a zeroed array, bit for
        /// bit, whatever the array held before.
        #[test]
        fn sweep_from_zero_is_the_sweep_of_zeros(
            n0 in 1usize..7, n1 in 1usize..7, n2 in 1usize..7,
            periodic in proptest::array::uniform3(any::<bool>()),
            seed in any::<u64>(),
            colour in 0usize..2,
            w in prop_oneof![Just(1.0), 0.5f64..1.9],
        ) {
            let lv = random_level([n0, n1, n2], periodic, seed);
            let other = random_level([n0, n1, n2], [false; 3], !seed);
            let (_, b) = fields(&other);
            let mut zeros = vec![0.0; lv.len()];
            let mut tmp = vec![0.0; lv.len()];
            lv.colour_sweep(&mut zeros, &b, &mut tmp, colour, w);
            let mut held = other.g[0].clone();
            lv.colour_sweep_from_zero(&mut held, &b, colour, w);
            prop_assert_eq!(bits(&held), bits(&zeros));
        }

        /// The fused products (`A p` with `p . A p`, a colour pass with
        /// `b . p` after it) are the passes followed by the solver's `dot`,
        /// bit for bit, values and products.
        #[test]
        fn fused_products_are_the_dot(
            n0 in 1usize..7, n1 in 1usize..7, n2 in 1usize..7,
            periodic in proptest::array::uniform3(any::<bool>()),
            seed in any::<u64>(),
            colour in 0usize..2,
            w in prop_oneof![Just(1.0), 0.5f64..1.9],
        ) {
            let lv = random_level([n0, n1, n2], periodic, seed);
            let other = random_level([n0, n1, n2], [false; 3], !seed);
            let (p, b) = fields(&other);
            let plane = lv.plane();
            let mut parts = Vec::new();
            let mut y = vec![0.0; lv.len()];
            lv.apply(&p, &mut y);
            let want = crate::pressure::dot(&p, &y, plane, &mut parts);
            let mut fused = vec![0.0; lv.len()];
            let got = lv.apply_dot(&p, &mut fused, &mut parts);
            prop_assert_eq!(bits(&fused), bits(&y));
            prop_assert_eq!(got.to_bits(), want.to_bits());
            let (mut swept, mut tmp) = (p.clone(), vec![0.0; lv.len()]);
            lv.colour_sweep(&mut swept, &b, &mut tmp, colour, w);
            let want = crate::pressure::dot(&b, &swept, plane, &mut parts);
            let (mut fused, mut tmp) = (p.clone(), vec![0.0; lv.len()]);
            let got = lv.colour_sweep_dot([&mut fused, &mut tmp], &b, colour, w, &mut parts);
            prop_assert_eq!(bits(&fused), bits(&swept));
            prop_assert_eq!(got.to_bits(), want.to_bits());
        }

        /// A level coarsened in place into one that held another level's
        /// coarsening is the level coarsened afresh, bit for bit (every
        /// coarse value is overwritten, none accumulates).
        #[test]
        fn coarsening_in_place_is_afresh(
            n0 in 2usize..9, n1 in 1usize..9, n2 in 2usize..9,
            periodic in proptest::array::uniform3(any::<bool>()),
            seed in any::<u64>(),
        ) {
            let n = [n0, n1, n2];
            let fine = random_level(n, periodic, seed);
            let mut reused = random_level(n, periodic, !seed).coarsen().expect("coarser");
            fine.coarsen_into(&mut reused);
            let fresh = fine.coarsen().expect("coarser");
            for a in 0..3 {
                prop_assert_eq!(bits(&reused.g[a]), bits(&fresh.g[a]));
            }
            prop_assert_eq!(bits(&reused.g_bc), bits(&fresh.g_bc));
            prop_assert_eq!(bits(&reused.diag), bits(&fresh.diag));
            prop_assert_eq!(&reused.active, &fresh.active);
        }
    }
}
