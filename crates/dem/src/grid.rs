//! Linked-cell neighbour search with a Verlet skin.

use nalgebra::Vector3;
use rayon::prelude::*;

/// A uniform cell grid over the domain.
#[derive(Debug, Clone)]
pub struct CellGrid {
    lo: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` is cell `c`'s run of `sorted`.
    start: Vec<u32>,
    /// The particles in cell order, each cell's in increasing index.
    sorted: Vec<u32>,
    /// Each particle's cell.
    cell_ids: Vec<u32>,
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
            start: vec![0; n + 1],
            sorted: Vec::new(),
            cell_ids: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.start.len() - 1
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
    ///
    /// The particles are counting-sorted by cell (each cell a contiguous
    /// run, x fastest), so a particle's 27 neighbour cells are 9 runs of
    /// three cells along x: independent loads, where a linked list of
    /// cells would chase one pointer per particle visited.
    pub fn pairs(&mut self, x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let n = x.len();
        let mut ids = std::mem::take(&mut self.cell_ids);
        ids.clear();
        ids.extend(x.iter().map(|p| self.index(self.coords(p)) as u32));
        self.cell_ids = ids;
        self.start.iter_mut().for_each(|s| *s = 0);
        for &c in &self.cell_ids {
            self.start[c as usize + 1] += 1;
        }
        for c in 1..self.start.len() {
            self.start[c] += self.start[c - 1];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        {
            // Fill each cell's run in increasing particle index; `start`
            // is shifted by one cell meanwhile and restored after.
            let (start, sorted) = (&mut self.start, &mut self.sorted);
            for (i, &c) in self.cell_ids.iter().enumerate() {
                let slot = &mut start[c as usize];
                sorted[*slot as usize] = i as u32;
                *slot += 1;
            }
            for c in (1..start.len()).rev() {
                start[c] = start[c - 1];
            }
            start[0] = 0;
        }
        let this = &*self;
        let [nx, ny, nz] = this.dims;
        // Each worker appends the pairs of a contiguous run of particles to
        // one vector (no vector per particle), each particle's own sorted;
        // the runs are joined in order, so the list is the same for any
        // thread count: sorted by (i, j).
        (0..n)
            .into_par_iter()
            .with_min_len(512)
            .fold(Vec::new, |mut mine: Vec<(u32, u32)>, i| {
                let begin = mine.len();
                let c = this.coords(&x[i]);
                let (x0, x1) = (c[0].saturating_sub(1), (c[0] + 1).min(nx - 1));
                for z in c[2].saturating_sub(1)..=(c[2] + 1).min(nz - 1) {
                    for y in c[1].saturating_sub(1)..=(c[1] + 1).min(ny - 1) {
                        let (a, b) = (this.index([x0, y, z]), this.index([x1, y, z]));
                        let run = this.start[a] as usize..this.start[b + 1] as usize;
                        for &j in &this.sorted[run] {
                            let ju = j as usize;
                            if ju > i {
                                let reach = r[i] + r[ju] + skin;
                                if (x[i] - x[ju]).norm_squared() < reach * reach {
                                    mine.push((i as u32, j));
                                }
                            }
                        }
                    }
                }
                mine[begin..].sort_unstable();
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
