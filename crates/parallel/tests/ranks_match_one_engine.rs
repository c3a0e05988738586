//! The decomposed DEM against the one engine on the thrown bed
//! (`granflow_parallel::thrown_bed`: 900 spheres thrown about in a box of
//! six walls, with gravity, so that particles collide, cross the slab cuts
//! migrating with their histories, touch the walls and are re-sorted in
//! memory): its state hash after the run on 1, 2, 3 and 4 ranks (threads
//! of this process) must be the one engine's: the same bits, not a
//! tolerance.

use granflow_dem::{Dem, Particles};
use granflow_parallel::{RankDem, ThreadRanks, Transport, dem_hash, thrown_bed};
use nalgebra::Vector3;

fn bed() -> Particles {
    thrown_bed().unwrap().particles
}

fn walls() -> granflow_walls::WallSet {
    thrown_bed().unwrap().walls
}

fn config() -> granflow_dem::DemConfig {
    thrown_bed().unwrap().cfg
}

fn model() -> granflow_contact::ContactModel {
    thrown_bed().unwrap().model
}

const STEPS: usize = 3000;

#[test]
fn any_number_of_ranks_gives_the_one_engines_bits() {
    let mut one = Dem::new(bed(), walls(), model(), config()).unwrap();
    one.run(STEPS).unwrap();
    let want = dem_hash(&one);
    assert!(
        one.stats().sorts >= 4,
        "re-sorts crossed: {}",
        one.stats().sorts
    );
    assert!(
        one.stats().contacts > 20,
        "contacts: {}",
        one.stats().contacts
    );
    for ranks in 1..=4 {
        let got = ThreadRanks::run(ranks, |t| {
            let mut r = RankDem::new(t, bed(), walls(), model(), config(), None).unwrap();
            r.run(STEPS).unwrap();
            let loads = r.loads();
            (r.state_hash(), loads, r.traffic())
        });
        let (hash, loads, _) = &got[0];
        assert_eq!(
            *hash, want,
            "{ranks} ranks: {hash:016x} against the one engine's {want:016x}"
        );
        assert_eq!(loads.iter().map(|l| l.owned).sum::<usize>(), 900);
        if ranks > 1 {
            // Every rank owned particles and moved some: the test crossed
            // the cuts.
            assert!(
                loads.iter().all(|l| l.owned > 0 && l.ghosts > 0),
                "{loads:?}"
            );
            assert!(
                got.iter()
                    .all(|g| g.2.build_bytes > 0 && g.2.step_bytes > 0)
            );
        }
    }
}

#[test]
fn a_failing_rank_stops_every_rank_with_its_error() {
    // One particle thrown out of the domain: the rank owning it reports
    // the engine's error, the others which rank failed.
    let mut p = bed();
    p.velocity[0] = Vector3::new(0.0, 0.0, -2000.0);
    let errors = ThreadRanks::run(2, |t| {
        let rank = t.rank();
        let mut r = RankDem::new(t, p.clone(), walls(), model(), config(), None).unwrap();
        (rank, r.run(50).unwrap_err().to_string())
    });
    assert!(
        errors
            .iter()
            .any(|(_, e)| e.contains("rank") && e.contains("failed")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|(_, e)| !e.contains("failed")),
        "{errors:?}"
    );
}

#[test]
fn too_many_ranks_for_the_halo_are_refused_with_the_figures() {
    let e = ThreadRanks::run(30, |t| {
        RankDem::new(t, bed(), walls(), model(), config(), None)
            .err()
            .map(|e| e.to_string())
    });
    let msg = e[0].as_ref().expect("refused");
    assert!(msg.contains("30 ranks") && msg.contains("halo"), "{msg}");
}

#[test]
fn a_state_written_on_three_ranks_continues_on_two_and_on_one_engine() {
    let half = STEPS / 2;
    let mut one = Dem::new(bed(), walls(), model(), config()).unwrap();
    one.run(half).unwrap();
    let at_half = one.state();
    one.run(STEPS - half).unwrap();
    let want = dem_hash(&one);
    // Written on three ranks: the one engine's state at that step.
    let states = ThreadRanks::run(3, |t| {
        let mut r = RankDem::new(t, bed(), walls(), model(), config(), None).unwrap();
        r.run(half).unwrap();
        r.gather_state()
    });
    let s = &states[0];
    assert_eq!(s.pairs, at_half.pairs);
    let bits = |v: &[Vector3<f64>]| {
        v.iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bits(&s.particles.position),
        bits(&at_half.particles.position)
    );
    assert_eq!(bits(&s.particles.force), bits(&at_half.particles.force));
    assert_eq!(
        bits(&s.positions_at_build),
        bits(&at_half.positions_at_build)
    );
    assert_eq!(s.particles.id, at_half.particles.id);
    assert_eq!(s.histories, at_half.histories);
    assert_eq!(s.wall_histories, at_half.wall_histories);
    assert_eq!(
        (s.stats.rebuilds, s.stats.sorts, s.stats.steps),
        (
            at_half.stats.rebuilds,
            at_half.stats.sorts,
            at_half.stats.steps
        )
    );
    // Read on two ranks, and on the one engine.
    let on_two = ThreadRanks::run(2, |t| {
        let mut r = RankDem::from_state(t, s.clone(), walls(), model(), config(), None).unwrap();
        r.run(STEPS - half).unwrap();
        r.state_hash()
    });
    assert_eq!(
        on_two[0], want,
        "3 ranks, then 2: {:016x} against {want:016x}",
        on_two[0]
    );
    let mut again = Dem::from_state(s.clone(), walls(), model(), config()).unwrap();
    again.run(STEPS - half).unwrap();
    assert_eq!(dem_hash(&again), want);
}
