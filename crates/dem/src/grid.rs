//! Linked-cell neighbour search with a Verlet skin.

use nalgebra::Vector3;
use rayon::prelude::*;

/// A uniform cell grid over the domain.
#[derive(Debug, Clone)]
pub struct CellGrid {
    lo: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` is the run of `sorted` of cell `c` of the
    /// particles' box at the last search (one entry more than the cells
    /// and one spare).
    start: Vec<u32>,
    /// The particles in cell order, each cell's in increasing index.
    sorted: Vec<u32>,
    /// Each particle's cell coordinates.
    cell_xyz: Vec<[u32; 3]>,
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
        Self {
            lo,
            cell,
            dims,
            start: Vec::new(),
            sorted: Vec::new(),
            cell_xyz: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.dims.iter().product()
    }

    #[inline]
    fn coords(&self, p: &Vector3<f64>) -> [usize; 3] {
        // The truncating cast of the clamped quotient is the floor's (below
        // zero and NaN both give 0), without a libm call.
        [0, 1, 2]
            .map(|k| (((p[k] - self.lo[k]) / self.cell).max(0.0) as usize).min(self.dims[k] - 1))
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
    ///
    /// The particles are counting-sorted by cell (each cell a contiguous
    /// run, x fastest), so the neighbour cells a particle scans are runs of
    /// cells along x: independent loads, where a linked list of cells
    /// would chase one pointer per particle visited. Only the cells
    /// of the box the particles span are counted (a bed fills the bottom of
    /// a tall chamber): the same cells and neighbours, so the same pairs.
    pub fn pairs(&mut self, x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let n = x.len();
        if n == 0 {
            return Vec::new();
        }
        let mut xyz = std::mem::take(&mut self.cell_xyz);
        xyz.clear();
        xyz.par_extend(x.par_iter().map(|p| self.coords(p).map(|c| c as u32)));
        self.cell_xyz = xyz;
        let (b0, b1) = self
            .cell_xyz
            .par_iter()
            .fold(
                || ([u32::MAX; 3], [0u32; 3]),
                |(lo, hi), c| {
                    (
                        [0, 1, 2].map(|k| lo[k].min(c[k])),
                        [0, 1, 2].map(|k| hi[k].max(c[k])),
                    )
                },
            )
            .reduce(
                || ([u32::MAX; 3], [0u32; 3]),
                |a, b| {
                    (
                        [0, 1, 2].map(|k| a.0[k].min(b.0[k])),
                        [0, 1, 2].map(|k| a.1[k].max(b.1[k])),
                    )
                },
            );
        let m = [0, 1, 2].map(|k| (b1[k] - b0[k] + 1) as usize);
        let local = |c: [u32; 3]| -> usize {
            (((c[2] - b0[2]) as usize * m[1]) + (c[1] - b0[1]) as usize) * m[0]
                + (c[0] - b0[0]) as usize
        };
        // A counting sort: cell c's count at `c + 2`, summed, leaves c's
        // first slot at `c + 1`, the cursor of its fill; once filled, that
        // is where c + 1 begins, so `start[c]..start[c + 1]` is c's run
        // (the last entry, `n`, is spare).
        self.start.clear();
        self.start.resize(m[0] * m[1] * m[2] + 2, 0);
        for &c in &self.cell_xyz {
            self.start[local(c) + 2] += 1;
        }
        for c in 2..self.start.len() {
            self.start[c] += self.start[c - 1];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        // Each cell's run in increasing particle index.
        for (i, &c) in self.cell_xyz.iter().enumerate() {
            let slot = &mut self.start[local(c) + 1];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        let this = &*self;
        // A half stencil: each particle scans its own cell for the
        // particles after it in index order, and the 13 neighbour cells
        // after its cell in the grid's order (the next along x, the row
        // above in y, the plane above in z) for all of theirs, so that each
        // pair of neighbour cells is scanned once, from its first cell: 5
        // runs of cells a particle where the full stencil took 9, half the
        // candidates, and no test of index order outside the own cell.
        // Each worker appends the pairs of a contiguous run of particles to
        // one vector (no vector per particle); the runs are joined and
        // sorted, so the list is the same for any thread count: sorted by
        // (i, j).
        let mut pairs = (0..n)
            .into_par_iter()
            .with_min_len(512)
            .fold(Vec::new, |mut mine: Vec<(u32, u32)>, i| {
                let c = this.cell_xyz[i];
                let (xi, ri) = (x[i], r[i]);
                let mut scan = |run: std::ops::Range<usize>, after_i: bool| {
                    for &j in &this.sorted[run] {
                        let ju = j as usize;
                        let reach = ri + r[ju] + skin;
                        if (!after_i || ju > i) && (xi - x[ju]).norm_squared() < reach * reach {
                            let (a, b) = if ju > i { (i as u32, j) } else { (j, i as u32) };
                            mine.push((a, b));
                        }
                    }
                };
                // The cells of a row along x from `x0` to `x1` (within the
                // particles' box), as one run.
                let row = |x0: u32, x1: u32, y: u32, z: u32| {
                    this.start[local([x0, y, z])] as usize
                        ..this.start[local([x1, y, z]) + 1] as usize
                };
                let lo = |k: usize| c[k].saturating_sub(1).max(b0[k]);
                let hi = |k: usize| (c[k] + 1).min(b1[k]);
                let own = local(c);
                scan(this.start[own] as usize..this.start[own + 1] as usize, true);
                if c[0] < b1[0] {
                    scan(row(c[0] + 1, c[0] + 1, c[1], c[2]), false);
                }
                if c[1] < b1[1] {
                    scan(row(lo(0), hi(0), c[1] + 1, c[2]), false);
                }
                if c[2] < b1[2] {
                    for y in lo(1)..=hi(1) {
                        scan(row(lo(0), hi(0), y, c[2] + 1), false);
                    }
                }
                mine
            })
            .reduce(Vec::new, |mut a, mut b| {
                if a.is_empty() {
                    b
                } else {
                    a.append(&mut b);
                    a
                }
            });
        // Each pair once (a pair of particles is in one pair of cells),
        // so the sorted list is unique.
        pairs.par_sort_unstable();
        pairs
    }
}
