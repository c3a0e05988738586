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
    /// particles' box at the last search.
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
    /// cells would chase one pointer per particle visited. Only the cells
    /// of the box the particles span are counted (a bed fills the bottom of
    /// a tall chamber): the same cells and neighbours, so the same pairs.
    pub fn pairs(&mut self, x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let n = x.len();
        if n == 0 {
            return Vec::new();
        }
        let mut xyz = std::mem::take(&mut self.cell_xyz);
        xyz.clear();
        xyz.extend(x.iter().map(|p| self.coords(p).map(|c| c as u32)));
        self.cell_xyz = xyz;
        let (mut b0, mut b1) = ([u32::MAX; 3], [0u32; 3]);
        for c in &self.cell_xyz {
            for k in 0..3 {
                b0[k] = b0[k].min(c[k]);
                b1[k] = b1[k].max(c[k]);
            }
        }
        let m = [0, 1, 2].map(|k| (b1[k] - b0[k] + 1) as usize);
        let local = |c: [u32; 3]| -> usize {
            (((c[2] - b0[2]) as usize * m[1]) + (c[1] - b0[1]) as usize) * m[0]
                + (c[0] - b0[0]) as usize
        };
        self.start.clear();
        self.start.resize(m[0] * m[1] * m[2] + 1, 0);
        for &c in &self.cell_xyz {
            self.start[local(c) + 1] += 1;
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
            for (i, &c) in self.cell_xyz.iter().enumerate() {
                let slot = &mut start[local(c)];
                sorted[*slot as usize] = i as u32;
                *slot += 1;
            }
            for c in (1..start.len()).rev() {
                start[c] = start[c - 1];
            }
            start[0] = 0;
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
                let begin = mine.len();
                let c = this.cell_xyz[i];
                // The neighbour cells within the particles' box (the rest
                // are empty).
                let lo = |k: usize| c[k].saturating_sub(1).max(b0[k]);
                let hi = |k: usize| (c[k] + 1).min(b1[k]);
                for z in lo(2)..=hi(2) {
                    for y in lo(1)..=hi(1) {
                        let a = local([lo(0), y, z]);
                        let b = local([hi(0), y, z]);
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
