//! The transfers between a level and the next coarser one for the
//! trilinear choice of [`super::Prolongation`]: the coarse correction
//! interpolated to each fine cell's centre from the 2 x 2 x 2 coarse
//! cells around it, and the residual restricted by the transpose of that
//! interpolation, so that the V-cycle stays a symmetric preconditioner.
//!
//! Along an axis coarsened by 2, fine cell `x` lies a quarter of a coarse
//! cell from its parent `x / 2`'s centre, towards the coarse neighbour
//! `x / 2 - 1` (`x` even) or `x / 2 + 1` (`x` odd): weights 3/4 and 1/4
//! (linear interpolation between the two centres). Where that neighbour is
//! missing (the box's side, not periodic) the parent takes the whole
//! weight. The three axes' weights multiply. Weights to closed coarse
//! cells are dropped and the rest scaled to sum to one (`norm`), so a
//! fine cell by a wall takes the correction of the open cells only, and
//! the restricted residual keeps its sum (a singular problem's coarse
//! right-hand side stays consistent).
//!
//! Piecewise-constant interpolation with summation (the other choice) has
//! orders 1 + 1, not above the equation's order 2, which cell-centred
//! multigrid needs for a V-cycle whose rate does not degrade with the
//! levels (Wesseling, *An Introduction to Multigrid Methods*, 1992,
//! section 5.3; Hemker 1990); linear interpolation has order 2.

use rayon::prelude::*;

use super::{Level, planes_per_job};

/// One fine coordinate's two coarse cells along an axis with their
/// weights (the second weight 0 where the neighbour is missing).
#[inline]
fn axis_weights(x: usize, n: usize, cn: usize, periodic: bool) -> [(usize, f64); 2] {
    if cn == n {
        return [(x, 1.0), (x, 0.0)];
    }
    let parent = x / 2;
    let wrap = periodic && cn > 1;
    let neighbour = if x % 2 == 0 {
        match parent {
            0 if wrap => Some(cn - 1),
            0 => None,
            _ => Some(parent - 1),
        }
    } else if parent + 1 < cn {
        Some(parent + 1)
    } else if wrap {
        Some(0)
    } else {
        None
    };
    match neighbour {
        Some(m) => [(parent, 0.75), (m, 0.25)],
        None => [(parent, 1.0), (parent, 0.0)],
    }
}

/// The trilinear transfer between one level and the next coarser.
#[derive(Debug, Clone, Default)]
pub(super) struct Transfer {
    /// Per fine cell, 1 over the sum of its weights to open coarse cells
    /// (0 for a closed fine cell).
    norm: Vec<f64>,
    /// Per axis and coarse coordinate, the fine coordinates that weigh on
    /// it with their weights (the transpose of [`axis_weights`]), in
    /// ascending fine order.
    gather: [Vec<Vec<(usize, f64)>>; 3],
    /// The sizes `gather` was built for (fine, coarse, periodic).
    built_for: Option<([usize; 3], [usize; 3], [bool; 3])>,
}

impl Transfer {
    /// Rebuild for `fine` and its coarsening `coarse` (the coarse open
    /// cells set): the per-axis lists only when the sizes change, the
    /// normalisation every time (in parallel over the fine z-planes).
    pub(super) fn update(&mut self, fine: &Level, coarse: &Level) {
        let (n, cn, periodic) = (fine.n, coarse.n, fine.periodic);
        if self.built_for != Some((n, cn, periodic)) {
            for a in 0..3 {
                let mut lists = vec![Vec::new(); cn[a]];
                for x in 0..n[a] {
                    for (c, w) in axis_weights(x, n[a], cn[a], periodic[a]) {
                        if w > 0.0 {
                            lists[c].push((x, w));
                        }
                    }
                }
                self.gather[a] = lists;
            }
            self.built_for = Some((n, cn, periodic));
        }
        self.norm.resize(fine.len(), 0.0);
        let plane = fine.plane();
        let cs = [1, cn[0], cn[0] * cn[1]];
        self.norm
            .par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, ns)| {
                let wz = axis_weights(k, n[2], cn[2], periodic[2]);
                for (o, v) in ns.iter_mut().enumerate() {
                    let c = k * plane + o;
                    if !fine.active[c] {
                        *v = 0.0;
                        continue;
                    }
                    let (i, j) = (o % n[0], o / n[0]);
                    let wx = axis_weights(i, n[0], cn[0], periodic[0]);
                    let wy = axis_weights(j, n[1], cn[1], periodic[1]);
                    let mut sum = 0.0;
                    for (kc, fz) in wz {
                        for (jc, fy) in wy {
                            for (ic, fx) in wx {
                                if coarse.active[ic * cs[0] + jc * cs[1] + kc * cs[2]] {
                                    sum += fz * fy * fx;
                                }
                            }
                        }
                    }
                    // The parent is open (it holds this open cell), and its
                    // weight is at least 1/8: the sum is positive.
                    *v = 1.0 / sum;
                }
            });
    }

    /// `x += P e`: the coarse correction `e` interpolated to the open fine
    /// cells (in parallel over the fine z-planes; each cell's eight terms
    /// in a fixed order).
    pub(super) fn prolong_add(&self, fine: &Level, e: &[f64], coarse: &Level, x: &mut [f64]) {
        let (n, cn, periodic) = (fine.n, coarse.n, fine.periodic);
        let cs = [1, cn[0], cn[0] * cn[1]];
        let plane = fine.plane();
        x.par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, xs)| {
                let wz = axis_weights(k, n[2], cn[2], periodic[2]);
                for (j, xr) in xs.chunks_exact_mut(n[0]).enumerate() {
                    let wy = axis_weights(j, n[1], cn[1], periodic[1]);
                    let base = k * plane + j * n[0];
                    for (i, xv) in xr.iter_mut().enumerate() {
                        let norm = self.norm[base + i];
                        if norm == 0.0 {
                            continue;
                        }
                        let wx = axis_weights(i, n[0], cn[0], periodic[0]);
                        let mut s = 0.0;
                        for (kc, fz) in wz {
                            for (jc, fy) in wy {
                                for (ic, fx) in wx {
                                    let cc = ic * cs[0] + jc * cs[1] + kc * cs[2];
                                    if coarse.active[cc] {
                                        s += fz * fy * fx * e[cc];
                                    }
                                }
                            }
                        }
                        *xv += norm * s;
                    }
                }
            });
    }

    /// `out = P^T (b - A x)`: the fine residual into `scratch` (in
    /// parallel over the fine z-planes), then each open coarse cell's sum
    /// over the fine cells that weigh on it, in ascending fine order (in
    /// parallel over the coarse z-planes); 0 on a closed coarse cell.
    pub(super) fn restrict_residual(
        &self,
        fine: &Level,
        [x, b]: [&[f64]; 2],
        coarse: &Level,
        scratch: &mut [f64],
        out: &mut [f64],
    ) {
        let (n, cn) = (fine.n, coarse.n);
        let plane = fine.plane();
        scratch
            .par_chunks_mut(plane)
            .with_min_len(planes_per_job(plane))
            .enumerate()
            .for_each(|(k, rs)| {
                for (j, rr) in rs.chunks_exact_mut(n[0]).enumerate() {
                    let base = k * plane + j * n[0];
                    let br = &b[base..base + n[0]];
                    fine.row_values(x, base, j, k, |i, v| rr[i] = br[i] - v);
                }
            });
        let r: &[f64] = scratch;
        let cplane = coarse.plane();
        out.par_chunks_mut(cplane)
            .with_min_len(planes_per_job(8 * cplane))
            .enumerate()
            .for_each(|(kc, os)| {
                for (o, v) in os.iter_mut().enumerate() {
                    if !coarse.active[kc * cplane + o] {
                        *v = 0.0;
                        continue;
                    }
                    let (ic, jc) = (o % cn[0], o / cn[0]);
                    let mut s = 0.0;
                    for &(k, fz) in &self.gather[2][kc] {
                        for &(j, fy) in &self.gather[1][jc] {
                            let row = k * plane + j * n[0];
                            for &(i, fx) in &self.gather[0][ic] {
                                let c = row + i;
                                s += fz * fy * fx * self.norm[c] * r[c];
                            }
                        }
                    }
                    *v = s;
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::{Transfer, axis_weights};
    use crate::pressure::Level;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Each fine coordinate's weights sum to one, reach its parent,
        /// and interpolate a linear function of the coarse centres exactly
        /// away from the box's sides (coarse centre `2 I + 1/2` in fine
        /// units, fine centre `x`).
        #[test]
        fn axis_weights_interpolate_linearly(n in 1usize..40, periodic in any::<bool>()) {
            let cn = n.div_ceil(2);
            for x in 0..n {
                let w = axis_weights(x, n, cn, periodic);
                prop_assert!((w[0].1 + w[1].1 - 1.0).abs() < 1e-15);
                prop_assert_eq!(w[0].0, if cn == n { x } else { x / 2 });
                // The neighbour on the side of the parent's centre that x
                // lies on, not a periodic wrap.
                let beside = if x % 2 == 0 { (x / 2).checked_sub(1) } else { Some(x / 2 + 1) };
                if cn < n && w[1].1 > 0.0 && Some(w[1].0) == beside {
                    let centre = |c: usize| 2.0 * c as f64 + 0.5;
                    let at = w[0].1 * centre(w[0].0) + w[1].1 * centre(w[1].0);
                    prop_assert!((at - x as f64).abs() < 1e-12, "x {} at {}", x, at);
                }
            }
        }

        /// The restriction is the prolongation's transpose, `(P^T r) . e =
        /// r . (P e)`, on any size, periodic or not, with closed cells; and
        /// a constant correction prolongs to that constant on the open fine
        /// cells.
        #[test]
        fn restriction_is_the_transpose(
            n0 in 1usize..9, n1 in 1usize..9, n2 in 2usize..9,
            periodic in proptest::array::uniform3(any::<bool>()),
            seed in any::<u64>(),
        ) {
            let mut state = seed | 1;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let n = [n0, n1, n2];
            let mut fine = Level::new(n, periodic);
            for c in 0..fine.len() {
                fine.active[c] = next() > 0.2;
            }
            let coarse = fine.coarsen().expect("n2 >= 2 coarsens");
            let mut t = Transfer::default();
            t.update(&fine, &coarse);
            let r: Vec<f64> = (0..fine.len())
                .map(|c| if fine.active[c] { next() - 0.5 } else { 0.0 })
                .collect();
            let e: Vec<f64> = (0..coarse.len())
                .map(|c| if coarse.active[c] { next() - 0.5 } else { 0.0 })
                .collect();
            // With x = 0 and b = r the restricted residual is P^T r.
            let zeros = vec![0.0; fine.len()];
            let (mut scratch, mut rc) = (vec![0.0; fine.len()], vec![0.0; coarse.len()]);
            t.restrict_residual(&fine, [&zeros, &r], &coarse, &mut scratch, &mut rc);
            let mut pe = vec![0.0; fine.len()];
            t.prolong_add(&fine, &e, &coarse, &mut pe);
            let lhs: f64 = rc.iter().zip(&e).map(|(a, b)| a * b).sum();
            let rhs: f64 = r.iter().zip(&pe).map(|(a, b)| a * b).sum();
            let scale: f64 = r.iter().map(|v| v.abs()).sum::<f64>().max(1e-300);
            prop_assert!((lhs - rhs).abs() <= 1e-13 * scale, "{} against {}", lhs, rhs);
            // Sums kept: the weights of an open fine cell sum to one.
            let total_r: f64 = r.iter().sum();
            let total_rc: f64 = rc.iter().sum();
            prop_assert!((total_r - total_rc).abs() <= 1e-13 * scale);
            let ones: Vec<f64> = coarse.active.iter().map(|&a| if a { 1.0 } else { 0.0 }).collect();
            let mut p1 = vec![0.0; fine.len()];
            t.prolong_add(&fine, &ones, &coarse, &mut p1);
            for c in 0..fine.len() {
                let want = if fine.active[c] { 1.0 } else { 0.0 };
                prop_assert!((p1[c] - want).abs() < 1e-14, "cell {}: {}", c, p1[c]);
            }
        }
    }
}
