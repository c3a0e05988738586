//! Checks of the state: the domain, the start (coincident and deeply
//! overlapping particles), the time step against the Rayleigh step, and
//! particles leaving the domain.

use super::*;

impl Dem {
    pub(super) fn check_bounds(&self) -> Result<(), DemError> {
        let (lo, hi) = (self.cfg.lo, self.cfg.hi);
        let inside = |x: &Vector3<f64>| (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k]);
        if self.particles.position.par_iter().all(inside) {
            return Ok(());
        }
        let out: Vec<usize> = (0..self.particles.len())
            .filter(|&i| {
                let x = self.particles.position[i];
                !(0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
            })
            .collect();
        let ratio = self.cfg.dt / self.smallest_rayleigh_step();
        let p = &self.particles;
        let finite = |i: usize| {
            p.position[i].iter().all(|c| c.is_finite())
                && p.velocity[i].iter().all(|c| c.is_finite())
        };
        if let Some(i) = out.iter().copied().find(|&i| !finite(i)) {
            let (x, v) = (p.position[i], p.velocity[i]);
            return Err(DemError::NonFinite {
                i,
                step: self.stats.steps,
                position: [x.x, x.y, x.z],
                velocity: [v.x, v.y, v.z],
                dt: self.cfg.dt,
                ratio,
            });
        }
        if let Some(&first) = out.first() {
            let x = self.particles.position[first];
            return Err(DemError::OutOfBounds {
                count: out.len(),
                first,
                position: [x.x, x.y, x.z],
                dt: self.cfg.dt,
                ratio,
            });
        }
        Ok(())
    }

    /// The Rayleigh step of the smallest particle (s; infinite without
    /// particles).
    pub(super) fn smallest_rayleigh_step(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter_map(|i| {
                let r = p.radius[i];
                let rho = p.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
                granflow_contact::Sphere::new(r, rho, self.cfg.material)
                    .ok()
                    .map(|s| granflow_contact::rayleigh_time_step(&s))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Refuse particles at the same position (no contact normal) and
    /// overlaps above `max_initial_overlap` of the smaller radius.
    pub(super) fn check_start(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let limit = self.cfg.max_initial_overlap;
        for &(i, j) in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            let d = (p.position[i] - p.position[j]).norm();
            if d == 0.0 {
                let x = p.position[i];
                return Err(DemError::Coincident {
                    i,
                    j,
                    position: [x.x, x.y, x.z],
                });
            }
            let tolerance = limit * p.radius[i].min(p.radius[j]);
            let overlap = p.radius[i] + p.radius[j] - d;
            if overlap > tolerance {
                return Err(DemError::InitialOverlap {
                    i,
                    j,
                    overlap,
                    tolerance,
                });
            }
        }
        Ok(())
    }

    pub(super) fn inside(&self, x: &Vector3<f64>) -> bool {
        (0..3).all(|k| x[k] >= self.cfg.lo[k] && x[k] <= self.cfg.hi[k])
    }

    /// Remove the particles outside the domain (their contacts' histories go
    /// with them); the rest keep their order.
    pub(super) fn remove_outside(&mut self) {
        if self.particles.position.par_iter().all(|x| self.inside(x)) {
            return;
        }
        let keep: Vec<usize> = (0..self.particles.len())
            .filter(|&i| self.inside(&self.particles.position[i]))
            .collect();
        self.stats.removed += (self.particles.len() - keep.len()) as u64;
        self.reorder_unchecked(&keep);
    }
}
