//! Scene-level verification cases: they need the assembled granulator, so
//! they live here rather than in `granflow-verify` (which the physics
//! crates' cases use and which must not depend on this crate).
//!
//! - `apparatus-flow-balance`: each distributor zone passes its velocity
//!   times its exact annulus area whatever the stair-step of the mesh, the
//!   plate passes the scene's fluidization flow and the nozzle its
//!   atomizing flow; in a coupled run, what enters (plate and nozzle)
//!   leaves through the outlet or stays as the change of the gas volume
//!   (continuity, summed over the mesh);
//! - `restart-bit-identical`: a run of `2T` and a run of `T`, a checkpoint,
//!   a restart from it and `T` more end with the same particles and gas
//!   fields, bit for bit.
//! - `hmt-water-balance` and `hmt-energy-balance`: the tiny Wurster with
//!   heat and mass transfer, sprayed and drying: water sprayed = films +
//!   vapour in the gas + vapour out + overspray and refused, and enthalpy
//!   in = out + held, every gas step, to round-off (the worst step over the
//!   run's throughput).
//! - `spray-apparatus-contrast` ([`contrast`]): the quick scenes restored
//!   at their statistics start and run through a window: the Wurster's
//!   residence per pass and per wetted particle narrower than the
//!   top-spray's.
//! - `stl-apparatus-matches-analytic` ([`stl`]): the quick Wurster as STL
//!   meshes and as analytic walls, one apparatus: blocked cells, leaks and
//!   a coupled window from one state.

pub mod contrast;
pub mod stl;

use std::time::Instant;

use granflow_verify::{Case, Options, Quantity};

use crate::apparatus::Apparatus;
use crate::checkpoint;
use crate::scene::Scene;
use crate::simulation::Simulation;

const TINY: &str = include_str!("../tests/data/tiny_wurster.toml");
const TINY_HMT: &str = include_str!("../tests/data/tiny_wurster_hmt.toml");
const WURSTER: &str = include_str!("../scenes/wurster.toml");
const TOP_SPRAY: &str = include_str!("../scenes/top_spray.toml");
const WURSTER_QUICK: &str = include_str!("../scenes/wurster_quick.toml");
const TOP_SPRAY_QUICK: &str = include_str!("../scenes/top_spray_quick.toml");

/// The scene-level cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "apparatus-flow-balance",
            description: "plate zones, plate and nozzle flows against the scene's numbers; gas volume in = out + accumulation in a coupled run",
            run: flow_balance,
            sweep: None,
        },
        Case {
            name: "restart-bit-identical",
            description: "T + checkpoint + restart + T equals 2T bit for bit (tiny coupled Wurster)",
            run: restart,
            sweep: None,
        },
        Case {
            name: "hmt-water-balance",
            description: "sprayed water = films + vapour in the gas + vapour out + overspray, every gas step, to round-off (tiny Wurster with heat)",
            run: hmt_water,
            sweep: None,
        },
        Case {
            name: "hmt-energy-balance",
            description: "enthalpy in (plate, nozzle, suspension) = out + held in gas, particles and films, every gas step, to round-off (tiny Wurster with heat)",
            run: hmt_energy,
            sweep: None,
        },
        Case {
            name: "spray-apparatus-contrast",
            description: "quick Wurster and top-spray from their statistics start: 0.1 s of statistics: the Wurster's pass-time CV at most 0.8 of the top-spray's, its wetted-residence CV below it (the paper's Figs. 5-6)",
            run: contrast::run,
            sweep: None,
        },
        Case {
            name: "stl-apparatus-matches-analytic",
            description: "quick Wurster as STL meshes against its analytic walls: blocked gas cells within a layer, no leak at 11 m/s, and from one circulating state the same tube flux, bed height and median pass within the window scatter",
            run: stl::run,
            sweep: None,
        },
    ]
}

/// The tiny heat run: (worst water residual / water in, worst energy
/// residual / enthalpy in, water in (kg), evaporated (kg), gas steps).
fn hmt_run(steps: usize) -> Result<(f64, f64, f64, f64, usize), String> {
    let scene = Scene::load(TINY_HMT, "tiny-hmt").map_err(|e| e.to_string())?;
    let mut s = settled(scene)?;
    let (mut w, mut e) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        s.step().map_err(|e| e.to_string())?;
        let (h, g) = (s.heat.as_ref().ok_or("no heat")?, s.gas().ok_or("no gas")?);
        w = w.max(h.water_balance(g, s.suspension_totals()).residual.abs());
        e = e.max(h.energy_balance(g).residual.abs());
    }
    let (h, g) = (s.heat.as_ref().ok_or("no heat")?, s.gas().ok_or("no gas")?);
    let wb = h.water_balance(g, s.suspension_totals());
    let eb = h.energy_balance(g);
    Ok((
        w / wb.inflow,
        e / eb.inflow,
        wb.inflow,
        h.totals.evaporated,
        steps,
    ))
}

fn hmt_water(_: &Options) -> Vec<Quantity> {
    const CASE: &str = "hmt-water-balance";
    let t = Instant::now();
    match hmt_run(60) {
        // Contents are sums over ~1e3 cells and 300 films, about ten times
        // the run's throughput; f64 rounds them at ~1e-16: 1e-10 (the
        // issue's target) leaves a factor 1e4.
        Ok((w, _, inflow, evap, n)) => vec![
            Quantity::absolute(
                CASE,
                "worst |in - out - held| / in over the gas steps",
                0.0,
                w,
                1e-10,
                t.elapsed().as_secs_f64(),
            )
            .param("gas_steps", n)
            .param("water_in_kg", inflow)
            .param("evaporated_kg", evap),
        ],
        Err(e) => failed(CASE, "tiny heat run", e),
    }
}

fn hmt_energy(_: &Options) -> Vec<Quantity> {
    const CASE: &str = "hmt-energy-balance";
    let t = Instant::now();
    match hmt_run(60) {
        // The same bookkeeping in J of the model's gas enthalpy
        // (c_h theta + h_fg(0 C) Y, see granflow::heat): closes to
        // round-off; the 0.1 % is the target for the real moist-air
        // enthalpy, which the constant humid heat meets exactly at
        // adiabatic saturation (adiabatic-saturation case).
        Ok((_, e, _, _, n)) => vec![
            Quantity::absolute(
                CASE,
                "worst |in - out - held| / in over the gas steps",
                0.0,
                e,
                1e-10,
                t.elapsed().as_secs_f64(),
            )
            .param("gas_steps", n),
        ],
        Err(e) => failed(CASE, "tiny heat run", e),
    }
}

fn settled(scene: Scene) -> Result<Simulation, String> {
    let mut s = Simulation::new(scene).map_err(|e| e.to_string())?;
    s.settle(|_, _| {}).map_err(|e| e.to_string())?;
    s.start_gas().map_err(|e| e.to_string())?;
    Ok(s)
}

fn failed(case: &'static str, what: &str, e: String) -> Vec<Quantity> {
    vec![Quantity::new(
        case,
        format!("{what}: {e}"),
        1.0,
        f64::NAN,
        0.0,
        0.0,
    )]
}

fn flow_balance(_: &Options) -> Vec<Quantity> {
    const CASE: &str = "apparatus-flow-balance";
    let mut out = Vec::new();
    for (name, text) in [
        ("wurster", WURSTER),
        ("top-spray", TOP_SPRAY),
        ("wurster-quick", WURSTER_QUICK),
        ("top-spray-quick", TOP_SPRAY_QUICK),
    ] {
        let t = Instant::now();
        let built = Scene::load(text, name).and_then(|s| Apparatus::build(&s).map(|a| (s, a)));
        let (scene, app) = match built {
            Ok(x) => x,
            Err(e) => return failed(CASE, name, e.to_string()),
        };
        let wall = t.elapsed().as_secs_f64();
        for (k, z) in app.zones.iter().enumerate() {
            // The faces' speeds are scaled to the exact area: equal to a
            // few ulps of a sum over a few hundred faces.
            out.push(
                Quantity::new(
                    CASE,
                    format!("{name} zone {k} flow (m3/s) vs velocity x area"),
                    z.velocity * z.area,
                    z.flow,
                    1e-12,
                    wall,
                )
                .param("scene", name)
                .param("stair_step_area_error", (z.face_area - z.area) / z.area),
            );
        }
        if let Some(q) = scene.operating_flow_rate() {
            // The scene's zone velocities are Table 1's rounded numbers:
            // they pass the scene's flow to the 1 % the validation allows.
            out.push(
                Quantity::new(
                    CASE,
                    format!("{name} plate flow (m3/s) vs gas.flow_rate"),
                    q,
                    app.plate_flow(),
                    1e-2,
                    wall,
                )
                .param("scene", name),
            );
        }
        out.push(
            Quantity::new(
                CASE,
                format!("{name} nozzle flow (m3/s)"),
                scene
                    .parts()
                    .nozzles
                    .iter()
                    .map(|n| n.flow_rate)
                    .sum::<f64>(),
                app.nozzle_flow(),
                1e-15,
                wall,
            )
            .param("scene", name),
        );
    }
    let t = Instant::now();
    let tiny = match Scene::load(TINY, "tiny")
        .map_err(|e| e.to_string())
        .and_then(settled)
    {
        Ok(s) => s,
        Err(e) => return failed(CASE, "tiny coupled run", e),
    };
    let mut sim = tiny;
    let mut worst = 0.0f64;
    for _ in 0..20 {
        if let Err(e) = sim.step() {
            return failed(CASE, "tiny coupled run", e.to_string());
        }
        worst = worst.max(sim.last.gas.relative_residual().abs());
    }
    // Continuity is solved to the pressure tolerance (relative, the scene's
    // default 1e-6): the global balance closes to below it, not to
    // round-off (3.9e-7 of the inflow measured at 1e-6, 1.9e-9 at 1e-8), so
    // the solve's own tolerance is the bound.
    let tolerance = sim.scene.gas.pressure_tolerance;
    out.push(
        Quantity::absolute(
            CASE,
            "tiny Wurster: (in - out - accumulation) / in, worst of 20 gas steps",
            0.0,
            worst,
            tolerance,
            t.elapsed().as_secs_f64(),
        )
        .param("gas_steps", 20),
    );
    out
}

fn restart(_: &Options) -> Vec<Quantity> {
    const CASE: &str = "restart-bit-identical";
    let t = Instant::now();
    let scene = match Scene::load(TINY, "tiny") {
        Ok(s) => s,
        Err(e) => return failed(CASE, "scene", e.to_string()),
    };
    let result = (|| -> Result<(f64, f64, usize), String> {
        let mut a = settled(scene.clone())?;
        let start = checkpoint::to_bytes(&a);
        for _ in 0..20 {
            a.step().map_err(|e| e.to_string())?;
        }
        let mut b =
            checkpoint::from_bytes(&start, scene.clone(), "start").map_err(|e| e.to_string())?;
        for _ in 0..10 {
            b.step().map_err(|e| e.to_string())?;
        }
        let mid = checkpoint::to_bytes(&b);
        let mut c =
            checkpoint::from_bytes(&mid, scene.clone(), "middle").map_err(|e| e.to_string())?;
        for _ in 0..10 {
            c.step().map_err(|e| e.to_string())?;
        }
        let (pa, pc) = (&a.dem().particles, &c.dem().particles);
        let dx = pa
            .position
            .iter()
            .zip(&pc.position)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max);
        let (ga, gc) = (a.gas().ok_or("no gas")?, c.gas().ok_or("no gas")?);
        let mut du = 0.0f64;
        let mut differing = 0;
        for k in 0..3 {
            for (x, y) in ga.u[k].iter().zip(&gc.u[k]) {
                du = du.max((x - y).abs());
                differing += usize::from(x.to_bits() != y.to_bits());
            }
        }
        for (x, y) in pa.position.iter().zip(&pc.position) {
            differing += (0..3).filter(|&k| x[k].to_bits() != y[k].to_bits()).count();
        }
        Ok((dx, du, differing))
    })();
    let wall = t.elapsed().as_secs_f64();
    match result {
        Ok((dx, du, n)) => vec![
            Quantity::absolute(CASE, "largest position difference (m)", 0.0, dx, 0.0, wall)
                .param("intervals", 20),
            Quantity::absolute(
                CASE,
                "largest gas velocity difference (m/s)",
                0.0,
                du,
                0.0,
                wall,
            ),
            Quantity::absolute(CASE, "values not bit-identical", 0.0, n as f64, 0.0, wall),
        ],
        Err(e) => failed(CASE, "run", e),
    }
}
