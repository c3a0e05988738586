//! What the rank programs share: their flags' values, the lines they
//! print (the speed, the state hash and the slabs, then each rank's time
//! by part, particles, ghosts and traffic per step), and the check against
//! the one engine.

use granflow_dem::{Dem, DemError};

use crate::hash::dem_hash;
use crate::rank_dem::RankDem;
use crate::transport::Transport;

/// The value after `name` in `args`, parsed; `None` if `name` is absent.
pub fn flag<T: std::str::FromStr>(args: &[String], name: &str) -> Result<Option<T>, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(None),
        Some(k) => {
            let v = args
                .get(k + 1)
                .ok_or(format!("{name}: a value is missing"))?;
            v.parse()
                .map(Some)
                .map_err(|_| format!("{name} {v:?}: not a valid value"))
        }
    }
}

/// Run `one` (the one engine from the rank run's start) `steps` steps and
/// compare its hash with the ranks' `hash`: the line to print, or the
/// error naming both hashes.
pub fn check_one_engine(
    mut one: Dem,
    steps: usize,
    hash: u64,
    ranks: usize,
) -> Result<String, String> {
    one.run(steps).map_err(|e: DemError| e.to_string())?;
    let want = dem_hash(&one);
    if want == hash {
        Ok(format!("the one engine: {want:016x} (the same)"))
    } else {
        Err(format!(
            "{ranks} ranks: {hash:016x}, the one engine: {want:016x}"
        ))
    }
}

/// Rank 0's report of `steps` steps timed at `seconds` of a run over
/// `particles` in all, with `all_steps` taken in all (the traffic is per
/// step of those); `None` on the other ranks. Collective.
pub fn report<T: Transport>(
    rank: &RankDem<T>,
    particles: usize,
    steps: usize,
    seconds: f64,
    all_steps: usize,
) -> Option<String> {
    let hash = rank.state_hash();
    let loads = rank.loads();
    let traffic = rank.traffic_all();
    let timing = rank.timing_all();
    if rank.rank() != 0 {
        return None;
    }
    let per = |v: u64| v as f64 / all_steps.max(1) as f64;
    let mut out = format!(
        "ranks {} threads {} particles {particles} steps {steps} seconds {seconds:.3} particle_steps_per_s {:.4e} state_fnv {hash:016x} slabs {:?}",
        loads.len(),
        rayon::current_num_threads(),
        (particles * steps) as f64 / seconds,
        rank.slabs().cuts(),
    );
    for (k, tm) in timing.iter().enumerate() {
        let ms = |v: f64| 1e3 * v / all_steps.max(1) as f64;
        out += &format!(
            "\nrank {k} ms per step: engine {:.3} criterion {:.3} list builds {:.3} (exchange {:.3}, lists {:.3}) ghosts {:.3}",
            ms(tm.engine),
            ms(tm.criterion),
            ms(tm.builds + tm.lists),
            ms(tm.builds),
            ms(tm.lists),
            ms(tm.ghosts),
        );
    }
    for (k, (l, t)) in loads.iter().zip(&traffic).enumerate() {
        out += &format!(
            "\nrank {k} particles {} ghosts {} sent per step: {:.0} bytes in {:.2} messages (each step: the list criterion and the ghosts' update), {:.0} bytes in {:.3} messages (list builds)",
            l.owned,
            l.ghosts,
            per(t.step_bytes),
            per(t.step_messages),
            per(t.build_bytes),
            per(t.build_messages),
        );
    }
    Some(out)
}
