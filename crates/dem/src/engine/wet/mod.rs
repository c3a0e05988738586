//! Wet contacts in the engine: a liquid film on each particle (an extra
//! column, [`FILM_FIELD`], the volume in m3), liquid bridges between pairs
//! whose films touch, with the capillary and viscous forces of
//! `granflow-contact::wet` added to each pair's dry contact.
//!
//! - A pair with no bridge whose gap falls below the films' touching gap
//!   (never beyond the rupture distance of the bridge it would make,
//!   `liquid::formation_gap`) forms one: each particle gives the film on
//!   its facing cap (`liquid::taken`). The bridge acts from the next step.
//! - A bridge pulls with the capillary force (Willett's closed form, its
//!   value at contact in an overlap) and resists the relative motion with
//!   the lubrication forces, normal and tangential, the tangential one
//!   with its torques as the dry tangential force has them. Each viscous
//!   force is at most what stops its relative motion within the step
//!   (`m* |v_n| / dt`; `2/7 m* |v_t| / dt` tangentially with rotation):
//!   an implicit step of a damper stiffer than the step resolves gives
//!   that, and an explicit one would reverse the motion (unstable) where
//!   `6 pi mu R*^2 dt / (m* s) > 2` (the paper's particles with a syrup of
//!   1 Pa s at a gap of 1 um and a step of 2 us: 4).
//! - A bridge whose gap exceeds its rupture distance (Lian's, or the
//!   wetting's `reach`, whichever is smaller) breaks and gives its liquid
//!   back in halves (`liquid::given_back`).
//!
//! Formation and rupture are found in the parallel pair pass (films as
//! they were at the step's start) and applied after it serially, in pair
//! order: deterministic for any thread count. The pair lists reach
//! `reach` beyond the skin, so a bridge never leaves them unbroken; a
//! bridge whose pair is not listed again at a rebuild gives its liquid
//! back as a rupture would, and a particle removed at an outlet takes its
//! film and half of each of its bridges with it (counted in
//! [`WetStats::removed`]): films, bridges and the removed liquid add up
//! to the liquid given, to round-off.
//!
//! Solid bridges (with [`Wetting::solidify`]): a bridge dried
//! ([`Dem::scale_liquid`]) to a fraction of the volume it formed with
//! leaves a bond of the suspension's solids (`granflow-contact::bond`),
//! its last liquid given back to the films; the bond acts in the pair
//! pass beside the contact until its stress reaches a strength.
//! [`Dem::agglomerates`] labels the connected sets of bonds.
//!
//! Walls: a particle's film that touches a wall (its gap below the film's
//! thickness) forms a bridge of half its film (`liquid::taken` against a
//! wall), which pulls and damps as a pair's with the wall's radius taken
//! as infinite (`capillary::pair_radius`, `lubrication::reduced_radius`
//! of `None`), and breaks beyond its rupture distance, giving all its
//! liquid back to the particle. The wall bridges are kept per particle by
//! (wall, feature), in a serial pass after the dry wall pass over the
//! particles with wall candidates (deterministic; on a mesh a bridge that
//! slides onto another triangle breaks and forms again there). They dry
//! with their particle and do not bond.

mod carry;
mod sets;
mod walls;

use granflow_contact::bond::{self, Bond, BondMaterial};
use granflow_contact::wet::{Binder, capillary, liquid, lubrication};

use super::*;
use crate::particles::FieldId;

/// The extra column of the film volume (m3) of each particle.
pub const FILM_FIELD: &str = "wet film volume (m3)";

/// This step's finding for a pair: a bridge forms.
pub(super) const FORM: u8 = 1;
/// This step's finding for a pair: its bridge breaks.
pub(super) const RUPTURE: u8 = 2;
/// This step's finding for a pair: its bond broke (counted only).
pub(super) const BROKE: u8 = 4;

/// The wet contacts' settings ([`Dem::set_wetting`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wetting {
    /// The liquid.
    pub binder: Binder,
    /// The farthest gap at which the liquid acts (m): bridges break at
    /// Lian's rupture distance or here, whichever is nearer, and the pair
    /// lists reach this far beyond the skin. Choose it above the rupture
    /// distance of the largest bridge the films can make (the lists then
    /// cost more, the physics is the same).
    pub reach: f64,
    /// Solid bridges: none when `None`.
    pub solidify: Option<Solidify>,
}

/// How dried bridges become bonds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solidify {
    /// The bonds' solid.
    pub material: BondMaterial,
    /// Solids per volume of a bridge's liquid when it formed (m3/m3): the
    /// suspension's solids per volume of its liquid, in (0, 10].
    pub solids: f64,
    /// A bridge dried to this fraction of the volume it formed with
    /// becomes a bond, in (0, 1).
    pub below: f64,
}

/// What a listed pair holds of liquid and solid.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairLiquid {
    /// The bridge's volume (m3), zero for none.
    pub bridge: f64,
    /// The volume it formed with (m3).
    pub formed: f64,
    /// The engine's time when it formed (s).
    pub since: f64,
    /// The bond (its radius zero for none).
    pub bond: Bond,
}

/// The liquid's counters ([`Dem::wet_stats`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WetStats {
    /// Bridges between particles now.
    pub bridges: usize,
    /// Bridges to walls now.
    pub wall_bridges: usize,
    /// Bridges formed so far.
    pub formed: u64,
    /// Bridges broken so far (a pair dropped from the lists included).
    pub ruptured: u64,
    /// Bonds now.
    pub bonds: usize,
    /// Bonds made so far.
    pub bonded: u64,
    /// Bonds broken so far.
    pub bonds_broken: u64,
    /// Liquid that left with removed particles (m3).
    pub removed: f64,
}

/// A bridge between a particle and a wall feature.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallBridge {
    /// The wall's index in the engine's wall set.
    pub wall: u32,
    /// The wall's feature (face, edge, triangle...).
    pub feature: u32,
    /// Its volume (m3).
    pub volume: f64,
    /// The engine's time when it formed (s).
    pub since: f64,
}

/// The wet state of an engine.
#[derive(Debug, Clone)]
pub(super) struct WetState {
    pub(super) cfg: Wetting,
    pub(super) film: FieldId,
    /// Per pair of the list: its bridge and bond.
    pub(super) pair: Vec<PairLiquid>,
    /// Per particle (memory order): its bridges to walls.
    pub(super) wall: Vec<Vec<WallBridge>>,
    /// Scratch of the wall pass: which of a particle's wall bridges hold.
    pub(super) seen: Vec<bool>,
    /// Per pair: this step's finding ([`FORM`], [`RUPTURE`], [`BROKE`],
    /// 0).
    pub(super) event: Vec<u8>,
    /// Per run of the pair pass: the findings in it.
    pub(super) run_events: Vec<u32>,
    pub(super) stats: WetStats,
}

/// One pair's liquid and bond: its force on `a`, the torques on `a` and
/// `b`, and this step's findings ([`FORM`], [`RUPTURE`], [`BROKE`], or
/// 0). `kin` is the pair's kinematics (touching or not), `films` the two
/// films' volumes, `pw` the pair's bridge and bond (the bond's shear
/// advanced, a broken bond cleared), `m_eff` the pair's reduced mass.
#[allow(clippy::too_many_arguments)]
pub(super) fn pair_liquid(
    w: &Wetting,
    kin: &ContactKinematics,
    [r_a, r_b]: [f64; 2],
    m_eff: f64,
    films: [f64; 2],
    pw: &mut PairLiquid,
    dt: f64,
    rotation: bool,
) -> (PairOut, u8) {
    let zero = Vector3::zeros();
    let mut out = (zero, zero, zero);
    let mut event = 0;
    if let Some(sol) = w.solidify
        && pw.bond.holds()
    {
        let f = bond::evaluate(&sol.material, &mut pw.bond, kin, [r_a, r_b], m_eff, dt);
        out = (f.force, f.torque_a, f.torque_b);
        if f.broke {
            event |= BROKE;
        }
    }
    let b = &w.binder;
    let gap = -kin.overlap;
    if pw.bridge > 0.0 {
        let rupture = capillary::rupture_distance(b, pw.bridge).min(w.reach);
        if gap > rupture {
            return (out, event | RUPTURE);
        }
        let n = kin.normal;
        let fc = capillary::force(b, capillary::pair_radius(r_a, Some(r_b)), pw.bridge, gap);
        let rs = lubrication::reduced_radius(r_a, Some(r_b));
        let v_n = kin.velocity.dot(&n);
        let v_t = kin.velocity - n * v_n;
        let cap_n = m_eff * v_n.abs() / dt;
        let f_n = lubrication::normal(b, rs, v_n, gap).clamp(-cap_n, cap_n);
        let mut f_t = lubrication::tangential(b, rs, &v_t, gap);
        let m_t = if rotation { 2.0 / 7.0 * m_eff } else { m_eff };
        let cap_t = m_t * v_t.norm() / dt;
        let ft = f_t.norm();
        if ft > cap_t {
            f_t *= cap_t / ft;
        }
        let nxf = n.cross(&f_t);
        out.0 += f_t - n * (fc + f_n);
        out.1 -= nxf * r_a;
        out.2 -= nxf * r_b;
    } else if films[0] > 0.0 || films[1] > 0.0 {
        let (va, vb) = liquid::taken(films[0], r_a, films[1], Some(r_b));
        let v = va + vb;
        let rupture = capillary::rupture_distance(b, v).min(w.reach);
        let form = liquid::formation_gap(
            liquid::film_thickness(films[0], r_a),
            liquid::film_thickness(films[1], r_b),
            rupture,
        );
        if v > 0.0 && gap < form {
            event |= FORM;
        }
    }
    (out, event)
}

impl Dem {
    /// Switch the wet contacts on (`Some`) or off. On, each particle gets
    /// the film column [`FILM_FIELD`] (zero-filled where new: set it with
    /// [`Dem::films_mut`]), the pair lists reach `reach` beyond the skin
    /// (rebuilt now, the histories kept), and the pair pass adds the
    /// bridges' and bonds' forces. Off, every bridge gives its liquid back
    /// to the films, the bonds are dropped, and the engine steps as a dry
    /// one, bit for bit. A `reach` that is not finite and positive, or a
    /// solidification's `solids` outside (0, 1] or `below` outside (0,
    /// 1), is refused by name.
    pub fn set_wetting(&mut self, wetting: Option<Wetting>) -> Result<(), DemError> {
        self.switch_wetting(wetting)?;
        self.rebuild();
        Ok(())
    }

    /// [`Dem::set_wetting`] but for the lists' rebuild: the wet state and
    /// the grid of the lists' reach.
    fn switch_wetting(&mut self, wetting: Option<Wetting>) -> Result<(), DemError> {
        match wetting {
            Some(w) => {
                positive("reach", w.reach)?;
                if let Some(s) = w.solidify {
                    if !(s.solids > 0.0 && s.solids <= 10.0) {
                        return Err(DemError::InvalidParameter {
                            name: "solids",
                            value: s.solids,
                            expected: "in (0, 10] (solids per volume of liquid)",
                        });
                    }
                    if !(s.below > 0.0 && s.below < 1.0) {
                        return Err(DemError::InvalidParameter {
                            name: "below",
                            value: s.below,
                            expected: "in (0, 1) (of the volume a bridge formed with)",
                        });
                    }
                }
                let kept = self.wet.take().map(|mut s| {
                    s.cfg = w;
                    if w.solidify.is_none() {
                        s.pair.iter_mut().for_each(|p| p.bond = Bond::default());
                    }
                    s
                });
                let film = self.particles.field(FILM_FIELD);
                self.wet = Some(kept.unwrap_or_else(|| WetState {
                    cfg: w,
                    film,
                    pair: vec![PairLiquid::default(); self.pairs.len()],
                    wall: vec![Vec::new(); self.particles.len()],
                    seen: Vec::new(),
                    event: vec![0; self.pairs.len()],
                    run_events: vec![0; self.pairs.len().div_ceil(forces::PAIR_RUN)],
                    stats: WetStats::default(),
                }));
            }
            None => {
                if let Some(mut s) = self.wet.take() {
                    let films = self.particles.values_mut(s.film);
                    for (m, &(i, j)) in self.pairs.iter().enumerate() {
                        give_back(films, i as usize, j as usize, &mut s.pair[m].bridge);
                    }
                    for (f, w) in films.iter_mut().zip(&s.wall) {
                        *f += w.iter().map(|b| b.volume).sum::<f64>();
                    }
                }
            }
        }
        let rmax = self.particles.radius.iter().cloned().fold(0.0, f64::max);
        self.grid = CellGrid::new(
            self.cfg.lo,
            self.cfg.hi,
            (2.0 * rmax + self.list_reach()).max(1e-9),
            (27 * self.particles.len()).max(4096),
        );
        Ok(())
    }

    /// Every listed pair holding a bridge or a bond: `(i, j, what)` in
    /// pair order (memory indices), for a checkpoint.
    pub fn pair_liquid(&self) -> Vec<(u32, u32, PairLiquid)> {
        let pair = self.wet.as_ref().map_or(&[][..], |s| &s.pair[..]);
        self.pairs
            .iter()
            .zip(pair)
            .filter(|(_, p)| p.bridge > 0.0 || p.bond.holds())
            .map(|(&(i, j), p)| (i, j, *p))
            .collect()
    }

    /// Every bridge to a wall: `(particle, bridge)` in particle order
    /// (memory indices), for a checkpoint.
    pub fn wall_bridges(&self) -> Vec<(u32, WallBridge)> {
        self.wet.as_ref().map_or_else(Vec::new, |s| {
            s.wall
                .iter()
                .enumerate()
                .flat_map(|(i, w)| w.iter().map(move |b| (i as u32, *b)))
                .collect()
        })
    }

    /// Switch the wet contacts on as a checkpoint left them: the lists as
    /// they are (not rebuilt, so that the run continues bit for bit),
    /// `pairs` ([`Dem::pair_liquid`]'s) laid on them, the counters
    /// `stats`. Refused where a pair is not in the list or the wetting
    /// is refused by [`Dem::set_wetting`]; the lists must have been made
    /// with the same reach.
    pub fn restore_wetting(
        &mut self,
        wetting: Wetting,
        pairs: &[(u32, u32, PairLiquid)],
        walls: &[(u32, WallBridge)],
        stats: WetStats,
    ) -> Result<(), DemError> {
        self.switch_wetting(Some(wetting))?;
        // The checkpoint's pair lists stay; the wall lists are remade to
        // the wet reach (a superset of the walls in reach either way).
        self.wall_lists_stale = true;
        self.build_wall_candidates();
        let s = self.wet.as_mut().expect("just set");
        s.pair = vec![PairLiquid::default(); self.pairs.len()];
        s.event = vec![0; self.pairs.len()];
        s.run_events = vec![0; self.pairs.len().div_ceil(forces::PAIR_RUN)];
        s.stats = stats;
        s.wall = vec![Vec::new(); self.particles.len()];
        for &(i, b) in walls {
            let Some(w) = s.wall.get_mut(i as usize) else {
                return Err(DemError::InvalidParameter {
                    name: "walls",
                    value: f64::from(i),
                    expected: "wall bridges of particles in the engine",
                });
            };
            w.push(b);
        }
        for &(i, j, p) in pairs {
            let Ok(m) = self.pairs.binary_search(&(i, j)) else {
                return Err(DemError::InvalidParameter {
                    name: "pairs",
                    value: f64::from(i),
                    expected: "bridges and bonds of listed pairs",
                });
            };
            s.pair[m] = p;
        }
        Ok(())
    }

    /// The wet contacts' settings, if on.
    pub fn wetting(&self) -> Option<&Wetting> {
        self.wet.as_ref().map(|s| &s.cfg)
    }

    /// The liquid's and the bonds' counters (all zero when dry).
    pub fn wet_stats(&self) -> WetStats {
        self.wet.as_ref().map_or_else(WetStats::default, |s| {
            let mut st = s.stats;
            st.bridges = s.pair.iter().filter(|p| p.bridge > 0.0).count();
            st.wall_bridges = s.wall.iter().map(Vec::len).sum();
            st.bonds = s.pair.iter().filter(|p| p.bond.holds()).count();
            st
        })
    }

    /// Each particle's film volume (m3), with the wet contacts on.
    pub fn films(&self) -> Option<&[f64]> {
        self.wet.as_ref().map(|s| self.particles.values(s.film))
    }

    /// Each particle's film volume (m3), to set it (the spray's
    /// deposition, the drying), with the wet contacts on.
    pub fn films_mut(&mut self) -> Option<&mut [f64]> {
        let id = self.wet.as_ref()?.film;
        Some(self.particles.values_mut(id))
    }

    /// The bridges: `(i, j, volume)` of each listed pair holding one, in
    /// pair order (memory indices).
    pub fn bridges(&self) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        let pair = self.wet.as_ref().map_or(&[][..], |s| &s.pair[..]);
        self.pairs
            .iter()
            .zip(pair)
            .filter(|(_, p)| p.bridge > 0.0)
            .map(|(&(i, j), p)| (i, j, p.bridge))
    }

    /// The bonds: `(i, j, neck radius)` of each listed pair holding one,
    /// in pair order (memory indices).
    pub fn bonds(&self) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        let pair = self.wet.as_ref().map_or(&[][..], |s| &s.pair[..]);
        self.pairs
            .iter()
            .zip(pair)
            .filter(|(_, p)| p.bond.holds())
            .map(|(&(i, j), p)| (i, j, p.bond.radius))
    }

    /// The liquid held: in the films and in the bridges, between particles
    /// and to walls (m3), each summed in memory order.
    pub fn liquid(&self) -> (f64, f64) {
        match &self.wet {
            None => (0.0, 0.0),
            Some(s) => (
                self.particles.values(s.film).iter().sum(),
                s.pair.iter().map(|p| p.bridge).sum::<f64>()
                    + s.wall
                        .iter()
                        .flat_map(|w| w.iter().map(|b| b.volume))
                        .sum::<f64>(),
            ),
        }
    }

    /// Dry the liquid by a factor per particle (`keep[i]` in [0, 1], the
    /// fraction of its liquid that stays): its film is scaled by it, a
    /// bridge by the mean of its two particles' factors. With
    /// [`Wetting::solidify`], a bridge dried to its `below` fraction of
    /// the volume it formed with becomes a bond of `solids` times that
    /// volume, at the pair's present distance, and its last liquid goes
    /// back to the films. The volume removed (m3), summed as it is taken.
    /// Refused by name for a factor outside [0, 1] or a length other than
    /// the particle count.
    pub fn scale_liquid(&mut self, keep: &[f64]) -> Result<f64, DemError> {
        let Some(s) = self.wet.as_mut() else {
            return Ok(0.0);
        };
        if keep.len() != self.particles.len() {
            return Err(DemError::InvalidParameter {
                name: "keep",
                value: keep.len() as f64,
                expected: "one factor per particle",
            });
        }
        if let Some(&k) = keep.iter().find(|k| !(0.0..=1.0).contains(*k)) {
            return Err(DemError::InvalidParameter {
                name: "keep",
                value: k,
                expected: "in [0, 1]",
            });
        }
        let (x, radius, _, films) = self.particles.geometry_and_values_mut(s.film);
        let mut removed = 0.0;
        for (f, k) in films.iter_mut().zip(keep) {
            let new = *f * k;
            removed += *f - new;
            *f = new;
        }
        for (w, k) in s.wall.iter_mut().zip(keep) {
            for b in w.iter_mut() {
                let new = b.volume * k;
                removed += b.volume - new;
                b.volume = new;
            }
        }
        for (pw, &(i, j)) in s.pair.iter_mut().zip(&self.pairs) {
            if pw.bridge <= 0.0 {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let new = pw.bridge * (0.5 * (keep[i] + keep[j]));
            removed += pw.bridge - new;
            pw.bridge = new;
            if let Some(sol) = s.cfg.solidify
                && new <= sol.below * pw.formed
                && !pw.bond.holds()
            {
                let d = (x[i] - x[j]).norm();
                pw.bond = Bond::new(sol.solids * pw.formed, radius[i], radius[j], d);
                give_back(films, i, j, &mut pw.bridge);
                s.stats.bonded += 1;
            }
        }
        Ok(removed)
    }

    /// How far beyond contact the pair lists reach: the skin, and the
    /// wet contacts' reach with them on.
    pub(super) fn list_reach(&self) -> f64 {
        self.cfg.skin + self.wet.as_ref().map_or(0.0, |s| s.cfg.reach)
    }

    /// The findings of the last pair pass applied in pair order: bridges
    /// formed from the two films (the film keeps `f - taken`, the bridge
    /// gets `f - kept`: exact), broken bridges given back in halves,
    /// broken bonds counted.
    pub(super) fn apply_liquid_events(&mut self) {
        let Some(s) = self.wet.as_mut() else {
            return;
        };
        let (_, radius, _, films) = self.particles.geometry_and_values_mut(s.film);
        for (c, n) in s.run_events.iter_mut().enumerate() {
            if *n == 0 {
                continue;
            }
            *n = 0;
            let base = c * forces::PAIR_RUN;
            let end = (base + forces::PAIR_RUN).min(s.event.len());
            for m in base..end {
                let ev = std::mem::take(&mut s.event[m]);
                if ev == 0 {
                    continue;
                }
                let (i, j) = (self.pairs[m].0 as usize, self.pairs[m].1 as usize);
                let pw = &mut s.pair[m];
                if ev & BROKE != 0 {
                    s.stats.bonds_broken += 1;
                }
                if ev & FORM != 0 {
                    let (va, vb) = liquid::taken(films[i], radius[i], films[j], Some(radius[j]));
                    let (ka, kb) = (films[i] - va, films[j] - vb);
                    let v = (films[i] - ka) + (films[j] - kb);
                    if v > 0.0 {
                        films[i] = ka;
                        films[j] = kb;
                        pw.bridge = v;
                        pw.formed = v;
                        pw.since = self.time;
                        s.stats.formed += 1;
                    }
                }
                if ev & RUPTURE != 0 {
                    give_back(films, i, j, &mut pw.bridge);
                    s.stats.ruptured += 1;
                }
            }
        }
    }
}

/// A bridge's liquid given back to its two particles' films, in halves.
fn give_back(films: &mut [f64], i: usize, j: usize, bridge: &mut f64) {
    let v = std::mem::take(bridge);
    if v > 0.0 {
        let (a, b) = liquid::given_back(v, false);
        films[i] += a;
        films[j] += b;
    }
}
