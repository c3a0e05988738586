//! Bad input, hard cases and invariants of the coupling.

use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_coupling::*;
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_drag::{DragLaw, DragModel};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, ModelForm, Side};
use granflow_walls::WallSet;
use nalgebra::Vector3;
use proptest::prelude::*;

const R: f64 = 1.5e-3;

fn dem(p: Particles, dt: f64) -> Dem {
    // Overlapping starts allowed: these tests place particles anywhere to
    // count their volume.
    let cfg = DemConfig {
        gravity: Vector3::new(0.0, 0.0, -9.81),
        wall: WallMaterial::Rigid,
        max_initial_overlap: f64::INFINITY,
        ..DemConfig::new(
            dt,
            3e-4,
            Vector3::repeat(-0.01),
            Vector3::new(0.034, 0.034, 0.058),
            granflow_contact::paper::material(),
        )
    };
    Dem::new(
        p,
        WallSet::new(),
        ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap(),
        cfg,
    )
    .unwrap()
}

/// A 4 x 4 x 8 mesh of 6 mm cells (2 diameters), inflow 0.5 m/s.
fn gas(dt: f64) -> Gas {
    let mut c = GasConfig::air_75c(dt);
    c.gravity = Vector3::new(0.0, 0.0, -9.81);
    c.pressure_tolerance = 1e-11;
    c.divergence_tolerance = 1e-12;
    gas_with(c)
}

/// The mesh and boundaries of [`gas`] with the gas configuration `c`.
fn gas_with(c: GasConfig) -> Gas {
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(0.024, 0.024, 0.048),
        [4, 4, 8],
    )
    .unwrap();
    let bc = [
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::inlet_uniform(
            &mesh,
            Side {
                axis: 2,
                high: false,
            },
            0.5,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    Gas::new(mesh, bc, c).unwrap()
}

fn cfg(interval: usize, vf: VoidFraction) -> CouplingConfig {
    CouplingConfig {
        drag: DragModel::new(DragLaw::Gidaspow),
        model: ModelForm::A,
        void_fraction: vf,
        eps_min: 0.35,
        interval,
        drag_update: granflow_coupling::DragUpdate::EveryStep,
        implicit_drag: false,
        coarse_grain: 1.0,
        void_fraction_spread: 1.0,
    }
}

fn one(x: Vector3<f64>) -> Particles {
    let mut p = Particles::new();
    p.push(x, R, 1500.0).unwrap();
    p
}

#[test]
fn bad_input_is_a_typed_error() {
    let x = Vector3::new(0.012, 0.012, 0.02);
    // 100 DEM steps of 2e-6 s are not a gas step of 1e-4 s.
    assert!(matches!(
        Coupling::new(
            dem(one(x), 2e-6),
            gas(1e-4),
            cfg(100, VoidFraction::Divided)
        ),
        Err(CouplingError::InvalidParameter {
            name: "interval",
            ..
        })
    ));
    let mut c = cfg(50, VoidFraction::Divided);
    c.eps_min = 1.5;
    assert!(matches!(
        Coupling::new(dem(one(x), 2e-6), gas(1e-4), c),
        Err(CouplingError::InvalidParameter {
            name: "eps_min",
            ..
        })
    ));
    // A particle outside the gas mesh (inside the DEM domain).
    assert!(matches!(
        Coupling::new(
            dem(one(Vector3::new(0.03, 0.012, 0.02)), 2e-6),
            gas(1e-4),
            cfg(50, VoidFraction::Centre)
        ),
        Err(CouplingError::OutsideMesh { index: 0, .. })
    ));
    assert!(matches!(
        "kernel".parse::<VoidFraction>(),
        Err(CouplingError::UnknownModel { .. })
    ));
    assert_eq!(
        "divided".parse::<VoidFraction>().unwrap(),
        VoidFraction::Divided
    );
    let mut c = cfg(50, VoidFraction::Divided);
    c.model = ModelForm::B;
    assert!(Coupling::new(dem(one(x), 2e-6), gas(1e-4), c).is_err());
}

#[test]
fn a_particle_at_a_cell_corner_is_shared_by_eight_cells() {
    // The corner of four cells in x-y and two in z, at (12, 12, 18) mm.
    let x = Vector3::new(0.012, 0.012, 0.018);
    let vp = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let c = Coupling::new(dem(one(x), 2e-6), gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    let m = c.gas.mesh();
    let vc = m.cell_volume();
    let eps = &c.void_fraction().eps;
    for (i, j, k) in [
        (1, 1, 2),
        (2, 1, 2),
        (1, 2, 2),
        (2, 2, 2),
        (1, 1, 3),
        (2, 1, 3),
        (1, 2, 3),
        (2, 2, 3),
    ] {
        let share = (1.0 - eps[m.idx(i, j, k)]) * vc / vp;
        assert!((share - 0.125).abs() < 1e-12, "cell {i} {j} {k}: {share}");
    }
    // The centre method puts it all in one.
    let c = Coupling::new(dem(one(x), 2e-6), gas(1e-4), cfg(50, VoidFraction::Centre)).unwrap();
    let full = c.void_fraction().eps.iter().filter(|&&e| e < 1.0).count();
    assert_eq!(full, 1);
}

/// A particle at a cell's centre divided over a sphere 4 times its radius
/// (6 mm, a cell): of the rule's 32 sub-volume centres (offsets of 1/4 and
/// 3/4 of the sphere's radius per axis, inside it), the 8 with every
/// offset 1/4 lie in the home cell, the 4 with one offset 3/4 in each of
/// the 6 face neighbours (3/4 r is 4.5 mm, past the cell's 3 mm half
/// width), none in the edge neighbours (two offsets of 3/4 lie outside
/// the sphere): shares of 8/32 and 6 x 4/32, exact counts. The particle's
/// own cell holds a quarter of its volume instead of all of it.
#[test]
fn a_spread_divides_a_particle_over_its_neighbours() {
    let x = Vector3::new(0.009, 0.009, 0.021);
    let vp = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let mut c4 = cfg(50, VoidFraction::Divided);
    c4.void_fraction_spread = 4.0;
    let c = Coupling::new(dem(one(x), 2e-6), gas(1e-4), c4).unwrap();
    let m = c.gas.mesh();
    let vc = m.cell_volume();
    let eps = &c.void_fraction().eps;
    let share = |i: isize, j: isize, k: isize| (1.0 - eps[m.idx(i, j, k)]) * vc / vp;
    assert!((share(1, 1, 3) - 0.25).abs() < 1e-12);
    for (i, j, k) in [
        (0, 1, 3),
        (2, 1, 3),
        (1, 0, 3),
        (1, 2, 3),
        (1, 1, 2),
        (1, 1, 4),
    ] {
        assert!((share(i, j, k) - 0.125).abs() < 1e-12, "cell {i} {j} {k}");
    }
    assert_eq!(eps.iter().filter(|&&e| e < 1.0).count(), 7);
    // At a spread of 1 the whole volume stays in the home cell, and a
    // spread outside [1, 10] is refused by name.
    let c = Coupling::new(dem(one(x), 2e-6), gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    assert_eq!(
        c.void_fraction().eps.iter().filter(|&&e| e < 1.0).count(),
        1
    );
    for bad in [0.5, 11.0, f64::NAN] {
        let mut b = cfg(50, VoidFraction::Divided);
        b.void_fraction_spread = bad;
        assert!(matches!(
            Coupling::new(dem(one(x), 2e-6), gas(1e-4), b),
            Err(CouplingError::InvalidParameter {
                name: "void_fraction_spread",
                ..
            })
        ));
    }
}

#[test]
fn the_clamp_counts_what_it_cannot_represent() {
    // 40 particles in one 6 mm cell (more than it can hold: they overlap,
    // which the DEM is not asked to check here).
    let mut p = Particles::new();
    for k in 0..40 {
        let t = k as f64 / 40.0;
        p.push(
            Vector3::new(
                0.0085 + 0.0005 * (7.0 * t).sin(),
                0.0085 + 0.0005 * (5.0 * t).cos(),
                0.0085 + 0.001 * t,
            ),
            R,
            1500.0,
        )
        .unwrap();
    }
    let c = Coupling::new(dem(p, 2e-6), gas(1e-4), cfg(50, VoidFraction::Centre)).unwrap();
    let f = c.void_fraction();
    let m = c.gas.mesh();
    let vp = 40.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let solid: f64 = m
        .interior_cells()
        .map(|k| (1.0 - f.eps[k]) * m.cell_volume())
        .sum();
    assert!(f.min_eps_unclamped < 0.35);
    assert!(
        (solid + f.clamped_volume - vp).abs() < 1e-15,
        "{solid} + {} vs {vp}",
        f.clamped_volume
    );
}

#[test]
fn a_particle_leaving_the_mesh_is_an_error() {
    let mut p = one(Vector3::new(0.012, 0.012, 0.046));
    p.velocity[0] = Vector3::new(0.0, 0.0, 5.0);
    let mut c = Coupling::new(dem(p, 2e-6), gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    let e = c.run(20).unwrap_err();
    assert!(
        matches!(e, CouplingError::OutsideMesh { index: 0, .. }),
        "{e}"
    );
}

#[test]
fn interval_changed_mid_run_and_an_empty_cell_beside_a_full_one() {
    // A column of touching particles in one cell column (cells 2 diameters:
    // 8 per cell, eps 0.476) beside empty cells; 10 intervals of 50, then of
    // 25 DEM steps: the momentum balance holds in both.
    let mut p = Particles::new();
    for k in 0..16 {
        for j in 0..2 {
            for i in 0..2 {
                p.push(
                    Vector3::new(
                        0.0075 + 0.003 * i as f64,
                        0.0075 + 0.003 * j as f64,
                        0.0015 + 0.003 * k as f64,
                    ),
                    R,
                    1500.0,
                )
                .unwrap();
            }
        }
    }
    let mut c = Coupling::new(dem(p, 2e-6), gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    let check = |r: &IntervalReport| {
        let m = (r.particle_impulse + r.gas_impulse).norm() / r.particle_impulse.norm();
        assert!(m < 1e-12, "mismatch {m}");
    };
    for _ in 0..10 {
        check(&c.step().unwrap());
    }
    c.set_interval(25).unwrap();
    assert!((c.gas.config().dt - 5e-5).abs() < 1e-18);
    for _ in 0..10 {
        check(&c.step().unwrap());
    }
    assert!(c.set_interval(0).is_err());
    let t = c.timing();
    assert!(t.dem_s > 0.0 && t.gas_s > 0.0 && t.coupling_s > 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Any particles anywhere in the mesh: the solids volume of the cells
    /// plus what the clamp counted is the particles' volume, to round-off,
    /// for both methods and any spread of the divided one.
    #[test]
    fn particle_volume_is_conserved(
        at in proptest::collection::vec((0.0..0.024f64, 0.0..0.024f64, 0.0..0.048f64), 1..60),
        centre in proptest::bool::ANY,
        spread in 1.0..5.0f64,
    ) {
        let n = at.len();
        let mut p = Particles::new();
        for &(x, y, z) in &at {
            p.push(Vector3::new(x, y, z), R, 1500.0).unwrap();
        }
        let vf = if centre { VoidFraction::Centre } else { VoidFraction::Divided };
        let mut config = cfg(50, vf);
        if !centre {
            // (divided over a sphere of up to 5 radii: 7.5 mm, past the
            // mesh's walls for particles near them, whose sub-volumes
            // outside go to the home cell)
            config.void_fraction_spread = spread;
        }
        let c = Coupling::new(dem(p, 2e-6), gas(1e-4), config).unwrap();
        let f = c.void_fraction();
        let m = c.gas.mesh();
        let solid: f64 = m.interior_cells().map(|k| (1.0 - f.eps[k]) * m.cell_volume()).sum();
        let vp = n as f64 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
        prop_assert!((solid + f.clamped_volume - vp).abs() < 1e-12 * vp, "{} vs {}", solid + f.clamped_volume, vp);
    }
}

#[test]
fn memory_resorts_inside_an_interval_keep_each_particle_its_gas() {
    // Particles with a re-sort at every pair-list rebuild (a tiny
    // skin rebuilds every step): the run must match the one that never
    // re-sorts, particle by particle (by id), to round-off.
    for update in [DragUpdate::EveryStep, DragUpdate::Frozen] {
        resorts_keep_gas(update);
    }
}

fn resorts_keep_gas(update: DragUpdate) {
    let run = |sort_every: u32| {
        // 4 particles alone (eps ~1) pushed first, above a touching cluster of
        // 8 in one cell (eps there 0.6): the first re-sort moves the cluster
        // to the front, and their drag differs several times, so a particle
        // given another's gas state would move differently.
        let mut p = Particles::new();
        for k in 0..4 {
            p.push(
                Vector3::new(0.004 + 0.005 * k as f64, 0.019, 0.035 - 0.004 * k as f64),
                R,
                1500.0,
            )
            .unwrap();
        }
        for k in 0..8 {
            let (i, j, l) = (k % 2, (k / 2) % 2, k / 4);
            p.push(
                Vector3::new(
                    0.0075 + 0.003 * i as f64,
                    0.0075 + 0.003 * j as f64,
                    0.0195 + 0.003 * l as f64,
                ),
                R,
                1500.0,
            )
            .unwrap();
        }
        let d = dem(p, 2e-6);
        let mut c = *d.config();
        c.sort_every = sort_every;
        c.skin = 1e-9;
        let d = Dem::new(
            d.particles.clone(),
            WallSet::new(),
            ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap(),
            c,
        )
        .unwrap();
        let cf = CouplingConfig {
            drag_update: update,
            ..cfg(50, VoidFraction::Divided)
        };
        let mut cp = Coupling::new(d, gas(1e-4), cf).unwrap();
        for _ in 0..6 {
            let r = cp.step().unwrap();
            let m = (r.particle_impulse + r.gas_impulse).norm() / r.particle_impulse.norm();
            assert!(m < 1e-12, "mismatch {m}");
        }
        let mut x: Vec<(u64, Vector3<f64>)> = cp
            .dem
            .particles
            .id
            .iter()
            .copied()
            .zip(cp.dem.particles.position.iter().copied())
            .collect();
        x.sort_by_key(|e| e.0);
        (x, cp.dem.stats().sorts)
    };
    let (a, sa) = run(0);
    let (b, sb) = run(1);
    assert_eq!(sa, 0);
    assert!(sb > 100, "sorts {sb}");
    for (p, q) in a.iter().zip(&b) {
        assert!((p.1 - q.1).norm() < 1e-12, "{:?} vs {:?}", p.1, q.1);
    }
}

#[test]
fn particles_removed_by_the_engine_are_an_error_not_a_panic() {
    // The DEM domain ends below the gas mesh's top, and removes leavers: the
    // coupling refuses the changed count instead of indexing past it.
    let mut p = one(Vector3::new(0.012, 0.012, 0.02));
    p.velocity[0] = Vector3::new(0.0, 0.0, 4.0);
    let mut c = DemConfig::new(
        2e-6,
        3e-4,
        Vector3::zeros(),
        Vector3::new(0.024, 0.024, 0.022),
        granflow_contact::paper::material(),
    );
    c.leaving = granflow_dem::Leaving::Remove;
    let d = Dem::new(
        p,
        WallSet::new(),
        ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).unwrap(),
        c,
    )
    .unwrap();
    let mut cp = Coupling::new(d, gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    let e = cp.run(10).unwrap_err();
    assert!(
        matches!(
            e,
            CouplingError::InvalidParameter {
                name: "particle count",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn frozen_drag_in_the_engine_pass_gives_the_gas_what_the_particle_got() {
    // One particle falling alone through rising air, Model B, frozen drag
    // applied by the engine's linear external force. What the particle
    // received from the drag (the intervals' exchange impulses) plus
    // gravity and buoyancy over the run must be its momentum change, to
    // round-off: velocity Verlet gives each force evaluation `dt` in two
    // half kicks, so the run's `v_end - v_0` is `sum F_k dt` corrected by
    // the first and last half kicks (`h (F_0 - F_K)`, both known).
    let mut g = gas(1e-4);
    let mut gc = *g.config();
    gc.model = ModelForm::B;
    g = Gas::new(g.mesh().clone(), g.boundaries().clone(), gc).unwrap();
    let mut d = dem(one(Vector3::new(0.012, 0.012, 0.03)), 2e-6);
    let v0 = Vector3::new(0.2, 0.0, -3.0);
    d.particles.velocity[0] = v0;
    let (m, vol) = (
        d.particles.mass[0],
        4.0 / 3.0 * std::f64::consts::PI * R.powi(3),
    );
    let f_start = d.particles.force[0];
    let cf = CouplingConfig {
        model: ModelForm::B,
        drag_update: DragUpdate::Frozen,
        ..cfg(50, VoidFraction::Divided)
    };
    let mut c = Coupling::new(d, g, cf).unwrap();
    let (rho, grav) = (c.gas.config().density, c.gas.config().gravity);
    let intervals = 20;
    let mut exchange = Vector3::zeros();
    for _ in 0..intervals {
        let r = c.step().unwrap();
        // Exact bookkeeping: the gas got minus what the particle got.
        let mis = (r.particle_impulse + r.gas_impulse).norm() / r.particle_impulse.norm();
        assert!(mis < 1e-12, "mismatch {mis}");
        exchange += r.particle_impulse;
    }
    assert!(c.dem.linear_external());
    let h = 1e-6;
    let t = intervals as f64 * 50.0 * 2e-6;
    let p = &c.dem.particles;
    let received = exchange + (grav * m - grav * (vol * rho)) * t;
    let change = (p.velocity[0] - v0) * m - h * f_start + h * p.force[0];
    let err = (received - change).norm() / received.norm();
    // Round-off of 1,000 steps' sums (each ~1e-16 relative).
    assert!(
        err < 1e-11,
        "momentum error {err}: {received:?} vs {change:?}"
    );
    // The drag acted: thrown down at 3 m/s into rising air, the slip of
    // about 3.5 m/s gives about a tenth of the weight.
    assert!(exchange.norm() > 0.05 * (m * 9.81 * t), "{exchange:?}");
}

#[test]
fn frozen_drag_in_the_engine_pass_matches_the_per_step_pass() {
    // The same fall with the drag coefficient frozen and applied by the
    // engine (velocity predicted to the full step) and with the law every
    // step (velocity at the step's start). They differ by the slip's
    // effect on k over an interval and by the half step between the two
    // velocities: measured 2.4e-6 of the speed after 20 intervals; the bar
    // 1e-4 is well above that and well below the drag's share of the
    // motion (a few per cent).
    let run = |update: DragUpdate| {
        let d = dem(one(Vector3::new(0.012, 0.012, 0.03)), 2e-6);
        let cf = CouplingConfig {
            drag_update: update,
            ..cfg(50, VoidFraction::Divided)
        };
        let mut c = Coupling::new(d, gas(1e-4), cf).unwrap();
        for _ in 0..20 {
            c.step().unwrap();
        }
        c.dem.particles.velocity[0]
    };
    let (a, b) = (run(DragUpdate::EveryStep), run(DragUpdate::Frozen));
    let d = (a - b).norm() / a.norm();
    assert!(
        d < 1e-4 && d > 0.0,
        "relative difference {d}: {a:?} vs {b:?}"
    );
}

/// Cell properties for the drag: uniform values equal to another gas's
/// configuration give that gas's frozen drag coefficient (to 1e-14: the
/// particle's cell weights sum to one only to rounding, a few ulps over its
/// 8 cells, and the law's powers carry that through); the law sees them;
/// bad arrays are refused with their name.
#[test]
fn cell_properties_reach_the_drag_law() {
    let x = Vector3::new(0.012, 0.012, 0.03);
    let frozen_c = |gas: Gas, props: Option<(f64, f64)>| {
        let d = dem(one(x), 2e-6);
        let cf = CouplingConfig {
            drag_update: DragUpdate::Frozen,
            ..cfg(50, VoidFraction::Divided)
        };
        let mut c = Coupling::new(d, gas, cf).unwrap();
        // A slip for the law to act on.
        c.dem.particles.velocity[0] = Vector3::new(0.0, 0.0, -0.7);
        if let Some((rho, mu)) = props {
            let len = c.gas.mesh().len();
            c.set_cell_properties(Some(CellProperties {
                density: vec![rho; len],
                viscosity: vec![mu; len],
            }))
            .unwrap();
        }
        c.begin_interval();
        (c.dem.particles.external_damping[0], c.drag_properties(0))
    };
    let (rho2, mu2) = (1.1, 1.9e-5);
    // The same mesh and boundaries with another gas's properties.
    let mut gc = *gas(1e-4).config();
    gc.density = rho2;
    gc.viscosity = mu2;
    let other = gas_with(gc);
    let (c_cells, seen) = frozen_c(gas(1e-4), Some((rho2, mu2)));
    let (c_other, _) = frozen_c(other, None);
    let (c_base, base) = frozen_c(gas(1e-4), None);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
    assert!(close(c_cells, c_other), "{c_cells} vs {c_other}");
    assert!(close(seen.0, rho2) && close(seen.1, mu2), "{seen:?}");
    // 8 % denser and 8 % less viscous: a different coefficient.
    assert!(
        (c_cells - c_base).abs() > 1e-3 * c_base,
        "{c_cells} vs {c_base}"
    );
    let g = GasConfig::air_75c(1e-4);
    assert_eq!(base, (g.density, g.viscosity));

    let d = dem(one(x), 2e-6);
    let mut c = Coupling::new(d, gas(1e-4), cfg(50, VoidFraction::Divided)).unwrap();
    let len = c.gas.mesh().len();
    let bad = [
        (vec![1.0; len - 1], vec![2e-5; len], "cell density"),
        (vec![1.0; len], vec![-2e-5; len], "cell viscosity"),
        (vec![f64::NAN; len], vec![2e-5; len], "cell density"),
    ];
    for (density, viscosity, name) in bad {
        let e = c
            .set_cell_properties(Some(CellProperties { density, viscosity }))
            .unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}
