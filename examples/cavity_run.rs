//! The lid-driven cavity of `lid-driven-cavity` at one Reynolds number and
//! mesh, run to a steady state (or `T_MAX`): prints the centre-line errors
//! against Ghia et al. (1982), the steps, the simulated time and the wall
//! time, for `benches/peers/icofoam_cavity.sh`.
//!
//! `cargo run --release --example cavity_run -- RE N T_MAX`
//!
//! Takes about a minute on 2 cores at Re 1000 on 64 x 64 cells with
//! T_MAX 80 s (15,688 steps to the steady state).

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let (re, n, t_max) = (
        a.first().copied().unwrap_or(1000.0),
        a.get(1).copied().unwrap_or(64.0) as usize,
        a.get(2).copied().unwrap_or(80.0),
    );
    let t = std::time::Instant::now();
    let r = granflow::verify::run_cavity(re, n, t_max);
    println!(
        "granflow re {re} n {n} steps {} time {:.4} wall_s {:.3} u_err {:.5} v_err {:.5} dt {:.6e}",
        r.steps,
        r.time,
        t.elapsed().as_secs_f64(),
        r.u_err,
        r.v_err,
        r.time / r.steps as f64
    );
}
