//! The binary layout of a checkpoint's state: particles with their contact
//! histories, the DEM engine's counters, the gas fields and the residence
//! trackers, each written and read in one fixed order.

use bytes::{ReadError, Reader, Writer};
use granflow_contact::ContactHistory;
use granflow_dem::{DemState, Particles, Stats};
use granflow_gas::GasState;
use granflow_spray::TrackerState;

use super::*;

pub(super) fn write_particles(w: &mut Writer, p: &Particles) {
    w.vec3s(&p.position);
    w.vec3s(&p.velocity);
    w.vec3s(&p.omega);
    w.vec3s(&p.force);
    w.vec3s(&p.torque);
    w.vec3s(&p.external_force);
    w.vec3s(&p.external_torque);
    w.f64s(&p.radius);
    w.f64s(&p.mass);
    w.f64s(&p.inertia);
    w.u64s(&p.id);
    w.u64(p.next_id());
    let names = p.field_names().to_vec();
    w.len(names.len());
    for name in &names {
        w.str(name);
    }
    let mut q = p.clone();
    for name in &names {
        let id = q.field(name);
        w.f64s(q.values(id));
    }
}

pub(super) fn read_particles(r: &mut Reader) -> Result<Particles, ReadError> {
    let position = r.vec3s("positions")?;
    let n = position.len();
    let mut p = Particles::new();
    let velocity = r.vec3s("velocities")?;
    let omega = r.vec3s("angular velocities")?;
    let force = r.vec3s("forces")?;
    let torque = r.vec3s("torques")?;
    let ext_f = r.vec3s("external forces")?;
    let ext_t = r.vec3s("external torques")?;
    let radius = r.f64s("radii")?;
    let mass = r.f64s("masses")?;
    let inertia = r.f64s("inertias")?;
    let ids = r.u64s("ids")?;
    let next = r.u64("next id")?;
    let lens = [
        velocity.len(),
        omega.len(),
        force.len(),
        torque.len(),
        ext_f.len(),
        ext_t.len(),
        radius.len(),
        mass.len(),
        inertia.len(),
        ids.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(ReadError(format!(
            "particle arrays of different lengths ({n} positions, {lens:?})"
        )));
    }
    for i in 0..n {
        p.push(position[i], radius[i].max(f64::MIN_POSITIVE), 1.0)
            .map_err(|e| ReadError(format!("particle {i}: {e}")))?;
    }
    p.velocity = velocity;
    p.omega = omega;
    p.force = force;
    p.torque = torque;
    p.external_force = ext_f;
    p.external_torque = ext_t;
    p.radius = radius;
    p.mass = mass;
    p.inertia = inertia;
    p.set_ids(ids)
        .map_err(|e| ReadError(format!("particle ids: {e}")))?;
    p.set_next_id(next)
        .map_err(|e| ReadError(format!("next particle id: {e}")))?;
    let nf = r.len(1, "extra column count")?;
    let names: Vec<String> = (0..nf)
        .map(|_| r.str("extra column name"))
        .collect::<Result<_, _>>()?;
    for name in &names {
        let v = r.f64s("extra column")?;
        if v.len() != n {
            return Err(ReadError(format!(
                "extra column {name:?} has {} values for {n} particles",
                v.len()
            )));
        }
        let id = p.field(name);
        p.values_mut(id).copy_from_slice(&v);
    }
    Ok(p)
}

pub(super) fn write_history(w: &mut Writer, h: &ContactHistory) {
    w.vec3(&h.tangential);
    w.vec3(&h.rolling);
}

pub(super) fn read_history(r: &mut Reader) -> Result<ContactHistory, ReadError> {
    Ok(ContactHistory {
        tangential: r.vec3("tangential history")?,
        rolling: r.vec3("rolling history")?,
    })
}

pub(super) fn write_stats(w: &mut Writer, s: &Stats) {
    for v in [
        s.steps,
        s.rebuilds,
        s.pairs as u64,
        s.contacts as u64,
        s.wall_contacts as u64,
        s.removed,
        s.sorts,
    ] {
        w.u64(v);
    }
}

pub(super) fn read_stats(r: &mut Reader) -> Result<Stats, ReadError> {
    Ok(Stats {
        steps: r.u64("dem steps")?,
        rebuilds: r.u64("rebuilds")?,
        pairs: r.u64("pairs")? as usize,
        contacts: r.u64("contacts")? as usize,
        wall_contacts: r.u64("wall contacts")? as usize,
        removed: r.u64("removed")?,
        sorts: r.u64("sorts")?,
        // The candidate counts describe the lists, which a restart remakes.
        ..Stats::default()
    })
}

pub(super) fn write_dem(w: &mut Writer, s: &DemState) {
    write_particles(w, &s.particles);
    w.len(s.pairs.len());
    for (&(i, j), h) in s.pairs.iter().zip(&s.histories) {
        w.u32(i);
        w.u32(j);
        write_history(w, h);
    }
    w.len(s.wall_histories.len());
    for wh in &s.wall_histories {
        w.len(wh.len());
        for (wall, feature, h) in wh {
            w.u32(*wall);
            w.u32(*feature);
            write_history(w, h);
        }
    }
    w.vec3s(&s.positions_at_build);
    write_stats(w, &s.stats);
    w.f64(s.time);
}

pub(super) fn read_dem(r: &mut Reader) -> Result<DemState, ReadError> {
    let particles = read_particles(r)?;
    let np = r.len(56, "pair count")?;
    let mut pairs = Vec::with_capacity(np);
    let mut histories = Vec::with_capacity(np);
    for _ in 0..np {
        pairs.push((r.u32("pair")?, r.u32("pair")?));
        histories.push(read_history(r)?);
    }
    let nw = r.len(8, "wall history count")?;
    let mut wall_histories = Vec::with_capacity(nw);
    for _ in 0..nw {
        let k = r.len(56, "wall contacts of a particle")?;
        let mut v = Vec::with_capacity(k);
        for _ in 0..k {
            v.push((r.u32("wall")?, r.u32("feature")?, read_history(r)?));
        }
        wall_histories.push(v);
    }
    Ok(DemState {
        particles,
        pairs,
        histories,
        wall_histories,
        positions_at_build: r.vec3s("positions at the last build")?,
        stats: read_stats(r)?,
        time: r.f64("dem time")?,
    })
}

pub(super) fn write_gas(w: &mut Writer, g: &GasState) {
    for a in 0..3 {
        w.f64s(&g.u[a]);
    }
    w.f64s(&g.p);
    w.f64s(&g.eps);
    w.f64s(&g.eps_next);
    w.len(g.scalars.len());
    for s in &g.scalars {
        w.f64s(s);
    }
    w.u64(g.steps);
    w.f64(g.time);
}

pub(super) fn read_gas(r: &mut Reader) -> Result<GasState, ReadError> {
    let u = [r.f64s("gas u")?, r.f64s("gas v")?, r.f64s("gas w")?];
    let p = r.f64s("gas pressure")?;
    let eps = r.f64s("gas eps")?;
    let eps_next = r.f64s("gas eps next")?;
    let ns = r.len(8, "scalar count")?;
    let scalars = (0..ns)
        .map(|_| r.f64s("scalar"))
        .collect::<Result<_, _>>()?;
    Ok(GasState {
        u,
        p,
        eps,
        eps_next,
        scalars,
        steps: r.u64("gas steps")?,
        time: r.f64("gas time")?,
    })
}

pub(super) fn write_tracker(w: &mut Writer, t: &TrackerState) {
    w.u64(t.calls);
    w.f64s(&t.total);
    w.u32s(&t.passes);
    w.bools(&t.inside);
    w.f64s(&t.current);
    w.f64s(&t.last_entry);
    w.f64s(&t.pass_durations);
    w.f64s(&t.cycle_times);
}

pub(super) fn read_tracker(r: &mut Reader) -> Result<TrackerState, ReadError> {
    Ok(TrackerState {
        calls: r.u64("tracker calls")?,
        total: r.f64s("residence totals")?,
        passes: r.u32s("passes")?,
        inside: r.bools("inside flags")?,
        current: r.f64s("open passes")?,
        last_entry: r.f64s("last entries")?,
        pass_durations: r.f64s("pass durations")?,
        cycle_times: r.f64s("cycle times")?,
    })
}
