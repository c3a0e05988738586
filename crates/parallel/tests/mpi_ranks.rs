//! With the feature `mpi`: the thrown bed of `ranks_match_one_engine.rs`
//! on 1 to 4 MPI processes (oversubscribed on this machine's cores), each
//! with 1 and 2 threads, through `mpirun` and the `granflow-ranks-bed`
//! binary: every run's state hash is the one engine's (the binary's
//! `--check` runs it on rank 0 and fails otherwise), and so one hash for
//! all.

#![cfg(feature = "mpi")]

use std::process::Command;

#[test]
fn one_hash_on_one_to_four_mpi_ranks_and_one_or_two_threads() {
    let bin = env!("CARGO_BIN_EXE_granflow-ranks-bed");
    let mut hashes = Vec::new();
    for ranks in 1..=4 {
        for threads in 1..=2 {
            let out = Command::new("mpirun")
                .args(["--oversubscribe", "--bind-to", "none", "-np"])
                .arg(ranks.to_string())
                .arg(bin)
                .args(["--steps", "1400", "--check"])
                .env("RAYON_NUM_THREADS", threads.to_string())
                .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
                .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
                .output()
                .expect("mpirun runs (scripts/install_mpi.sh installs it)");
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(
                out.status.success(),
                "{ranks} ranks x {threads} threads: {text}\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let hash = text
                .split_whitespace()
                .skip_while(|w| *w != "state_fnv")
                .nth(1)
                .expect("a state hash")
                .to_string();
            assert!(text.contains("(the same)"), "{text}");
            assert!(
                text.contains(&format!("ranks {ranks} threads {threads} ")),
                "{text}"
            );
            hashes.push(hash);
        }
    }
    assert!(hashes.windows(2).all(|w| w[0] == w[1]), "{hashes:?}");
}
