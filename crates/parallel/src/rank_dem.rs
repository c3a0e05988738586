//! One rank's engine: the particles it owns and their ghosts, in the one
//! engine's memory order, the step with its list builds taken on all
//! ranks at once, migration and the ghosts' update after every step (see
//! the crate's docs for why the bits are the one engine's).

use std::collections::HashMap;

use granflow_contact::{ContactHistory, ContactModel};
use granflow_dem::grid::CellGrid;
use granflow_dem::{Dem, DemConfig, Leaving, Particles, WallHist};
use granflow_walls::WallSet;
use nalgebra::Vector3;

use crate::ParallelError;
use crate::hash::{ParticleBits, pair_bits, particle_bits, state_hash};
use crate::slabs::{BINS, Slabs};
use crate::transport::Transport;
use crate::wire::{Columns, Reader, Writer};

/// Bytes and messages this rank has sent: the exchanges' messages that
/// were not empty, and every all-gather's (one message to each other
/// rank).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Traffic {
    /// Bytes sent at list builds (migration, ghosts, keys, histograms).
    pub build_bytes: u64,
    /// Messages sent at list builds.
    pub build_messages: u64,
    /// Bytes sent in each step's list criterion (a byte to each rank) and
    /// the ghosts' update after it.
    pub step_bytes: u64,
    /// Messages sent in the ghosts' update.
    pub step_messages: u64,
}

/// Wall time of a rank by part (s), summed over its steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RankTiming {
    /// The engine's own passes (both halves of each step).
    pub engine: f64,
    /// The list criterion's all-gather (waiting for the slowest rank
    /// included).
    pub criterion: f64,
    /// The list builds: slabs, keys, migration, the new particle set
    /// (the engine's new lists apart).
    pub builds: f64,
    /// The engine's new lists at the builds: pairs with their histories,
    /// wall candidates.
    pub lists: f64,
    /// The ghosts' update.
    pub ghosts: f64,
}

/// What a rank holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RankLoad {
    /// Particles it owns.
    pub owned: usize,
    /// Ghosts it keeps.
    pub ghosts: usize,
}

/// A rank's engine.
pub struct RankDem<T: Transport> {
    pub(crate) comm: T,
    pub(crate) dem: Dem,
    /// Per local particle: its place in the one engine's memory order.
    pub(crate) key: Vec<u64>,
    /// Per local particle: the rank owning it.
    pub(crate) owner: Vec<u32>,
    /// Per rank: the local particles owned here that are ghosts there, and
    /// the local ghosts owned there, both in memory order.
    send: Vec<Vec<u32>>,
    recv: Vec<Vec<u32>>,
    slabs: Slabs,
    halo: f64,
    sort_grid: CellGrid,
    sort_every: u64,
    /// The one engine's list builds and re-sorts so far.
    pub(crate) rebuilds: u64,
    pub(crate) sorts: u64,
    pub(crate) next_id: u64,
    traffic: Traffic,
    timing: RankTiming,
}

/// Where a run's particles go at its start: the slabs, and this rank's
/// particles (the indices of the whole set, ascending) with their owners.
pub(crate) struct Layout {
    slabs: Slabs,
    halo: f64,
    sort_grid: CellGrid,
    pub(crate) order: Vec<usize>,
    pub(crate) owner: Vec<u32>,
}

/// A particle arriving at a list build: its place, its owner and its
/// record.
struct Arrival {
    key: u64,
    owner: u32,
    /// Where it comes from: a local index, or a record from another rank.
    from: From,
}

enum From {
    Local(usize),
    Remote(Box<Record>),
}

struct Record {
    columns: Columns,
    walls: WallHist,
    /// (partner id, history seen from this particle).
    pairs: Vec<(u64, ContactHistory)>,
}

const FAILED: u8 = 1;
const MOVED: u8 = 2;
const MISSING: u8 = 4;
/// Bytes of a ghost's update: velocity, spin, force, torque.
const GHOST_UPDATE: usize = 96;
const FULL: u64 = 1;
const GHOST: u64 = 2;

impl<T: Transport> RankDem<T> {
    /// The rank's part of the engine `Dem::new(particles, walls, model,
    /// cfg)` would be: every rank is given the same `particles` (the whole
    /// set, in the one engine's push order) and keeps the ones of its slab
    /// along `axis` (when `None`, the one along which the particles spread
    /// furthest) and their ghosts.
    pub fn new(
        comm: T,
        particles: Particles,
        walls: WallSet,
        model: ContactModel,
        cfg: DemConfig,
        axis: Option<usize>,
    ) -> Result<Self, ParallelError> {
        let layout = Self::layout(&comm, &particles, &cfg, axis)?;
        let next_id = particles.next_id();
        let mut local = particles;
        local.gather(&layout.order);
        let dem = Dem::new(local, walls, model, cfg)?;
        let mut rank = Self::assemble(comm, dem, layout, &cfg, next_id);
        // The constructor's forces of a ghost lack its pairs beyond this
        // rank's set: its owner's replace them.
        rank.update_ghosts();
        Ok(rank)
    }

    /// The slabs for the whole set of `particles` and this rank's share.
    pub(crate) fn layout(
        comm: &T,
        particles: &Particles,
        cfg: &DemConfig,
        axis: Option<usize>,
    ) -> Result<Layout, ParallelError> {
        if cfg.leaving == Leaving::Remove {
            return Err(ParallelError::Unsupported {
                what: "leaving = Remove (an outlet)",
            });
        }
        let n = particles.len();
        let rmax = particles.radius.iter().cloned().fold(0.0, f64::max);
        let halo = 2.0 * rmax + cfg.skin;
        // By default the axis along which the particles spread furthest (a
        // bed on a floor is cut across, a tall column along its height).
        let extent = |k: usize| {
            let (lo, hi) = particles
                .position
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x[k]), b.max(x[k]))
                });
            hi - lo
        };
        let axis = axis.unwrap_or_else(|| {
            (0..3)
                .max_by(|&a, &b| extent(a).total_cmp(&extent(b)))
                .unwrap_or(2)
        });
        if axis > 2 {
            return Err(ParallelError::Unsupported {
                what: "an axis beyond z",
            });
        }
        // The grid the one engine re-sorts by (as its constructor makes it).
        let sort_grid = CellGrid::new(
            cfg.lo,
            cfg.hi,
            (2.0 * rmax + cfg.skin).max(1e-9),
            (27 * n).max(4096),
        );
        let mut counts = vec![0u64; BINS];
        for x in &particles.position {
            counts[Slabs::bin(cfg.lo[axis], cfg.hi[axis], x[axis])] += 1;
        }
        let slabs = Slabs::balanced(&counts, axis, &cfg.lo, &cfg.hi, comm.size(), halo)?;
        let me = comm.rank();
        let (mut order, mut owner) = (Vec::new(), Vec::new());
        for (i, x) in particles.position.iter().enumerate() {
            let o = slabs.owner(x);
            if o == me || slabs.ghost_ranks(x, halo, o).contains(&me) {
                order.push(i);
                owner.push(o as u32);
            }
        }
        Ok(Layout {
            slabs,
            halo,
            sort_grid,
            order,
            owner,
        })
    }

    /// The rank over its engine, at the one engine's first list build.
    pub(crate) fn assemble(
        comm: T,
        dem: Dem,
        layout: Layout,
        cfg: &DemConfig,
        next_id: u64,
    ) -> Self {
        let size = comm.size();
        let mut rank = Self {
            comm,
            dem,
            key: layout.order.iter().map(|&i| i as u64).collect(),
            owner: layout.owner,
            send: vec![Vec::new(); size],
            recv: vec![Vec::new(); size],
            slabs: layout.slabs,
            halo: layout.halo,
            sort_grid: layout.sort_grid,
            sort_every: u64::from(cfg.sort_every),
            // The engine's constructor built the lists once.
            rebuilds: 1,
            sorts: 0,
            next_id,
            traffic: Traffic::default(),
            timing: RankTiming::default(),
        };
        rank.make_exchange_lists();
        rank
    }

    /// One step, as the one engine's [`Dem::step`]: collective.
    pub fn step(&mut self) -> Result<(), ParallelError> {
        let t0 = std::time::Instant::now();
        let missing = self.dem.lists_missing();
        let begun = self.dem.begin_step();
        let t1 = std::time::Instant::now();
        let flag = match &begun {
            Err(_) => FAILED,
            Ok(moved) => u8::from(*moved) * MOVED + u8::from(missing) * MISSING,
        };
        let others = self.comm.size() as u64 - 1;
        self.traffic.step_bytes += others;
        self.traffic.step_messages += others;
        let flags = self.comm.all_gather_byte(flag);
        if let Some(rank) = flags.iter().position(|f| f & FAILED != 0) {
            return Err(match begun {
                Err(e) => e.into(),
                Ok(_) => ParallelError::OtherRank { rank },
            });
        }
        // The one engine's criterion over all particles: one moved, or no
        // pair is listed anywhere yet (every pair is on its owner's rank).
        let moved = flags.iter().any(|f| f & MOVED != 0);
        let t2 = std::time::Instant::now();
        let lists_before = self.timing.lists;
        if moved || flags.iter().all(|f| f & MISSING != 0) {
            self.redistribute()?;
        }
        let t3 = std::time::Instant::now();
        self.dem.finish_step(false);
        let t4 = std::time::Instant::now();
        self.update_ghosts();
        let tm = &mut self.timing;
        tm.engine += (t1 - t0 + (t4 - t3)).as_secs_f64();
        tm.criterion += (t2 - t1).as_secs_f64();
        tm.builds += (t3 - t2).as_secs_f64() - (tm.lists - lists_before);
        tm.ghosts += t4.elapsed().as_secs_f64();
        Ok(())
    }

    /// Run `n` steps. (A program whose ranks are processes makes its
    /// main thread a worker of its rayon pool, as `granflow-ranks-bed`
    /// does, so that the parallel loops of a step do not hand their work
    /// over from another thread, which [`Dem::run`] avoids by running on a
    /// worker.)
    pub fn run(&mut self, n: usize) -> Result<(), ParallelError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// This rank's engine (its particles: the owned ones and the ghosts).
    pub fn dem(&self) -> &Dem {
        &self.dem
    }

    /// This rank.
    pub fn rank(&self) -> usize {
        self.comm.rank()
    }

    /// The present slabs.
    pub fn slabs(&self) -> &Slabs {
        &self.slabs
    }

    /// What this rank has sent so far.
    pub fn traffic(&self) -> Traffic {
        self.traffic
    }

    /// This rank's wall time by part.
    pub fn timing(&self) -> RankTiming {
        self.timing
    }

    /// Every rank's [`RankTiming`], by rank (collective).
    pub fn timing_all(&self) -> Vec<RankTiming> {
        let t = self.timing;
        let mut w = Writer::default();
        for v in [t.engine, t.criterion, t.builds, t.lists, t.ghosts] {
            w.f64(v);
        }
        self.comm
            .all_gather(w.0)
            .iter()
            .map(|m| {
                let mut r = Reader::new(m);
                RankTiming {
                    engine: r.f64(),
                    criterion: r.f64(),
                    builds: r.f64(),
                    lists: r.f64(),
                    ghosts: r.f64(),
                }
            })
            .collect()
    }

    /// Every rank's [`Traffic`], by rank (collective).
    pub fn traffic_all(&self) -> Vec<Traffic> {
        let t = self.traffic;
        let mut w = Writer::default();
        for v in [
            t.build_bytes,
            t.build_messages,
            t.step_bytes,
            t.step_messages,
        ] {
            w.u64(v);
        }
        self.comm
            .all_gather(w.0)
            .iter()
            .map(|m| {
                let mut r = Reader::new(m);
                Traffic {
                    build_bytes: r.u64(),
                    build_messages: r.u64(),
                    step_bytes: r.u64(),
                    step_messages: r.u64(),
                }
            })
            .collect()
    }

    /// Each rank's owned particles and ghosts (collective).
    pub fn loads(&self) -> Vec<RankLoad> {
        let me = self.comm.rank() as u32;
        let owned = self.owner.iter().filter(|&&o| o == me).count() as u64;
        let ghosts = self.owner.len() as u64 - owned;
        let mut w = Writer::default();
        w.u64(owned);
        w.u64(ghosts);
        self.comm
            .all_gather(w.0)
            .iter()
            .map(|m| {
                let mut r = Reader::new(m);
                RankLoad {
                    owned: r.u64() as usize,
                    ghosts: r.u64() as usize,
                }
            })
            .collect()
    }

    /// The hash of the whole state over all ranks ([`crate::state_hash`]),
    /// the same as [`crate::dem_hash`] of the one engine holding the same
    /// bits (collective).
    pub fn state_hash(&self) -> u64 {
        let me = self.comm.rank() as u32;
        let p = &self.dem.particles;
        let mut w = Writer::default();
        let owned: Vec<usize> = (0..p.len()).filter(|&i| self.owner[i] == me).collect();
        w.u64(owned.len() as u64);
        for &i in &owned {
            let b = particle_bits(&self.dem, i);
            w.u64(b.id);
            b.state.iter().for_each(|v| w.v3(v));
        }
        // A pair by the rank owning its lower id's particle (it holds the
        // history right).
        let pairs = pair_bits(&self.dem, |i, j| {
            let low = if p.id[i] < p.id[j] { i } else { j };
            self.owner[low] == me
        });
        w.u64(pairs.len() as u64);
        for (a, b, h) in &pairs {
            w.u64(*a);
            w.u64(*b);
            w.history(h);
        }
        let (mut parts, mut all_pairs) = (Vec::new(), Vec::new());
        for m in self.comm.all_gather(w.0) {
            let mut r = Reader::new(&m);
            for _ in 0..r.u64() {
                let id = r.u64();
                let state = [r.v3(), r.v3(), r.v3(), r.v3(), r.v3()];
                parts.push(ParticleBits { id, state });
            }
            for _ in 0..r.u64() {
                let (a, b) = (r.u64(), r.u64());
                all_pairs.push((a, b, r.history()));
            }
        }
        state_hash(parts, all_pairs)
    }

    /// The per-rank lists of the ghosts' update, from the owners and the
    /// present slabs.
    fn make_exchange_lists(&mut self) {
        let me = self.comm.rank();
        self.send.iter_mut().for_each(Vec::clear);
        self.recv.iter_mut().for_each(Vec::clear);
        let x = &self.dem.particles.position;
        for (i, &o) in self.owner.iter().enumerate() {
            if o as usize == me {
                for g in self.slabs.ghost_ranks(&x[i], self.halo, me) {
                    self.send[g].push(i as u32);
                }
            } else {
                self.recv[o as usize].push(i as u32);
            }
        }
    }

    /// After the step: each ghost gets its owner's velocity, spin, force
    /// and torque (its position is its owner's already: the same drift of
    /// the same values).
    fn update_ghosts(&mut self) {
        if self.comm.size() == 1 {
            return;
        }
        let p = &self.dem.particles;
        let out: Vec<Vec<u8>> = self
            .send
            .iter()
            .map(|list| {
                let mut w = Writer(Vec::with_capacity(list.len() * GHOST_UPDATE));
                for &i in list {
                    let i = i as usize;
                    w.v3(&p.velocity[i]);
                    w.v3(&p.omega[i]);
                    w.v3(&p.force[i]);
                    w.v3(&p.torque[i]);
                }
                w.0
            })
            .collect();
        let (bytes, msgs) = sent(self.comm.rank(), &out);
        self.traffic.step_bytes += bytes;
        self.traffic.step_messages += msgs;
        let lengths: Vec<usize> = self.recv.iter().map(|l| l.len() * GHOST_UPDATE).collect();
        let got = self.comm.exchange_sized(out, &lengths);
        let p = &mut self.dem.particles;
        for (src, m) in got.iter().enumerate() {
            let mut r = Reader::new(m);
            for &i in &self.recv[src] {
                let i = i as usize;
                p.velocity[i] = r.v3();
                p.omega[i] = r.v3();
                p.force[i] = r.v3();
                p.torque[i] = r.v3();
            }
        }
    }

    /// The list build on all ranks: new slabs, the re-sort's keys when due,
    /// migration and ghosts, and the engine's lists over the new set.
    fn redistribute(&mut self) -> Result<(), ParallelError> {
        let me = self.comm.rank();
        let size = self.comm.size();
        let cfg = *self.dem.config();
        let axis = self.slabs.axis().0;
        let p = &self.dem.particles;
        let n = p.len();
        let owned: Vec<usize> = (0..n).filter(|&i| self.owner[i] as usize == me).collect();
        // The slabs, balanced by the particles where they are now.
        let mut counts = vec![0u64; BINS];
        for &i in &owned {
            counts[Slabs::bin(cfg.lo[axis], cfg.hi[axis], p.position[i][axis])] += 1;
        }
        let others = size as u64 - 1;
        self.traffic.build_bytes += 8 * BINS as u64 * others;
        self.traffic.build_messages += others;
        self.comm.sum_u64(&mut counts);
        let slabs = Slabs::balanced(&counts, axis, &cfg.lo, &cfg.hi, size, self.halo)?;
        // The one engine re-sorts its memory by cell (stably) every
        // `sort_every` builds: each owned particle's new key is its place
        // among all particles by (cell, key).
        let mut key = self.key.clone();
        let sorted = self.sort_every > 0 && self.rebuilds.is_multiple_of(self.sort_every);
        if sorted {
            let mine: Vec<(u64, u64)> = owned
                .iter()
                .map(|&i| (self.sort_grid.cell_of(&p.position[i]) as u64, key[i]))
                .collect();
            let mut w = Writer::default();
            mine.iter().for_each(|&(c, k)| {
                w.u64(c);
                w.u64(k);
            });
            self.traffic.build_bytes += w.0.len() as u64 * others;
            self.traffic.build_messages += others;
            let mut all = Vec::with_capacity(self.next_id as usize);
            for m in self.comm.all_gather(w.0) {
                let mut r = Reader::new(&m);
                while !r.done() {
                    all.push((r.u64(), r.u64()));
                }
            }
            all.sort_unstable();
            self.sorts += 1;
            for (&i, ck) in owned.iter().zip(&mine) {
                key[i] = all
                    .binary_search(ck)
                    .expect("every rank's keys are gathered") as u64;
            }
        }
        // Each owned particle to its new owner (whole) and to the ranks
        // that keep it as a ghost.
        let nf = p.field_names().len();
        let fields: Vec<&[f64]> = (0..nf).map(|k| p.column(k)).collect();
        let mut moving = vec![false; n];
        let mut dest = vec![0u32; n];
        for &i in &owned {
            let d = slabs.owner(&p.position[i]);
            dest[i] = d as u32;
            moving[i] = d != me;
        }
        let mut partner_hist: HashMap<usize, Vec<(u64, ContactHistory)>> = HashMap::new();
        for (&(i, j), h) in self.dem.pairs().iter().zip(self.dem.histories()) {
            let (i, j) = (i as usize, j as usize);
            if moving[i] {
                partner_hist.entry(i).or_default().push((p.id[j], *h));
            }
            if moving[j] {
                partner_hist
                    .entry(j)
                    .or_default()
                    .push((p.id[i], h.swapped()));
            }
        }
        let mut out: Vec<Writer> = (0..size).map(|_| Writer::default()).collect();
        let mut arrivals: Vec<Arrival> = Vec::new();
        for &i in &owned {
            let d = dest[i] as usize;
            if d == me {
                arrivals.push(Arrival {
                    key: key[i],
                    owner: me as u32,
                    from: From::Local(i),
                });
            } else {
                let w = &mut out[d];
                w.u64(FULL);
                w.u64(key[i]);
                w.columns(p, i, &fields);
                w.wall_histories(&self.dem.wall_histories()[i]);
                let pairs = partner_hist.get(&i).map_or(&[][..], |v| v.as_slice());
                w.u64(pairs.len() as u64);
                for (other, h) in pairs {
                    w.u64(*other);
                    w.history(h);
                }
            }
            for g in slabs.ghost_ranks(&p.position[i], self.halo, d) {
                if g == me {
                    arrivals.push(Arrival {
                        key: key[i],
                        owner: d as u32,
                        from: From::Local(i),
                    });
                } else {
                    let w = &mut out[g];
                    w.u64(GHOST);
                    w.u64(key[i]);
                    w.u64(d as u64);
                    w.u64(p.id[i]);
                    for v in [
                        &p.position[i],
                        &p.velocity[i],
                        &p.omega[i],
                        &p.force[i],
                        &p.torque[i],
                    ] {
                        w.v3(v);
                    }
                    for s in [p.radius[i], p.mass[i], p.inertia[i]] {
                        w.f64(s);
                    }
                }
            }
        }
        let out: Vec<Vec<u8>> = out.into_iter().map(|w| w.0).collect();
        let (bytes, msgs) = sent(me, &out);
        self.traffic.build_bytes += bytes;
        self.traffic.build_messages += msgs;
        let got = self.comm.exchange(out);
        for m in &got {
            let mut r = Reader::new(m);
            while !r.done() {
                arrivals.push(read_record(&mut r, nf, me as u32));
            }
        }
        arrivals.sort_unstable_by_key(|a| a.key);
        // The histories the new lists take, by ids (lower first): every
        // pair of a particle owned here (right here), and those the
        // migrants bring.
        let mut known: HashMap<(u64, u64), ContactHistory> = HashMap::new();
        let by_ids = |a: u64, b: u64, h: ContactHistory| {
            if a < b {
                ((a, b), h)
            } else {
                ((b, a), h.swapped())
            }
        };
        // (Without a re-sort the engine carries the pairs between two
        // particles kept here itself: only the others are looked up.)
        let mut kept_here = vec![false; n];
        if !sorted {
            for a in &arrivals {
                if let From::Local(i) = a.from {
                    kept_here[i] = true;
                }
            }
        }
        for (&(i, j), h) in self.dem.pairs().iter().zip(self.dem.histories()) {
            let (i, j) = (i as usize, j as usize);
            let mine = self.owner[i] as usize == me || self.owner[j] as usize == me;
            if mine && !(kept_here[i] && kept_here[j]) {
                let (k, h) = by_ids(p.id[i], p.id[j], *h);
                known.insert(k, h);
            }
        }
        for a in &arrivals {
            if let From::Remote(rec) = &a.from {
                for &(other, h) in &rec.pairs {
                    let (k, h) = by_ids(rec.columns.id, other, h);
                    known.insert(k, h);
                }
            }
        }
        // The new particle set, in key order.
        let mut np = Particles::new();
        let mut walls = Vec::with_capacity(arrivals.len());
        let mut new_fields: Vec<Vec<f64>> = vec![Vec::with_capacity(arrivals.len()); nf];
        for a in &arrivals {
            let ghost = a.owner as usize != me;
            match &a.from {
                From::Local(i) => {
                    let i = *i;
                    np.position.push(p.position[i]);
                    np.velocity.push(p.velocity[i]);
                    np.omega.push(p.omega[i]);
                    np.force.push(p.force[i]);
                    np.torque.push(p.torque[i]);
                    let z = Vector3::zeros();
                    let keep = |v: Vector3<f64>| if ghost { z } else { v };
                    np.external_force.push(keep(p.external_force[i]));
                    np.external_torque.push(keep(p.external_torque[i]));
                    np.velocity_integral.push(keep(p.velocity_integral[i]));
                    np.external_damping
                        .push(if ghost { 0.0 } else { p.external_damping[i] });
                    np.radius.push(p.radius[i]);
                    np.mass.push(p.mass[i]);
                    np.inertia.push(p.inertia[i]);
                    np.id.push(p.id[i]);
                    for (f, nfv) in fields.iter().zip(new_fields.iter_mut()) {
                        nfv.push(if ghost { 0.0 } else { f[i] });
                    }
                    walls.push(if ghost {
                        Vec::new()
                    } else {
                        self.dem.wall_histories()[i].clone()
                    });
                }
                From::Remote(rec) => {
                    rec.columns.push_to(&mut np);
                    for (k, nfv) in new_fields.iter_mut().enumerate() {
                        nfv.push(rec.columns.fields.get(k).copied().unwrap_or(0.0));
                    }
                    walls.push(rec.walls.clone());
                }
            }
        }
        let names: Vec<String> = p.field_names().to_vec();
        for (name, values) in names.iter().zip(new_fields) {
            let f = np.field(name);
            np.values_mut(f).copy_from_slice(&values);
        }
        np.set_next_id(self.next_id)?;
        self.key = arrivals.iter().map(|a| a.key).collect();
        self.owner = arrivals.iter().map(|a| a.owner).collect();
        self.slabs = slabs;
        let lookup = |a: u64, b: u64| -> Option<ContactHistory> {
            if a < b {
                known.get(&(a, b)).copied()
            } else {
                known.get(&(b, a)).map(ContactHistory::swapped)
            }
        };
        let owner = &self.owner;
        let me32 = me as u32;
        let keep = |i: usize, j: usize| owner[i] == me32 || owner[j] == me32;
        let t = std::time::Instant::now();
        // Where no re-sort moved them, the particles kept here are in
        // their old order: the engine keeps their wall lists.
        let previous: Vec<Option<u32>> = arrivals
            .iter()
            .map(|a| match a.from {
                From::Local(i) => Some(i as u32),
                From::Remote(_) => None,
            })
            .collect();
        let previous = (!sorted).then_some(previous.as_slice());
        self.dem
            .replace_particles(np, walls, &lookup, &keep, previous)?;
        self.timing.lists += t.elapsed().as_secs_f64();
        self.make_exchange_lists();
        self.rebuilds += 1;
        Ok(())
    }
}

/// The bytes and the messages (not empty, not to itself) in `out`.
fn sent(me: usize, out: &[Vec<u8>]) -> (u64, u64) {
    out.iter()
        .enumerate()
        .filter(|(r, m)| *r != me && !m.is_empty())
        .fold((0, 0), |(b, n), (_, m)| (b + m.len() as u64, n + 1))
}

/// A record of another rank's message (a whole particle comes to be owned
/// by `me`).
fn read_record(r: &mut Reader<'_>, nf: usize, me: u32) -> Arrival {
    let tag = r.u64();
    let key = r.u64();
    if tag == GHOST {
        let owner = r.u64() as u32;
        let id = r.u64();
        let z = Vector3::zeros();
        let vectors = [r.v3(), r.v3(), r.v3(), r.v3(), r.v3(), z, z, z];
        let scalars = [r.f64(), r.f64(), r.f64(), 0.0];
        let columns = Columns {
            id,
            vectors,
            scalars,
            fields: Vec::new(),
        };
        return Arrival {
            key,
            owner,
            from: From::Remote(Box::new(Record {
                columns,
                walls: Vec::new(),
                pairs: Vec::new(),
            })),
        };
    }
    debug_assert_eq!(tag, FULL);
    let columns = r.columns(nf);
    let walls = r.wall_histories();
    let pairs = (0..r.u64()).map(|_| (r.u64(), r.history())).collect();
    Arrival {
        key,
        owner: me,
        from: From::Remote(Box::new(Record {
            columns,
            walls,
            pairs,
        })),
    }
}
