//! The bridges to walls: the serial pass after the dry wall pass.

use granflow_contact::wet::{capillary, liquid, lubrication};
use granflow_walls::Touch;

use super::super::*;
use super::WallBridge;

impl Dem {
    /// The bridges to walls of one pass (serial, after the dry wall pass):
    /// each particle with wall candidates and liquid (a film or bridges)
    /// has its walls within the reach asked, its bridges' forces added to
    /// its wall output (the dry pass's slot flag marked, so that the output
    /// is cleared when it no longer acts), bridges formed where its film
    /// touches a wall and broken beyond their rupture distance or out of
    /// reach.
    pub(in crate::engine) fn wall_liquid(&mut self) {
        let Some(s) = self.wet.as_mut() else {
            return;
        };
        let w = s.cfg;
        let b = &w.binder;
        let (dt, rotation, time) = (self.cfg.dt, self.cfg.rotation, self.time);
        let (x, radius, mass, films) = self.particles.geometry_and_values_mut(s.film);
        let walls = self.walls.walls();
        let mut ts: Vec<Touch> = Vec::new();
        for (slot, &i) in self.wall_ids.iter().enumerate() {
            let i = i as usize;
            let bridges = &mut s.wall[i];
            if films[i] <= 0.0 && bridges.is_empty() {
                continue;
            }
            let (r, m) = (radius[i], mass[i]);
            let motion = SphereMotion {
                position: x[i],
                velocity: self.v_pred[i],
                omega: self.w_pred[i],
                radius: r,
            };
            let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
            // Which of the bridges are in reach and unbroken this pass.
            let seen = &mut s.seen;
            seen.clear();
            seen.resize(bridges.len(), false);
            let (c0, c1) = (self.wall_start[i] as usize, self.wall_start[i + 1] as usize);
            for c in c0..c1 {
                let wi = self.wall_cand[c];
                let wall = &walls[wi as usize];
                ts.clear();
                if wall.velocity != Vector3::zeros() || wall.angular_velocity != Vector3::zeros() {
                    wall.touches(&x[i], r + w.reach, &mut ts);
                } else {
                    let tris =
                        &self.tri_cand[self.tri_start[c] as usize..self.tri_start[c + 1] as usize];
                    wall.touches_among(&x[i], r + w.reach, tris, &mut ts);
                }
                for touch in &ts {
                    let gap = touch.distance - r;
                    let at = bridges
                        .iter()
                        .position(|q| q.wall == wi && q.feature == touch.feature);
                    match at {
                        Some(k) => {
                            let vol = bridges[k].volume;
                            if gap > capillary::rupture_distance(b, vol).min(w.reach) {
                                continue;
                            }
                            seen[k] = true;
                            let kin = ContactKinematics::sphere_wall(
                                &motion,
                                touch.normal,
                                -gap,
                                wall.velocity_at(&touch.point),
                            );
                            let n = kin.normal;
                            let fc = capillary::force(b, capillary::pair_radius(r, None), vol, gap);
                            let rs = lubrication::reduced_radius(r, None);
                            let v_n = kin.velocity.dot(&n);
                            let v_t = kin.velocity - n * v_n;
                            let cap_n = m * v_n.abs() / dt;
                            let f_n = lubrication::normal(b, rs, v_n, gap).clamp(-cap_n, cap_n);
                            let mut f_t = lubrication::tangential(b, rs, &v_t, gap);
                            let cap_t =
                                if rotation { 2.0 / 7.0 } else { 1.0 } * m * v_t.norm() / dt;
                            let ft = f_t.norm();
                            if ft > cap_t {
                                f_t *= cap_t / ft;
                            }
                            f += f_t - n * (fc + f_n);
                            t -= n.cross(&f_t) * r;
                        }
                        None => {
                            let (va, _) = liquid::taken(films[i], r, 0.0, None);
                            let rupture = capillary::rupture_distance(b, va).min(w.reach);
                            let h = liquid::film_thickness(films[i], r);
                            if va > 0.0 && gap < liquid::formation_gap(h, 0.0, rupture) {
                                let kept = films[i] - va;
                                let vol = films[i] - kept;
                                films[i] = kept;
                                bridges.push(WallBridge {
                                    wall: wi,
                                    feature: touch.feature,
                                    volume: vol,
                                    since: time,
                                });
                                seen.push(true);
                                s.stats.formed += 1;
                            }
                        }
                    }
                }
            }
            // Bridges beyond their rupture distance or out of reach break,
            // all their liquid back to the particle.
            let mut k = 0;
            bridges.retain(|q| {
                let keep = seen[k];
                k += 1;
                if !keep {
                    films[i] += q.volume;
                    s.stats.ruptured += 1;
                }
                keep
            });
            if f != Vector3::zeros() || t != Vector3::zeros() {
                self.wall_out[i].0 += f;
                self.wall_out[i].1 += t;
                self.slot_flags[slot] |= forces::MAY_BE_NONZERO;
            }
        }
    }
}
