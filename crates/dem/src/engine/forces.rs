//! The force evaluation of a step: velocities predicted to the full step
//! (at the start; the step predicts them in its first sweep), then,
//! monomorphised on the contact kernel, the pair pass (one result per
//! pair), the wall pass (per particle, histories matched by wall and
//! feature); the per-particle sum that follows is `force_sum.rs`.

use super::force_sum::SPARSE_SUM_RATIO;
use super::*;

/// Candidate particles per parallel job of the wall pass.
const WALL_RUN: usize = 256;

/// Flags per candidate particle: it has wall histories; its output may be
/// non-zero.
const HAS_HISTORY: u8 = 1;
pub(super) const MAY_BE_NONZERO: u8 = 2;

/// The flags of a candidate particle whose output was just written, with
/// its histories `hist`.
pub(super) fn flags_after(hist: &WallHist) -> u8 {
    MAY_BE_NONZERO | if hist.is_empty() { 0 } else { HAS_HISTORY }
}

thread_local! {
    /// One touch buffer per worker, reused: no allocation per particle
    /// and step once warm.
    static TOUCHES: std::cell::RefCell<Vec<Touch>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The wall pass over the candidate slots of `ids`, whose particles lie in
/// `base..base + out.len()` (`out` and `hist` are theirs): halves on the
/// pool down to [`WALL_RUN`] slots, each half with the particles below or
/// from its first (the slots ascend by particle, so the halves' particles
/// are disjoint). The sum of the leaves' touch counts.
#[allow(clippy::too_many_arguments)]
fn wall_slots<F>(
    leaf: &F,
    ids: &[u32],
    sx: &mut [Vector3<f64>],
    sc: &mut [f64],
    sf: &mut [u8],
    base: usize,
    out: &mut [(Vector3<f64>, Vector3<f64>)],
    hist: &mut [WallHist],
) -> usize
where
    F: Fn(
            &[u32],
            &mut [Vector3<f64>],
            &mut [f64],
            &mut [u8],
            usize,
            &mut [(Vector3<f64>, Vector3<f64>)],
            &mut [WallHist],
        ) -> usize
        + Sync,
{
    if ids.len() <= WALL_RUN {
        return leaf(ids, sx, sc, sf, base, out, hist);
    }
    let mid = ids.len() / 2;
    let split = ids[mid] as usize - base;
    let (il, ir) = ids.split_at(mid);
    let (sxl, sxr) = sx.split_at_mut(mid);
    let (scl, scr) = sc.split_at_mut(mid);
    let (sfl, sfr) = sf.split_at_mut(mid);
    let (ol, or) = out.split_at_mut(split);
    let (hl, hr) = hist.split_at_mut(split);
    let (a, b) = rayon::join(
        || wall_slots(leaf, il, sxl, scl, sfl, base, ol, hl),
        || wall_slots(leaf, ir, sxr, scr, sfr, base + split, or, hr),
    );
    a + b
}

/// Pairs per parallel job of the pair pass.
pub(super) const PAIR_RUN: usize = 2048;

/// Whether two spheres apart by `-overlap` (the kinematics' own
/// `r_a + r_b - |x_a - x_b|`), with the relative velocity `dv` of their
/// centres and `spin = w_a r_a + w_b r_b`, cannot begin to touch within the
/// half step, whatever the direction of either: the kernel then clears the
/// pair's history and gives zero (`Kernel::evaluate` for `overlap <= 0`,
/// whose onset impulse needs `overlap - dt/2 v_n > 0`). The spin's term of
/// the contact velocity is normal to the line of centres, so
/// `|v_n| <= |dv| + |spin|` bounds its rounding too, and
/// `dt/2 |v_n| < -overlap` holds where
/// `dt^2/2 (|dv|^2 + |spin|^2) < overlap^2`; the factor `1 + 1e-6` covers
/// the rounding of both sides (relative 1e-16 each). False for anything
/// not finite.
fn idle_apart(overlap: f64, dv: Vector3<f64>, spin: Vector3<f64>, dt: f64) -> bool {
    let speed2 = dv.norm_squared() + spin.norm_squared();
    overlap < 0.0 && 0.5 * dt * dt * speed2 * (1.0 + 1e-6) < overlap * overlap
}

impl Dem {
    /// The velocities predicted to the full step from the last force,
    /// `v + dt/2 F/m` (and `w`), which the contacts see. The step computes
    /// them in its first sweep; this pass serves the start and a step whose
    /// particles were re-ordered.
    pub(super) fn predict(&mut self) {
        let h = 0.5 * self.cfg.dt;
        let rotation = self.cfg.rotation;
        let p = &self.particles;
        self.v_pred
            .par_iter_mut()
            .zip(self.w_pred.par_iter_mut())
            .enumerate()
            .for_each(|(i, (vp, wp))| {
                *vp = p.velocity[i] + p.force[i] * (h / p.mass[i]);
                *wp = if rotation {
                    p.omega[i] + p.torque[i] * (h / p.inertia[i])
                } else {
                    p.omega[i]
                };
            });
    }

    /// Forces and torques at the present positions, seen with the
    /// predicted velocities (see [`Dem::predict`]); with `kick`, the second
    /// half kick of the step follows each particle's sum.
    pub(super) fn evaluate_forces(&mut self, kick: bool) {
        let model = self.model;
        model.dispatch(Forces { dem: self, kick });
    }
}

/// The force evaluation, monomorphised on the contact kernel.
struct Forces<'a> {
    dem: &'a mut Dem,
    /// Follow each particle's sum with the second half kick.
    kick: bool,
}

impl KernelVisitor for Forces<'_> {
    type Output = ();
    fn visit<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(self, k: &Kernel<N, T, R>) {
        let d = self.dem;
        let t0 = std::time::Instant::now();
        let dt = d.cfg.dt;
        let p = &d.particles;
        let (vp, wp) = (&d.v_pred, &d.w_pred);
        let (e_pw, g_pw) = (d.e_pw, d.g_pw);
        let motion = |i: usize| SphereMotion {
            position: p.position[i],
            velocity: vp[i],
            omega: wp[i],
            radius: p.radius[i],
        };
        // Pairs.
        let pairs = &d.pairs;
        let (e_pp, g_pp) = (d.e_pp, d.g_pp);
        // One pair in reach: its contact, into its result and history;
        // whether it touches, and whether it acts (a non-zero output).
        let near = |i: usize, j: usize, out: &mut PairOut, hist: &mut ContactHistory| {
            let cf = match ContactKinematics::sphere_sphere(&motion(i), &motion(j)) {
                Some(kin) => {
                    let props =
                        pair_props(e_pp, g_pp, p.radius[i], p.radius[j], p.mass[i], p.mass[j]);
                    k.evaluate(&props, &kin, hist, dt)
                }
                None => ContactForce::default(),
            };
            *out = (cf.force, cf.torque_a, cf.torque_b);
            let zero = Vector3::zeros();
            let acts = cf.force != zero || cf.torque_a != zero || cf.torque_b != zero;
            (usize::from(cf.normal_force > 0.0), acts)
        };
        // A pair in reach that cannot begin to touch within the half step
        // ([`idle_apart`]); in the full Wurster most pairs in reach are such
        // (about 14,000 of 15,000), and the kernel's path cost them about
        // 47 ns each.
        // (Touching pairs, most of a dense bed's, skip the test.)
        let idle = |i: usize, j: usize, dist2: f64| {
            let rsum = p.radius[i] + p.radius[j];
            dist2 > rsum * rsum && {
                let spin = wp[i] * p.radius[i] + wp[j] * p.radius[j];
                idle_apart(rsum - dist2.sqrt(), vp[i] - vp[j], spin, dt)
            }
        };
        // In runs of pairs, the far test inlined in the loop and the
        // contact called only for pairs in reach (in a fluidized bed nearly
        // every listed pair is apart: 721 of 62,016 in the full Wurster).
        // A far pair's history and output are zeroed once, when it moves
        // apart, and it is then marked not live: its 120 bytes are not
        // written again while it stays apart (on the full Wurster's state
        // at 1.22 s this pass took 0.58 ms a step against 0.74).
        let (x, radius) = (&p.position, &p.radius);
        // Each run also writes the indices of its pairs with a non-zero
        // output (that act) into its own part of `acting`, and their count,
        // for the sparse sum.
        // One run of pairs (`c`), with the wet part of the pass when the
        // wet contacts are on: each pair's bridge and this step's finding.
        let wet_cfg = d.wet.as_ref().map(|s| (s.cfg, s.film));
        let films = wet_cfg.map_or(&[][..], |(_, id)| p.values(id));
        let rotation = d.cfg.rotation;
        let run = |c: usize,
                   out: &mut [PairOut],
                   hist: &mut [ContactHistory],
                   live: &mut [bool],
                   idx: &mut [u32],
                   n_acting: &mut u32,
                   wet: Option<(&mut [wet::PairLiquid], &mut [u8], &mut u32)>| {
            let base = c * PAIR_RUN;
            let len = out.len();
            let (pr, hist, live, idx) = (
                &pairs[base..base + len],
                &mut hist[..len],
                &mut live[..len],
                &mut idx[..len],
            );
            let (mut touching, mut na) = (0, 0);
            match (wet, wet_cfg) {
                (Some((pw, event, n_events)), Some((w, _))) => {
                    // Wet: every pair within the liquid's reach is
                    // evaluated, its dry contact and its liquid.
                    let far = (25.0 * dt).max(w.reach);
                    let mut ne = 0;
                    for m in 0..len {
                        let (i, j) = (pr[m].0 as usize, pr[m].1 as usize);
                        let ahead = radius[i] + radius[j] + far;
                        let dist2 = (x[i] - x[j]).norm_squared();
                        let kin = if dist2 > ahead * ahead {
                            None
                        } else {
                            ContactKinematics::sphere_sphere(&motion(i), &motion(j))
                        };
                        let Some(kin) = kin else {
                            if live[m] {
                                hist[m] = ContactHistory::default();
                                out[m] = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
                                live[m] = false;
                            }
                            // (A bridge or bond beyond the reach breaks.)
                            let mut ev = 0;
                            if pw[m].bridge > 0.0 {
                                ev |= wet::RUPTURE;
                            }
                            if pw[m].bond.holds() {
                                pw[m].bond = Default::default();
                                ev |= wet::BROKE;
                            }
                            event[m] = ev;
                            ne += u32::from(ev != 0);
                            continue;
                        };
                        let props =
                            pair_props(e_pp, g_pp, p.radius[i], p.radius[j], p.mass[i], p.mass[j]);
                        let cf = k.evaluate(&props, &kin, &mut hist[m], dt);
                        let ((f, ta, tb), ev) = wet::pair_liquid(
                            &w,
                            &kin,
                            [radius[i], radius[j]],
                            props.m_eff,
                            [films[i], films[j]],
                            &mut pw[m],
                            dt,
                            rotation,
                        );
                        out[m] = (cf.force + f, cf.torque_a + ta, cf.torque_b + tb);
                        event[m] = ev;
                        ne += u32::from(ev != 0);
                        touching += usize::from(cf.normal_force > 0.0);
                        live[m] = true;
                        let zero = Vector3::zeros();
                        let acts = out[m].0 != zero || out[m].1 != zero || out[m].2 != zero;
                        idx[na] = (base + m) as u32;
                        na += usize::from(acts);
                    }
                    *n_events = ne;
                }
                _ => {
                    for m in 0..len {
                        let (i, j) = (pr[m].0 as usize, pr[m].1 as usize);
                        // Fast path: apart by more than the half step the onset
                        // impulse looks ahead (a relative speed of up to 50 m/s).
                        let ahead = radius[i] + radius[j] + 25.0 * dt;
                        let dist2 = (x[i] - x[j]).norm_squared();
                        if dist2 > ahead * ahead || idle(i, j, dist2) {
                            if live[m] {
                                hist[m] = ContactHistory::default();
                                out[m] = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
                                live[m] = false;
                            }
                        } else {
                            let (touches, acts) = near(i, j, &mut out[m], &mut hist[m]);
                            touching += touches;
                            live[m] = true;
                            // (The touching pairs act, and an approaching
                            // pair's onset impulse may. Written always, kept
                            // when it acts: no branch.)
                            idx[na] = (base + m) as u32;
                            na += usize::from(acts);
                        }
                    }
                }
            }
            *n_acting = na as u32;
            (touching, na)
        };
        let add = |a: (usize, usize), b: (usize, usize)| (a.0 + b.0, a.1 + b.1);
        let runs = d
            .pair_out
            .par_chunks_mut(PAIR_RUN)
            .zip(d.hist.par_chunks_mut(PAIR_RUN))
            .zip(d.pair_live.par_chunks_mut(PAIR_RUN))
            .zip(d.acting.par_chunks_mut(PAIR_RUN))
            .zip(d.run_acting.par_iter_mut())
            .enumerate();
        let (contacts, acting_total) = match d.wet.as_mut() {
            None => runs
                .map(|(c, ((((out, hist), live), idx), n_acting))| {
                    run(c, out, hist, live, idx, n_acting, None)
                })
                .reduce(|| (0, 0), add),
            Some(s) => runs
                .zip(s.pair.par_chunks_mut(PAIR_RUN))
                .zip(s.event.par_chunks_mut(PAIR_RUN))
                .zip(s.run_events.par_iter_mut())
                .map(
                    |((((c, ((((out, hist), live), idx), n_acting)), pw), event), n_events)| {
                        run(
                            c,
                            out,
                            hist,
                            live,
                            idx,
                            n_acting,
                            Some((pw, event, n_events)),
                        )
                    },
                )
                .reduce(|| (0, 0), add),
        };
        let t1 = std::time::Instant::now();
        // Walls: per particle, histories matched by (wall, feature).
        let walls = &d.walls;
        let (wall_start, wall_cand) = (&d.wall_start, &d.wall_cand);
        let (tri_start, tri_cand) = (&d.tri_start, &d.tri_cand);
        let x_wall = &d.x_wall;
        // Where the build's reach ends beyond the contact reach (as in
        // `build_wall_candidates`): every wall and triangle not among a
        // particle's candidates was beyond it where its list was made.
        let skin = d.cfg.skin;
        // One particle with candidates that may be in reach: its wall
        // force, torque and touches, and its clearance measured again.
        let one = |ts: &mut Vec<Touch>,
                   i: usize,
                   out: &mut (Vector3<f64>, Vector3<f64>),
                   wh: &mut WallHist,
                   xc: &mut Vector3<f64>,
                   clear: &mut f64|
         -> usize {
            let x = p.position[i];
            let mut nearest = f64::INFINITY;
            // A static wall's contact can begin within the half step
            // only if its gap is below dt/2 times the speed towards it,
            // at most the particle's speed (the kernel's onset gives zero
            // otherwise): the touches beyond that (and 1 nm) would be
            // evaluated to nothing. Never beyond the look-ahead of 25 dt.
            let ahead = (0.5 * dt * vp[i].norm() + 1e-9).min(25.0 * dt);
            let r = p.radius[i];
            let m = motion(i);
            let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
            // The last step's histories (a particle touches a few walls
            // at most), then the same buffer refilled: no allocation once
            // warm, and no copy for the many particles touching no wall.
            // (The buffer is only initialised when there is history: a
            // 448-byte fill per particle and step cost 14 % of a step.)
            let n_old = wh.len().min(8);
            let buf;
            let old: &[(u32, u32, ContactHistory)] = if n_old == 0 {
                &[]
            } else {
                let mut b = [(u32::MAX, 0u32, ContactHistory::default()); 8];
                b[..n_old].copy_from_slice(&wh[..n_old]);
                buf = b;
                &buf[..n_old]
            };
            wh.clear();
            let pair = PairProperties {
                r_eff: r,
                m_eff: p.mass[i],
                e_eff: e_pw,
                g_eff: g_pw,
                radius_a: r,
                radius_b: 0.0,
                i_roll: 1.4 * p.mass[i] * r * r,
            };
            let mut touching = 0;
            let (c0, c1) = (wall_start[i] as usize, wall_start[i + 1] as usize);
            for slot in c0..c1 {
                let wi = wall_cand[slot] as usize;
                let wall = &walls.walls()[wi];
                let moving =
                    wall.velocity != Vector3::zeros() || wall.angular_velocity != Vector3::zeros();
                let tris = &tri_cand[tri_start[slot] as usize..tri_start[slot + 1] as usize];
                ts.clear();
                // As for pairs: within the look-ahead of the onset
                // impulse (the damping of the half step before first
                // overlap), not only when overlapping.
                if moving {
                    wall.touches(&x, r + 25.0 * dt, ts);
                    nearest = f64::NEG_INFINITY;
                } else {
                    nearest = nearest.min(wall.touches_among(&x, r + ahead, tris, ts));
                }
                for touch in ts.iter() {
                    let overlap = r - touch.distance;
                    let mut hist = old
                        .iter()
                        .find(|(w, fe, _)| *w == wi as u32 && *fe == touch.feature)
                        .map(|x| x.2)
                        .unwrap_or_default();
                    let kin = ContactKinematics::sphere_wall(
                        &m,
                        touch.normal,
                        overlap,
                        wall.velocity_at(&touch.point),
                    );
                    let cf = k.evaluate(&pair, &kin, &mut hist, dt);
                    f += cf.force;
                    t += cf.torque_a;
                    touching += usize::from(cf.normal_force > 0.0);
                    if overlap > 0.0 {
                        wh.push((wi as u32, touch.feature, hist));
                    }
                }
            }
            *out = (f, t);
            // The clearance measured here: the nearest candidate, or the
            // end of the build's reach for the rest, beyond the contact
            // reach (and the build's 1 nm against round-off).
            let beyond = skin - (x - x_wall[i]).norm();
            *clear = (nearest - r - 25.0 * dt).min(beyond) - 1e-9;
            *xc = x;
            touching
        };
        // Per candidate particle (by slot, in particle order): most have
        // moved less than their clearance since it was measured
        // (`build_wall_candidates`) and have no history, and no wall can be
        // in reach this step; their output is zeroed once. The clearances
        // are stored by slot, so this streams them; only the position is
        // read per particle (at one particle in ten, each per-particle read
        // was a cache miss).
        let leaf = |ids: &[u32],
                    sx: &mut [Vector3<f64>],
                    sc: &mut [f64],
                    sf: &mut [u8],
                    base: usize,
                    out: &mut [(Vector3<f64>, Vector3<f64>)],
                    hist: &mut [WallHist]|
         -> usize {
            TOUCHES.with_borrow_mut(|ts| {
                let mut touching = 0;
                for k in 0..ids.len() {
                    let i = ids[k] as usize;
                    let x = p.position[i];
                    let clear = sc[k];
                    let apart = sf[k] & HAS_HISTORY == 0
                        && clear > 0.0
                        && (x - sx[k]).norm_squared() < clear * clear;
                    let o = i - base;
                    if !apart {
                        touching += one(ts, i, &mut out[o], &mut hist[o], &mut sx[k], &mut sc[k]);
                        sf[k] = flags_after(&hist[o]);
                    } else if sf[k] & MAY_BE_NONZERO != 0 {
                        out[o] = (Vector3::zeros(), Vector3::zeros());
                        sf[k] &= !MAY_BE_NONZERO;
                    }
                }
                touching
            })
        };
        let wall_contacts = wall_slots(
            &leaf,
            &d.wall_ids,
            &mut d.slot_x,
            &mut d.slot_clear,
            &mut d.slot_flags,
            0,
            &mut d.wall_out,
            &mut d.wall_hist,
        );
        let t2 = std::time::Instant::now();
        // Accumulate in a fixed order, then the second half kick: by
        // gathering every listed pair's output per particle, or, with few
        // pairs acting (a fluidized bed), by adding those alone. Both add
        // the same non-zero terms in the same order.
        // The bridges formed and broken in the pair pass (the pairs'
        // outputs are this step's already), then the bridges to walls.
        d.apply_liquid_events();
        d.wall_liquid();
        let sparse = match d.force_sum {
            ForceSum::Auto => {
                acting_total * rayon::current_num_threads() <= SPARSE_SUM_RATIO * d.pairs.len()
            }
            ForceSum::Gather => false,
            ForceSum::Sparse => true,
        };
        if sparse {
            d.sum_sparse(self.kick);
        } else {
            d.sum_gather(self.kick);
        }
        d.timing.pairs += (t1 - t0).as_secs_f64();
        d.timing.walls += (t2 - t1).as_secs_f64();
        d.timing.sum += t2.elapsed().as_secs_f64();
        d.stats.contacts = contacts;
        d.stats.acting_pairs = acting_total;
        d.stats.wall_contacts = wall_contacts;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use granflow_contact::{ContactModel, ContactSpec, DampingQuadrature, RollingModel};
    use proptest::prelude::*;

    fn unit(theta: f64, phi: f64) -> Vector3<f64> {
        Vector3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Wherever [`idle_apart`] holds, the kernel gives nothing and clears
        /// the history, for pairs from touching to 60 um apart, closing
        /// at up to twice the speed the gap needs to close in half a step,
        /// in any direction, spinning up to 2e4 rad/s.
        #[test]
        fn an_idle_pair_gets_nothing(
            ra in 5e-4f64..2e-3, rb in 5e-4f64..2e-3,
            gap in 0.0f64..6e-5,
            th in 0.0f64..3.2, ph in 0.0f64..6.3,
            tv in 0.0f64..3.2, pv in 0.0f64..6.3,
            closing in 0.0f64..2.0,
            wa in -2e4f64..2e4, wb in -2e4f64..2e4,
            dt in 1e-7f64..5e-6,
            rolling: bool,
        ) {
            let n = unit(th, ph);
            let (xa, xb) = (n * (ra + rb + gap), Vector3::zeros());
            let dist2 = (xa - xb).norm_squared();
            let overlap = (ra + rb) - dist2.sqrt();
            // The speed at which the gap closes in half a step, scaled,
            // towards the other sphere or anywhere.
            let speed = closing * 2.0 * gap / dt;
            let dir = if closing < 1.0 { -n } else { unit(tv, pv) };
            let (va, vb) = (dir * speed, Vector3::zeros());
            let (oa, ob) = (unit(tv, ph) * wa, unit(ph, tv) * wb);
            let spin = oa * ra + ob * rb;
            if idle_apart(overlap, va - vb, spin, dt) {
                let mut spec = ContactSpec::hertz_mindlin(0.8, 0.3);
                spec.damping_quadrature = DampingQuadrature::StepAveraged;
                if rolling {
                    spec.rolling = RollingModel::Epsd { coefficient: 0.1, damping_ratio: 0.3 };
                }
                let model = ContactModel::new(spec).unwrap();
                let a = SphereMotion { position: xa, velocity: va, omega: oa, radius: ra };
                let b = SphereMotion { position: xb, velocity: vb, omega: ob, radius: rb };
                let kin = ContactKinematics::sphere_sphere(&a, &b).unwrap();
                prop_assert_eq!(kin.overlap, overlap);
                let props = pair_props(1e8, 4e7, ra, rb, 1e-5, 2e-5);
                let mut hist = ContactHistory {
                    tangential: Vector3::new(1e-6, 0.0, 0.0),
                    rolling: Vector3::new(0.0, 1e-9, 0.0),
                };
                let cf = model.evaluate(&props, &kin, &mut hist, dt);
                prop_assert_eq!(cf.force, Vector3::zeros());
                prop_assert_eq!(cf.torque_a, Vector3::zeros());
                prop_assert_eq!(cf.torque_b, Vector3::zeros());
                prop_assert_eq!(hist, ContactHistory::default());
            }
        }
    }

    /// The bound is not empty: a pair 10 um apart at rest is idle, one
    /// closing the gap within the half step is not.
    #[test]
    fn idle_separates_the_cases() {
        let z = Vector3::zeros();
        assert!(idle_apart(-1e-5, z, z, 2e-6));
        assert!(!idle_apart(-1e-5, Vector3::new(0.0, 0.0, 10.0), z, 2e-6));
        assert!(!idle_apart(0.0, z, z, 2e-6));
        assert!(!idle_apart(f64::NAN, z, z, 2e-6));
    }
}
