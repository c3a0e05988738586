//! Heat and mass transfer between a fixed bed and the gas through it: the
//! gas crate's temperature and humidity scalars with volumetric sources,
//! the psychro crate's film step per particle, exchanged at an interval
//! as the granulator does (`granflow::heat`): each exchange steps every
//! particle against the gas of its cell frozen over the interval and
//! returns what it gave as the sources of the next gas steps.
//!
//! - `packed-bed-heating`: a bed of dry particles at 0 (relative), hot
//!   gas (1) from below, no conduction: gas and solid temperatures against
//!   Schumann's (1929) analytic solution, `theta_g = J(y, z)`,
//!   `theta_s = 1 - J(z, y)`, with `J(y, z) = 1 - int_0^y exp(-z - s)
//!   I0(2 sqrt(z s)) ds`, `y = h a x / (eps rho_g c_g u)` and
//!   `z = h a (t - x/u) / ((1 - eps) rho_s c_s)` (A. Anzelius 1926,
//!   T. E. W. Schumann, J. Franklin Inst. 208 (1929) 405); `--sweep`: error
//!   against cells and exchange interval, with the cost;
//! - `adiabatic-saturation`: a deep bed of particles kept fully wetted:
//!   the outlet air reaches the adiabatic saturation state of the inlet air
//!   (its thermodynamic wet-bulb temperature): against the psychro crate's
//!   ASHRAE wet bulb and PsychroLib's (shipped in
//!   `data/adiabatic_saturation_psychrolib.csv`);
//! - `outlet-balance`: in that bed at steady state, the outlet humidity
//!   against `Y_in + evaporation / (gas mass flow)`.

use granflow_gas::{Boundary, Gas, GasConfig, Mesh, Side};
use granflow_psychro::film::{self, FilmParams, Surroundings, T_REF};
use granflow_psychro::{Psychrometrics, WetParticle, properties};
use nalgebra::Vector3;

use crate::{Case, Options, Quantity, csv, timed};

/// The cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "packed-bed-heating",
            description: "dry packed bed heated by gas from below: outlet gas and solid temperatures against Schumann (1929); --sweep: cells and exchange interval",
            run: schumann,
            sweep: Some(schumann_sweep),
        },
        Case {
            name: "adiabatic-saturation",
            description: "deep wetted bed: outlet air at the inlet air's adiabatic saturation temperature (psychro ASHRAE and PsychroLib)",
            run: saturation,
            sweep: None,
        },
        Case {
            name: "outlet-balance",
            description: "deep wetted bed at steady state: outlet humidity = Y_in + evaporation / gas mass flow",
            run: outlet_balance,
            sweep: None,
        },
    ]
}

/// `I0(x) exp(-x)` for `x >= 0`: the power series below 30, the
/// asymptotic series (six terms, < 1e-9 relative) above.
fn i0_scaled(x: f64) -> f64 {
    if x < 30.0 {
        let q = 0.25 * x * x;
        let (mut term, mut sum) = (1.0, 1.0);
        for k in 1..200 {
            term *= q / (k * k) as f64;
            sum += term;
            if term < 1e-17 * sum {
                break;
            }
        }
        sum * (-x).exp()
    } else {
        let t = 1.0 / (8.0 * x);
        let mut term = 1.0;
        let mut sum = 1.0;
        for k in 1..6 {
            let m = (2 * k - 1) as f64;
            term *= m * m * t / k as f64;
            sum += term;
        }
        sum / (2.0 * std::f64::consts::PI * x).sqrt()
    }
}

/// Schumann's J function, `1 - int_0^y exp(-z - s) I0(2 sqrt(z s)) ds`,
/// by composite Simpson's rule in `sqrt(s)` (the integrand's scale).
pub fn schumann_j(y: f64, z: f64) -> f64 {
    if y <= 0.0 {
        return 1.0;
    }
    // s = r^2: ds = 2 r dr; the integrand exp(-(sqrt z - r)^2) I0e(2 r sqrt z).
    let n = 4000;
    let (rmax, sz) = (y.sqrt(), z.max(0.0).sqrt());
    let f = |r: f64| 2.0 * r * (-(sz - r) * (sz - r)).exp() * i0_scaled(2.0 * r * sz);
    let h = rmax / n as f64;
    let mut s = f(0.0) + f(rmax);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    1.0 - s * h / 3.0
}

/// The fixed bed: a column of `n` cells (periodic sideways), gas fraction
/// `eps`, one representative particle per cell standing for the cell's
/// solids.
struct Bed {
    gas: Gas,
    particles: Vec<WetParticle>,
    /// Particles each representative stands for.
    count: f64,
    cells: Vec<usize>,
    rho: f64,
    cp: f64,
}

const D: f64 = 3e-3;
const EPS: f64 = 0.4;
const RHO_S: f64 = 1500.0;

fn bed(n: usize, length: f64, superficial: f64, dt_max: f64, scalars: &[(f64, f64, f64)]) -> Bed {
    let h = length / n as f64;
    let side = 2.0 * h;
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(side, side, length),
        [1, 1, n],
    )
    .expect("mesh");
    let u = superficial / EPS;
    let bc = [
        Boundary::Periodic,
        Boundary::Periodic,
        Boundary::Periodic,
        Boundary::Periodic,
        // The inlet's speed is the superficial one (eps u on the face).
        Boundary::inlet_uniform(
            &mesh,
            Side {
                axis: 2,
                high: false,
            },
            superficial,
        ),
        Boundary::Outlet { pressure: 0.0 },
    ];
    // CFL 0.4 of the interstitial velocity.
    let steps_per = (0.4 * h / u).min(dt_max);
    let mut cfg = GasConfig {
        pressure_tolerance: 1e-12,
        divergence_tolerance: 1e-13,
        pressure_relaxation: 1.0,
        pressure_coarsening: granflow_gas::Coarsening::Blocks,
        ..GasConfig::air_75c(steps_per)
    };
    cfg.viscosity = 1e-9;
    cfg.gravity = Vector3::zeros();
    let (rho, cp) = (cfg.density, 1009.0);
    let mut gas = Gas::new(mesh, bc, cfg).expect("valid column");
    let cells = gas.cells().to_vec();
    let mut e = gas.eps().to_vec();
    for &c in &cells {
        e[c] = EPS;
    }
    gas.set_eps(&e).expect("eps");
    for v in gas.u[2].iter_mut() {
        *v = u;
    }
    for &(init, diff, inlet) in scalars {
        gas.add_scalar("s", init, diff, inlet);
    }
    let v_cell = gas.mesh().cell_volume();
    let v_p = std::f64::consts::PI / 6.0 * D * D * D;
    let count = (1.0 - EPS) * v_cell / v_p;
    let particles = vec![WetParticle::dry(D, RHO_S * v_p, T_REF + 20.0).expect("particle"); n];
    Bed {
        gas,
        particles,
        count,
        cells,
        rho,
        cp,
    }
}

/// Schumann's bed: `n` cells, exchange every `every` gas steps; returns
/// (max outlet gas error, max solid error at the end, gas steps, y_L,
/// z_end).
fn run_schumann(n: usize, every: usize) -> Result<(f64, f64, u64, f64, f64), String> {
    let (length, superficial, alpha) = (0.05, 0.5, 100.0);
    // Solid heat capacity lowered (a free parameter of the solution, which
    // holds for any ratio of the heat capacities: the retarded time takes
    // the gas's) so that the breakthrough takes 1.3 s of gas time, not 80:
    // the solids hold 22 times the gas's heat, not 2,000.
    let cs = 10.0;
    let (t0, t1) = (20.0, 60.0);
    let mut b = bed(n, length, superficial, 1.0, &[(t0, 0.0, t1)]);
    let fp = FilmParams {
        solid_heat_capacity: cs,
        ..FilmParams::paper()
    };
    let u = superficial / EPS;
    let a = 6.0 * (1.0 - EPS) / D;
    let y_rate = alpha * a / (EPS * b.rho * b.cp * u);
    let z_rate = alpha * a / ((1.0 - EPS) * RHO_S * cs);
    let y_l = y_rate * length;
    let t_end = (1.5 * y_l / z_rate + length / u).min(30.0);
    let dt = b.gas.config().dt;
    let steps = (t_end / dt).ceil() as usize;
    let v_cell = b.gas.mesh().cell_volume();
    let mut worst_gas = 0.0f64;
    let top = *b.cells.last().expect("cells");
    // The gas's heat capacity of this case: the psychro film model's dry
    // particle against the gas temperature as the cell scalar in deg C.
    let cg = b.cp;
    for step in 0..steps {
        if step % every == 0 {
            let dte = every as f64 * dt;
            let th = b.gas.scalars[0].values.clone();
            for (k, &c) in b.cells.iter().enumerate() {
                let s = Surroundings {
                    temperature: th[c] + T_REF,
                    humidity_ratio: 0.0,
                    pressure: 101_325.0,
                    alpha,
                    beta_mass: 0.0,
                    curve: Psychrometrics::new(101_325.0).expect("air").curve(),
                };
                let src = film::dry(&mut b.particles[k], &fp, &s, dte)
                    .map_err(|e| format!("unstable at exchange step {step}: {e}"))?;
                b.gas.scalars[0].source[c] =
                    src.sensible_heat * b.count / (b.rho * cg * v_cell * dte);
            }
        }
        b.gas.step().map_err(|e| e.to_string())?;
        // The outlet gas against J at the top cell's centre.
        let t = (step + 1) as f64 * dt;
        let x = b.gas.mesh().centre(b.gas.mesh().coords(top)).z;
        let z = z_rate * (t - x / u);
        if z > 0.0 {
            let exact = schumann_j(y_rate * x, z);
            let got = (b.gas.scalars[0].values[top] - t0) / (t1 - t0);
            worst_gas = worst_gas.max((got - exact).abs());
        }
    }
    let t = steps as f64 * dt;
    let mut worst_solid = 0.0f64;
    for (k, &c) in b.cells.iter().enumerate() {
        let x = b.gas.mesh().centre(b.gas.mesh().coords(c)).z;
        let z = z_rate * (t - x / u);
        let exact = if z > 0.0 {
            1.0 - schumann_j(z, y_rate * x)
        } else {
            0.0
        };
        let got = (b.particles[k].temperature - T_REF - t0) / (t1 - t0);
        worst_solid = worst_solid.max((got - exact).abs());
    }
    Ok((worst_gas, worst_solid, b.gas.steps(), y_l, z_rate * t))
}

/// The gas's thermal relaxation time in the bed, `eps rho_g c_g / (h a)`
/// (s): an exchange interval above about twice it overshoots (the gas
/// takes the interval's heat explicitly).
fn gas_relaxation() -> f64 {
    let a = 6.0 * (1.0 - EPS) / D;
    EPS * GasConfig::air_75c(1e-4).density * 1009.0 / (100.0 * a)
}

fn schumann_quantities(n: usize, every: usize, tol: f64) -> Vec<Quantity> {
    const C: &str = "packed-bed-heating";
    let (r, wall) = timed(|| run_schumann(n, every));
    let (g, s, steps, y_l, z_end) = match r {
        Ok(x) => x,
        Err(e) => {
            return vec![
                Quantity::absolute(
                    C,
                    format!("outlet gas temperature/n{n}/every{every}: {e}"),
                    0.0,
                    f64::NAN,
                    tol,
                    wall,
                )
                .param("cells", n)
                .param("exchange_every", every)
                .param(
                    "interval_over_gas_relaxation",
                    every as f64 * 0.4 * 0.05 / n as f64 / 1.25 / gas_relaxation(),
                ),
            ];
        }
    };
    vec![
        Quantity::absolute(
            C,
            format!("outlet gas temperature, max error over the step/n{n}/every{every}"),
            0.0,
            g,
            tol,
            wall,
        )
        .param("cells", n)
        .param("exchange_every", every)
        .param("gas_steps", steps)
        .param("y_bed", y_l)
        .param("z_end", z_end)
        .param(
            "interval_over_gas_relaxation",
            every as f64 * 0.4 * 0.05 / n as f64 / 1.25 / gas_relaxation(),
        ),
        Quantity::absolute(
            C,
            format!("solid temperature profile at the end, max error/n{n}/every{every}"),
            0.0,
            s,
            tol,
            wall,
        ),
    ]
}

fn schumann(o: &Options) -> Vec<Quantity> {
    let mut v = Vec::new();
    // The J function itself: its symmetry identity J(y,z) + J(z,y) =
    // 1 + exp(-y-z) I0(2 sqrt(yz)) (Schumann 1929), to the quadrature's
    // 1e-10.
    let (y, z): (f64, f64) = (7.3, 4.1);
    let ident = 1.0 + (-(y + z) + 2.0 * (y * z).sqrt()).exp() * i0_scaled(2.0 * (y * z).sqrt());
    v.push(Quantity::new(
        "packed-bed-heating",
        "J(y,z) + J(z,y) against 1 + exp(-y-z) I0(2 sqrt(yz)) at (7.3, 4.1)",
        ident,
        schumann_j(y, z) + schumann_j(z, y),
        1e-9,
        0.0,
    ));
    // Van Leer's limiter smears the front over ~3 cells: measured 9.9e-3
    // of the temperature step at 50 cells, 4.8e-3 at 100 (first order in
    // the cells: see the sweep); 0.02 and 0.01.
    let n = if o.quick { 50 } else { 100 };
    v.extend(schumann_quantities(n, 1, if o.quick { 0.02 } else { 0.01 }));
    v
}

fn schumann_sweep(_: &Options) -> Vec<Quantity> {
    let mut v = Vec::new();
    for n in [25, 50, 100] {
        v.extend(schumann_quantities(n, 1, 1.0));
    }
    // The exchange interval against the gas's relaxation time (3.4 ms
    // here; the gas step is 0.32 ms at 50 cells): at 10 steps (0.94 of
    // it) the error triples; at 20 (1.9 of it) the explicit exchange
    // overshoots and the run fails (measured: the gas at -30 C after 100
    // steps), which is why scenes refuse an interval above the relaxation
    // time (`heat.exchange_every`).
    for every in [2, 5, 10] {
        v.extend(schumann_quantities(50, every, 1.0));
    }
    v
}

const PSYCHROLIB: &str = include_str!("../data/adiabatic_saturation_psychrolib.csv");

/// A deep wetted bed: returns (outlet T (K), outlet Y, evaporation rate
/// (kg/s), gas mass flow (kg/s), inlet Y flow check).
fn run_saturation(t_in: f64, y_in: f64) -> (f64, f64, f64, f64) {
    let (length, superficial, alpha) = (0.06, 0.5, 100.0);
    let n = 60;
    let th_in = t_in - T_REF;
    let mut b = bed(
        n,
        length,
        superficial,
        1.0,
        &[(th_in, 0.0, th_in), (y_in, 0.0, y_in)],
    );
    let fp = FilmParams::paper();
    let air = Psychrometrics::new(101_325.0).expect("air");
    let cg = properties::moist_air_cp(t_in, y_in).expect("cp");
    let h0 = properties::latent_heat_unchecked(T_REF);
    // Lewis number one: beta_m = alpha / c_h, so the films sit at the
    // adiabatic saturation temperature.
    let beta = alpha / cg;
    let tw = air.wet_bulb(t_in, y_in).expect("wet bulb");
    for p in &mut b.particles {
        p.temperature = tw;
        p.film_mass = p.full_cover_mass(&fp);
        p.film_temperature = tw;
    }
    let dt = b.gas.config().dt;
    let u = superficial / EPS;
    let steps = (2.0 * length / u / dt).ceil() as usize * 3 + 2000;
    let v_cell = b.gas.mesh().cell_volume();
    let mut evap = 0.0;
    for _ in 0..steps {
        let th = b.gas.scalars[0].values.clone();
        let yy = b.gas.scalars[1].values.clone();
        evap = 0.0;
        for (k, &c) in b.cells.iter().enumerate() {
            let s = Surroundings {
                temperature: th[c] + T_REF,
                humidity_ratio: yy[c],
                pressure: 101_325.0,
                alpha,
                beta_mass: beta,
                curve: air.curve(),
            };
            let p = &mut b.particles[k];
            let src = film::dry(p, &fp, &s, dt).expect("film step");
            // Kept fully wet: the water evaporated is replaced at the
            // film's temperature (its enthalpy is part of the films', not
            // the gas's).
            p.film_mass = p.full_cover_mass(&fp);
            let energy = src.sensible_heat + src.vapour_enthalpy;
            b.gas.scalars[0].source[c] =
                (energy - src.vapour_mass * h0) * b.count / (b.rho * cg * v_cell * dt);
            b.gas.scalars[1].source[c] = src.vapour_mass * b.count / (b.rho * v_cell * dt);
            evap += src.vapour_mass * b.count / dt;
        }
        b.gas.step().expect("stable column");
    }
    let top = *b.cells.last().expect("cells");
    let area = b.gas.mesh().h().x * b.gas.mesh().h().y;
    let flow = b.rho * superficial * area;
    (
        b.gas.scalars[0].values[top] + T_REF,
        b.gas.scalars[1].values[top],
        evap,
        flow,
    )
}

fn saturation(_: &Options) -> Vec<Quantity> {
    const C: &str = "adiabatic-saturation";
    let (_, rows) = csv(PSYCHROLIB);
    let air = Psychrometrics::new(101_325.0).expect("air");
    let mut v = Vec::new();
    for r in rows {
        let (t_in, y_in, t_lib) = (r[0] + T_REF, r[1], r[2] + T_REF);
        let ((t_out, _, _, _), wall) = timed(|| run_saturation(t_in, y_in));
        let tw = air.wet_bulb(t_in, y_in).expect("wet bulb");
        let label = format!("{:.0} C, Y {y_in}", t_in - T_REF);
        // The psychro crate's wet bulb against PsychroLib: the same ASHRAE
        // equations, 1e-3 K.
        v.push(
            Quantity::absolute(
                C,
                format!("{label}: psychro wet bulb - PsychroLib (K)"),
                0.0,
                tw - t_lib,
                1e-3,
                0.0,
            )
            .param("psychrolib_k", t_lib),
        );
        // The bed's outlet: the gas model's humid heat is constant at the
        // inlet's, c_pa + Y_in c_pv, which is exactly what the adiabatic
        // saturation balance has (ASHRAE 2017 Eq. 35 rearranged:
        // (c_pa + Y_in c_pv)(t - t*) = (Y*_s - Y_in) h_fg(t*)); the bed
        // saturates the gas to exp(-y) ~ 1e-10; what is left is the latent
        // heat correlation (IAPWS-95 against ASHRAE's 2501 - 2.326 t
        // kJ/kg: < 0.02 K). Measured 4e-4 K at 75 C. 0.02 K.
        v.push(
            Quantity::absolute(
                C,
                format!("{label}: outlet temperature - PsychroLib adiabatic saturation (K)"),
                0.0,
                t_out - t_lib,
                0.02,
                wall,
            )
            .param("outlet_k", t_out),
        );
    }
    v
}

fn outlet_balance(_: &Options) -> Vec<Quantity> {
    const C: &str = "outlet-balance";
    let (t_in, y_in) = (348.15, 0.005);
    let ((_, y_out, evap, flow), wall) = timed(|| run_saturation(t_in, y_in));
    // At steady state the gas carries out what the films give; the
    // residual is the approach to the steady state after three flow-through
    // times plus 2,000 steps (measured 2e-5 of the rise). The issue's
    // target: 0.5 %.
    let predicted = y_in + evap / flow;
    vec![
        Quantity::new(
            C,
            "75 C, Y 0.005: outlet Y rise against evaporation / gas mass flow",
            predicted - y_in,
            y_out - y_in,
            5e-3,
            wall,
        )
        .param("outlet_y", y_out)
        .param("evaporation_kg_s", evap),
    ]
}
