//! The lines a rank program prints: the speed, the state hash and the
//! slabs, then each rank's particles, ghosts and traffic per step.

use crate::rank_dem::RankDem;
use crate::transport::Transport;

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
