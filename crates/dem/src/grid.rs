//! Linked-cell neighbour search with a Verlet skin.

use nalgebra::Vector3;
use rayon::prelude::*;

/// A uniform cell grid over the domain.
#[derive(Debug, Clone)]
pub struct CellGrid {
    lo: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    head: Vec<u32>,
    next: Vec<u32>,
}

impl CellGrid {
    /// A grid over `[lo, hi]` with cubic cells of at least `cell` (m) and
    /// at most `max_cells` cells (larger cells where the domain is much
    /// larger than the particles fill: one particle in a 45 m column does
    /// not need 1e8 cells; the search stays exact, only coarser).
    pub fn new(lo: Vector3<f64>, hi: Vector3<f64>, cell: f64, max_cells: usize) -> Self {
        let span = hi - lo;
        let count = |c: f64| {
            (0..3)
                .map(|k| (span[k] / c).floor().max(1.0))
                .product::<f64>()
        };
        let mut cell = cell;
        while count(cell) > max_cells.max(1) as f64 {
            cell *= 1.25;
        }
        let dims = [0, 1, 2].map(|k| ((span[k] / cell).floor() as usize).max(1));
        let cell = (0..3)
            .map(|k| span[k] / dims[k] as f64)
            .fold(f64::INFINITY, f64::min)
            .max(cell.min(span.min()));
        let n = dims[0] * dims[1] * dims[2];
        Self {
            lo,
            cell,
            dims,
            head: vec![u32::MAX; n],
            next: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.head.len()
    }

    #[inline]
    fn coords(&self, p: &Vector3<f64>) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            (((p[k] - self.lo[k]) / self.cell).floor().max(0.0) as usize).min(self.dims[k] - 1)
        })
    }

    /// The linear index of the cell holding `p` (x fastest), clamped to
    /// the grid.
    #[inline]
    pub fn cell_of(&self, p: &Vector3<f64>) -> usize {
        self.index(self.coords(p))
    }

    #[inline]
    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// All pairs `(i, j)`, `i < j`, closer than `r_i + r_j + skin`, sorted.
    pub fn pairs(&mut self, x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let n = x.len();
        self.head.iter_mut().for_each(|h| *h = u32::MAX);
        self.next.clear();
        self.next.resize(n, u32::MAX);
        for i in (0..n).rev() {
            let c = self.index(self.coords(&x[i]));
            self.next[i] = self.head[c];
            self.head[c] = i as u32;
        }
        let this = &*self;
        // Each worker appends the pairs of a contiguous run of particles to
        // one vector (no vector per particle), each particle's own sorted;
        // the runs are joined in order, so the list is the same for any
        // thread count: sorted by (i, j).
        (0..n)
            .into_par_iter()
            .with_min_len(512)
            .fold(Vec::new, |mut mine: Vec<(u32, u32)>, i| {
                let start = mine.len();
                let c = this.coords(&x[i]);
                for dz in -1i64..=1 {
                    for dy in -1i64..=1 {
                        for dx in -1i64..=1 {
                            let cc = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                            if (0..3).any(|k| cc[k] < 0 || cc[k] >= this.dims[k] as i64) {
                                continue;
                            }
                            let mut j = this.head[this.index(cc.map(|v| v as usize))];
                            while j != u32::MAX {
                                let ju = j as usize;
                                if ju > i {
                                    let reach = r[i] + r[ju] + skin;
                                    if (x[i] - x[ju]).norm_squared() < reach * reach {
                                        mine.push((i as u32, j));
                                    }
                                }
                                j = this.next[ju];
                            }
                        }
                    }
                }
                mine[start..].sort_unstable();
                mine
            })
            .reduce(Vec::new, |mut a, mut b| {
                if a.is_empty() {
                    b
                } else {
                    a.append(&mut b);
                    a
                }
            })
    }
}
