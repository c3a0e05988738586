//! The step's first sweep over the particles: the half kick, the drift,
//! the velocity prediction and the rebuild and bounds criteria, fused.

use super::*;

/// Particles per parallel job of the sweep.
const RUN: usize = 1024;

impl Dem {
    /// The step's first pass over the particles: the last step's second
    /// half kick where it was deferred ([`Dem::advance`]), the half kick
    /// `v += dt/2 F/m` (and `w`), the drift `x += dt v`, the velocities
    /// predicted to the full step with the same force (`v + dt/2 F/m`, what
    /// the contacts see), and whether any particle moved more than half the
    /// skin since the last list build or left the domain (or is not
    /// finite), in one sweep.
    pub(super) fn kick_drift_predict(&mut self) -> (bool, bool) {
        let dt = self.cfg.dt;
        let h = 0.5 * dt;
        let rotation = self.cfg.rotation;
        // The deferred kick adds `dt/2 F/m` with the same force: the same
        // term, computed once, added twice in the order of the two passes.
        let pending = std::mem::take(&mut self.kick_pending);
        let half_skin = 0.5 * self.cfg.skin;
        let (lo, hi) = (self.cfg.lo, self.cfg.hi);
        let p = &mut self.particles;
        let (x, v, w) = (&mut p.position, &mut p.velocity, &mut p.omega);
        let (f, t, m, ii) = (&p.force, &p.torque, &p.mass, &p.inertia);
        let x_build = &self.x_build;
        // In runs of particles, each array cut to the run first: no
        // bounds check per access (as in the force sum).
        x.par_chunks_mut(RUN)
            .zip(v.par_chunks_mut(RUN))
            .zip(w.par_chunks_mut(RUN))
            .zip(self.v_pred.par_chunks_mut(RUN))
            .zip(self.w_pred.par_chunks_mut(RUN))
            .enumerate()
            .map(|(c, ((((x, v), w), vp), wp))| {
                let base = c * RUN;
                let len = x.len();
                let r = base..base + len;
                let (v, w, vp, wp) = (&mut v[..len], &mut w[..len], &mut vp[..len], &mut wp[..len]);
                let (f, t, m, ii) = (&f[r.clone()], &t[r.clone()], &m[r.clone()], &ii[r.clone()]);
                // (No list build yet, or a state whose build positions are
                // missing: rebuild.)
                let nb = x_build.len();
                let xb = &x_build[base.min(nb)..(base + len).min(nb)];
                let (mut moved, mut outside) = (xb.len() < len, false);
                for k in 0..len {
                    let kick = f[k] * (h / m[k]);
                    if pending {
                        v[k] += kick;
                    }
                    v[k] += kick;
                    x[k] += v[k] * dt;
                    vp[k] = v[k] + kick;
                    if rotation {
                        let spin = t[k] * (h / ii[k]);
                        if pending {
                            w[k] += spin;
                        }
                        w[k] += spin;
                        wp[k] = w[k] + spin;
                    } else {
                        wp[k] = w[k];
                    }
                    let xk = x[k];
                    if let Some(b) = xb.get(k) {
                        moved |= (xk - b).norm_squared() > half_skin * half_skin;
                    }
                    outside |= !(0..3).all(|a| xk[a] >= lo[a] && xk[a] <= hi[a]);
                }
                (moved, outside)
            })
            .reduce(|| (false, false), |a, b| (a.0 || b.0, a.1 || b.1))
    }
}
