//! The multigrid's coarse levels by connected aggregation
//! ([`Coarsening::Connected`](super::Coarsening::Connected)): each coarse
//! unknown is one connected part, through the open links, of a 2 x 2 x 2
//! block of the level below. A block that a closed link splits (a thin
//! wall through it, such as the Wurster's draft tube) gives one unknown per
//! side, so a coarse level can hold a pressure difference across the wall,
//! which the blocks of [`Level::coarsen_into`] merge away.
//!
//! Otherwise the levels are built as the blocks' are: a coarse link sums
//! the fine links between its two unknowns, halved along a coarsened axis
//! (the path doubles); the boundary conductance is half the sum of the
//! fine ones; restriction sums, prolongation copies (its transpose); the
//! red-black colour of an unknown is its block's (two unknowns of one block
//! are never linked; where an odd periodic axis links two of one colour,
//! each colour is computed from the present values before any is written,
//! as the blocks' sweep does, which keeps the preconditioner symmetric).
//! The coarsest level
//! (at most [`PressureSolver::direct_cells`](super::PressureSolver::direct_cells)
//! unknowns) is solved exactly by a dense Cholesky factor, each of its
//! connected parts without a fixed pressure grounded at its first unknown
//! (as `coarse.rs` does); one that cannot coarsen so far takes 20
//! red-black sweeps each way instead.
//!
//! Which links are open changes only when walls do: the aggregates and the
//! sparsity are kept, and a gas step's rebuild refills the values in a
//! fixed order. Each value of every pass is computed from fixed inputs in a
//! fixed order, whether the pass runs in parallel (the sweeps, the
//! residual, the transfers to and from the fine level, the first level's
//! values) or serially (the rest, on levels an eighth of the fine one and
//! less), so the results do not depend on the thread count.
//!
//! One file, above 600 lines: the aggregation, its coarse operator, its
//! colour lists and its sweeps share the aggregates' numbering, which each
//! pass indexes directly.

use rayon::prelude::*;

use super::Level;

/// Marks no unknown, no slot.
const NONE: u32 = u32::MAX;

/// The fewest cells a parallel job of the transfers to and from the fine
/// level takes (as the structured levels' jobs).
const PAR_MIN: usize = 4096;

/// The fewest unknowns a parallel job of an aggregated level's sweep or
/// residual takes: their rows are longer than the fine level's cells, and
/// the Wurster's first aggregated level (8,186 unknowns, 4,093 a colour)
/// ran on one thread at [`PAR_MIN`]; at 1,024 it runs on two, and the
/// whole V-cycle took 1.60 against 1.89 ms (the best of eight runs each, in
/// turn, on two threads).
const SWEEP_MIN: usize = 1024;

/// The most unknowns the coarsest level's dense factor takes.
const DENSE_MAX: usize = 1024;

/// One aggregated level: unknowns with the coordinates of their block,
/// and symmetric links in compressed rows (each link stored both ways).
#[derive(Debug, Clone, Default)]
struct AggLevel {
    /// The block grid at this level.
    n: [usize; 3],
    coord: Vec<[u32; 3]>,
    /// The unknowns of each colour, ascending.
    by_colour: [Vec<u32>; 2],
    row_ptr: Vec<u32>,
    col: Vec<u32>,
    /// The link conductances, by entry.
    val: Vec<f64>,
    g_bc: Vec<f64>,
    diag: Vec<f64>,
}

impl AggLevel {
    fn len(&self) -> usize {
        self.coord.len()
    }

    fn entries(&self, u: usize) -> std::ops::Range<usize> {
        self.row_ptr[u] as usize..self.row_ptr[u + 1] as usize
    }

    /// `sum_e val_e x_col(e)` over row `u`'s entries in their order, from
    /// `start`.
    #[inline]
    fn row_sum(&self, u: usize, start: f64, x: &[f64]) -> f64 {
        let e = self.entries(u);
        self.col[e.clone()]
            .iter()
            .zip(&self.val[e])
            .fold(start, |s, (&c, &v)| s + v * x[c as usize])
    }

    /// The diagonal from the links and the boundary conductance (1 for an
    /// unknown with neither, which is then decoupled).
    fn finish(&mut self) {
        for u in 0..self.len() {
            let mut s = self.g_bc[u];
            for e in self.entries(u) {
                s += self.val[e];
            }
            self.diag[u] = if s > 0.0 { s } else { 1.0 };
        }
    }

    /// One red-black Gauss-Seidel sweep, colour `first` then the other,
    /// over-relaxed by `w` (1: Gauss-Seidel's value itself). Each colour's
    /// values come from the present ones in `x` into the front of `tmp`,
    /// one per unknown of the colour, and are then written back, as the
    /// blocks' sweep does: on a periodic axis of odd length two linked
    /// unknowns share a colour, and updating them in place would make the
    /// sweep back (the colours reversed) not the adjoint of the sweep
    /// forth, and the preconditioner not symmetric. The passes run over
    /// each colour's own list of unknowns, with no test of each unknown's
    /// colour (on these irregular levels the colours do not alternate in a
    /// pattern a branch predictor follows, and this machine's counters
    /// cannot say how often it missed): with the test, the Wurster's first
    /// aggregated level (8,186 unknowns) took 0.62 ms a V-cycle, and the
    /// lists took the whole V-cycle from 1.81 to 1.57 ms.
    fn sweep(&self, x: &mut [f64], b: &[f64], tmp: &mut [f64], first: u8, w: f64) {
        for colour in [first, 1 - first] {
            let list = &self.by_colour[colour as usize];
            let t = &mut tmp[..list.len()];
            // Each unknown from the present values alone: in parallel,
            // with the same bits in any order.
            let xr = &*x;
            t.par_iter_mut()
                .zip(list.par_iter())
                .with_min_len(SWEEP_MIN)
                .for_each(|(t, &u)| {
                    let u = u as usize;
                    let gs = self.row_sum(u, b[u], xr) / self.diag[u];
                    *t = if w == 1.0 {
                        gs
                    } else {
                        xr[u] + w * (gs - xr[u])
                    };
                });
            for (&t, &u) in t.iter().zip(list) {
                x[u as usize] = t;
            }
        }
    }

    /// `r = b - A x`.
    fn residual(&self, x: &[f64], b: &[f64], r: &mut [f64]) {
        r.par_iter_mut()
            .enumerate()
            .with_min_len(SWEEP_MIN)
            .for_each(|(u, r)| {
                let e = self.entries(u);
                let s = self.col[e.clone()]
                    .iter()
                    .zip(&self.val[e])
                    .fold(self.diag[u] * x[u], |s, (&c, &v)| s - v * x[c as usize]);
                *r = b[u] - s;
            });
    }
}

fn find(root: &mut [u32], mut x: u32) -> u32 {
    while root[x as usize] != x {
        let up = root[root[x as usize] as usize];
        root[x as usize] = up;
        x = up;
    }
    x
}

/// The pattern of the level above a graph of unknowns at `coord` (on a
/// block grid of `n`) with the links `links` (`u < v`, open): the coarse
/// level (values zero), each unknown's coarse unknown, and each link's two
/// coarse entries (`p -> q`, `q -> p`; `NONE` for a link inside one
/// aggregate). `None` if the grid cannot coarsen.
#[allow(clippy::type_complexity)]
fn coarsen(
    coord: &[[u32; 3]],
    n: [usize; 3],
    links: &[(u32, u32)],
) -> Option<(AggLevel, Vec<u32>, Vec<(u32, u32)>)> {
    let cn = n.map(|m| m.div_ceil(2));
    if cn == n {
        return None;
    }
    let block = |c: [u32; 3]| c.map(|x| x / 2);
    let m = coord.len();
    // The parts of each block: union-find over the links inside blocks,
    // the root the smallest unknown of its part.
    let mut root: Vec<u32> = (0..m as u32).collect();
    for &(u, v) in links {
        if block(coord[u as usize]) == block(coord[v as usize]) {
            let (a, b) = (find(&mut root, u), find(&mut root, v));
            if a != b {
                root[a.max(b) as usize] = a.min(b);
            }
        }
    }
    // Coarse unknowns in the order of their first fine unknown.
    let mut id = vec![NONE; m];
    let mut parent = vec![NONE; m];
    let mut ccoord = Vec::new();
    for u in 0..m {
        let r = find(&mut root, u as u32) as usize;
        if id[r] == NONE {
            id[r] = ccoord.len() as u32;
            ccoord.push(block(coord[u]));
        }
        parent[u] = id[r];
    }
    let nc = ccoord.len();
    // The coarse links, both ways, in compressed rows sorted by column.
    let mut pairs: Vec<(u32, u32)> = links
        .iter()
        .map(|&(u, v)| (parent[u as usize], parent[v as usize]))
        .filter(|(p, q)| p != q)
        .flat_map(|(p, q)| [(p, q), (q, p)])
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    let (row_ptr, col) = compressed_rows(nc, pairs.iter().copied());
    let slot = |p: u32, q: u32| {
        let (a, b) = (
            row_ptr[p as usize] as usize,
            row_ptr[p as usize + 1] as usize,
        );
        (a + col[a..b].binary_search(&q).expect("a coarse link")) as u32
    };
    let slots = links
        .iter()
        .map(|&(u, v)| {
            let (p, q) = (parent[u as usize], parent[v as usize]);
            if p == q {
                (NONE, NONE)
            } else {
                (slot(p, q), slot(q, p))
            }
        })
        .collect();
    let entries = col.len();
    let level = AggLevel {
        n: cn,
        by_colour: [0, 1].map(|colour| {
            (0..nc as u32)
                .filter(|&u| {
                    let c = ccoord[u as usize];
                    (c[0] + c[1] + c[2]) % 2 == colour
                })
                .collect()
        }),
        coord: ccoord,
        row_ptr,
        col,
        val: vec![0.0; entries],
        g_bc: vec![0.0; nc],
        diag: vec![1.0; nc],
    };
    Some((level, parent, slots))
}

/// Rows `0..rows` of the `(row, value)` items, each row's values in the
/// items' order (compressed rows: row `r` is `values[ptr[r]..ptr[r + 1]]`).
fn compressed_rows(
    rows: usize,
    items: impl Iterator<Item = (u32, u32)> + Clone,
) -> (Vec<u32>, Vec<u32>) {
    let mut ptr = vec![0u32; rows + 1];
    for (r, _) in items.clone() {
        ptr[r as usize + 1] += 1;
    }
    for r in 0..rows {
        ptr[r + 1] += ptr[r];
    }
    let mut at = ptr.clone();
    let mut values = vec![0; ptr[rows] as usize];
    for (r, v) in items {
        values[at[r as usize] as usize] = v;
        at[r as usize] += 1;
    }
    (ptr, values)
}

/// `out[r]` = the sum over row `r` of `rows` (`ptr`, `values`, see
/// [`compressed_rows`]) of `term(value)`, from +0 in the row's order: in
/// parallel, with the bits of one pass in that order.
fn gather(out: &mut [f64], ptr: &[u32], values: &[u32], term: impl Fn(usize) -> f64 + Sync) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(PAR_MIN)
        .for_each(|(r, o)| {
            let mut s = 0.0;
            for &v in &values[ptr[r] as usize..ptr[r + 1] as usize] {
                s += term(v as usize);
            }
            *o = s;
        });
}

/// The Cholesky factor of `a` (dense, `m` x `m`, row-major) in place: its
/// lower triangle becomes `L` with `a = L L^T`.
fn cholesky(a: &mut [f64], m: usize) {
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        // The grounded and the decoupled rows are the identity, and the
        // rest is definite: a non-positive pivot is only round-off on a
        // part that is nearly singular; it is kept finite.
        let d = if d > 0.0 { d.sqrt() } else { 1.0 };
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut s = a[i * m + j];
            for k in 0..j {
                s -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = s / d;
        }
    }
}

/// The aggregated hierarchy under a structured fine level.
#[derive(Debug, Clone, Default)]
pub(crate) struct Aggregation {
    /// The fine level's size and open links when the pattern was built:
    /// per cell, bit `a` for the link along axis `a`, bit 3 for an active
    /// cell.
    pattern: Vec<u8>,
    /// The coarsest size it was built for.
    direct: usize,
    /// The next pattern's buffer.
    scratch: Vec<u8>,
    /// Per fine cell: its first level's unknown (`NONE` for a closed cell).
    fine_parent: Vec<u32>,
    /// Per first-level unknown, its fine cells, ascending (compressed
    /// rows): the restriction gathers by them, in parallel.
    children_ptr: Vec<u32>,
    children: Vec<u32>,
    /// The fine links that cross aggregates, as (cell, axis), and per
    /// entry of the first level the links it sums, ascending (compressed
    /// rows): the values gather by them, in parallel.
    fine_links: Vec<(u32, u8)>,
    entry_ptr: Vec<u32>,
    entry_links: Vec<u32>,
    /// The fine level's halving per axis.
    fine_half: [f64; 3],
    levels: Vec<AggLevel>,
    /// Per level but the last: each unknown's coarse unknown; each entry
    /// `u -> v` with `u < v`, its two entries in the next level (`NONE`
    /// inside an aggregate); the halving per axis.
    parents: Vec<Vec<u32>>,
    entry_slots: Vec<Vec<(u32, u32)>>,
    halves: Vec<[f64; 3]>,
    /// Per level: x, b, a temporary.
    work: Vec<[Vec<f64>; 3]>,
    /// The coarsest level's factor (empty: sweeps instead), and its
    /// grounded unknowns.
    chol: Vec<f64>,
    grounded: Vec<bool>,
}

/// The halving per axis of a coarsening from a grid of `n` to `cn`.
fn halving(n: [usize; 3], cn: [usize; 3]) -> [f64; 3] {
    [0, 1, 2].map(|a| if n[a] > 1 && cn[a] < n[a] { 0.5 } else { 1.0 })
}

/// The axis along which two linked unknowns' blocks differ.
fn axis_of(a: [u32; 3], b: [u32; 3]) -> usize {
    (0..3).find(|&k| a[k] != b[k]).unwrap_or(0)
}

impl Aggregation {
    /// The open-link pattern of `fine`.
    fn pattern_into(fine: &Level, pattern: &mut Vec<u8>) {
        pattern.clear();
        pattern.par_extend(
            (0..fine.len())
                .into_par_iter()
                .with_min_len(PAR_MIN)
                .map(|c| {
                    let mut bits = u8::from(fine.active[c]) << 3;
                    for a in 0..3 {
                        let open = fine.g[a][c] > 0.0
                            && fine.active[c]
                            && fine.up(c, a).is_some_and(|u| fine.active[u]);
                        bits |= u8::from(open) << a;
                    }
                    bits
                }),
        );
    }

    /// The hierarchy for `fine`'s values, its pattern kept from `self`
    /// where `fine`'s open links are the same, built afresh otherwise;
    /// coarsening while a level has more than `direct` unknowns.
    pub(crate) fn update(&mut self, fine: &Level, direct: usize) {
        // Into a kept buffer: no allocation while the pattern holds.
        let mut pattern = std::mem::take(&mut self.scratch);
        Self::pattern_into(fine, &mut pattern);
        if pattern != self.pattern || direct != self.direct {
            *self = Self::build(fine, pattern.clone(), direct);
        }
        self.scratch = pattern;
        self.fill(fine);
    }

    /// The aggregates and sparsity for `fine` (values not yet set).
    fn build(fine: &Level, pattern: Vec<u8>, direct: usize) -> Self {
        let n = fine.n;
        let len = fine.len();
        let mut unknown = vec![NONE; len];
        let mut coord = Vec::new();
        for c in 0..len {
            if fine.active[c] {
                unknown[c] = coord.len() as u32;
                let x = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
                coord.push(x.map(|v| v as u32));
            }
        }
        let mut fine_links = Vec::new();
        let mut links = Vec::new();
        for (c, &bits) in pattern.iter().enumerate() {
            for a in 0..3 {
                if bits & (1 << a) != 0 {
                    let up = fine.up(c, a).expect("an open link has a neighbour");
                    let (u, v) = (unknown[c], unknown[up]);
                    fine_links.push((c as u32, a as u8));
                    links.push((u.min(v), u.max(v)));
                }
            }
        }
        let mut s = Self {
            pattern,
            direct,
            ..Self::default()
        };
        let Some((first, parent, slots)) = coarsen(&coord, n, &links) else {
            return s;
        };
        s.fine_half = halving(n, first.n);
        s.fine_parent = unknown
            .iter()
            .map(|&u| if u == NONE { NONE } else { parent[u as usize] })
            .collect();
        (s.children_ptr, s.children) = compressed_rows(
            first.len(),
            s.fine_parent
                .iter()
                .enumerate()
                .filter(|(_, p)| **p != NONE)
                .map(|(c, &p)| (p, c as u32)),
        );
        // Only the links that cross aggregates carry a value up, each to
        // its two entries.
        let mut by_link = Vec::new();
        for (l, slot) in fine_links.into_iter().zip(slots) {
            if slot.0 != NONE {
                s.fine_links.push(l);
                by_link.push(slot);
            }
        }
        (s.entry_ptr, s.entry_links) = compressed_rows(
            first.col.len(),
            by_link
                .iter()
                .enumerate()
                .flat_map(|(k, &(s1, s2))| [(s1, k as u32), (s2, k as u32)]),
        );
        s.levels.push(first);
        loop {
            let lv = s.levels.last().expect("a level");
            if lv.len() <= direct {
                break;
            }
            let mut links = Vec::new();
            for u in 0..lv.len() {
                for e in lv.entries(u) {
                    let v = lv.col[e];
                    if (u as u32) < v {
                        links.push((u as u32, v));
                    }
                }
            }
            let Some((next, parent, slots)) = coarsen(&lv.coord, lv.n, &links) else {
                break;
            };
            // A level that hardly shrinks (aggregates that do not merge)
            // is not worth its sweeps.
            if 10 * next.len() > 9 * lv.len() {
                break;
            }
            // The slots by entry (`u < v` only), NONE elsewhere.
            let mut by_entry = vec![(NONE, NONE); lv.col.len()];
            let mut k = 0;
            for u in 0..lv.len() {
                for e in lv.entries(u) {
                    if (u as u32) < lv.col[e] {
                        by_entry[e] = slots[k];
                        k += 1;
                    }
                }
            }
            s.halves.push(halving(lv.n, next.n));
            s.parents.push(parent);
            s.entry_slots.push(by_entry);
            s.levels.push(next);
        }
        s.work = s
            .levels
            .iter()
            .map(|l| [vec![0.0; l.len()], vec![0.0; l.len()], vec![0.0; l.len()]])
            .collect();
        s
    }

    /// The levels' values from `fine`'s conductances, in a fixed order,
    /// and the coarsest level's factor.
    fn fill(&mut self, fine: &Level) {
        let Some(first) = self.levels.first_mut() else {
            return;
        };
        gather(&mut first.g_bc, &self.children_ptr, &self.children, |c| {
            0.5 * fine.g_bc[c]
        });
        let (links, half) = (&self.fine_links, self.fine_half);
        gather(&mut first.val, &self.entry_ptr, &self.entry_links, |k| {
            let (c, a) = links[k];
            half[a as usize] * fine.g[a as usize][c as usize]
        });
        first.finish();
        for l in 0..self.parents.len() {
            let (lower, upper) = self.levels.split_at_mut(l + 1);
            let (lv, next) = (&lower[l], &mut upper[0]);
            next.val.iter_mut().for_each(|v| *v = 0.0);
            next.g_bc.iter_mut().for_each(|v| *v = 0.0);
            for (u, &p) in self.parents[l].iter().enumerate() {
                next.g_bc[p as usize] += 0.5 * lv.g_bc[u];
            }
            let half = self.halves[l];
            for u in 0..lv.len() {
                for e in lv.entries(u) {
                    let (s1, s2) = self.entry_slots[l][e];
                    if s1 != NONE {
                        let v = lv.col[e] as usize;
                        let g = half[axis_of(lv.coord[u], lv.coord[v])] * lv.val[e];
                        next.val[s1 as usize] += g;
                        next.val[s2 as usize] += g;
                    }
                }
            }
            next.finish();
        }
        self.factor();
    }

    /// The coarsest level's dense factor, each connected part without a
    /// fixed pressure grounded at its first unknown (its row and column
    /// the identity, its right-hand side zero): the parts are then
    /// definite. Left empty (sweeps instead) above [`DENSE_MAX`] unknowns.
    fn factor(&mut self) {
        let lv = self.levels.last().expect("a level");
        let m = lv.len();
        self.chol.clear();
        self.grounded.clear();
        if m > DENSE_MAX {
            return;
        }
        // Connected parts, in unknown order.
        let mut part = vec![NONE; m];
        self.grounded = vec![false; m];
        let mut queue = Vec::new();
        for start in 0..m {
            if part[start] != NONE {
                continue;
            }
            part[start] = start as u32;
            queue.clear();
            queue.push(start);
            let mut fixed = false;
            let mut head = 0;
            while head < queue.len() {
                let u = queue[head];
                head += 1;
                fixed |= lv.g_bc[u] > 0.0;
                for e in lv.entries(u) {
                    let v = lv.col[e] as usize;
                    if lv.val[e] > 0.0 && part[v] == NONE {
                        part[v] = start as u32;
                        queue.push(v);
                    }
                }
            }
            // A lone unknown with neither links nor a fixed pressure has
            // the diagonal 1 already: definite.
            self.grounded[start] = !fixed && queue.len() > 1;
        }
        let mut a = vec![0.0; m * m];
        for u in 0..m {
            if self.grounded[u] {
                a[u * m + u] = 1.0;
                continue;
            }
            a[u * m + u] = lv.diag[u];
            for e in lv.entries(u) {
                let v = lv.col[e] as usize;
                if !self.grounded[v] {
                    a[u * m + v] -= lv.val[e];
                }
            }
        }
        cholesky(&mut a, m);
        self.chol = a;
    }

    /// `x = A^-1 b` on the coarsest level by its factor.
    fn direct(chol: &[f64], grounded: &[bool], b: &[f64], x: &mut [f64]) {
        let m = b.len();
        for i in 0..m {
            let mut s = if grounded[i] { 0.0 } else { b[i] };
            for k in 0..i {
                s -= chol[i * m + k] * x[k];
            }
            x[i] = s / chol[i * m + i];
        }
        for i in (0..m).rev() {
            let mut s = x[i];
            for k in i + 1..m {
                s -= chol[k * m + i] * x[k];
            }
            x[i] = s / chol[i * m + i];
        }
    }

    /// One V-cycle on level `l` from zero: `work[l][0]` from `work[l][1]`.
    fn cycle(&mut self, l: usize, sweeps: usize, w: f64) {
        if l + 1 == self.levels.len() {
            let lv = &self.levels[l];
            let [x, b, tmp] = &mut self.work[l];
            if self.chol.is_empty() {
                x.iter_mut().for_each(|v| *v = 0.0);
                for _ in 0..20 {
                    lv.sweep(x, b, tmp, 0, w);
                }
                for _ in 0..20 {
                    lv.sweep(x, b, tmp, 1, w);
                }
            } else {
                Self::direct(&self.chol, &self.grounded, b, x);
            }
            return;
        }
        let lv = &self.levels[l];
        let (left, right) = self.work.split_at_mut(l + 1);
        let [x, b, r] = &mut left[l];
        x.iter_mut().for_each(|v| *v = 0.0);
        for _ in 0..sweeps {
            lv.sweep(x, b, r, 0, w);
        }
        lv.residual(x, b, r);
        let cb = &mut right[0][1];
        cb.iter_mut().for_each(|v| *v = 0.0);
        for (u, &p) in self.parents[l].iter().enumerate() {
            cb[p as usize] += r[u];
        }
        self.cycle(l + 1, sweeps, w);
        let lv = &self.levels[l];
        let (left, right) = self.work.split_at_mut(l + 1);
        let [x, b, tmp] = &mut left[l];
        let e = &right[0][0];
        for (u, &p) in self.parents[l].iter().enumerate() {
            x[u] += e[p as usize];
        }
        for _ in 0..sweeps {
            lv.sweep(x, b, tmp, 1, w);
        }
    }

    /// Whether there is a coarse level (a fine level that cannot coarsen
    /// has none).
    pub(crate) fn is_empty(&self) -> bool {
        self.levels.is_empty()
    }

    /// The unknowns of each level, the first coarse level first.
    pub(crate) fn sizes(&self) -> Vec<usize> {
        self.levels.iter().map(AggLevel::len).collect()
    }

    /// The coarsest level's unknowns and the factor's lower-triangle
    /// non-zeros (dense), or `None` where sweeps stand in.
    pub(crate) fn direct_size(&self) -> Option<(usize, usize)> {
        let m = self.levels.last()?.len();
        (!self.chol.is_empty()).then_some((m, m * (m + 1) / 2))
    }

    /// The coarse correction of the fine residual `b - A x` (`ax` is
    /// `A x`) added to the fine `x`: the residual summed into the first
    /// level, one V-cycle of `sweeps`
    /// red-black sweeps (over-relaxed by `w`) each way, its result copied
    /// back onto the fine cells.
    pub(crate) fn correct(&mut self, b: &[f64], ax: &[f64], x: &mut [f64], sweeps: usize, w: f64) {
        // Gathered per unknown over its fine cells in ascending order (the
        // order of one pass over the fine cells), in parallel; the fine
        // level's passes are the large ones.
        gather(
            &mut self.work[0][1],
            &self.children_ptr,
            &self.children,
            |c| b[c] - ax[c],
        );
        self.cycle(0, sweeps, w);
        let e = &self.work[0][0];
        x.par_iter_mut()
            .zip(self.fine_parent.par_iter())
            .with_min_len(PAR_MIN)
            .for_each(|(x, &p)| {
                if p != NONE {
                    *x += e[p as usize];
                }
            });
    }
}
