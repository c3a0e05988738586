//! `fluidization-curve`: a coupled packed bed whose superficial velocity is
//! raised step by step through minimum fluidization, the bed's pressure
//! drop over its weight per area against Ergun's fixed-bed line and
//! Wen-Yu's u_mf.

//! - `fluidization-curve`: pressure drop against superficial velocity for a
//!   poured bed, u_mf against Wen-Yu, the plateau against the bed weight.

use crate::{Options, Quantity, timed};
use granflow_contact::{ContactModel, ContactSpec};
use granflow_coupling::{Coupling, CouplingConfig, VoidFraction};
use granflow_dem::fill::random_fill;
use granflow_dem::{Dem, Particles};
use granflow_drag::correlations::minimum_fluidization_wen_yu;
use granflow_drag::{DragLaw, DragModel};
use granflow_gas::{Boundary, Gas, Mesh, ModelForm, Side};
use granflow_walls::{Primitive, Wall};
use nalgebra::Vector3;

use super::*;

/// What a fluidization run measured.
pub struct FluidizationCurve {
    /// (superficial velocity, bed pressure drop over weight per area).
    pub points: Vec<(f64, f64)>,
    /// u_mf from the curve: the fixed-bed branch (a U + b U^2 fitted to the
    /// points below 0.8 of the weight) reaching the weight.
    pub u_mf: f64,
    /// Mean pressure drop over weight per area above 1.5 u_mf.
    pub plateau: f64,
    /// Porosity of the settled bed.
    pub porosity: f64,
    /// Bed weight less buoyancy over the area (Pa).
    pub weight_per_area: f64,
    /// DEM, coupling, gas wall seconds.
    pub timing: (f64, f64, f64),
}

/// `n` of the paper's particles poured into a `w x w` box and settled,
/// then gas (Gidaspow drag, cells of 2 diameters) at superficial velocities
/// from 0.2 to 2.4 m/s, each held `hold` s (8 `hold` above 1.6 m/s where
/// `plateau` asks for the fluidized plateau): the bed pressure drop (from
/// the distributor face to the outlet, less the gas's hydrostatic part)
/// averaged over the second half of each hold (the last three quarters of
/// the long ones).
pub fn fluidization_curve(n: usize, w: f64, hold: f64, plateau: bool) -> FluidizationCurve {
    let (h, l) = (0.006, 0.15);
    let nc = (w / h).round() as usize;
    let w = nc as f64 * h;
    let mut walls = box_walls(w);
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::new(0.0, 0.0, l),
            normal: -Vector3::z(),
        })
        .expect("valid"),
    );
    let vp = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let fill_h = (n as f64 * vp / (0.25 * w * w)).min(l - 0.01);
    let mut p = Particles::new();
    random_fill(
        &mut p,
        &walls,
        Vector3::repeat(R),
        Vector3::new(w - R, w - R, fill_h),
        n,
        |_| R,
        RHO_P,
        1e-4,
        17,
    )
    .expect("loose fill fits");
    let dem_dt = 4e-6;
    let interval = 50;
    let mut dem = Dem::new(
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
    // Settle: the fall plus 0.08 s.
    let settle = ((2.0 * fill_h / 9.81).sqrt() + 0.08) / dem_dt;
    dem.run(settle as usize).expect("settles");
    let top = dem
        .particles
        .position
        .iter()
        .map(|x| x.z + R)
        .fold(0.0, f64::max);
    let mesh = Mesh::new(
        Vector3::zeros(),
        Vector3::new(w, w, l),
        [nc, nc, (l / h) as usize],
    )
    .expect("mesh");
    let side = Side {
        axis: 2,
        high: false,
    };
    let bc = [
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::Slip,
        Boundary::inlet_uniform(&mesh, side, 0.0),
        Boundary::Outlet { pressure: 0.0 },
    ];
    let mut gcfg = air(dem_dt * interval as f64);
    gcfg.max_substeps = 4;
    gcfg.pressure_tolerance = 1e-8;
    gcfg.divergence_tolerance = 1e-9;
    let gas = Gas::new(mesh, bc, gcfg).expect("valid");
    let cfg = CouplingConfig {
        drag: DragModel::new(DragLaw::Gidaspow),
        model: ModelForm::A,
        void_fraction: VoidFraction::Divided,
        eps_min: 0.3,
        interval,
        drag_update: granflow_coupling::DragUpdate::EveryStep,
        implicit_drag: false,
        coarse_grain: 1.0,
        void_fraction_spread: 1.0,
    };
    let mut c = Coupling::new(dem, gas, cfg).expect("valid");
    let area = w * w;
    let weight = n as f64 * vp * (RHO_P - gcfg.density) * 9.81 / area;
    let porosity = 1.0 - n as f64 * vp / (area * (top - 0.5 * R));
    let per_hold = (hold / gcfg.dt).round() as usize;
    let mut points = Vec::new();
    // Where the plateau is checked, the fluidized points are held 8 times
    // longer and averaged over their last three quarters: a bubbling or
    // slugging bed's pressure drop fluctuates by tens of per cent about the
    // weight. Where only u_mf is checked (from the fixed-bed points), they
    // get the plain hold.
    for u in [0.2, 0.4, 0.6, 0.8, 1.0, 1.1, 1.2, 1.4, 1.8, 2.4] {
        let mesh = c.gas.mesh().clone();
        c.gas
            .set_boundary(side, Boundary::inlet_uniform(&mesh, side, u))
            .expect("valid inlet");
        let mut sum = 0.0;
        let mut k = 0;
        let (steps, from) = if plateau && u > 1.6 {
            (8 * per_hold, 2 * per_hold)
        } else {
            (per_hold, per_hold / 2)
        };
        for step in 0..steps {
            c.run(1).expect("stable");
            if step >= from {
                let m = c.gas.mesh();
                let mut p0 = 0.0;
                for j in 0..nc as isize {
                    for i in 0..nc as isize {
                        p0 += 1.5 * c.gas.p[m.idx(i, j, 0)] - 0.5 * c.gas.p[m.idx(i, j, 1)];
                    }
                }
                p0 /= (nc * nc) as f64;
                sum += p0 - gcfg.density * 9.81 * l;
                k += 1;
            }
        }
        points.push((u, sum / k as f64 / weight));
    }
    // Fixed-bed branch: least squares of dp/W = a U + b U^2 over the first
    // points, up to the first at 0.8 of the weight or above.
    let fixed: Vec<&(f64, f64)> = points.iter().take_while(|p| p.1 < 0.8).collect();
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &&(u, y) in &fixed {
        s11 += u * u;
        s12 += u * u * u;
        s22 += u * u * u * u;
        r1 += u * y;
        r2 += u * u * y;
    }
    let det = s11 * s22 - s12 * s12;
    let (a, b) = ((r1 * s22 - r2 * s12) / det, (s11 * r2 - s12 * r1) / det);
    let u_mf = if b.abs() > 1e-12 {
        (-a + (a * a + 4.0 * b).sqrt()) / (2.0 * b)
    } else {
        1.0 / a
    };
    let high: Vec<f64> = points
        .iter()
        .filter(|p| p.0 >= 1.5 * u_mf)
        .map(|p| p.1)
        .collect();
    let plateau = high.iter().sum::<f64>() / high.len().max(1) as f64;
    let t = c.timing();
    FluidizationCurve {
        points,
        u_mf,
        plateau,
        porosity,
        weight_per_area: weight,
        timing: (t.dem_s, t.coupling_s, t.gas_s),
    }
}

pub(super) fn fluidization_quantities(n: usize, w: f64, hold: f64, plateau: bool) -> Vec<Quantity> {
    const C: &str = "fluidization-curve";
    let (f, wall) = timed(|| fluidization_curve(n, w, hold, plateau));
    let gas = air(1.0);
    let wen_yu = minimum_fluidization_wen_yu(&suspension(&gas)).expect("u_mf");
    let curve: Vec<String> = f
        .points
        .iter()
        .map(|(u, y)| format!("{u}:{y:.4}"))
        .collect();
    let mut out = vec![
        // 10 %: the bar. Wen & Yu's correlation stands for beds of
        // eps_mf ~ 0.4-0.45; this poured bed's porosity is in the params.
        Quantity::new(C, format!("u_mf_vs_wen_yu/n{n}"), wen_yu, f.u_mf, 0.1, wall)
            .param("particles", n)
            .param("bed_porosity", f.porosity)
            .param("hold_s", hold)
            .param("curve_u_dp_over_weight", curve.join(" ")),
    ];
    if plateau {
        // 2 %: the bar; above u_mf the bed hangs on the gas.
        out.push(
            Quantity::new(
                C,
                format!("plateau_dp_over_weight/n{n}"),
                1.0,
                f.plateau,
                2e-2,
                wall,
            )
            .param("weight_per_area_pa", f.weight_per_area)
            .param("dem_s", f.timing.0)
            .param("coupling_s", f.timing.1)
            .param("gas_s", f.timing.2),
        );
    }
    out
}

pub(super) fn fluidization(_: &Options) -> Vec<Quantity> {
    // The plateau of this narrow (16-diameter) bed slugs: its pressure drop
    // swings between 0.7 and 1.3 of the weight over the holds CI affords
    // (measured 0.84 and 0.69 at 1.8 and 2.4 m/s over 0.18 s), so it is
    // reported in the curve, and checked in the sweep's wider bed.
    fluidization_quantities(2000, 0.048, 0.03, false)
}

pub(super) fn fluidization_sweep(_: &Options) -> Vec<Quantity> {
    fluidization_quantities(10_000, 0.108, 0.1, true)
}
