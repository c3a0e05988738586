//! A rank run's state as the one engine's [`DemState`], and a rank run
//! continued from one: the checkpoint of a run on N ranks is the one
//! engine's, bit for bit, so that it continues on one engine or on any
//! number of ranks.

use granflow_contact::{ContactHistory, ContactModel};
use granflow_dem::{Dem, DemConfig, DemState, Particles, Stats};
use granflow_walls::WallSet;
use nalgebra::Vector3;

use crate::ParallelError;
use crate::rank_dem::RankDem;
use crate::transport::Transport;
use crate::wire::{Columns, Reader, Writer};

impl<T: Transport> RankDem<T> {
    /// The whole state over all ranks, as the one engine's
    /// [`Dem::state`] would be after the same steps: the particles in its
    /// memory order with every column, the pair list with its histories,
    /// the wall histories and the build positions (collective; every rank
    /// gets it). The counters are the list builds, re-sorts and steps
    /// (the others are zero).
    pub fn gather_state(&self) -> DemState {
        let me = self.comm.rank() as u32;
        let p = &self.dem.particles;
        let names = p.field_names().to_vec();
        let xb = self.dem.positions_at_build();
        let mut w = Writer::default();
        let owned: Vec<usize> = (0..p.len()).filter(|&i| self.owner[i] == me).collect();
        w.u64(owned.len() as u64);
        let fields: Vec<&[f64]> = (0..names.len()).map(|k| p.column(k)).collect();
        for &i in &owned {
            w.u64(self.key[i]);
            w.columns(p, i, &fields);
            w.v3(&xb[i]);
            w.wall_histories(&self.dem.wall_histories()[i]);
        }
        // A pair by the rank owning its first particle (the lower key).
        let pairs: Vec<(usize, &ContactHistory)> = self
            .dem
            .pairs()
            .iter()
            .zip(self.dem.histories())
            .enumerate()
            .filter(|&(_, (&(i, _), _))| self.owner[i as usize] == me)
            .map(|(k, (_, h))| (k, h))
            .collect();
        w.u64(pairs.len() as u64);
        for (k, h) in pairs {
            let (i, j) = self.dem.pairs()[k];
            w.u64(self.key[i as usize]);
            w.u64(self.key[j as usize]);
            w.history(h);
        }
        let all = self.comm.all_gather(w.0);
        let n: usize = all.iter().map(|m| Reader::new(m).u64() as usize).sum();
        let mut slots: Vec<Option<Slot>> = (0..n).map(|_| None).collect();
        let mut list: Vec<((u32, u32), ContactHistory)> = Vec::new();
        for m in &all {
            let mut r = Reader::new(m);
            for _ in 0..r.u64() {
                let key = r.u64() as usize;
                let columns = r.columns(names.len());
                let build = r.v3();
                let walls = r.wall_histories();
                slots[key] = Some(Slot {
                    columns,
                    build,
                    walls,
                });
            }
            for _ in 0..r.u64() {
                let (a, b) = (r.u64() as u32, r.u64() as u32);
                list.push(((a, b), r.history()));
            }
        }
        list.sort_unstable_by_key(|e| e.0);
        let mut np = Particles::new();
        let mut columns: Vec<Vec<f64>> = vec![Vec::with_capacity(n); names.len()];
        let (mut wall_histories, mut positions_at_build) = (Vec::new(), Vec::new());
        for slot in slots {
            let s = slot.expect("the keys of a rank run are its particles' places, 0..n");
            s.columns.push_to(&mut np);
            positions_at_build.push(s.build);
            for (c, v) in columns.iter_mut().zip(&s.columns.fields) {
                c.push(*v);
            }
            wall_histories.push(s.walls);
        }
        for (name, values) in names.iter().zip(columns) {
            let f = np.field(name);
            np.values_mut(f).copy_from_slice(&values);
        }
        np.set_next_id(self.next_id)
            .expect("the next id is above every id of the run");
        let stats = Stats {
            steps: self.dem.stats().steps,
            rebuilds: self.rebuilds,
            sorts: self.sorts,
            pairs: list.len(),
            ..Stats::default()
        };
        DemState {
            particles: np,
            pairs: list.iter().map(|e| e.0).collect(),
            histories: list.iter().map(|e| e.1).collect(),
            wall_histories,
            positions_at_build,
            stats,
            time: self.dem.time(),
        }
    }

    /// This rank's part of a run continuing from `state` (the one
    /// engine's [`Dem::state`], or [`RankDem::gather_state`] of a run on
    /// any number of ranks), as [`Dem::from_state`] continues it on one
    /// engine: every rank is given the whole state.
    pub fn from_state(
        comm: T,
        state: DemState,
        walls: WallSet,
        model: ContactModel,
        cfg: DemConfig,
        axis: Option<usize>,
    ) -> Result<Self, ParallelError> {
        let layout = Self::layout(&comm, &state.particles, &cfg, axis)?;
        let n = state.particles.len();
        let mut local_of = vec![u32::MAX; n];
        for (l, &g) in layout.order.iter().enumerate() {
            local_of[g] = l as u32;
        }
        let (mut pairs, mut histories) = (Vec::new(), Vec::new());
        let me = comm.rank() as u32;
        for (&(i, j), h) in state.pairs.iter().zip(&state.histories) {
            let (a, b) = (local_of[i as usize], local_of[j as usize]);
            // Both here, and not two ghosts (as a list build keeps them).
            let mine = |l: u32| l != u32::MAX && layout.owner[l as usize] == me;
            if a != u32::MAX && b != u32::MAX && (mine(a) || mine(b)) {
                pairs.push((a, b));
                histories.push(*h);
            }
        }
        let pick = |v: &[Vector3<f64>]| layout.order.iter().map(|&g| v[g]).collect();
        let mut particles = state.particles.clone();
        particles.gather(&layout.order);
        let local = DemState {
            particles,
            pairs,
            histories,
            wall_histories: layout
                .order
                .iter()
                .map(|&g| state.wall_histories[g].clone())
                .collect(),
            positions_at_build: pick(&state.positions_at_build),
            stats: state.stats,
            time: state.time,
        };
        let dem = Dem::from_state(local, walls, model, cfg)?;
        let mut rank = Self::assemble(comm, dem, layout, &cfg, state.particles.next_id());
        rank.rebuilds = state.stats.rebuilds;
        rank.sorts = state.stats.sorts;
        Ok(rank)
    }
}

/// One particle of a gathered state.
struct Slot {
    columns: Columns,
    /// Where it was at the last list build.
    build: Vector3<f64>,
    walls: granflow_dem::WallHist,
}
