//! Verification of `granflow-pbe`, the Monte Carlo population balance.
//!
//! - `pbe-constant-kernel`: 40,000 single particles
//!   coalescing with a constant kernel against Smoluchowski's solution
//!   (1917): the count `N_0 / (1 + tau)` and the singles `N_0 / (1 +
//!   tau)^2`, `tau = beta N_0 t / 2`, at tau = 1, 3 and 9; and the
//!   primaries conserved (a conservation law, exactly).

use granflow_pbe::{Kernel, Population};

use super::{Case, Options, Quantity, timed};

pub fn cases() -> Vec<Case> {
    vec![Case {
        name: NAME,
        description: "Monte Carlo coalescence with a constant kernel against Smoluchowski's solution, and the primaries conserved",
        run,
        sweep: None,
    }]
}

const NAME: &str = "pbe-constant-kernel";

fn run(opts: &Options) -> Vec<Quantity> {
    // (A few milliseconds: quick or not, the same batch.)
    let _ = opts;
    let n0 = 40_000;
    let kernel = Kernel::constant(1, 2.0 / n0 as f64).expect("a constant kernel");
    let mut out = Vec::new();
    let (mut pop, _) = timed(|| Population::new(vec![1.0; n0], 1.0, 3).expect("singles"));
    for tau in [1.0, 3.0, 9.0] {
        let (_, wall_s) = timed(|| pop.run(&kernel, tau));
        let n = pop.len() as f64;
        // The count fluctuates by about sqrt(N) (1 % of the 5,000-20,000
        // left of 40,000; 2 % of 10,000's) and the pairs' N (N - 1) / 2
        // shift it by 1/N: tolerance 3 % (measured below 1 %).
        let mut q = Quantity::new(
            NAME,
            format!("agglomerates at tau = {tau} (of N0 = {n0})"),
            n0 as f64 / (1.0 + tau),
            n,
            0.03,
            wall_s,
        );
        q.params.insert("events".into(), pop.events().into());
        out.push(q);
        let singles = pop.volumes().iter().filter(|&&v| v == 1.0).count() as f64;
        // Fewer singles than agglomerates (400 of 40,000 at tau = 9): the
        // fluctuation sqrt(n_1) is 5 % there; tolerance three of it, at
        // least 3 % (measured 0.35-1.8 %).
        let want = n0 as f64 / (1.0 + tau).powi(2);
        out.push(Quantity::new(
            NAME,
            format!("single particles at tau = {tau}"),
            want,
            singles,
            (3.0 / want.sqrt()).max(0.03),
            0.0,
        ));
    }
    out.push(Quantity::absolute(
        NAME,
        "primaries after the events less before (conserved)",
        0.0,
        pop.total_volume() - n0 as f64,
        0.0,
        0.0,
    ));
    out
}
