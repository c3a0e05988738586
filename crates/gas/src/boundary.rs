//! Boundary conditions on the six sides of the mesh box.

use nalgebra::Vector3;

use crate::error::GasError;
use crate::mesh::Mesh;

/// A side of the box: axis (0, 1, 2) and whether it is the high one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Side {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// The `+` side.
    pub high: bool,
}

impl Side {
    /// All six, in the order -x, +x, -y, +y, -z, +z.
    pub const ALL: [Side; 6] = [
        Side {
            axis: 0,
            high: false,
        },
        Side {
            axis: 0,
            high: true,
        },
        Side {
            axis: 1,
            high: false,
        },
        Side {
            axis: 1,
            high: true,
        },
        Side {
            axis: 2,
            high: false,
        },
        Side {
            axis: 2,
            high: true,
        },
    ];
    /// Position in [`Side::ALL`].
    pub fn index(&self) -> usize {
        2 * self.axis + usize::from(self.high)
    }
    /// `-x`, `+y`, ...
    pub fn name(&self) -> &'static str {
        ["-x", "+x", "-y", "+y", "-z", "+z"][self.index()]
    }
    /// The two other axes, in increasing order: the face order of an inlet
    /// profile is the first of them fastest.
    pub fn others(&self) -> (usize, usize) {
        match self.axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        }
    }
}

/// The condition on one side.
#[derive(Debug, Clone, PartialEq)]
pub enum Boundary {
    /// No slip; the wall may move in its own plane (the lid of a cavity).
    Wall {
        /// Wall velocity (m/s); its normal component must be zero.
        velocity: Vector3<f64>,
    },
    /// Free slip (symmetry): zero normal velocity and zero shear.
    Slip,
    /// Periodic with the opposite side (which must be periodic too).
    Periodic,
    /// Prescribed superficial normal velocity into the domain per boundary
    /// face (m/s; the face's gas velocity is it over the eps of the cell it
    /// opens on),
    /// the first other axis fastest ([`Side::others`]); zero tangential
    /// velocity. Scalars enter at the values given in the scalar.
    Inlet {
        /// Normal speed into the domain per face (m/s).
        velocity: Vec<f64>,
    },
    /// Fixed pressure, zero-gradient velocity and scalars.
    Outlet {
        /// Pressure (Pa).
        pressure: f64,
    },
}

impl Boundary {
    /// A still no-slip wall.
    pub fn wall() -> Self {
        Boundary::Wall {
            velocity: Vector3::zeros(),
        }
    }

    /// An inlet whose speed at each face centre is `profile(point)`.
    pub fn inlet_profile(mesh: &Mesh, side: Side, profile: impl Fn(&Vector3<f64>) -> f64) -> Self {
        let (b, c) = side.others();
        let n = mesh.n();
        let h = mesh.h();
        let mut v = Vec::with_capacity(n[b] * n[c]);
        for jc in 0..n[c] {
            for jb in 0..n[b] {
                let mut p = mesh.lo();
                if side.high {
                    p[side.axis] = mesh.hi()[side.axis];
                }
                p[b] += (jb as f64 + 0.5) * h[b];
                p[c] += (jc as f64 + 0.5) * h[c];
                v.push(profile(&p));
            }
        }
        Boundary::Inlet { velocity: v }
    }

    /// A uniform inlet.
    pub fn inlet_uniform(mesh: &Mesh, side: Side, speed: f64) -> Self {
        Self::inlet_profile(mesh, side, |_| speed)
    }
}

/// Check the six conditions against the mesh.
pub(crate) fn validate(mesh: &Mesh, bc: &[Boundary; 6]) -> Result<(), GasError> {
    let n = mesh.n();
    for s in Side::ALL {
        let other = Side {
            axis: s.axis,
            high: !s.high,
        };
        let b = &bc[s.index()];
        match b {
            Boundary::Periodic => {
                if bc[other.index()] != Boundary::Periodic {
                    return Err(GasError::Boundary {
                        side: s.name(),
                        why: format!("periodic, but {} is not", other.name()),
                    });
                }
            }
            Boundary::Inlet { velocity } => {
                let (p, q) = s.others();
                if velocity.len() != n[p] * n[q] {
                    return Err(GasError::Boundary {
                        side: s.name(),
                        why: format!(
                            "inlet profile has {} values for {} faces",
                            velocity.len(),
                            n[p] * n[q]
                        ),
                    });
                }
                if let Some(k) = velocity.iter().position(|v| !v.is_finite()) {
                    return Err(GasError::Boundary {
                        side: s.name(),
                        why: format!("inlet speed at face {k} is not finite"),
                    });
                }
                // No inflow into a blocked cell.
                for jq in 0..n[q] {
                    for jp in 0..n[p] {
                        let v = velocity[jp + n[p] * jq];
                        if v == 0.0 {
                            continue;
                        }
                        let mut x = [0isize; 3];
                        x[s.axis] = if s.high { n[s.axis] as isize - 1 } else { 0 };
                        x[p] = jp as isize;
                        x[q] = jq as isize;
                        if mesh.is_solid(mesh.idx(x[0], x[1], x[2])) {
                            return Err(GasError::Boundary {
                                side: s.name(),
                                why: format!(
                                    "inlet face {} (speed {v}) opens on a blocked cell",
                                    jp + n[p] * jq
                                ),
                            });
                        }
                    }
                }
            }
            Boundary::Wall { velocity } => {
                if velocity[s.axis] != 0.0 || !velocity.iter().all(|v| v.is_finite()) {
                    return Err(GasError::Boundary {
                        side: s.name(),
                        why: format!("wall velocity {velocity:?} must be finite and tangential"),
                    });
                }
            }
            Boundary::Outlet { pressure } => {
                if !pressure.is_finite() {
                    return Err(GasError::Boundary {
                        side: s.name(),
                        why: "outlet pressure is not finite".into(),
                    });
                }
            }
            Boundary::Slip => {}
        }
    }
    Ok(())
}
