//! Verification of `granflow-gas`.
//!
//! One file for the crate's 5 cases (each a function with its reference,
//! tolerance and the reason for it), so that they read as the crate's rows
//! of the verification table; the file is above 600 lines for that reason.
//!
//! - `poiseuille`: plane channel flow driven by a body force against the
//!   parabola (`--sweep`: order of accuracy and cost);
//! - `lid-driven-cavity`: Re = 100 and 1000 against the centre-line
//!   velocities of Ghia, Ghia & Shin (1982) (`crates/verify/data/ghia_1982.csv`), as
//!   a 2-D slab (one cell in z, slip sides) of the 3-D solver;
//! - `packed-bed-ergun`: a fixed bed at eps = 0.4 with the Ergun drag sink,
//!   pressure gradient against Ergun (1952) at three velocities;
//! - `eps-mass-conservation`: a prescribed eps bump rising through a column:
//!   continuity residual, gas volume balance and a uniform scalar staying
//!   uniform, over 1,000 steps;
//! - `scalar-advection-diffusion`: a Gaussian pulse advected and diffused,
//!   against the analytic solution, bounded.

use granflow_drag::correlations::{Suspension, ergun_pressure_gradient};
use granflow_drag::{DragLaw, Slip};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, ModelForm, Side};
use nalgebra::Vector3;

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "poiseuille",
            description: "plane channel flow driven by a body force against the analytic parabola; --sweep: order in cells across",
            run: poiseuille,
            sweep: Some(poiseuille_sweep),
        },
        Case {
            name: "lid-driven-cavity",
            description: "lid-driven cavity at Re 100 and 1000 against Ghia, Ghia & Shin (1982) centre-line velocities, a 2-D slab of the 3-D solver",
            run: cavity,
            sweep: Some(cavity_sweep),
        },
        Case {
            name: "packed-bed-ergun",
            description: "a fixed bed at eps = 0.4 with the Ergun drag sink: pressure gradient against Ergun (1952) at three velocities",
            run: ergun,
            sweep: None,
        },
        Case {
            name: "eps-mass-conservation",
            description: "a prescribed eps bump rising through a column: continuity residual, gas volume balance, uniform scalar kept uniform",
            run: eps_mass,
            sweep: None,
        },
        Case {
            name: "scalar-advection-diffusion",
            description: "a Gaussian pulse advected and diffused against the analytic solution, bounded; --sweep: error against cells",
            run: scalar,
            sweep: Some(scalar_sweep),
        },
    ]
}

const GHIA: &str = include_str!("../data/ghia_1982.csv");

/// (line, coordinate, value at Re 100, value at Re 1000).
fn ghia() -> Vec<(char, f64, f64, f64)> {
    GHIA.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("line"))
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                f.first()?.chars().next()?,
                f.get(1)?.parse().ok()?,
                f.get(2)?.parse().ok()?,
                f.get(3)?.parse().ok()?,
            ))
        })
        .collect()
}

fn slab_config(density: f64, viscosity: f64, dt: f64) -> GasConfig {
    GasConfig {
        density,
        viscosity,
        gravity: Vector3::zeros(),
        dt,
        model: ModelForm::A,
        max_cfl: 0.8,
        pressure_tolerance: 1e-10,
        divergence_tolerance: 1e-12,
        pressure_relaxation: 1.0,
        pressure_coarsening: granflow_gas::Coarsening::Blocks,
        max_substeps: 1,
    }
}

/// Linear interpolation in a sorted table.
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let k = xs.partition_point(|&v| v < x).clamp(1, xs.len() - 1);
    let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    ys[k - 1] + t * (ys[k] - ys[k - 1])
}

/// The lid-driven cavity's outcome against Ghia et al. (1982).
pub struct CavityResult {
    /// Largest error of u on the vertical centreline, over the lid speed.
    pub u_err: f64,
    /// Largest error of v on the horizontal centreline, over the lid speed.
    pub v_err: f64,
    /// Gas steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Mean pressure iterations per step.
    pub mean_iterations: f64,
}

/// The cavity at `re` on `n x n` cells run to a steady state (the largest
/// velocity change rate below 1e-5 per unit time, or `t_max`).
pub fn run_cavity(re: f64, n: usize, t_max: f64) -> CavityResult {
    let h = 1.0 / n as f64;
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(1.0, 1.0, h), [n, n, 1]).expect("mesh");
    let lid = Boundary::Wall {
        velocity: Vector3::new(1.0, 0.0, 0.0),
    };
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        lid,
        Boundary::Slip,
        Boundary::Slip,
    ];
    // The step: CFL 0.3 at the lid speed (u + v reach 1.6 of it), viscous number 0.8.
    let dt = (0.3 * h).min(0.8 / (4.0 / (h * h) / re));
    let mut gas = Gas::new(mesh, bc, slab_config(1.0, 1.0 / re, dt)).expect("valid");
    let mut iters = 0u64;
    let check = (0.5 / dt) as u64; // every half time unit
    let mut prev = gas.u.clone();
    while gas.time() < t_max {
        let before = gas.steps();
        let r = gas.run(check as usize).expect("stable");
        iters += r.pressure.iterations as u64 * (gas.steps() - before);
        {
            let change = (0..2)
                .map(|a| {
                    gas.u[a]
                        .iter()
                        .zip(&prev[a])
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max)
                / (check as f64 * dt);
            prev = gas.u.clone();
            if change < 1e-5 {
                break;
            }
        }
    }
    let m = gas.mesh();
    // u on the faces x = 0.5 at the cell-centre heights, the walls added.
    let mut ys = vec![0.0];
    let mut us = vec![0.0];
    for j in 0..n {
        ys.push((j as f64 + 0.5) * h);
        us.push(gas.u[0][m.idx((n / 2) as isize, j as isize, 0)]);
    }
    ys.push(1.0);
    us.push(1.0);
    let mut xs = vec![0.0];
    let mut vs = vec![0.0];
    for i in 0..n {
        xs.push((i as f64 + 0.5) * h);
        vs.push(gas.u[1][m.idx(i as isize, (n / 2) as isize, 0)]);
    }
    xs.push(1.0);
    vs.push(0.0);
    let col = |row: &(char, f64, f64, f64)| if re < 500.0 { row.2 } else { row.3 };
    let (mut ue, mut ve) = (0.0f64, 0.0f64);
    for row in ghia() {
        if row.1 == 0.0 || row.1 == 1.0 {
            continue;
        }
        if row.0 == 'u' {
            ue = ue.max((interp(&ys, &us, row.1) - col(&row)).abs());
        } else {
            ve = ve.max((interp(&xs, &vs, row.1) - col(&row)).abs());
        }
    }
    CavityResult {
        u_err: ue,
        v_err: ve,
        steps: gas.steps(),
        time: gas.time(),
        mean_iterations: iters as f64 / gas.steps().max(1) as f64,
    }
}

fn cavity_quantities(re: f64, n: usize, tol: f64, t_max: f64) -> Vec<Quantity> {
    const C: &str = "lid-driven-cavity";
    let (r, wall) = timed(|| run_cavity(re, n, t_max));
    [("u_centreline", r.u_err), ("v_centreline", r.v_err)]
        .into_iter()
        .map(|(name, e)| {
            Quantity::absolute(C, format!("{name}_max_error/re{re}"), 0.0, e, tol, wall)
                .param("cells_per_side", n)
                .param("steps", r.steps)
                .param("time", r.time)
                .param("mean_cg_iterations", r.mean_iterations)
        })
        .collect()
}

fn cavity(opts: &Options) -> Vec<Quantity> {
    // The bars: 2 % of the lid speed at Re 100, 5 % at Re 1000.
    let mut out = cavity_quantities(100.0, if opts.quick { 48 } else { 64 }, 0.02, 40.0);
    if !opts.quick {
        out.extend(cavity_quantities(1000.0, 64, 0.05, 80.0));
    }
    out
}

fn cavity_sweep(_: &Options) -> Vec<Quantity> {
    let mut out = Vec::new();
    for n in [16, 32, 64, 128] {
        out.extend(cavity_quantities(100.0, n, 1.0, 40.0));
    }
    out
}

/// Air at 75 C, the paper's gas (DESIGN: incompressible at this density).
fn air(dt: f64) -> GasConfig {
    GasConfig {
        pressure_tolerance: 1e-12,
        divergence_tolerance: 1e-13,
        pressure_relaxation: 1.0,
        pressure_coarsening: granflow_gas::Coarsening::Blocks,
        ..GasConfig::air_75c(dt)
    }
}

/// Channel of height 0.01 m between no-slip walls (y), periodic in x, one
/// cell in z (slip), driven by a body force `G`: returns the largest error
/// over the centreline speed and the steps.
fn run_poiseuille(n: usize) -> (f64, u64) {
    let hgt = 0.01;
    let h = hgt / n as f64;
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(h, hgt, h), [1, n, 1]).expect("mesh");
    let bc = [
        Boundary::Periodic,
        Boundary::Periodic,
        Boundary::wall(),
        Boundary::wall(),
        Boundary::Slip,
        Boundary::Slip,
    ];
    let mut cfg = air(1.0);
    let nu = cfg.viscosity / cfg.density;
    cfg.dt = 0.4 * h * h / nu;
    // G = 8 mu u_max / H^2 for u_max = 0.05 m/s.
    let u_max = 0.05;
    let g = 8.0 * cfg.viscosity * u_max / (hgt * hgt);
    cfg.gravity = Vector3::new(g / cfg.density, 0.0, 0.0);
    let mut gas = Gas::new(mesh, bc, cfg).expect("valid");
    // 2 diffusion times H^2 / nu: the slowest mode decays by e^-20.
    let steps = (2.0 * hgt * hgt / nu / cfg.dt).ceil() as usize;
    gas.run(steps).expect("stable");
    let m = gas.mesh();
    let mut worst = 0.0f64;
    for j in 0..n {
        let y = (j as f64 + 0.5) * h;
        let exact = g / (2.0 * cfg.viscosity) * y * (hgt - y);
        let got = gas.u[0][m.idx(0, j as isize, 0)];
        worst = worst.max((got - exact).abs() / u_max);
    }
    (worst, gas.steps())
}

fn poiseuille_quantity(n: usize, tol: f64) -> Quantity {
    let ((err, steps), wall) = timed(|| run_poiseuille(n));
    Quantity::absolute(
        "poiseuille",
        format!("max_error_over_u_max/n{n}"),
        0.0,
        err,
        tol,
        wall,
    )
    .param("cells_across", n)
    .param("steps", steps)
}

/// Hagen-Poiseuille flow in a pipe of radius 5 mm whose wall is a
/// `granflow-walls` cylinder, stair-stepped into a mesh of `n x n` cells
/// across (periodic along the axis, one cell long), driven by a body force:
/// the flow rate against `pi G R^4 / (8 mu)`. The stair-step error of the
/// blocking, measured.
fn run_pipe(n: usize) -> (f64, usize) {
    use granflow_walls::{End, Frame, Primitive, Side as WallSide, Wall, WallSet};
    let r = 0.005;
    let span = 2.0 * r;
    let h = span / n as f64;
    let mut mesh =
        Mesh::new(Vector3::new(-r, -r, 0.0), Vector3::new(r, r, h), [n, n, 1]).expect("mesh");
    let mut walls = WallSet::new();
    walls.push(
        Wall::primitive(Primitive::Cylinder {
            frame: Frame::new(Vector3::new(0.0, 0.0, -1.0), Vector3::z()).expect("frame"),
            radius: r,
            length: 2.0,
            side: WallSide::Inside,
            ends: [End::Free; 2],
        })
        .expect("cylinder"),
    );
    let blocked = mesh.block_walls(&walls, 8);
    let bc = [
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::wall(),
        Boundary::Periodic,
        Boundary::Periodic,
    ];
    let mut cfg = air(1.0);
    let nu = cfg.viscosity / cfg.density;
    cfg.dt = 0.2 * h * h / nu;
    let u_max = 0.05;
    let g = 4.0 * cfg.viscosity * u_max / (r * r);
    cfg.gravity = Vector3::new(0.0, 0.0, g / cfg.density);
    let mut gas = Gas::new(mesh, bc, cfg).expect("valid");
    let steps = (1.5 * r * r / nu / cfg.dt).ceil() as usize;
    gas.run(steps).expect("stable");
    let m = gas.mesh();
    let q: f64 = gas.cells().iter().map(|&c| gas.u[2][c] * h * h).sum();
    let exact = std::f64::consts::PI * g * r.powi(4) / (8.0 * cfg.viscosity);
    let _ = m;
    ((q - exact) / exact, blocked)
}

fn pipe_quantity(n: usize, tol: f64) -> Quantity {
    let ((err, blocked), wall) = timed(|| run_pipe(n));
    Quantity::absolute(
        "poiseuille",
        format!("pipe_stair_step_flow_rate_error/n{n}"),
        0.0,
        err.abs(),
        tol,
        wall,
    )
    .param("cells_across", n)
    .param("blocked_cells", blocked)
    .param("signed_error", err)
}

fn poiseuille(_: &Options) -> Vec<Quantity> {
    // The wall ghost u_g = -u_0 puts the no-slip wall at the face to second
    // order: the error is (h/H)^2 of u_max (9.77e-4 at 32 cells, falling 4x
    // per halving in the sweep); 2e-3 leaves room for the steady-state
    // residual (e^-20).
    let mut out = vec![poiseuille_quantity(32, 2e-3)];
    // The stair-stepped pipe: the open area differs from the circle's by
    // up to a cell width around the rim, and the no-slip wall sits on the
    // steps, so the error falls like 1/n (sweep: 19 %, 10.0 %, 6.5 % at 10,
    // 20, 40 cells across): 12 % at 20 cells is a bound on what blocking
    // costs, not an accuracy claim; cut cells would remove it.
    out.push(pipe_quantity(20, 0.12));
    out
}

fn poiseuille_sweep(_: &Options) -> Vec<Quantity> {
    let mut out: Vec<Quantity> = [8, 16, 32, 64]
        .into_iter()
        .map(|n| poiseuille_quantity(n, 1.0))
        .collect();
    out.extend([10, 20, 40].into_iter().map(|n| pipe_quantity(n, 1.0)));
    out
}

/// A column of 0.3 m (60 cells, slip sides) with a fixed bed of eps = 0.4
/// between 0.05 and 0.25 m, air at 75 C entering at `u0` (superficial), the
/// Ergun drag `beta` re-evaluated each step at the cell's velocity. Returns
/// the pressure gradient inside the bed (Pa/m) and the steps.
fn run_ergun(u0: f64, d: f64) -> (f64, u64) {
    let (l, nz) = (0.3, 60usize);
    let h = l / nz as f64;
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(h, h, l), [1, 1, nz]).expect("mesh");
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
            u0,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let eps_bed = 0.4;
    let cfg = air(0.5 * h * eps_bed / u0);
    let mut gas = Gas::new(mesh, bc, cfg).expect("valid");
    let cells: Vec<usize> = gas.cells().to_vec();
    let mut eps = gas.eps().to_vec();
    for &c in &cells {
        let z = gas.mesh().centre(gas.mesh().coords(c)).z;
        if (0.05..0.25).contains(&z) {
            eps[c] = eps_bed;
        }
    }
    gas.set_eps(&eps).expect("valid eps");
    let law = DragLaw::Ergun;
    let steps = (3.0 * l / (u0 * cfg.dt)).ceil() as usize;
    for _ in 0..steps {
        for &c in &cells {
            gas.drag[c] = if eps[c] < 1.0 {
                let s = gas.cell_velocity(c).norm();
                law.beta(&Slip {
                    eps: eps[c],
                    slip: s,
                    diameter: d,
                    density: cfg.density,
                    viscosity: cfg.viscosity,
                })
            } else {
                0.0
            };
        }
        gas.step().expect("stable");
    }
    let m = gas.mesh();
    // Between cells well inside the bed (z 0.1 and 0.2 m).
    let (k0, k1) = (20isize, 40isize);
    let dp = gas.p[m.idx(0, 0, k0)] - gas.p[m.idx(0, 0, k1)];
    (dp / ((k1 - k0) as f64 * h), gas.steps())
}

fn ergun(_: &Options) -> Vec<Quantity> {
    const C: &str = "packed-bed-ergun";
    let d = 3e-3;
    let cfg = GasConfig::air_75c(1.0);
    let s = Suspension {
        diameter: d,
        particle_density: 1500.0,
        gas_density: cfg.density,
        viscosity: cfg.viscosity,
        gravity: 9.81,
    };
    [0.2, 0.5, 1.0]
        .into_iter()
        .map(|u0| {
            let ((grad, steps), wall) = timed(|| run_ergun(u0, d));
            let want = ergun_pressure_gradient(&s, 0.4, u0);
            // 1 %: the bar. At steady state the discrete balance
            // -eps dp/dz = beta u is exact; what remains is the fixed-point
            // iteration of beta(u) and the steady-state residual.
            Quantity::new(
                C,
                format!("pressure_gradient/u{u0}"),
                want,
                grad,
                1e-2,
                wall,
            )
            .param("eps", 0.4)
            .param("diameter_m", d)
            .param("steps", steps)
        })
        .collect()
}

/// A column 0.08 x 0.08 x 0.32 m (16 x 16 x 64 cells), walls on the sides,
/// air entering at 0.5 m/s at the bottom, a pressure outlet at the top, and
/// a Gaussian dip of eps (to 0.5, radius 0.03 m) rising at 0.5 m/s: the
/// continuity residual, the gas volume balance and a scalar that starts and
/// enters uniform.
fn eps_mass(opts: &Options) -> Vec<Quantity> {
    const C: &str = "eps-mass-conservation";
    let steps = if opts.quick { 200 } else { 1000 };
    let ((resid, balance, spread, total, rate), wall) = timed(|| {
        let (n, nz) = (16usize, 64usize);
        let (w, l) = (0.08, 0.32);
        let mesh = Mesh::new(Vector3::zeros(), Vector3::new(w, w, l), [n, n, nz]).expect("mesh");
        let u_in = 0.5;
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
                u_in,
            ),
            Boundary::Outlet { pressure: 0.0 },
        ];
        let h = l / nz as f64;
        let dt = 0.3 * h / 2.0;
        let mut gas = Gas::new(mesh, bc, air(dt)).expect("valid");
        let phi = gas.add_scalar("tracer", 1.0, 1e-5, 1.0);
        let cells: Vec<usize> = gas.cells().to_vec();
        let centres: Vec<Vector3<f64>> = cells
            .iter()
            .map(|&c| gas.mesh().centre(gas.mesh().coords(c)))
            .collect();
        let len = gas.mesh().len();
        let field = |t: f64| {
            let mut e = vec![1.0; len];
            let z0 = 0.08 + 0.5 * t;
            for (k, &c) in cells.iter().enumerate() {
                let x = centres[k] - Vector3::new(0.5 * w, 0.5 * w, z0);
                e[c] = 1.0 - 0.5 * (-x.norm_squared() / (0.03f64 * 0.03)).exp();
            }
            e
        };
        gas.set_eps(&field(0.0)).expect("valid");
        let v0 = gas.gas_volume();
        let cell_area = (w / n as f64).powi(2);
        let mut net_in = 0.0;
        let mut resid = 0.0f64;
        let t0 = std::time::Instant::now();
        for k in 0..steps {
            gas.set_eps_next(&field((k + 1) as f64 * dt))
                .expect("valid");
            let r = gas.step().expect("stable");
            resid = resid.max(r.continuity_residual);
            // Volume in at the bottom minus out at the top in this step.
            let m = gas.mesh();
            let e = gas.eps();
            let mut flow = 0.0;
            for j in 0..n as isize {
                for i in 0..n as isize {
                    let bottom = m.idx(i, j, 0);
                    let top = m.idx(i, j, nz as isize - 1);
                    flow +=
                        e[bottom] * gas.u[2][bottom] - e[top] * gas.u[2][m.idx(i, j, nz as isize)];
                }
            }
            net_in += flow * cell_area * dt;
        }
        let rate = (cells.len() * steps) as f64 / t0.elapsed().as_secs_f64();
        let balance = (gas.gas_volume() - v0 - net_in).abs() / v0;
        let values = &gas.scalars[phi].values;
        let spread = cells
            .iter()
            .map(|&c| (values[c] - 1.0).abs())
            .fold(0.0, f64::max);
        (resid, balance, spread, v0, rate)
    });
    // d(eps)/dt peaks at 0.5 * 0.5 m/s / 0.03 m ~ 8 1/s: a residual of 1e-9
    // 1/s is 1e-10 of it (the pressure solve's tolerance, 1e-13 RMS).
    vec![
        Quantity::absolute(C, "max_continuity_residual_per_s", 0.0, resid, 1e-9, wall)
            .param("steps", steps)
            .param("cell_steps_per_s", rate),
        // The discrete continuity equation telescopes: the gas volume changes
        // by what enters minus what leaves, to round-off of 1e4 cells over
        // 1e3 steps.
        Quantity::absolute(C, "gas_volume_balance_relative", 0.0, balance, 1e-11, wall)
            .param("gas_volume_m3", total),
        // A scalar that is 1 everywhere and enters at 1 stays 1 when eps
        // changes, if scalar and continuity are discretised consistently:
        // off by dt times the continuity residual.
        Quantity::absolute(C, "uniform_scalar_max_deviation", 0.0, spread, 1e-10, wall),
    ]
}

/// A Gaussian pulse (sigma 0.05 m) in a periodic 1 m line of `n` cells,
/// carried at 1 m/s with diffusivity 1e-3 m2/s for 0.4 s at CFL 0.4 (or
/// less where diffusion limits the step): the
/// largest error over the exact peak, and the extrema against [0, 1].
fn run_scalar(n: usize) -> (f64, f64, f64, u64) {
    let h = 1.0 / n as f64;
    let mesh = Mesh::new(Vector3::zeros(), Vector3::new(1.0, h, h), [n, 1, 1]).expect("mesh");
    let bc = [
        Boundary::Periodic,
        Boundary::Periodic,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
    ];
    let (u, d, s0, x0, t_end) = (1.0, 1e-3, 0.05, 0.3, 0.4);
    // CFL 0.4, and the diffusion number dt D 2/h^2 at most 0.4.
    let mut cfg = air((0.4 * h / u).min(0.2 * h * h / d));
    cfg.viscosity = 1e-9;
    let steps = (t_end / cfg.dt).round() as usize;
    cfg.dt = t_end / steps as f64;
    let mut gas = Gas::new(mesh, bc, cfg).expect("valid");
    for v in gas.u[0].iter_mut() {
        *v = u;
    }
    let k = gas.add_scalar("pulse", 0.0, d, 0.0);
    let cells: Vec<usize> = gas.cells().to_vec();
    let xs: Vec<f64> = cells
        .iter()
        .map(|&c| gas.mesh().centre(gas.mesh().coords(c)).x)
        .collect();
    // Cell averages of the initial pulse (exact integral by erf is not
    // needed: midpoint of 8 sub-points is accurate to 1e-6 here).
    for (i, &c) in cells.iter().enumerate() {
        let mut s = 0.0;
        for q in 0..8 {
            let x = xs[i] - 0.5 * h + (q as f64 + 0.5) * h / 8.0;
            s += (-(x - x0).powi(2) / (2.0 * s0 * s0)).exp() / 8.0;
        }
        gas.scalars[k].values[c] = s;
    }
    gas.run(steps).expect("stable");
    let sig = (s0 * s0 + 2.0 * d * t_end).sqrt();
    let peak = s0 / sig;
    let vals = &gas.scalars[k].values;
    let mut err = 0.0f64;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &c) in cells.iter().enumerate() {
        let exact = peak * (-(xs[i] - x0 - u * t_end).powi(2) / (2.0 * sig * sig)).exp();
        err = err.max((vals[c] - exact).abs() / peak);
        lo = lo.min(vals[c]);
        hi = hi.max(vals[c]);
    }
    (err, lo, hi, gas.steps())
}

fn scalar_quantities(n: usize, tol: f64) -> Vec<Quantity> {
    const C: &str = "scalar-advection-diffusion";
    let ((err, lo, hi, steps), wall) = timed(|| run_scalar(n));
    vec![
        Quantity::absolute(C, format!("max_error_over_peak/n{n}"), 0.0, err, tol, wall)
            .param("cells", n)
            .param("steps", steps)
            .param("cfl", 0.4),
        // Bounded: no value below the initial minimum (0) or above the
        // initial maximum (1): the TVD limiter's guarantee, to round-off.
        Quantity::absolute(
            C,
            format!("undershoot_below_0/n{n}"),
            0.0,
            (-lo).max(0.0),
            1e-14,
            wall,
        ),
        Quantity::absolute(
            C,
            format!("overshoot_above_1/n{n}"),
            0.0,
            (hi - 1.0).max(0.0),
            1e-14,
            wall,
        ),
    ]
}

fn scalar(_: &Options) -> Vec<Quantity> {
    // Van Leer in space, two-stage SSP Runge-Kutta in time: second order
    // away from the peak, where the limiter clips (measured 2.1e-3 at 400
    // cells, 4.5x less per halving in the sweep); 5e-3 at 400 cells.
    scalar_quantities(400, 5e-3)
}

fn scalar_sweep(_: &Options) -> Vec<Quantity> {
    [100, 200, 400, 800]
        .into_iter()
        .flat_map(|n| scalar_quantities(n, 1.0))
        .collect()
}
