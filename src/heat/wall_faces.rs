//! The gas cells that touch a wall, for the heat the walls exchange with
//! the gas.

use granflow_gas::Gas;

/// The open cells next to a wall and the wall area of each (m2): faces to
/// a blocked cell, faces closed by a thin wall, and the mesh's sides that
/// are walls.
pub(super) fn wall_faces(gas: &Gas) -> Vec<(u32, f64)> {
    use granflow_gas::{Boundary, Side};
    let m = gas.mesh();
    let (n, s, h) = (m.n(), m.stride(), m.h());
    let area = [h.y * h.z, h.x * h.z, h.x * h.y];
    let wall_side = |axis: usize, high: bool| {
        matches!(
            gas.boundaries()[Side { axis, high }.index()],
            Boundary::Wall { .. } | Boundary::Slip
        )
    };
    let mut out = Vec::new();
    for &c in gas.cells() {
        if m.is_solid(c) {
            continue;
        }
        let x = m.coords(c);
        let mut a = 0.0;
        for ax in 0..3 {
            for high in [false, true] {
                let (nb, face) = if high {
                    (c + s[ax], c + s[ax])
                } else {
                    (c - s[ax], c)
                };
                let at_side = if high {
                    x[ax] == n[ax] as isize - 1
                } else {
                    x[ax] == 0
                };
                let wall = if at_side {
                    wall_side(ax, high)
                } else {
                    m.is_solid(nb) || m.is_closed(ax, face)
                };
                if wall {
                    a += area[ax];
                }
            }
        }
        if a > 0.0 {
            out.push((c as u32, a));
        }
    }
    out
}
