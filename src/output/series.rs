//! The time series of a run: one row per `output.every` seconds.

use std::f64::consts::PI;

use crate::apparatus;
use crate::simulation::Simulation;

/// One row of `timeseries.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Observation {
    /// Coupled time (s).
    pub time: f64,
    /// Pressure drop over the bed (Pa).
    pub pressure_drop: f64,
    /// It over the bed's weight per plate area (buoyancy deducted).
    pub dp_over_weight: f64,
    /// Bed height: the 95th percentile of particle centre heights (m).
    pub bed_height: f64,
    /// Particles in the spray zone.
    pub in_spray_zone: usize,
    /// Particles in the draft tube's bore.
    pub in_tube: usize,
    /// Their mean vertical velocity (m/s).
    pub tube_vz: f64,
    /// Mean vertical velocity of the particles outside the tube's radius
    /// (the annulus) (m/s).
    pub annulus_vz: f64,
    /// Solids flux up the tube, `sum m v_z / L` over its particles (kg/s).
    pub tube_flux: f64,
    /// Particle volume held by the eps clamp (m3).
    pub clamped_volume: f64,
    /// Suspension sprayed so far (kg).
    pub sprayed: f64,
    /// Deposited so far (kg).
    pub deposited: f64,
    /// Overspray so far (kg).
    pub overspray: f64,
    /// Coefficient of variation of the suspension deposited per particle
    /// so far (the coating CV; 0 before any deposition; NaN in a row kept
    /// from a run that did not record it).
    pub coating_cv: f64,
    /// Mean speed of the particles in the spray zone at its last sample
    /// (m/s; 0 with none inside; NaN in a row kept from a run that did not
    /// record it).
    pub zone_speed: f64,
    /// Relative residual of the last gas step's volume balance.
    pub gas_residual: f64,
    /// Gas sub-steps of the last step.
    pub substeps: u32,
    /// Pressure iterations of the last step.
    pub pressure_iterations: usize,
    /// Wall time of the run so far (s).
    pub wall_s: f64,
    /// Particle-steps per second since the gas started.
    pub particle_steps_per_s: f64,
    /// Liquid bridges now (0 without a binder, and in a row kept from a
    /// run that did not record it).
    pub bridges: usize,
    /// Bonds now.
    pub bonds: usize,
    /// Agglomerates now: connected sets of bonds of two or more
    /// particles.
    pub agglomerates: usize,
}

impl Observation {
    /// The CSV header.
    pub const HEADER: &'static str = "time_s,pressure_drop_pa,dp_over_weight,bed_height_m,in_spray_zone,in_tube,tube_vz_m_s,annulus_vz_m_s,tube_flux_kg_s,clamped_volume_m3,sprayed_kg,deposited_kg,overspray_kg,gas_balance_residual,gas_substeps,pressure_iterations,wall_s,particle_steps_per_s,coating_cv,spray_zone_speed_m_s,bridges,bonds,agglomerates";

    /// The row.
    pub fn csv(&self) -> String {
        format!(
            "{:.6},{:.4},{:.5},{:.5},{},{},{:.5},{:.5},{:.6},{:.4e},{:.6e},{:.6e},{:.6e},{:.3e},{},{},{:.2},{:.4e},{:.5},{:.5},{},{},{}",
            self.time,
            self.pressure_drop,
            self.dp_over_weight,
            self.bed_height,
            self.in_spray_zone,
            self.in_tube,
            self.tube_vz,
            self.annulus_vz,
            self.tube_flux,
            self.clamped_volume,
            self.sprayed,
            self.deposited,
            self.overspray,
            self.gas_residual,
            self.substeps,
            self.pressure_iterations,
            self.wall_s,
            self.particle_steps_per_s,
            self.coating_cv,
            self.zone_speed,
            self.bridges,
            self.bonds,
            self.agglomerates
        )
    }
}

impl Observation {
    /// A row of `timeseries.csv` read back (a restart into the same folder
    /// keeps the rows before it; a row of a layout before the coating CV
    /// or the spray-zone speed column keeps a NaN there); `None` for a line
    /// of another layout.
    pub fn parse(line: &str) -> Option<Self> {
        let v: Vec<&str> = line.split(',').collect();
        if !(18..=23).contains(&v.len()) {
            return None;
        }
        let f = |k: usize| v[k].trim().parse::<f64>().ok();
        let u = |k: usize| v[k].trim().parse::<usize>().ok();
        Some(Self {
            time: f(0)?,
            pressure_drop: f(1)?,
            dp_over_weight: f(2)?,
            bed_height: f(3)?,
            in_spray_zone: u(4)?,
            in_tube: u(5)?,
            tube_vz: f(6)?,
            annulus_vz: f(7)?,
            tube_flux: f(8)?,
            clamped_volume: f(9)?,
            sprayed: f(10)?,
            deposited: f(11)?,
            overspray: f(12)?,
            gas_residual: f(13)?,
            substeps: v[14].trim().parse().ok()?,
            pressure_iterations: u(15)?,
            wall_s: f(16)?,
            particle_steps_per_s: f(17)?,
            coating_cv: if v.len() >= 19 { f(18)? } else { f64::NAN },
            zone_speed: if v.len() >= 20 { f(19)? } else { f64::NAN },
            bridges: if v.len() >= 23 { u(20)? } else { 0 },
            bonds: if v.len() >= 23 { u(21)? } else { 0 },
            agglomerates: if v.len() >= 23 { u(22)? } else { 0 },
        })
    }
}

/// The bed's weight per plate area less buoyancy (Pa).
pub fn weight_per_area(sim: &Simulation) -> f64 {
    let p = &sim.dem().particles;
    let rho_g = sim.apparatus.gas_density;
    let rho_p = sim.scene.particles.density;
    let m: f64 = p.mass.iter().sum();
    let area = PI * sim.scene.chamber_radius(0.0).powi(2);
    m * (1.0 - rho_g / rho_p) * 9.81 / area
}

/// Observe the simulation now.
pub fn observe(sim: &Simulation, wall_s: f64, particle_steps_per_s: f64) -> Observation {
    let p = &sim.dem().particles;
    let n = p.len();
    let mut z: Vec<f64> = p.position.iter().map(|x| x.z).collect();
    let k = ((0.95 * n as f64) as usize).min(n.saturating_sub(1));
    let bed_height = if n > 0 {
        *z.select_nth_unstable_by(k, f64::total_cmp).1
    } else {
        0.0
    };
    let (mut in_tube, mut vz_tube, mut flux) = (0usize, 0.0, 0.0);
    let (mut n_ann, mut vz_ann) = (0usize, 0.0);
    // In a tube's bore (the flux summed over the tubes), or in the
    // annulus: outside every tube's wall, below the highest rim.
    let tubes = &sim.apparatus.tubes;
    let rim = tubes
        .iter()
        .map(|t| t.top)
        .fold(f64::NEG_INFINITY, f64::max);
    if !tubes.is_empty() {
        for i in 0..n {
            let x = &p.position[i];
            let vz = p.velocity[i].z;
            if let Some(t) = tubes.iter().find(|t| t.contains(x)) {
                in_tube += 1;
                vz_tube += vz;
                flux += p.mass[i] * vz / (t.top - t.bottom);
            } else if x.z < rim
                && tubes
                    .iter()
                    .all(|t| t.axis_distance2(x) > t.outer * t.outer)
            {
                n_ann += 1;
                vz_ann += vz;
            }
        }
    }
    let (dp, residual) = match sim.gas() {
        Some(g) => (
            apparatus::bed_pressure_drop(g),
            sim.last.gas.relative_residual(),
        ),
        None => (0.0, 0.0),
    };
    let w = weight_per_area(sim);
    let (sprayed, deposited, overspray, in_zone, coating_cv) =
        sim.spray.as_ref().map_or((0.0, 0.0, 0.0, 0, 0.0), |s| {
            (
                s.totals.sprayed,
                s.totals.deposited,
                s.totals.overspray,
                s.in_zone,
                granflow_spray::stats::coefficient_of_variation(&s.deposited),
            )
        });
    let wet = sim.dem().wet_stats();
    let agglomerates = if wet.bonds > 0 {
        let mut labels = sim.dem().agglomerates();
        labels.sort_unstable();
        labels
            .chunk_by(|a, b| a == b)
            .filter(|c| c.len() > 1)
            .count()
    } else {
        0
    };
    let (mut zone_n, mut zone_v) = (0usize, 0.0);
    if let Some(s) = &sim.spray {
        let inside = s.tracker.inside();
        for (id, v) in p.id.iter().zip(&p.velocity) {
            if inside.get(*id as usize).copied().unwrap_or(false) {
                zone_n += 1;
                zone_v += v.norm();
            }
        }
    }
    Observation {
        time: sim.time,
        pressure_drop: dp,
        dp_over_weight: if w > 0.0 { dp / w } else { 0.0 },
        bed_height,
        in_spray_zone: in_zone,
        in_tube,
        tube_vz: if in_tube > 0 {
            vz_tube / in_tube as f64
        } else {
            0.0
        },
        annulus_vz: if n_ann > 0 {
            vz_ann / n_ann as f64
        } else {
            0.0
        },
        tube_flux: flux,
        clamped_volume: sim.last.clamped_volume,
        sprayed,
        deposited,
        overspray,
        coating_cv,
        zone_speed: if zone_n > 0 {
            zone_v / zone_n as f64
        } else {
            0.0
        },
        gas_residual: residual,
        substeps: sim.last.substeps,
        pressure_iterations: sim.last.pressure_iterations,
        wall_s,
        particle_steps_per_s,
        bridges: wet.bridges,
        bonds: wet.bonds,
        agglomerates,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back_in_every_layout() {
        let row = Observation {
            time: 0.25,
            in_spray_zone: 3,
            deposited: 1.5e-6,
            coating_cv: 2.125,
            zone_speed: 1.75,
            substeps: 1,
            pressure_iterations: 7,
            bridges: 4,
            bonds: 2,
            agglomerates: 1,
            ..Default::default()
        };
        let full = row.csv();
        let back = Observation::parse(&full).expect("its own row");
        assert_eq!(back.coating_cv, 2.125);
        assert_eq!(back.zone_speed, 1.75);
        assert_eq!(back.in_spray_zone, 3);
        assert_eq!((back.bridges, back.bonds, back.agglomerates), (4, 2, 1));
        // The layouts before the columns: kept, the new values not recorded.
        let line = full.rsplitn(4, ',').last().expect("columns");
        let before_binder = Observation::parse(line).expect("row without the binder");
        assert_eq!(before_binder.zone_speed, 1.75);
        assert_eq!(before_binder.bridges, 0);
        let before_speed = line.rsplit_once(',').expect("columns").0;
        let old = Observation::parse(before_speed).expect("row without speed");
        assert!(old.zone_speed.is_nan() && old.coating_cv == 2.125);
        let before_cv = before_speed.rsplit_once(',').expect("columns").0;
        let older = Observation::parse(before_cv).expect("row without the CV");
        assert!(older.coating_cv.is_nan() && older.zone_speed.is_nan());
        assert_eq!(
            Observation::HEADER.split(',').count(),
            full.split(',').count()
        );
    }
}
