//! Ghost layers and fixed faces: which faces are solved for, the walls'
//! and inlets' face velocities, and the ghost values beyond each side
//! (periodic wrap, an inlet's value, or zero gradient), for face and cell
//! arrays.

use super::Gas;
use crate::boundary::{Boundary, Side};
use crate::mesh::GHOST;

impl Gas {
    pub(super) fn side_bc(&self, axis: usize, high: bool) -> &Boundary {
        &self.bc[2 * axis + usize::from(high)]
    }

    /// Which faces are solved for (the rest are fixed by walls, inlets,
    /// blocked cells, or are the periodic copy).
    pub(super) fn classify_faces(&mut self) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            let mut unk = vec![false; self.mesh.len()];
            for &c in &self.compact {
                // The face on the low side of c, and for the last cell the
                // high boundary face too.
                let x = self.mesh.coords(c);
                let mut faces = vec![(c, x[a])];
                if x[a] as usize == n[a] - 1 {
                    faces.push((c + s[a], n[a] as isize));
                }
                for (f, ia) in faces {
                    let boundary = ia == 0 || ia == n[a] as isize;
                    let solved = if boundary {
                        match self.side_bc(a, ia != 0) {
                            Boundary::Periodic => ia == 0,
                            Boundary::Outlet { .. } => true,
                            _ => false,
                        }
                    } else {
                        true
                    };
                    let lo = f - s[a];
                    let blocked = (ia > 0 && ia < n[a] as isize
                        || matches!(self.side_bc(a, ia != 0), Boundary::Periodic) && ia == 0)
                        && (self.mesh.is_solid(f) || self.mesh.is_solid(lo));
                    let edge_blocked = (ia == 0 && self.mesh.is_solid(f))
                        || (ia == n[a] as isize && self.mesh.is_solid(lo));
                    let thin = ia > 0 && ia < n[a] as isize && self.mesh.is_closed(a, f);
                    unk[f] = solved && !blocked && !edge_blocked && !thin;
                }
            }
            self.unknown[a] = unk;
        }
        // A periodic face at i = 0 couples to the wrapped cell: blocked if
        // that one is.
        for a in 0..3 {
            if *self.side_bc(a, false) == Boundary::Periodic {
                for &c in &self.compact {
                    let x = self.mesh.coords(c);
                    if x[a] == 0 {
                        let wrapped = c + (n[a] - 1) * s[a];
                        if self.mesh.is_solid(wrapped) {
                            self.unknown[a][c] = false;
                        }
                    }
                }
            }
        }
    }

    /// Set the fixed boundary faces: walls, slip and blocked faces to zero,
    /// inlets to their speed.
    pub(super) fn apply_fixed_faces(&mut self) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            for &c in &self.compact {
                if !self.unknown[a][c] {
                    self.u[a][c] = 0.0;
                }
                let x = self.mesh.coords(c);
                if x[a] as usize == n[a] - 1 && !self.unknown[a][c + s[a]] {
                    self.u[a][c + s[a]] = 0.0;
                }
            }
        }
        let eps = self.eps_next.clone();
        self.apply_inlets(&eps);
    }

    /// Set the inlet faces to the superficial speed over the gas fraction
    /// of the cell they open on (so that `eps u` at the face is the
    /// prescribed superficial speed).
    pub(super) fn apply_inlets(&mut self, eps: &[f64]) {
        let n = self.mesh.n();
        let s = self.mesh.stride();
        for a in 0..3 {
            for high in [false, true] {
                if let Boundary::Inlet { velocity } = self.side_bc(a, high).clone() {
                    let side = Side { axis: a, high };
                    let (p, q) = side.others();
                    for jq in 0..n[q] {
                        for jp in 0..n[p] {
                            let mut x = [0isize; 3];
                            x[a] = if high { n[a] as isize } else { 0 };
                            x[p] = jp as isize;
                            x[q] = jq as isize;
                            let f = self.mesh.idx(x[0], x[1], x[2]);
                            let cell = if high { f - s[a] } else { f };
                            let v = velocity[jp + n[p] * jq] / eps[cell];
                            self.u[a][f] = if high { -v } else { v };
                        }
                    }
                }
            }
        }
    }

    /// Fill the ghost layers of the face array of axis `a`: along x, then
    /// y, then z (a later axis's ghosts take the earlier ones' corners).
    pub(super) fn fill_face_ghosts(&self, a: usize, u: &mut [f64]) {
        self.fill_ghosts(u, |line, u| self.face_line(a, line, u));
    }

    /// Fill the ghost cells of a cell array: periodic wrap, else the value
    /// `inlet[side]` where given (inlets of a scalar), else zero gradient.
    pub(super) fn fill_cell_ghosts(&self, v: &mut [f64], inlet: Option<&[f64; 6]>) {
        self.fill_ghosts(v, |line, v| self.cell_line(inlet, line, v));
    }

    /// Run `fill(line, values)` on every line of the array along each axis
    /// in turn (x, y, z), in the order of the array's other two axes. Each
    /// line's indices are its origin plus a multiple of its stride: no
    /// index is computed from coordinates per point (with that, the
    /// bubbling bed's ghost stage took 0.73-0.77 ms a gas step, and
    /// 0.51-0.52 without, the same bits).
    fn fill_ghosts<F>(&self, v: &mut [f64], fill: F)
    where
        F: Fn(Line, &mut [f64]),
    {
        let dims = self.mesh.dims();
        let s = self.mesh.stride();
        let g = GHOST as isize;
        for b in 0..3 {
            let (p, q) = Side {
                axis: b,
                high: false,
            }
            .others();
            for iq in 0..dims[q] {
                for ip in 0..dims[p] {
                    // The array index of the line's point i_b = 0.
                    let origin = (g as usize * s[b] + ip * s[p] + iq * s[q]) as isize;
                    fill(
                        Line {
                            b,
                            origin,
                            stride: s[b] as isize,
                            n: self.mesh.n()[b] as isize,
                        },
                        v,
                    );
                }
            }
        }
    }

    /// The ghosts of one line of the face array of axis `a`.
    fn face_line(&self, a: usize, line: Line, u: &mut [f64]) {
        let (b, nb, at) = (line.b, line.n, |ib| line.at(ib));
        let g = GHOST as isize;
        for high in [false, true] {
            let bc = self.side_bc(b, high);
            if b == a {
                // Normal component: ghosts beyond the boundary face.
                for m in 1..=g {
                    let (ghost, mirror, face) = if high {
                        (nb + m, nb - m, nb)
                    } else {
                        (-m, m, 0)
                    };
                    u[at(ghost)] = match bc {
                        Boundary::Periodic => {
                            if high {
                                u[at(m)]
                            } else {
                                u[at(nb - m)]
                            }
                        }
                        Boundary::Wall { .. } | Boundary::Slip => -u[at(mirror)],
                        _ => u[at(face)],
                    };
                }
                if high && *bc == Boundary::Periodic {
                    u[at(nb)] = u[at(0)];
                }
            } else {
                for m in 0..g {
                    let (ghost, mirror) = if high {
                        (nb + m, nb - 1 - m)
                    } else {
                        (-1 - m, m)
                    };
                    u[at(ghost)] = match bc {
                        Boundary::Periodic => {
                            if high {
                                u[at(m)]
                            } else {
                                u[at(nb - 1 - m)]
                            }
                        }
                        Boundary::Wall { velocity } => 2.0 * velocity[a] - u[at(mirror)],
                        Boundary::Slip | Boundary::Outlet { .. } => u[at(mirror)],
                        Boundary::Inlet { .. } => -u[at(mirror)],
                    };
                }
            }
        }
    }

    /// The ghosts of one line of a cell array.
    fn cell_line(&self, inlet: Option<&[f64; 6]>, line: Line, v: &mut [f64]) {
        let (b, nb, at) = (line.b, line.n, |ib| line.at(ib));
        let g = GHOST as isize;
        for high in [false, true] {
            let bc = self.side_bc(b, high);
            let side = 2 * b + usize::from(high);
            for m in 0..=g {
                if !high && m == g {
                    continue;
                }
                let (ghost, mirror, wrap) = if high {
                    (nb + m, nb - 1 - m.min(nb - 1), m.min(nb - 1))
                } else {
                    (-1 - m, m.min(nb - 1), nb - 1 - m.min(nb - 1))
                };
                v[at(ghost)] = match (bc, inlet) {
                    (Boundary::Periodic, _) => v[at(wrap)],
                    (Boundary::Inlet { .. }, Some(vals)) => vals[side],
                    _ => v[at(mirror)],
                };
            }
        }
    }
}

/// A line of an array along axis `b`: the index of its point `i` (`-GHOST`
/// to `n + GHOST`) is `origin + i stride`; `n` the cells along it.
#[derive(Clone, Copy)]
struct Line {
    b: usize,
    origin: isize,
    stride: isize,
    n: isize,
}

impl Line {
    /// The array index of the line's point `i`.
    #[inline]
    fn at(&self, i: isize) -> usize {
        (self.origin + i * self.stride) as usize
    }
}
