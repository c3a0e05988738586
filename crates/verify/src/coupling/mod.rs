//! Verification of `granflow-coupling`.
//!
//! - `terminal-velocity-coupled`: one of the paper's particles falling from
//!   rest in still air at 75 C, two-way coupled on a coarse mesh, against the
//!   single-sphere terminal velocity (Schiller-Naumann);
//! - `packed-bed-coupled`: a DEM bed on the distributor, gas below u_mf:
//!   pressure gradient against Ergun at the bed's measured porosity;
//! - `momentum-conservation`: per interval, the drag impulse the particles
//!   received plus the momentum the gas solver applied from them;
//! - `fluidization-curve`: pressure drop against superficial velocity for a
//!   poured bed, u_mf against Wen-Yu, the plateau against the bed weight.

use granflow_contact::{ContactModel, ContactSpec, Material, WallMaterial};
use granflow_coupling::{Coupling, CouplingConfig, DragUpdate, VoidFraction};
use granflow_dem::fill::lattice_fill;
use granflow_dem::{Dem, DemConfig, Particles};
use granflow_drag::correlations::{Suspension, ergun_pressure_gradient, terminal_velocity};
use granflow_drag::{DragLaw, DragModel, SingleSphere};
use granflow_gas::{Boundary, Gas, GasConfig, Mesh, ModelForm, Side};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

use crate::{Case, Options, Quantity, timed};

mod coarse_grain;
mod fluidization;

use fluidization::{fluidization, fluidization_sweep};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "terminal-velocity-coupled",
            description: "one of the paper's particles falling from rest in still 75 C air, two-way coupled: terminal velocity against Schiller-Naumann",
            run: terminal,
            sweep: None,
        },
        Case {
            name: "packed-bed-coupled",
            description: "a DEM bed on the distributor with gas below u_mf: pressure gradient against Ergun at the measured porosity",
            run: packed,
            sweep: None,
        },
        Case {
            name: "fluidization-curve",
            description: "a poured bed of 2,000 of the paper's particles, gas from 0.2 to 2.4 m/s: u_mf against Wen-Yu, plateau against the bed weight; --sweep: 10,000 particles",
            run: fluidization,
            sweep: Some(fluidization_sweep),
        },
        Case {
            name: coarse_grain::CASE,
            description: "coarse-grained parcels (k real diameters for k^3 particles): a parcel's fall against the real particle's terminal velocity, a parcel bed's Ergun gradient and u_mf against the real bed's, a parcel pair's restitution and contact time",
            run: coarse_grain::parcels,
            sweep: None,
        },
        Case {
            name: "momentum-conservation",
            description: "per coupling interval: drag impulse received by the particles plus the momentum the gas solver applied, zero to round-off",
            run: momentum,
            sweep: None,
        },
    ]
}

fn update_name(u: DragUpdate) -> &'static str {
    match u {
        DragUpdate::EveryStep => "every-step",
        DragUpdate::Frozen => "frozen",
    }
}

const R: f64 = 1.5e-3;
const RHO_P: f64 = 1500.0;

fn material() -> Material {
    granflow_contact::paper::material()
}

fn suspension(gas: &GasConfig) -> Suspension {
    Suspension {
        diameter: 2.0 * R,
        particle_density: RHO_P,
        gas_density: gas.density,
        viscosity: gas.viscosity,
        gravity: 9.81,
    }
}

fn air(dt: f64) -> GasConfig {
    GasConfig {
        gravity: Vector3::new(0.0, 0.0, -9.81),
        pressure_tolerance: 1e-10,
        divergence_tolerance: 1e-12,
        pressure_relaxation: 1.0,
        pressure_coarsening: granflow_gas::Coarsening::Blocks,
        ..GasConfig::air_75c(dt)
    }
}

fn dem_config(dt: f64, lo: Vector3<f64>, hi: Vector3<f64>) -> DemConfig {
    DemConfig {
        gravity: Vector3::new(0.0, 0.0, -9.81),
        wall: WallMaterial::Rigid,
        ..DemConfig::new(dt, 3e-4, lo, hi, material())
    }
}

/// The single-particle ODE `m dv/dt = (m - rho V) g - (C_d Re) mu v pi d / 8`
/// with Schiller-Naumann's `C_d Re` (capped), by RK4 at 1e-4 s: the speed
/// after `t` s from rest.
fn fall_ode(gas: &GasConfig, t: f64) -> f64 {
    let d = 2.0 * R;
    let vol = std::f64::consts::PI / 6.0 * d.powi(3);
    let m = RHO_P * vol;
    let f = |v: f64| {
        let re = gas.density * v * d / gas.viscosity;
        ((m - gas.density * vol) * 9.81
            - SingleSphere::SchillerNaumann.cd_re(re)
                * gas.viscosity
                * v
                * std::f64::consts::PI
                * d
                / 8.0)
            / m
    };
    let h = 1e-4;
    let n = (t / h).round() as usize;
    let mut v = 0.0;
    for _ in 0..n {
        let k1 = f(v);
        let k2 = f(v + 0.5 * h * k1);
        let k3 = f(v + 0.5 * h * k2);
        let k4 = f(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    v
}

fn terminal(opts: &Options) -> Vec<Quantity> {
    let mut out = terminal_with(opts, DragUpdate::EveryStep, 1.0);
    out.extend(terminal_with(opts, DragUpdate::Frozen, 1.0));
    out
}

/// The fall of one particle, or at `k > 1` of one parcel of `k` real
/// diameters (coarse-grained: the drag at the real diameter on the
/// parcel's volume), against the real particle's fall.
fn terminal_with(opts: &Options, update: DragUpdate, k: f64) -> Vec<Quantity> {
    let tag = if k == 1.0 {
        update_name(update).to_string()
    } else {
        format!("{}/k{k}", update_name(update))
    };
    let c_name = if k == 1.0 {
        "terminal-velocity-coupled"
    } else {
        coarse_grain::CASE
    };
    // A column of 0.3 x 0.3 x 45 m in cells of 0.1 x 0.1 x 0.3 m (the
    // particle is 5e-6 of a cell: eps 0.999995), closed below, outlet at the
    // top; the particle falls from rest near the top.
    let t_end = if opts.quick { 1.0 } else { 4.5 };
    let (w, l) = (0.3, 45.0);
    let dem_dt = 2e-5;
    let interval = 10;
    let ((v, steps), wall) = timed(|| {
        let mesh = Mesh::new(Vector3::zeros(), Vector3::new(w, w, l), [3, 3, 150]).expect("mesh");
        let bc = [
            Boundary::wall(),
            Boundary::wall(),
            Boundary::wall(),
            Boundary::wall(),
            Boundary::wall(),
            Boundary::Outlet { pressure: 0.0 },
        ];
        let gas = Gas::new(mesh, bc, air(dem_dt * interval as f64)).expect("valid");
        let mut p = Particles::new();
        p.push(Vector3::new(0.5 * w, 0.5 * w, l - 0.05), k * R, RHO_P)
            .expect("valid");
        let dem = Dem::new(
            p,
            WallSet::new(),
            ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).expect("valid"),
            dem_config(dem_dt, Vector3::zeros(), Vector3::new(w, w, l)),
        )
        .expect("valid");
        let cfg = CouplingConfig {
            drag: DragModel::new(DragLaw::WenYu),
            model: ModelForm::A,
            void_fraction: VoidFraction::Divided,
            eps_min: 0.35,
            interval,
            drag_update: update,
            implicit_drag: false,
            coarse_grain: k,
            void_fraction_spread: 1.0,
        };
        let mut c = Coupling::new(dem, gas, cfg).expect("valid");
        let n = (t_end / (dem_dt * interval as f64)).round() as usize;
        c.run(n).expect("stays in the column");
        (-c.dem.particles.velocity[0].z, n)
    });
    let gas = air(1.0);
    let vt = terminal_velocity(SingleSphere::SchillerNaumann, &suspension(&gas)).expect("v_t");
    let ode = fall_ode(&gas, t_end);
    // 1e-3 against the particle's own ODE (an independent RK4 integration
    // with the same C_d): what remains is Wen-Yu's eps^-3.65 at eps
    // 0.999995 (2e-5), the gas the particle drags along in its cell (~1e-4)
    // and the DEM's explicit drag over a 2e-5 s step. A parcel drags k^3
    // times the gas momentum into the same cell (as its k^3 particles side
    // by side would: 6e-5 measured at k = 1, 5e-4 at k = 2, 1.7e-3 at
    // k = 3): 1e-4 k^3 more.
    let tol = if k == 1.0 {
        1e-3
    } else {
        1e-3 + 1e-4 * k.powi(3)
    };
    let mut out = vec![
        Quantity::new(
            c_name,
            format!("fall_speed_at_{t_end}s_vs_single_particle_ode/{tag}"),
            ode,
            v,
            tol,
            wall,
        )
        .param("intervals", steps)
        .param("drag_law", "wen-yu")
        .param("drag_update", update_name(update))
        .param("coarse_grain", k),
    ];
    if !opts.quick {
        // 1 %: the bar; the fall from rest is 6e-4 short of v_t at
        // 4.5 s (the ODE's own value).
        out.push(
            Quantity::new(
                c_name,
                format!("fall_speed_vs_single_sphere_terminal/{tag}"),
                vt,
                v,
                1e-2,
                wall,
            )
            .param("fall_time_s", t_end)
            .param("ode_speed_at_t", ode),
        );
    }
    out
}

/// The distributor plate and four side planes of a `w x w` box.
fn box_walls(w: f64) -> WallSet {
    let mut walls = WallSet::new();
    let planes = [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(w, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, w, 0.0), -Vector3::y()),
    ];
    for (point, normal) in planes {
        walls.push(Wall::primitive(Primitive::Plane { point, normal }).expect("valid"));
    }
    walls
}

/// A simple-cubic lattice bed of the paper's particles, 16 x 16 x 16
/// (4,096; eps = 1 - pi/6 = 0.476), on the plate of a 48 mm box with cells
/// of 6 mm (2 diameters), gas at `u0` below u_mf. Returns the pressure
/// gradient inside the bed, the measured porosity and the worst momentum
/// mismatch per interval.
fn run_packed(u0: f64, intervals: usize, update: DragUpdate) -> (f64, f64, f64) {
    run_packed_grained(u0, intervals, update, 1)
}

/// [`run_packed`] with parcels of `k` real diameters (`k` dividing 16):
/// `(16 / k)^3` of them in the same lattice bed (the same porosity), cells
/// of 2 parcel diameters.
fn run_packed_grained(u0: f64, intervals: usize, update: DragUpdate, k: usize) -> (f64, f64, f64) {
    let (w, h, l) = (0.048, 0.006 * k as f64, 0.096);
    let r = R * k as f64;
    let n = (16 / k).pow(3);
    let mut p = Particles::new();
    // The eighth parcel of a row sits a parcel's radius from the side
    // wall, which rounds to less than the radius in f64: a nanometre of
    // slack in the box keeps it (the real lattice's box as it was).
    let slack = if k == 1 { 0.0 } else { 1e-9 };
    let walls = box_walls(w + slack);
    let placed = lattice_fill(
        &mut p,
        &walls,
        Vector3::zeros(),
        Vector3::new(w, w, 0.048) + Vector3::repeat(slack),
        n,
        r,
        RHO_P,
        0.0,
    )
    .expect("lattice");
    assert_eq!(placed, n);
    let dem_dt = 2e-6;
    let interval = 100;
    let dem = Dem::new(
        p,
        walls,
        ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.1)).expect("valid"),
        dem_config(
            dem_dt,
            Vector3::repeat(-1e-3),
            Vector3::new(w, w, l) + Vector3::repeat(1e-3),
        ),
    )
    .expect("valid");
    let nc = 8 / k;
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(w, w, l),
        [nc, nc, (l / h).round() as usize],
    )
    .expect("mesh");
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
    let gas = Gas::new(mesh, bc, air(dem_dt * interval as f64)).expect("valid");
    let cfg = CouplingConfig {
        drag: DragModel::new(DragLaw::Ergun),
        model: ModelForm::A,
        void_fraction: VoidFraction::Divided,
        eps_min: 0.35,
        interval,
        drag_update: update,
        implicit_drag: false,
        coarse_grain: k as f64,
        void_fraction_spread: 1.0,
    };
    let mut c = Coupling::new(dem, gas, cfg).expect("valid");
    let mut worst = 0.0f64;
    for _ in 0..intervals {
        let r = c.step().expect("stable");
        let mismatch =
            (r.particle_impulse + r.gas_impulse).norm() / r.particle_impulse.norm().max(1e-300);
        worst = worst.max(mismatch);
    }
    let m = c.gas.mesh();
    // Between the centres of layer 1 and of the layer a cell and a half
    // below the bed's top (48 mm deep: z 9 and 39 mm in cells of 6 mm, 18
    // and 30 mm in cells of 12 mm), inside the bed and away from the eps
    // jump at its surface, whose face spreads the drop over the cells on
    // either side; minus the gas's own hydrostatic gradient.
    let (k0, k1) = (1isize, (0.048 / h).round() as isize - 2);
    let mid = (nc / 2) as isize;
    let dp = c.gas.p[m.idx(mid, mid, k0)] - c.gas.p[m.idx(mid, mid, k1)];
    let grad = dp / ((k1 - k0) as f64 * h) - c.gas.config().density * 9.81;
    let eps = 1.0 - n as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / (w * w * 0.048);
    (grad, eps, worst)
}

fn packed(opts: &Options) -> Vec<Quantity> {
    const C: &str = "packed-bed-coupled";
    let intervals = if opts.quick { 40 } else { 100 };
    let gas = air(1.0);
    [0.2, 0.4, 0.6]
        .into_iter()
        .flat_map(|u0| [(u0, DragUpdate::EveryStep), (u0, DragUpdate::Frozen)])
        .map(|(u0, update)| {
            let ((grad, eps, _), wall) = timed(|| run_packed(u0, intervals, update));
            let want = ergun_pressure_gradient(&suspension(&gas), eps, u0);
            // 3 %: the bar. The bed's eps is uniform (8 particles
            // per cell exactly, divided method); the differences left are
            // the settling of the lattice under its weight and the drag's
            // interpolation to particles that sit at cell corners.
            Quantity::new(
                C,
                format!("pressure_gradient/u{u0}/{}", update_name(update)),
                want,
                grad,
                3e-2,
                wall,
            )
            .param("measured_porosity", eps)
            .param("drag_update", update_name(update))
            .param("particles", 4096)
            .param("cells_per_diameter", 0.5)
            .param("intervals", intervals)
        })
        .collect()
}

fn momentum(opts: &Options) -> Vec<Quantity> {
    const C: &str = "momentum-conservation";
    let intervals = if opts.quick { 20 } else { 60 };
    let ((_, _, worst), wall) = timed(|| run_packed(0.6, intervals, DragUpdate::EveryStep));
    // The sink is the sum of the particles' drag impulses distributed with
    // weights that sum to 1, and the gas solver gives each cell's source to
    // its open faces in full: the two agree to the round-off of summing
    // 4,096 impulses (1e-13 relative).
    vec![
        Quantity::absolute(
            C,
            "max_relative_mismatch_per_interval",
            0.0,
            worst,
            1e-12,
            wall,
        )
        .param("intervals", intervals)
        .param("particles", 4096),
    ]
}
