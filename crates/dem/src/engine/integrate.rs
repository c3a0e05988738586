//! The step's first sweep over the particles: the half kick, the drift,
//! the velocity prediction and the rebuild and bounds criteria, fused.

use super::*;

impl Dem {
    /// The step's first pass over the particles: the half kick
    /// `v += dt/2 F/m` (and `w`), the drift `x += dt v`, the velocities
    /// predicted to the full step with the same force (`v + dt/2 F/m`, what
    /// the contacts see), and whether any particle moved more than half the
    /// skin since the last list build or left the domain (or is not
    /// finite), in one sweep.
    pub(super) fn kick_drift_predict(&mut self) -> (bool, bool) {
        let dt = self.cfg.dt;
        let h = 0.5 * dt;
        let rotation = self.cfg.rotation;
        let half_skin = 0.5 * self.cfg.skin;
        let (lo, hi) = (self.cfg.lo, self.cfg.hi);
        let p = &mut self.particles;
        let (x, v, w) = (&mut p.position, &mut p.velocity, &mut p.omega);
        let (f, t, m, ii) = (&p.force, &p.torque, &p.mass, &p.inertia);
        let x_build = &self.x_build;
        x.par_iter_mut()
            .zip(v.par_iter_mut())
            .zip(w.par_iter_mut())
            .zip(self.v_pred.par_iter_mut())
            .zip(self.w_pred.par_iter_mut())
            .enumerate()
            .map(|(i, ((((x, v), w), vp), wp))| {
                let kick = f[i] * (h / m[i]);
                *v += kick;
                *x += *v * dt;
                *vp = *v + kick;
                if rotation {
                    let spin = t[i] * (h / ii[i]);
                    *w += spin;
                    *wp = *w + spin;
                } else {
                    *wp = *w;
                }
                // (No list build yet, or a state whose build positions are
                // missing: rebuild.)
                let moved = x_build
                    .get(i)
                    .is_none_or(|b| (*x - b).norm_squared() > half_skin * half_skin);
                let inside = (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k]);
                (moved, !inside)
            })
            .reduce(|| (false, false), |a, b| (a.0 || b.0, a.1 || b.1))
    }
}
