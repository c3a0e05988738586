//! `bridge-liquid-balance`: the liquid of the wet contacts in the DEM
//! engine, conserved. A closed box (30 mm; 300 particles are 19 % of it)
//! of the paper's particles (3 mm, 1,500
//! kg/m3) moving at random at up to 1 m/s, each with a film of water of
//! 1 % of its volume: bridges form where films touch, break beyond their
//! rupture distance, and every 500 steps each particle's liquid dries by
//! 0.1-0.7 % (`Dem::scale_liquid`, its volume taken counted as vapour).
//! The films plus the bridges plus the vapour against the liquid given:
//! a conservation law, to round-off. Twice: with liquid bridges only, and
//! with the bridges that dry to a tenth of their volume turned into
//! sugar bonds (their last liquid back to the films; the drying then 4-30
//! % a round).

use granflow_contact::bond::BondMaterial;
use granflow_contact::wet::{Binder, capillary, liquid};
use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::{Dem, DemConfig, Leaving, Particles, Solidify, WetStats, Wetting};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

use super::super::{Case, Options, Quantity, timed};

pub fn case() -> Case {
    Case {
        name: NAME,
        description: "liquid in films plus bridges plus vapour conserved through bridges formed, broken and dried in a shaken wet bed",
        run,
        sweep: None,
    }
}

const NAME: &str = "bridge-liquid-balance";
const R: f64 = 1.5e-3;
const RHO: f64 = 1500.0;
const BOX: f64 = 0.015;

fn volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// The bed: `n` particles in the box of half-width [`BOX`], seeded.
fn bed(n: usize) -> Dem {
    let mut walls = WallSet::new();
    for k in 0..3 {
        for s in [-1.0, 1.0] {
            let (mut normal, mut point) = (Vector3::zeros(), Vector3::zeros());
            normal[k] = -s;
            point[k] = s * BOX;
            walls.push(Wall::primitive(Primitive::Plane { point, normal }).expect("a plane"));
        }
    }
    let mut p = Particles::new();
    let lo = Vector3::repeat(-BOX + 5e-4);
    random_fill(&mut p, &walls, lo, -lo, n, |_| R, RHO, 1e-4, 7).expect("the box holds them");
    let mut rng = Rng::new(7);
    for v in &mut p.velocity {
        *v = Vector3::new(
            rng.range(-0.6, 0.6),
            rng.range(-0.6, 0.6),
            rng.range(-0.6, 0.6),
        );
    }
    let cfg = DemConfig {
        dt: 2e-6,
        skin: 3e-4,
        gravity: Vector3::zeros(),
        lo: Vector3::repeat(-BOX - 1e-3),
        hi: Vector3::repeat(BOX + 1e-3),
        material: granflow_contact::paper::material(),
        wall: WallMaterial::Rigid,
        leaving: Leaving::Error,
        sort_every: 2,
        rotation: true,
        max_initial_overlap: 0.05,
    };
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.3)).expect("the paper's model");
    Dem::new(p, walls, model, cfg).expect("a valid bed")
}

fn run(opts: &Options) -> Vec<Quantity> {
    let (n, rounds) = if opts.quick { (150, 6) } else { (300, 20) };
    let sugar = Solidify {
        material: BondMaterial::new(1e9, 0.25, 1e6, 1e6, 0.3).expect("a valid bond"),
        solids: 0.3,
        below: 0.1,
    };
    let mut out = Vec::new();
    for solidify in [None, Some(sugar)] {
        let ((given, held, dried, stats), wall_s) = timed(|| balance(n, rounds, solidify));
        // Each film and bridge operation is exact or rounded once (a
        // bridge takes `f - (f - taken)`, exact by Sterbenz's lemma; its
        // return and each drying round once): some 1e4 roundings of
        // 1.1e-16 relative, so 1e-12 of the total bounds it with room.
        let mut q = Quantity::new(
            NAME,
            format!(
                "films + bridges + vapour against the liquid given (m3){}",
                if solidify.is_some() {
                    ", bridges drying into bonds"
                } else {
                    ""
                }
            ),
            given,
            held + dried,
            1e-12,
            wall_s,
        );
        q.params.insert("particles".into(), n.into());
        q.params.insert("steps".into(), (500 * rounds).into());
        q.params
            .insert("bridges_formed".into(), stats.formed.into());
        q.params
            .insert("bridges_broken".into(), stats.ruptured.into());
        q.params
            .insert("bridges_at_end".into(), stats.bridges.into());
        q.params.insert("bonds_made".into(), stats.bonded.into());
        q.params.insert("bonds_at_end".into(), stats.bonds.into());
        q.params
            .insert("vapour_fraction".into(), (dried / given).into());
        out.push(q);
    }
    out
}

/// The shaken bed's liquid: given, held at the end (films and bridges),
/// dried, and the counters.
fn balance(n: usize, rounds: usize, solidify: Option<Solidify>) -> (f64, f64, f64, WetStats) {
    let mut dem = bed(n);
    let water = Binder::new(0.072, 0.0, 1e-3, 1e-6).expect("water");
    let film = 0.01 * volume(R);
    // Reach: beyond the rupture distance of the largest bridge two such
    // films make (13.4 % of a film).
    let largest = 2.0 * liquid::facing_fraction(R, Some(R)) * film;
    let reach = 1.01 * capillary::rupture_distance(&water, largest);
    dem.set_wetting(Some(Wetting {
        binder: water,
        reach,
        solidify,
    }))
    .expect("a positive reach");
    dem.films_mut().expect("wet").fill(film);
    let given = dem.liquid().0;
    let rate = if solidify.is_some() { 0.3 / 7.0 } else { 1e-3 };
    let keep: Vec<f64> = (0..n).map(|i| 1.0 - rate * (1 + i % 7) as f64).collect();
    let mut dried = 0.0;
    for _ in 0..rounds {
        dem.run(500).expect("the bed runs");
        dried += dem.scale_liquid(&keep).expect("factors in [0, 1]");
    }
    let (films, bridges) = dem.liquid();
    (given, films + bridges, dried, dem.wet_stats())
}
