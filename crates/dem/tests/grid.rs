//! The cell grid's pair search against the definition: every pair closer
//! than `r_i + r_j + skin`, by a loop over all pairs.

use granflow_dem::grid::CellGrid;
use nalgebra::Vector3;
use proptest::prelude::*;

fn brute(x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let reach = r[i] + r[j] + skin;
            if (x[i] - x[j]).norm_squared() < reach * reach {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

proptest! {
    /// Random spheres in a box, some outside it (clamped into the edge
    /// cells), of radii up to the cell size; the cap on cells coarsens the
    /// grid in some cases. The list is the brute-force one, in order.
    #[test]
    fn pairs_are_every_pair_within_reach(
        pts in prop::collection::vec((-0.012..0.012f64, -0.012..0.012f64, -0.03..0.03f64, 0.0005..0.0015f64), 1..300),
        skin in 0.0..0.001f64,
        max_cells in prop::sample::select(vec![8usize, 1000, 100_000]),
    ) {
        let x: Vec<Vector3<f64>> = pts.iter().map(|p| Vector3::new(p.0, p.1, p.2)).collect();
        let r: Vec<f64> = pts.iter().map(|p| p.3).collect();
        let lo = Vector3::new(-0.01, -0.01, -0.025);
        let hi = Vector3::new(0.01, 0.01, 0.025);
        let mut grid = CellGrid::new(lo, hi, 2.0 * 0.0015 + skin, max_cells);
        let got = grid.pairs(&x, &r, skin);
        prop_assert_eq!(&got, &brute(&x, &r, skin));
        // Reused: the same answer again.
        prop_assert_eq!(grid.pairs(&x, &r, skin), got);
    }
}
