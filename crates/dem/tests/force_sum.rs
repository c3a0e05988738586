//! The two ways of the force sum ([`ForceSum`]) give the same bits: the
//! gathering sum adds every listed pair's output per particle, the sparse
//! sum only the outputs of the pairs that act, serially. A run of each on
//! the same random bed, through list rebuilds, memory re-sorts, removals,
//! wall contacts, rotation on or off and the linear external force, must
//! agree in every bit of every particle's state after every run of steps.
//!
//! [`Dem::run`] leaves each step's second half kick to the next step's
//! first sweep: a run in pieces of any length must match single steps,
//! bit for bit, also when a particle leaves the domain part-way (an
//! error) and when one is removed, and its order ([`Dem::last_order`])
//! must be its steps' re-orders composed.

use granflow_contact::{ContactModel, ContactSpec};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::*;
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;
use proptest::prelude::*;

/// The floor and four side walls of a box `l` wide (open at the top, so a
/// particle thrown up leaves the domain).
fn open_box(l: f64) -> WallSet {
    let mut w = WallSet::new();
    for (point, normal) in [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(l, 0.0, 0.0), -Vector3::x()),
        (Vector3::new(0.0, l, 0.0), -Vector3::y()),
    ] {
        w.push(Wall::primitive(Primitive::Plane { point, normal }).unwrap());
    }
    w
}

/// Every bit of the state the sum writes or the step carries.
fn bits(dem: &Dem) -> Vec<u64> {
    let p = &dem.particles;
    let mut out: Vec<u64> = p.id.clone();
    for col in [
        &p.position,
        &p.velocity,
        &p.omega,
        &p.force,
        &p.torque,
        &p.velocity_integral,
    ] {
        out.extend(col.iter().flat_map(|v| v.iter().map(|x| x.to_bits())));
    }
    out
}

/// A random bed of `n` particles in a box `l` wide, its list with `skin`,
/// thrown about at up to 2 m/s.
#[derive(Clone, Copy)]
struct Bed {
    seed: u64,
    l: f64,
    skin: f64,
    n: usize,
    rotation: bool,
    linear: bool,
    sort_every: u32,
    leaving: Leaving,
}

impl Bed {
    fn small(seed: u64, n: usize) -> Self {
        Bed {
            seed,
            l: 0.02,
            skin: 3e-4,
            n,
            rotation: true,
            linear: false,
            sort_every: 2,
            leaving: Leaving::Remove,
        }
    }

    /// The engine on this bed, with the force sum `how`.
    fn make(&self, how: ForceSum) -> Dem {
        let Bed {
            seed, l, skin, n, ..
        } = *self;
        let walls = open_box(l);
        let mut p = Particles::new();
        random_fill(
            &mut p,
            &walls,
            Vector3::zeros(),
            Vector3::new(l, l, l),
            n,
            |r| 1.0e-3 + 5e-4 * r.next_f64(),
            1500.0,
            2e-5,
            seed,
        )
        .unwrap();
        // Random velocities of up to 2 m/s: the bed collides with itself
        // and the walls, the lists are rebuilt, and some particles leave.
        let mut rng = Rng::new(seed ^ 0x5eed);
        for i in 0..p.len() {
            p.velocity[i] = Vector3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            if self.linear {
                p.external_force[i] = Vector3::new(0.0, 0.0, 0.5 * p.mass[i] * 9.81);
                p.external_damping[i] = p.mass[i] / 2e-3;
            }
        }
        let mut cfg = DemConfig::new(
            2e-6,
            skin,
            Vector3::new(-1e-3, -1e-3, -1e-3),
            Vector3::new(l + 1e-3, l + 1e-3, 1.2 * l),
            granflow_contact::paper::material(),
        );
        cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
        cfg.leaving = self.leaving;
        cfg.sort_every = self.sort_every;
        cfg.rotation = self.rotation;
        let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.3)).unwrap();
        let mut dem = Dem::new(p, walls, model, cfg).unwrap();
        dem.set_force_sum(how);
        dem.set_linear_external(self.linear);
        dem
    }

    /// Run with the force sum `how`: the state after each of four runs of
    /// 150 steps, and the stats at the end.
    fn run(&self, how: ForceSum) -> (Vec<Vec<u64>>, Stats) {
        let mut dem = self.make(how);
        let states = (0..4)
            .map(|_| {
                dem.run(150).unwrap();
                bits(&dem)
            })
            .collect();
        (states, dem.stats())
    }
}

/// A random bed of 2,000 particles: both ways agree to the bit, and the
/// run exercised what the sum must get right (contacts, rebuilds,
/// re-sorts, and, with a skin of 1 mm, more pairs than two runs of the
/// pair pass hold, so that a particle's pairs fall in several runs).
#[test]
fn both_force_sums_agree_on_a_colliding_bed() {
    let bed = Bed {
        l: 0.04,
        skin: 1e-3,
        linear: true,
        ..Bed::small(7, 2000)
    };
    let (a, sa) = bed.run(ForceSum::Gather);
    let (b, sb) = bed.run(ForceSum::Sparse);
    assert!(a == b, "the two force sums differ");
    assert!(sa.contacts > 20, "contacts {}", sa.contacts);
    assert!(sa.pairs > 2 * 2048, "pairs {}", sa.pairs);
    assert!(sa.rebuilds >= 3 && sa.sorts >= 1, "{sa:?}");
    assert_eq!(sa.acting_pairs, sb.acting_pairs);
    // Pairs in the list that do not act (the sparse sum skips them).
    assert!(sa.pairs > sa.acting_pairs, "{sa:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn both_force_sums_agree(
        seed in 0u64..1_000_000,
        n in 20usize..300,
        rotation: bool,
        linear: bool,
        sort_every in 1u32..8,
    ) {
        let bed = Bed { rotation, linear, sort_every, ..Bed::small(seed, n) };
        let (a, _) = bed.run(ForceSum::Gather);
        let (b, _) = bed.run(ForceSum::Sparse);
        prop_assert!(a == b, "the two force sums differ");
    }
}

/// `pieces` runs of [`Dem::run`] against single steps on the same bed:
/// the states after each piece (and the first error, if any) agree bit
/// for bit.
fn pieces_match_steps(bed: Bed, pieces: &[usize]) {
    let (mut a, mut b) = (bed.make(ForceSum::Auto), bed.make(ForceSum::Auto));
    for &k in pieces {
        let ids = a.particles.id.clone();
        let ra = a.run(k).map_err(|e| e.to_string());
        let rb = (0..k).try_for_each(|_| b.step()).map_err(|e| e.to_string());
        assert_eq!(ra, rb);
        assert!(bits(&a) == bits(&b), "states differ after a piece of {k}");
        // The run's order is its steps' re-orders composed: it takes the
        // ids before the run to those after.
        let now = &a.particles.id;
        match a.last_order() {
            Some(o) => assert!(o.iter().zip(now).all(|(&old, &id)| ids[old] == id)),
            None => assert_eq!(&ids, now),
        }
        if ra.is_err() {
            return;
        }
    }
}

#[test]
fn runs_in_pieces_match_single_steps() {
    // Pieces of one step (no kick deferred), two, and longer, through
    // list builds, re-sorts and removals, with the linear force on and off.
    for linear in [false, true] {
        let bed = Bed {
            linear,
            ..Bed::small(3, 250)
        };
        pieces_match_steps(bed, &[1, 2, 1, 37, 150, 3, 400]);
    }
    // A particle leaving the domain part-way through a run is an error
    // there; the state it leaves is the state the single steps leave.
    let bed = Bed {
        leaving: Leaving::Error,
        ..Bed::small(5, 100)
    };
    let mut dem = bed.make(ForceSum::Auto);
    dem.particles.velocity[0] = Vector3::new(0.0, 0.0, 40.0);
    let err = dem.run(1000).expect_err("the particle leaves");
    assert!(err.to_string().contains("domain"), "{err}");
    let mut tossed = bed.make(ForceSum::Auto);
    tossed.particles.velocity[0] = Vector3::new(0.0, 0.0, 40.0);
    let mut steps = 0;
    while tossed.step().is_ok() {
        steps += 1;
    }
    assert!(steps > 10 && steps < 1000, "left after {steps} steps");
    assert!(bits(&dem) == bits(&tossed), "states differ after the error");
}
