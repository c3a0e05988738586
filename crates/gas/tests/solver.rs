//! Bad input, hard cases and invariants of the gas solver.

use granflow_gas::*;
use nalgebra::Vector3;
use proptest::prelude::*;

fn column(n: [usize; 3]) -> (Mesh, [Boundary; 6]) {
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.06, 0.06, 0.18), n).unwrap();
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::inlet_uniform(
            &mesh,
            Side {
                axis: 2,
                high: false,
            },
            1.0,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    (mesh, bc)
}

fn cfg(dt: f64) -> GasConfig {
    GasConfig {
        pressure_tolerance: 1e-12,
        divergence_tolerance: 1e-12,
        pressure_relaxation: 1.0,
        pressure_coarsening: granflow_gas::Coarsening::Blocks,
        ..GasConfig::air_75c(dt)
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    assert!(matches!(
        Mesh::new(Vector3::zeros(), Vector3::repeat(1.0), [0, 4, 4]),
        Err(GasError::InvalidParameter { .. })
    ));
    assert!(Mesh::new(Vector3::zeros(), Vector3::new(1.0, -1.0, 1.0), [4, 4, 4]).is_err());
    let (mesh, bc) = column([6, 6, 18]);
    let mut c = cfg(1e-4);
    c.viscosity = -1e-5;
    assert!(matches!(
        Gas::new(mesh.clone(), bc.clone(), c),
        Err(GasError::InvalidParameter {
            name: "viscosity",
            ..
        })
    ));
    // The smoother diverges from an over-relaxation of 2 on, and does
    // nothing at 0.
    for omega in [0.0, 2.0, f64::NAN] {
        let mut c = cfg(1e-4);
        c.pressure_relaxation = omega;
        assert!(matches!(
            Gas::new(mesh.clone(), bc.clone(), c),
            Err(GasError::InvalidParameter {
                name: "pressure_relaxation",
                ..
            })
        ));
    }
    let mut c = cfg(1e-4);
    c.density = 0.0;
    assert!(Gas::new(mesh.clone(), bc.clone(), c).is_err());
    // An inlet profile of the wrong size, an unpaired periodic side, a wall
    // moving through itself.
    let mut b = bc.clone();
    b[4] = Boundary::Inlet {
        velocity: vec![1.0; 5],
    };
    assert!(matches!(
        Gas::new(mesh.clone(), b, cfg(1e-4)),
        Err(GasError::Boundary { side: "-z", .. })
    ));
    let mut b = bc.clone();
    b[0] = Boundary::Periodic;
    assert!(matches!(
        Gas::new(mesh.clone(), b, cfg(1e-4)),
        Err(GasError::Boundary { side: "-x", .. })
    ));
    let mut b = bc.clone();
    b[0] = Boundary::Wall {
        velocity: Vector3::new(1.0, 0.0, 0.0),
    };
    assert!(Gas::new(mesh.clone(), b, cfg(1e-4)).is_err());
    // An inlet onto a blocked cell.
    let mut blocked = mesh.clone();
    blocked.block(|p| p.z < 0.01 && p.x < 0.01 && p.y < 0.01);
    assert!(matches!(
        Gas::new(blocked, bc.clone(), cfg(1e-4)),
        Err(GasError::Boundary { .. })
    ));
    // A step beyond the CFL limit is refused before it is taken.
    let mut gas = Gas::new(mesh.clone(), bc.clone(), cfg(0.1)).unwrap();
    assert!(matches!(
        gas.step(),
        Err(GasError::TimeStep {
            why: "CFL number",
            ..
        })
    ));
    assert_eq!(gas.steps(), 0);
    // eps outside (0, 1].
    let mut gas = Gas::new(mesh, bc, cfg(1e-4)).unwrap();
    let mut e = gas.eps().to_vec();
    let c0 = gas.cells()[0];
    e[c0] = 0.0;
    assert!(gas.set_eps(&e).is_err());
    assert!(
        gas.add_jet(&Vector3::new(1.0, 1.0, 1.0), 0.0, 1e-3, Vector3::z())
            .is_err()
    );
}

/// Sum of the inflow minus the outflow of volume (eps u A) through the
/// column's bottom and top.
fn net_outflow(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let h = m.h();
    let e = gas.eps();
    let mut s = 0.0;
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let top = m.idx(i, j, n[2] as isize - 1);
            let bottom = m.idx(i, j, 0);
            s += (e[top] * gas.u[2][m.idx(i, j, n[2] as isize)] - e[bottom] * gas.u[2][bottom])
                * h.x
                * h.y;
        }
    }
    s
}

#[test]
fn eps_jump_from_1_to_04_between_neighbours() {
    // A bed with a sharp top (eps 0.4 below z = 0.09, 1 above), Ergun-like
    // drag, driven through: stable, mass conserving, and the interstitial
    // speed in the bed is the superficial one over eps.
    let (mesh, bc) = column([6, 6, 18]);
    let dt = 2e-4;
    let mut gas = Gas::new(mesh, bc, cfg(dt)).unwrap();
    let cells = gas.cells().to_vec();
    let mut e = gas.eps().to_vec();
    for &c in &cells {
        if gas.mesh().centre(gas.mesh().coords(c)).z < 0.09 {
            e[c] = 0.4;
            gas.drag[c] = 1600.0;
        }
    }
    gas.set_eps(&e).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..500 {
        worst = worst.max(gas.step().unwrap().continuity_residual);
    }
    assert!(worst < 1e-9, "continuity residual {worst}");
    let m = gas.mesh();
    let mid = m.idx(3, 3, 4);
    let w = 0.5 * (gas.u[2][mid] + gas.u[2][mid + m.stride()[2]]);
    // The plug flow of 1 m/s superficial: 2.5 m/s interstitial in the bed,
    // within 1 % (the side walls' boundary layers are thin at this drag).
    assert!((w / 2.5 - 1.0).abs() < 1e-2, "interstitial {w}");
    assert!(
        net_outflow(&gas).abs() < 1e-12,
        "outflow {}",
        net_outflow(&gas)
    );
}

#[test]
fn cell_at_the_lower_eps_clamp_with_stiff_drag_is_stable() {
    // eps = 0.01 in one cell with the drag of a packed cell at that
    // fraction (1e6 kg/m3/s, dt K = 200 rho eps): the implicit drag keeps
    // the step stable at the CFD step of the paper.
    let (mesh, bc) = column([6, 6, 18]);
    let mut gas = Gas::new(mesh, bc, cfg(2e-4)).unwrap();
    let c = gas.mesh().idx(2, 2, 4);
    let mut e = gas.eps().to_vec();
    e[c] = 0.01;
    gas.set_eps(&e).unwrap();
    gas.drag[c] = 1e6;
    for _ in 0..300 {
        gas.step().unwrap();
    }
    let v = gas.cell_velocity(c).norm();
    assert!(v.is_finite() && v < 1.0, "speed in the clamped cell {v}");
}

#[test]
fn jet_at_11_m_s_into_a_dense_bed_at_the_paper_step() {
    // Cells of 9 mm (3 particle diameters), dt = 2e-4 s: the central 2 x 2
    // faces of the base blow 11 m/s (superficial) into a bed of eps 0.4 (27.5
    // m/s interstitial, CFL 0.6 rising to 0.95 as the jet spreads: the step
    // splits in two where it must), the rest 0.5 m/s.
    let (w, h) = (0.108, 0.009);
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(w, w, 2.0 * w), [12, 12, 24]).unwrap();
    let side = Side {
        axis: 2,
        high: false,
    };
    let jet = |p: &Vector3<f64>| {
        if (p.x - 0.5 * w).abs() < h && (p.y - 0.5 * w).abs() < h {
            11.0
        } else {
            0.5
        }
    };
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::inlet_profile(&mesh, side, jet),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let mut c = cfg(2e-4);
    c.pressure_tolerance = 1e-11;
    c.max_substeps = 4;
    let mut gas = Gas::new(mesh, bc, c).unwrap();
    let cells = gas.cells().to_vec();
    let mut e = gas.eps().to_vec();
    for &k in &cells {
        if gas.mesh().centre(gas.mesh().coords(k)).z < 0.1 {
            e[k] = 0.4;
            gas.drag[k] = 1600.0;
        }
    }
    gas.set_eps(&e).unwrap();
    let mut worst = 0.0f64;
    let mut split = 0;
    for _ in 0..200 {
        let r = gas.step().unwrap();
        worst = worst.max(r.continuity_residual);
        assert!(r.cfl < 0.8, "cfl {}", r.cfl);
        split += usize::from(r.substeps > 1);
    }
    assert!(split > 0, "the jet needs sub-steps at 2e-4 s");
    assert!(worst < 1e-7, "continuity {worst}");
    // A checked step (no sub-steps) refuses instead of blowing up.
    let mut c1 = *gas.config();
    c1.max_substeps = 1;
    let mut strict = Gas::new(gas.mesh().clone(), gas.boundaries().clone(), c1).unwrap();
    strict.u = gas.u.clone();
    strict.set_eps(gas.eps()).unwrap();
    if gas.stability_numbers(2e-4).0 > 0.8 {
        assert!(matches!(strict.step(), Err(GasError::TimeStep { .. })));
    }
    // All that enters leaves, to round-off.
    let inflow = (4.0 * 11.0 + 140.0 * 0.5) * h * h;
    let out = net_outflow(&gas) + inflow;
    assert!((out / inflow - 1.0).abs() < 1e-9, "out {out} in {inflow}");
}

#[test]
fn a_jet_smaller_than_a_cell_is_a_volume_source() {
    // 7 m3/h (the paper's nozzle) spread over the cells within 1.5 cells of
    // the nozzle tip: what the jet brings leaves through the outlet.
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(0.096, 0.096, 0.192),
        [16, 16, 32],
    )
    .unwrap();
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let mut gas = Gas::new(mesh, bc, cfg(5e-5)).unwrap();
    let q = 7.0 / 3600.0;
    let n = gas
        .add_jet(
            &Vector3::new(0.048, 0.048, 0.03),
            0.009,
            q,
            Vector3::new(0.0, 0.0, 30.0),
        )
        .unwrap();
    assert!(n > 1);
    for _ in 0..100 {
        gas.step().unwrap();
    }
    let out = net_outflow(&gas);
    assert!((out / q - 1.0).abs() < 1e-9, "out {out} jet {q}");
}

#[test]
fn all_outflow_through_one_open_face() {
    // The top is a wall except one face: a pressure outlet on a separate
    // side is modelled by blocking all but one cell of the top layer.
    let (mut mesh, bc) = column([6, 6, 18]);
    mesh.block(|p| p.z > 0.17 && !(p.x > 0.02 && p.x < 0.03 && p.y > 0.02 && p.y < 0.03));
    assert_eq!(mesh.cells() - mesh.open_cells(), 35);
    let mut gas = Gas::new(mesh, bc, cfg(2e-5)).unwrap();
    for _ in 0..200 {
        gas.step().unwrap();
    }
    let m = gas.mesh();
    let n = m.n();
    let out = gas.u[2][m.idx(2, 2, n[2] as isize)];
    // 36 faces' worth of 1 m/s through one face, to round-off.
    assert!((out / 36.0 - 1.0).abs() < 1e-9, "outlet speed {out}");
    assert!(gas.check_time_step().is_ok());
}

#[test]
fn a_mesh_of_150k_cells_steps() {
    let (mesh, bc) = column([40, 40, 96]);
    let mut gas = Gas::new(mesh, bc, cfg(5e-5)).unwrap();
    gas.pressure_solver_mut().tolerance = 1e-8;
    let r = gas.run(2).unwrap();
    assert!(r.continuity_residual < 1e-6, "{r:?}");
    assert_eq!(gas.cells().len(), 153_600);
}

#[test]
fn results_are_bit_identical_on_1_and_2_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mesh, bc) = column([8, 8, 24]);
            let mut gas = Gas::new(mesh, bc, cfg(1e-4)).unwrap();
            gas.add_scalar("T", 300.0, 2e-5, 350.0);
            gas.run(50).unwrap();
            (gas.u.clone(), gas.p.clone(), gas.scalars[0].values.clone())
        })
    };
    let (a, b) = (run(1), run(2));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for k in 0..3 {
        assert_eq!(bits(&a.0[k]), bits(&b.0[k]));
    }
    assert_eq!(bits(&a.1), bits(&b.1));
    assert_eq!(bits(&a.2), bits(&b.2));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Any gas fraction field in [0.35, 1] changing to any other in one
    /// step: the continuity equation holds to the solver's tolerance, and a
    /// uniform scalar stays uniform.
    #[test]
    fn continuity_holds_for_any_eps_change(
        e0v in proptest::collection::vec(0.35f64..1.0, 432),
        dv in proptest::collection::vec(-0.005f64..0.005, 432),
    ) {
        let (mesh, bc) = column([6, 6, 12]);
        let mut gas = Gas::new(mesh, bc, cfg(1e-4)).unwrap();
        let k = gas.add_scalar("tracer", 1.0, 0.0, 1.0);
        let cells = gas.cells().to_vec();
        prop_assert_eq!(cells.len(), e0v.len());
        let mut e0 = gas.eps().to_vec();
        let mut e1 = e0.clone();
        for (i, &c) in cells.iter().enumerate() {
            e0[c] = e0v[i];
            e1[c] = (e0v[i] + dv[i]).clamp(0.35, 1.0);
        }
        gas.set_eps(&e0).unwrap();
        gas.set_eps_next(&e1).unwrap();
        let r = gas.step().unwrap();
        // d(eps)/dt up to 50 1/s: 1e-8 1/s is 2e-10 of it.
        prop_assert!(r.continuity_residual < 1e-8, "{}", r.continuity_residual);
        let dev = cells.iter().map(|&c| (gas.scalars[k].values[c] - 1.0).abs()).fold(0.0, f64::max);
        prop_assert!(dev < 1e-9, "{}", dev);
    }

    /// The multigrid and Jacobi preconditioners solve the same system to the
    /// same answer (the operator with random conductances, a Dirichlet cell).
    #[test]
    fn multigrid_and_jacobi_agree(
        g in proptest::collection::vec(0.1f64..1.1, 3 * 210),
        b in proptest::collection::vec(-0.5f64..0.5, 210),
    ) {
        let n = [7usize, 6, 5];
        let len = n[0] * n[1] * n[2];
        prop_assert_eq!(len, 210);
        let mut lv = pressure::Level::new(n, [false, true, false]);
        for a in 0..3 {
            for c in 0..len {
                lv.g[a][c] = g[a * len + c];
            }
        }
        // No link leaves the box on the non-periodic axes.
        for c in 0..len {
            if c % n[0] == n[0] - 1 { lv.g[0][c] = 0.0; }
            if c / (n[0] * n[1]) == n[2] - 1 { lv.g[2][c] = 0.0; }
        }
        lv.g_bc[0] = 1.0;
        lv.finish();
        let mut s = PressureSolver::new(lv);
        s.tolerance = 1e-13;
        let mut xm = vec![0.0; len];
        s.solve(&b, &mut xm);
        s.preconditioner = Preconditioner::Jacobi;
        let mut xj = vec![0.0; len];
        s.solve(&b, &mut xj);
        let d = xm.iter().zip(&xj).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        let scale = xm.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        prop_assert!(d < 1e-9 * scale, "{} of {}", d, scale);
        // With the whole operator factored (one level, solved exactly), the
        // preconditioner is the inverse: CG stops after one iteration (two
        // allowed for round-off) at the same answer.
        s.preconditioner = Preconditioner::Multigrid;
        s.direct_cells = len;
        s.rebuild_hierarchy();
        prop_assert_eq!(s.depth(), 1);
        let mut xd = vec![0.0; len];
        let r = s.solve(&b, &mut xd);
        prop_assert!(r.converged && r.iterations <= 2, "{:?}", r);
        let d = xm.iter().zip(&xd).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        prop_assert!(d < 1e-9 * scale, "{} of {}", d, scale);
    }
}

/// The scalar budget closes to round-off: the content `sum eps phi V`
/// changes by exactly what came through the sides, the sources and the
/// jets, on a column with a blocked block, a jet carrying its own value,
/// a changing eps, diffusion and an inlet value (every face kind). This
/// is the conservation law the heat and vapour balances of a granulator
/// stand on.
#[test]
fn scalar_budget_closes_to_round_off() {
    let (mut mesh, bc) = column([6, 6, 18]);
    mesh.block(|x| x.z > 0.08 && x.z < 0.1 && x.x < 0.03);
    let mut gas = Gas::new(mesh, bc, cfg(1e-4)).unwrap();
    gas.add_jet(
        &Vector3::new(0.045, 0.03, 0.05),
        0.01,
        2e-4,
        Vector3::new(0.0, 0.0, 5.0),
    )
    .unwrap();
    let k = gas.add_scalar("Y", 0.01, 3e-5, 0.005);
    gas.scalars[k].volume_value = Some(0.02);
    let cells = gas.cells().to_vec();
    for (n, &c) in cells.iter().enumerate() {
        gas.scalars[k].source[c] = 1e-3 * ((n % 7) as f64 - 2.0);
    }
    let mut e = gas.eps().to_vec();
    for (n, &c) in cells.iter().enumerate() {
        e[c] = 0.6 + 0.3 * ((n * 37 % 11) as f64 / 11.0);
    }
    gas.set_eps(&e).unwrap();
    let c0 = gas.scalar_content(k);
    for step in 0..40 {
        for (n, &c) in cells.iter().enumerate() {
            e[c] = (e[c] + 0.002 * (((n + step) % 5) as f64 - 2.0)).clamp(0.4, 1.0);
        }
        gas.set_eps_next(&e).unwrap();
        gas.step().unwrap();
    }
    let b = gas.scalars[k].budget;
    let change = gas.scalar_content(k) - c0;
    let flows = b.boundary + b.source + b.volume;
    // Each term is ~1e-6 phi m3; sums of ~650 cells over 40 steps in f64
    // round at ~1e-13 of the largest term.
    let scale = b.boundary.abs() + b.source.abs() + b.volume.abs();
    assert!(b.boundary.abs() > 0.0 && b.volume > 0.0, "{b:?}");
    assert!(
        (change - flows).abs() < 1e-11 * scale,
        "{change} vs {flows} ({b:?})"
    );
}

#[test]
fn a_field_that_speeds_up_within_a_step_is_split_finer_not_stopped() {
    // A periodic box of uniform gas at 60 m/s along x, pushed by a uniform
    // body force of 3e5 m/s2: at 2e-4 s and 1 cm cells the CFL number is
    // 1.2, so the step is split in two. The second half starts at 90 m/s,
    // CFL 0.9 over its 1e-4 s, above the limit of 0.8: the step used to
    // stop there. It is now finished in two quarter steps (CFL 0.45 and
    // 0.525). The field stays uniform, so it gains exactly a dt (Newton's
    // law for the gas): 120 m/s at the end, to round-off.
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(0.08, 0.04, 0.04), [8, 4, 4]).unwrap();
    let bc = std::array::from_fn(|_| Boundary::Periodic);
    let mut c = cfg(2e-4);
    c.max_substeps = 8;
    let mut gas = Gas::new(mesh, bc, c).unwrap();
    let (u0, a) = (60.0, 3e5);
    gas.u[0].iter_mut().for_each(|u| *u = u0);
    gas.body_force[0]
        .iter_mut()
        .for_each(|f| *f = c.density * a);
    let r = gas.step().unwrap();
    assert_eq!(r.substeps, 3, "two halves, the second split in two");
    assert!(r.cfl <= 0.8, "cfl {}", r.cfl);
    let expected = u0 + a * 2e-4;
    for &cell in gas.cells() {
        let u = gas.cell_velocity(cell);
        // Round-off of a few additions of order 100 m/s.
        assert!((u.x - expected).abs() < 1e-9 * expected, "u {u}");
        assert!(u.y.abs() < 1e-9 && u.z.abs() < 1e-9, "u {u}");
    }
    // With no room for the extra parts (one taken and two more, over a cap
    // of 2) the step refuses, as before.
    let mut strict = Gas::new(
        gas.mesh().clone(),
        gas.boundaries().clone(),
        GasConfig {
            max_substeps: 2,
            ..*gas.config()
        },
    )
    .unwrap();
    strict.u[0].iter_mut().for_each(|u| *u = u0);
    strict.body_force[0]
        .iter_mut()
        .for_each(|f| *f = c.density * a);
    assert!(matches!(
        strict.step(),
        Err(GasError::TimeStep { value, .. }) if value == 3.0
    ));
}
