//! The structured Cartesian mesh: uniform spacing per axis, cells blocked by
//! walls (stair-step), and the indexing of cell and face arrays.
//!
//! Every array (cell values and the face values of each axis) has the same
//! shape: the `n` cells of each axis plus [`GHOST`] layers on each side plus
//! one, so that the face on the low side of cell `(i, j, k)` along an axis
//! has the cell's index, and the face at `i = n` (the high boundary) exists.

use granflow_walls::WallSet;
use nalgebra::Vector3;

use crate::error::{GasError, positive};

/// Ghost layers on each side.
pub const GHOST: usize = 2;

/// A uniform Cartesian mesh of the box `[lo, lo + n h]`.
#[derive(Debug, Clone)]
pub struct Mesh {
    lo: Vector3<f64>,
    h: Vector3<f64>,
    n: [usize; 3],
    dims: [usize; 3],
    stride: [usize; 3],
    solid: Vec<bool>,
    closed: [Vec<bool>; 3],
}

impl Mesh {
    /// A mesh of `n` cells per axis over `[lo, hi]`.
    pub fn new(lo: Vector3<f64>, hi: Vector3<f64>, n: [usize; 3]) -> Result<Self, GasError> {
        for k in 0..3 {
            if n[k] == 0 {
                return Err(GasError::InvalidParameter {
                    name: "cells per axis",
                    value: 0.0,
                    expected: "at least 1 cell on every axis",
                });
            }
            positive("hi - lo", hi[k] - lo[k])?;
        }
        let h = Vector3::new(
            (hi.x - lo.x) / n[0] as f64,
            (hi.y - lo.y) / n[1] as f64,
            (hi.z - lo.z) / n[2] as f64,
        );
        let dims = n.map(|m| m + 2 * GHOST + 1);
        let stride = [1, dims[0], dims[0] * dims[1]];
        let len = dims[0] * dims[1] * dims[2];
        Ok(Self {
            lo,
            h,
            n,
            dims,
            stride,
            solid: vec![false; len],
            closed: [vec![false; len], vec![false; len], vec![false; len]],
        })
    }

    /// Cells per axis.
    pub fn n(&self) -> [usize; 3] {
        self.n
    }
    /// Spacing per axis (m).
    pub fn h(&self) -> Vector3<f64> {
        self.h
    }
    /// Lower corner (m).
    pub fn lo(&self) -> Vector3<f64> {
        self.lo
    }
    /// Upper corner (m).
    pub fn hi(&self) -> Vector3<f64> {
        self.lo
            + Vector3::new(
                self.h.x * self.n[0] as f64,
                self.h.y * self.n[1] as f64,
                self.h.z * self.n[2] as f64,
            )
    }
    /// Volume of a cell (m3).
    pub fn cell_volume(&self) -> f64 {
        self.h.x * self.h.y * self.h.z
    }
    /// Number of cells (without ghosts).
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    /// Length of every array (cells and faces, with ghosts).
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
    /// Whether the mesh has no cells (never: a mesh has at least one).
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Strides of the arrays per axis.
    pub fn stride(&self) -> [usize; 3] {
        self.stride
    }
    /// Shape of the arrays (with ghosts and the extra face layer).
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Array index of cell `(i, j, k)` (may lie in the ghost layers).
    #[inline]
    pub fn idx(&self, i: isize, j: isize, k: isize) -> usize {
        let g = GHOST as isize;
        ((i + g) as usize)
            + self.stride[1] * ((j + g) as usize)
            + self.stride[2] * ((k + g) as usize)
    }
    /// Cell coordinates of an array index.
    #[inline]
    pub fn coords(&self, c: usize) -> [isize; 3] {
        [self.coord(c, 0), self.coord(c, 1), self.coord(c, 2)]
    }
    /// Cell coordinate `a` of an array index (one of [`Mesh::coords`]).
    #[inline(always)]
    pub fn coord(&self, c: usize, a: usize) -> isize {
        let g = GHOST as isize;
        match a {
            0 => (c % self.dims[0]) as isize - g,
            1 => ((c / self.dims[0]) % self.dims[1]) as isize - g,
            _ => (c / self.stride[2]) as isize - g,
        }
    }
    /// Whether the coordinates are of an interior cell.
    #[inline]
    pub fn interior(&self, x: [isize; 3]) -> bool {
        (0..3).all(|a| x[a] >= 0 && x[a] < self.n[a] as isize)
    }
    /// Centre of cell `(i, j, k)` (m).
    pub fn centre(&self, x: [isize; 3]) -> Vector3<f64> {
        Vector3::new(
            self.lo.x + (x[0] as f64 + 0.5) * self.h.x,
            self.lo.y + (x[1] as f64 + 0.5) * self.h.y,
            self.lo.z + (x[2] as f64 + 0.5) * self.h.z,
        )
    }
    /// The interior cell holding `p`, if any.
    pub fn cell_at(&self, p: &Vector3<f64>) -> Option<usize> {
        let mut x = [0isize; 3];
        for a in 0..3 {
            // floor(q) is in [0, n) exactly when q is (n an integer; NaN
            // fails both), and there the truncating cast is the floor: no
            // libm call on the baseline x86-64 target.
            let q = (p[a] - self.lo[a]) / self.h[a];
            if !(q >= 0.0 && q < self.n[a] as f64) {
                return None;
            }
            x[a] = q as isize;
        }
        Some(self.idx(x[0], x[1], x[2]))
    }
    /// Whether the cell (array index) is blocked.
    #[inline]
    pub fn is_solid(&self, c: usize) -> bool {
        self.solid[c]
    }
    /// The interior cells' array indices, in k, j, i order.
    pub fn interior_cells(&self) -> impl Iterator<Item = usize> + '_ {
        let n = self.n;
        (0..n[2]).flat_map(move |k| {
            (0..n[1]).flat_map(move |j| {
                (0..n[0]).map(move |i| self.idx(i as isize, j as isize, k as isize))
            })
        })
    }
    /// Block every cell whose centre `blocked` says is solid.
    pub fn block(&mut self, blocked: impl Fn(&Vector3<f64>) -> bool) {
        let cells: Vec<usize> = self.interior_cells().collect();
        for c in cells {
            if blocked(&self.centre(self.coords(c))) {
                self.solid[c] = true;
            }
        }
    }
    /// Stair-step blocking by walls: a cell is solid when more than half of
    /// it lies inside solid walls (`samples` per direction, see
    /// `granflow_walls::raster`). Returns the number of blocked cells.
    pub fn block_walls(&mut self, walls: &WallSet, samples: usize) -> usize {
        let cells: Vec<usize> = self.interior_cells().collect();
        let mut count = 0;
        for c in cells {
            let lo = self.centre(self.coords(c)) - 0.5 * self.h;
            let hi = lo + self.h;
            let f = granflow_walls::raster::cell_fractions(walls, &lo, &hi, samples);
            if f.solid > 0.5 {
                self.solid[c] = true;
                count += 1;
            }
        }
        count
    }
    /// Whether the face of axis `axis` at array index `f` (the low face of
    /// cell `f`) is closed by a thin wall.
    #[inline]
    pub fn is_closed(&self, axis: usize, f: usize) -> bool {
        self.closed[axis][f]
    }

    /// Close the faces that a wall too thin to block a cell crosses (a
    /// draft tube of 2 mm in cells of 10 mm): every interior face between
    /// two open cells whose centre-to-centre segment passes through the
    /// solid of `walls` at one of `samples` evenly spaced points. A closed
    /// face carries no flow and no diffusion; the velocities along it on
    /// either side are not tied to zero (a thin wall without shear: the
    /// mesh cannot resolve its boundary layer anyway). Returns the number
    /// of faces closed.
    pub fn close_thin_walls(&mut self, walls: &WallSet, samples: usize) -> usize {
        let samples = samples.max(1);
        let n = self.n;
        let mut count = 0;
        for a in 0..3 {
            let cells: Vec<usize> = self.interior_cells().collect();
            for c in cells {
                let x = self.coords(c);
                if x[a] == 0 {
                    continue;
                }
                let lo = c - self.stride[a];
                if self.solid[c] || self.solid[lo] {
                    continue;
                }
                let (pa, pb) = (self.centre(self.coords(lo)), self.centre(x));
                // Walls all solid or all free along the segment answer once.
                let uniform =
                    walls.uniform_solid(&(0.5 * (pa + pb)), 0.5 * (pb - pa).norm() * (1.0 + 1e-9));
                let crosses = (0..samples).any(|k| {
                    let t = (k as f64 + 0.5) / samples as f64;
                    walls.solid_at_given(&(pa + (pb - pa) * t), &uniform)
                });
                if crosses && (x[a] as usize) < n[a] {
                    self.closed[a][c] = true;
                    count += 1;
                }
            }
        }
        count
    }

    /// Block the cells with these array indices.
    pub fn block_cells(&mut self, cells: &[usize]) {
        for &c in cells {
            self.solid[c] = true;
        }
    }

    /// The open cells that no path of open faces (between open cells, not
    /// closed by a thin wall) joins to a cell of `reach` (array indices):
    /// pockets that walls cut off, which no flow can leave.
    pub fn cut_off_cells(&self, reach: &[usize]) -> Vec<usize> {
        let mut seen = vec![false; self.len()];
        let mut stack: Vec<usize> = reach.iter().copied().filter(|&c| !self.solid[c]).collect();
        for &c in &stack {
            seen[c] = true;
        }
        while let Some(c) = stack.pop() {
            let x = self.coords(c);
            for a in 0..3 {
                for up in [false, true] {
                    let mut y = x;
                    y[a] += if up { 1 } else { -1 };
                    if !self.interior(y) {
                        continue;
                    }
                    let n = self.idx(y[0], y[1], y[2]);
                    let face = if up { n } else { c };
                    if self.solid[n] || seen[n] || self.closed[a][face] {
                        continue;
                    }
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        self.interior_cells()
            .filter(|&c| !self.solid[c] && !seen[c])
            .collect()
    }

    /// Number of open (not blocked) interior cells.
    pub fn open_cells(&self) -> usize {
        self.interior_cells().filter(|&c| !self.solid[c]).count()
    }
}
