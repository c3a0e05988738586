//! The per-particle force sum: each particle's gravity, external and wall
//! terms, then its pair results in the order of the pair list, and the
//! second half kick; sparse (only the pairs whose output is not zero,
//! serially between two parallel passes) or gathering (every pair per
//! particle, in parallel), with the same bits either way.

use super::forces::PAIR_RUN;
use super::*;

/// Particles per parallel job of the force sum.
pub(super) const SUM_RUN: usize = 1024;

/// The sparse force sum is taken when the pairs that act (a non-zero
/// output), times the threads, are at most this many times the listed
/// pairs. Its scatter is serial, so it does not gain from more threads,
/// and the gathering sum does. On this project's 2-core machine the
/// sparse sum was the faster at both 1 and 2 threads even on the dense
/// peer bed (10,000 particles, 25,548 of 45,512 pairs touching: 0.30-0.33
/// against 0.34-0.36 ms a step at 2 threads), so at up to 2 threads it is
/// always taken; the bound for more threads is not measured.
pub(super) const SPARSE_SUM_RATIO: usize = 2;

/// The start of a particle's force sum, as both sums take it: gravity,
/// the external force and the wall force, then, with the linear external
/// force on (`linear`: the predicted velocity, the damping and the
/// velocity integral to advance), less `c v`.
#[inline(always)]
pub(super) fn force_before_pairs(
    g: Vector3<f64>,
    mass: f64,
    external: Vector3<f64>,
    wall: Vector3<f64>,
    linear: Option<(Vector3<f64>, f64, &mut Vector3<f64>)>,
    dt: f64,
) -> Vector3<f64> {
    let mut fs = g * mass + external + wall;
    if let Some((vp, damping, vi)) = linear {
        fs -= vp * damping;
        *vi += vp * dt;
    }
    fs
}

impl Dem {
    /// The force sum by gathering: per particle, its body, external and
    /// wall forces, then every listed pair's output through the incidence
    /// lists (a pair not live holds zeros), then the second half kick.
    pub(super) fn sum_gather(&mut self, kick: bool) {
        if self.incidence_stale {
            self.build_incidence();
        }
        let g = self.cfg.gravity;
        let (rotation, h, dt) = (self.cfg.rotation, 0.5 * self.cfg.dt, self.cfg.dt);
        let (inc_start, inc, own_start) = (&self.inc_start, &self.inc, &self.own_start);
        let (pair_out, wall_out) = (&self.pair_out, &self.wall_out);
        let linear = self.linear_external;
        let vp = &self.v_pred;
        let pm = &mut self.particles;
        let (force, torque, vint) = (&mut pm.force, &mut pm.torque, &mut pm.velocity_integral);
        let (velocity, omega) = (&mut pm.velocity, &mut pm.omega);
        let (mass, inertia, ef, et, damping) = (
            &pm.mass,
            &pm.inertia,
            &pm.external_force,
            &pm.external_torque,
            &pm.external_damping,
        );
        // In runs of particles, each array cut to the run first, so that
        // the loop indexes slices of one known length: no bounds check per
        // access (measured on a 45,000-particle model of this loop: a
        // third of its time went to them).
        force
            .par_chunks_mut(SUM_RUN)
            .zip(torque.par_chunks_mut(SUM_RUN))
            .zip(vint.par_chunks_mut(SUM_RUN))
            .zip(velocity.par_chunks_mut(SUM_RUN))
            .zip(omega.par_chunks_mut(SUM_RUN))
            .enumerate()
            .for_each(|(c, ((((f, t), vi), v), w))| {
                let base = c * SUM_RUN;
                let len = f.len();
                let r = base..base + len;
                let (t, vi, v, w) = (&mut t[..len], &mut vi[..len], &mut v[..len], &mut w[..len]);
                let (mass, inertia) = (&mass[r.clone()], &inertia[r.clone()]);
                let (ef, et, wall_out) = (&ef[r.clone()], &et[r.clone()], &wall_out[r.clone()]);
                let (inc_start, own_start) =
                    (&inc_start[base..=base + len], &own_start[base..=base + len]);
                // (Read only with the linear external force on; a particle
                // set built by hand may leave its damping empty otherwise.)
                let (vp, damping) = if linear {
                    (&vp[r.clone()], &damping[r])
                } else {
                    (&[][..], &[][..])
                };
                for k in 0..len {
                    let lin = linear.then(|| (vp[k], damping[k], &mut vi[k]));
                    let mut fs = force_before_pairs(g, mass[k], ef[k], wall_out[k].0, lin, dt);
                    let mut ts = et[k] + wall_out[k].1;
                    // In pair order: the pairs (j, i), j < i, come before the
                    // run of i's own (i, j) in the sorted list. Every pair is
                    // added, live or not (a pair not live holds zeros): on
                    // the full Wurster a test of the flag per pair made this
                    // pass 20 % slower than reading the output.
                    for &n in &inc[inc_start[k] as usize..inc_start[k + 1] as usize] {
                        let (pf, _, tb) = &pair_out[n as usize];
                        fs -= pf;
                        ts += tb;
                    }
                    for (pf, ta, _) in &pair_out[own_start[k] as usize..own_start[k + 1] as usize] {
                        fs += pf;
                        ts += ta;
                    }
                    f[k] = fs;
                    t[k] = ts;
                    if kick {
                        v[k] += fs * (h / mass[k]);
                        if rotation {
                            w[k] += ts * (h / inertia[k]);
                        }
                    }
                }
            });
    }

    /// The force sum adding only the pairs that act: the body, external
    /// and wall forces per particle (in parallel), then each acting pair's
    /// output onto its two particles in ascending pair order (serially: a
    /// fluidized bed has few), then the second half kick (in parallel).
    /// A particle's terms come in the order [`Dem::sum_gather`] adds them
    /// (its pairs as the second particle, by pair index, before its own
    /// run), less the pairs whose output is zero. Leaving those out keeps
    /// the same bits. Each sum adds its wall term (+0, or a sum from +0,
    /// so never −0) before any pair's, and under round to nearest `a + w`
    /// is −0 only if both are, so the sum is not −0 from then on; adding
    /// or subtracting a zero of either sign leaves a sum that is not −0
    /// as it is.
    pub(super) fn sum_sparse(&mut self, kick: bool) {
        let g = self.cfg.gravity;
        let (rotation, dt) = (self.cfg.rotation, self.cfg.dt);
        let h = 0.5 * dt;
        let linear = self.linear_external;
        let wall_out = &self.wall_out;
        let vp = &self.v_pred;
        let pm = &mut self.particles;
        let (force, torque, vint) = (&mut pm.force, &mut pm.torque, &mut pm.velocity_integral);
        let (mass, ef, et, damping) = (
            &pm.mass,
            &pm.external_force,
            &pm.external_torque,
            &pm.external_damping,
        );
        force
            .par_chunks_mut(SUM_RUN)
            .zip(torque.par_chunks_mut(SUM_RUN))
            .zip(vint.par_chunks_mut(SUM_RUN))
            .enumerate()
            .for_each(|(c, ((f, t), vi))| {
                let base = c * SUM_RUN;
                let len = f.len();
                let r = base..base + len;
                let (t, vi) = (&mut t[..len], &mut vi[..len]);
                let mass = &mass[r.clone()];
                let (ef, et, wall_out) = (&ef[r.clone()], &et[r.clone()], &wall_out[r.clone()]);
                let (vp, damping) = if linear {
                    (&vp[r.clone()], &damping[r])
                } else {
                    (&[][..], &[][..])
                };
                for k in 0..len {
                    let lin = linear.then(|| (vp[k], damping[k], &mut vi[k]));
                    f[k] = force_before_pairs(g, mass[k], ef[k], wall_out[k].0, lin, dt);
                    t[k] = et[k] + wall_out[k].1;
                }
            });
        for (c, &n) in self.run_acting.iter().enumerate() {
            let base = c * PAIR_RUN;
            for &m in &self.acting[base..base + n as usize] {
                let (i, j) = self.pairs[m as usize];
                let (i, j) = (i as usize, j as usize);
                let (pf, ta, tb) = &self.pair_out[m as usize];
                force[i] += pf;
                torque[i] += ta;
                force[j] -= pf;
                torque[j] += tb;
            }
        }
        if !kick {
            return;
        }
        let inertia = &pm.inertia;
        pm.velocity
            .par_chunks_mut(SUM_RUN)
            .zip(pm.omega.par_chunks_mut(SUM_RUN))
            .enumerate()
            .for_each(|(c, (v, w))| {
                let base = c * SUM_RUN;
                let len = v.len();
                let r = base..base + len;
                let w = &mut w[..len];
                let (f, t) = (&force[r.clone()], &torque[r.clone()]);
                let (mass, inertia) = (&mass[r.clone()], &inertia[r]);
                for k in 0..len {
                    v[k] += f[k] * (h / mass[k]);
                    if rotation {
                        w[k] += t[k] * (h / inertia[k]);
                    }
                }
            });
    }
}
