//! The connected coarsening of the pressure multigrid
//! ([`Coarsening::Connected`]): a symmetric positive definite
//! preconditioner on any operator (so the conjugate gradients stay
//! correct), whose solves meet the tolerance by the operator's own
//! residual, that keeps a thin wall's two sides apart (fewer iterations
//! than the blocks' levels where a wall splits the box) and that gives the
//! same bits on any thread count.

use granflow_gas::pressure::Level;
use granflow_gas::{Coarsening, PressureSolver};
use proptest::prelude::*;

/// A xorshift stream in [0, 1).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A level of `n` cells with random links, a share `closed` of them
/// closed (zero: the walls that split blocks), blocked cells, and with
/// `dirichlet` a fixed pressure on every cell (weak on most: each part the
/// closed links cut off is then definite), or none.
fn random_level(
    n: [usize; 3],
    periodic: [bool; 3],
    closed: f64,
    dirichlet: bool,
    seed: u64,
) -> Level {
    let mut next = stream(seed);
    let mut lv = Level::new(n, periodic);
    let len = n[0] * n[1] * n[2];
    for c in 0..len {
        let x = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
        for a in 0..3 {
            let has_up = x[a] + 1 < n[a] || (periodic[a] && n[a] > 1);
            lv.g[a][c] = if has_up && next() >= closed {
                0.1 + next()
            } else {
                0.0
            };
        }
        lv.g_bc[c] = match (dirichlet, next() < 0.1) {
            (false, _) => 0.0,
            (true, true) => next(),
            (true, false) => 1e-3 * (1.0 + next()),
        };
        lv.active[c] = next() > 0.1;
    }
    lv.finish();
    lv
}

/// A right-hand side on the active cells, zero elsewhere.
fn rhs(lv: &Level, seed: u64) -> Vec<f64> {
    let mut next = stream(seed);
    lv.active
        .iter()
        .map(|&a| if a { next() - 0.5 } else { 0.0 })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn solver(lv: Level, coarsening: Coarsening, direct: usize) -> PressureSolver {
    let mut s = PressureSolver::new(lv);
    s.coarsening = coarsening;
    s.direct_cells = direct;
    s.rebuild_hierarchy();
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// On random operators (closed links splitting blocks, blocked cells,
    /// periodic axes, with and without fixed pressures, coarsest levels
    /// factored or swept), the preconditioner is symmetric,
    /// `r1 . M r2 = r2 . M r1` to 1e-10 of the terms' size (the two sides
    /// sum the same products in another order), and positive on the
    /// active cells, `r . M r > 0`. With fixed pressures the solve meets
    /// its tolerance by the residual `b - A x` computed here.
    #[test]
    fn connected_is_a_symmetric_definite_preconditioner(
        n0 in 1usize..9, n1 in 1usize..9, n2 in 2usize..12,
        periodic in proptest::array::uniform3(any::<bool>()),
        closed in 0.0f64..0.5,
        dirichlet: bool,
        direct in prop_oneof![Just(1usize), Just(8), Just(64)],
        seed in any::<u64>(),
    ) {
        let n = [n0, n1, n2];
        let lv = random_level(n, periodic, closed, dirichlet, seed);
        let len = lv.n.iter().product::<usize>();
        let active = lv.active.clone();
        let (r1, r2) = (rhs(&lv, seed ^ 1), rhs(&lv, seed ^ 2));
        let mut s = solver(lv.clone(), Coarsening::Connected, direct);
        let (mut z1, mut z2) = (vec![0.0; len], vec![0.0; len]);
        s.apply_preconditioner(&r1, &mut z1);
        s.apply_preconditioner(&r2, &mut z2);
        let (a, b) = (dot(&r1, &z2), dot(&r2, &z1));
        let size: f64 = r1.iter().zip(&z2).map(|(x, y)| (x * y).abs()).sum::<f64>()
            + r2.iter().zip(&z1).map(|(x, y)| (x * y).abs()).sum::<f64>();
        prop_assert!((a - b).abs() <= 1e-10 * size.max(1e-300), "{} against {}", a, b);
        if active.iter().any(|&x| x) {
            prop_assert!(dot(&r1, &z1) > 0.0, "r . M r = {}", dot(&r1, &z1));
        }
        if dirichlet {
            s.tolerance = 1e-10;
            let mut x = vec![0.0; len];
            let report = s.solve(&r1, &mut x);
            prop_assert!(report.converged, "{:?}", report);
            // The residual by the operator itself, on the active cells.
            let mut ax = vec![0.0; len];
            lv.apply(&x, &mut ax);
            let res: f64 = (0..len).filter(|&c| active[c]).map(|c| (r1[c] - ax[c]).powi(2)).sum::<f64>().sqrt();
            let norm = (0..len).filter(|&c| active[c]).map(|c| r1[c] * r1[c]).sum::<f64>().sqrt();
            // The solver's own test is 1e-10 of the same norm; 1e-9 leaves
            // room for the rounding of the two sums.
            prop_assert!(res <= 1e-9 * norm.max(1e-300), "{} of {}", res, norm);
        }
    }
}

/// A box of 16 x 16 x 32 cells split by a thin wall (the x-links between
/// cells 8 and 9 closed) from the bottom up to two cells below the top,
/// where a fixed pressure sits: the two halves meet only over the wall.
/// The blocks' coarse cells straddle the wall (it runs through the blocks
/// of cells 8 and 9), the connected ones do not. Both solves reach the tolerance at
/// the same answer (1e-7 of its size: both stop at 1e-10 of the
/// right-hand side, on an operator whose condition number is about 1e3),
/// the connected one in fewer iterations.
#[test]
fn a_thin_wall_takes_fewer_iterations_connected() {
    let n = [16usize, 16, 32];
    let len = n[0] * n[1] * n[2];
    let mut lv = Level::new(n, [false; 3]);
    for c in 0..len {
        let x = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
        for a in 0..3 {
            let has_up = x[a] + 1 < n[a];
            let wall = a == 0 && x[0] == 8 && x[2] + 2 < n[2];
            lv.g[a][c] = if has_up && !wall { 1.0 } else { 0.0 };
        }
        if x[2] == n[2] - 1 {
            lv.g_bc[c] = 2.0;
        }
    }
    lv.finish();
    // A source on one side, a sink on the other: the pressure differs
    // across the wall.
    let b: Vec<f64> = (0..len)
        .map(|c| {
            let (i, k) = (c % n[0], c / (n[0] * n[1]));
            if k < 8 {
                if i <= 8 { 1.0 } else { -1.0 }
            } else {
                0.0
            }
        })
        .collect();
    let solve = |coarsening| {
        let mut s = solver(lv.clone(), coarsening, 64);
        s.tolerance = 1e-10;
        let mut x = vec![0.0; len];
        let r = s.solve(&b, &mut x);
        assert!(r.converged, "{coarsening:?}: {r:?}");
        (r.iterations, x)
    };
    let (blocks, xb) = solve(Coarsening::Blocks);
    let (connected, xc) = solve(Coarsening::Connected);
    assert!(
        connected < blocks,
        "connected {connected} against blocks {blocks}"
    );
    let scale = xb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d = xb
        .iter()
        .zip(&xc)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-7 * scale, "{d} of {scale}");
}

/// The same solve on 1 and 2 threads gives the same bits, on a mesh large
/// enough that every kind of pass runs in parallel jobs (38,400 cells;
/// the first aggregated level's colours large enough for two jobs of a
/// sweep, checked).
#[test]
fn connected_is_bit_identical_on_1_and_2_threads() {
    let lv = random_level([32, 30, 40], [false, true, false], 0.2, true, 42);
    // Two jobs of at least 1,024 unknowns a colour need 4,096 unknowns.
    let first = solver(lv.clone(), Coarsening::Connected, 64).level_cells()[1];
    assert!(first >= 4096, "the first aggregated level has {first}");
    let b = rhs(&lv, 7);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = solver(lv.clone(), Coarsening::Connected, 64);
            let mut x = vec![0.0; b.len()];
            let r = s.solve(&b, &mut x);
            (
                r.iterations,
                x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            )
        })
    };
    assert_eq!(run(1), run(2));
}

/// A level whose aggregates cannot merge (every link closed, 2,048 cells:
/// more than the dense factor takes) keeps one aggregated level solved by
/// sweeps: still symmetric, and its solve still meets the tolerance.
#[test]
fn a_level_that_cannot_merge_is_swept() {
    let lv = random_level([16, 16, 8], [false; 3], 1.0, true, 3);
    let len = 16 * 16 * 8;
    let mut s = solver(lv.clone(), Coarsening::Connected, 64);
    assert_eq!(s.depth(), 2, "{:?}", s.level_cells());
    assert_eq!(s.direct_size(), None);
    let (r1, r2) = (rhs(&lv, 1), rhs(&lv, 2));
    let (mut z1, mut z2) = (vec![0.0; len], vec![0.0; len]);
    s.apply_preconditioner(&r1, &mut z1);
    s.apply_preconditioner(&r2, &mut z2);
    let (a, b) = (dot(&r1, &z2), dot(&r2, &z1));
    assert!(
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
        "{a} against {b}"
    );
    let mut x = vec![0.0; len];
    assert!(s.solve(&r1, &mut x).converged);
}
