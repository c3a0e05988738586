//! The wet contacts in the engine: liquid conserved through bridges
//! formed, broken and dried in a shaken bed; a wet head-on impact against
//! the lubrication closed form (restitution and sticking); the dry engine
//! unchanged by switching the liquid on and off; bad input refused.

use granflow_contact::bond::BondMaterial;
use granflow_contact::wet::{Binder, capillary, liquid, lubrication};
use granflow_contact::{ContactModel, ContactSpec, WallMaterial};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::*;
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

const R: f64 = 1.5e-3;
const RHO: f64 = 1500.0;

fn cfg(half: f64) -> DemConfig {
    DemConfig {
        dt: 2e-6,
        skin: 3e-4,
        gravity: Vector3::zeros(),
        lo: Vector3::repeat(-half),
        hi: Vector3::repeat(half),
        material: granflow_contact::paper::material(),
        wall: WallMaterial::Rigid,
        leaving: Leaving::Error,
        sort_every: 2,
        rotation: true,
        max_initial_overlap: 0.05,
    }
}

fn model() -> ContactModel {
    ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.3)).unwrap()
}

fn volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// A closed box (30 mm, 19 % solids) of 300 of the paper's particles moving at random at up to
/// 1 m/s, each with a film of 1 % of its volume (33 um).
fn shaken_bed(seed: u64) -> Dem {
    let half = 0.016;
    let mut walls = WallSet::new();
    for k in 0..3 {
        for s in [-1.0, 1.0] {
            let mut n = Vector3::zeros();
            n[k] = -s;
            let mut x = Vector3::zeros();
            x[k] = s * 0.015;
            walls.push(
                Wall::primitive(Primitive::Plane {
                    point: x,
                    normal: n,
                })
                .unwrap(),
            );
        }
    }
    let mut p = Particles::new();
    let lo = Vector3::repeat(-0.0145);
    random_fill(&mut p, &walls, lo, -lo, 300, |_| R, RHO, 1e-4, seed).unwrap();
    let mut rng = Rng::new(seed);
    for v in &mut p.velocity {
        *v = Vector3::new(
            rng.range(-0.6, 0.6),
            rng.range(-0.6, 0.6),
            rng.range(-0.6, 0.6),
        );
    }
    Dem::new(p, walls, model(), cfg(half)).unwrap()
}

fn water() -> Binder {
    Binder::new(0.072, 0.0, 1e-3, 1e-6).unwrap()
}

/// Dried sugar bonds (E = 1 GPa, 1 MPa in tension and shear), of a
/// suspension of 30 % solids, made at a tenth of a bridge's volume.
fn sugar() -> Solidify {
    Solidify {
        material: BondMaterial::new(1e9, 0.25, 1e6, 1e6, 0.3).unwrap(),
        solids: 0.3,
        below: 0.1,
    }
}

fn wet(dem: &mut Dem, binder: Binder) {
    wet_with(dem, binder, None);
}

fn wet_with(dem: &mut Dem, binder: Binder, solidify: Option<Solidify>) {
    // The largest bridge two 1 % films make: 13.4 % of one film; its
    // rupture distance is (1 + theta/2) V^(1/3) = 0.18 mm.
    let v = 2.0 * liquid::facing_fraction(R, Some(R)) * 0.01 * volume(R);
    let reach = capillary::rupture_distance(&binder, v) * 1.01;
    dem.set_wetting(Some(Wetting {
        binder,
        reach,
        solidify,
    }))
    .unwrap();
    for f in dem.films_mut().unwrap() {
        *f = 0.01 * volume(R);
    }
}

/// Films plus bridges plus what dried equal the liquid given, through
/// thousands of bridges formed and broken and a drying every 500 steps;
/// the sums differ from it by round-off only: 300 films and a few hundred
/// bridges of about 1e-10 m3, each operation exact or rounded once:
/// about 1e4 roundings of 1.1e-16 at most, 1.1e-12 of the total (measured
/// 2.8e-15, with 705 bridges formed and 637 broken).
#[test]
fn liquid_is_conserved_through_formation_rupture_and_drying() {
    for solidify in [None, Some(sugar())] {
        conserved(solidify);
    }
}

fn conserved(solidify: Option<Solidify>) {
    let mut dem = shaken_bed(7);
    wet_with(&mut dem, water(), solidify);
    let given = dem.liquid().0;
    let mut dried = 0.0;
    // Drying by 0.1-0.7 % a round, or (with bonds) by 4-30 %, so that
    // bridges reach a tenth of their volume.
    let keep: Vec<f64> = (0..dem.particles.len())
        .map(|i| {
            let k = (1 + i % 7) as f64;
            if solidify.is_some() {
                1.0 - 0.3 * k / 7.0
            } else {
                1.0 - 1e-3 * k
            }
        })
        .collect();
    for _ in 0..20 {
        dem.run(500).unwrap();
        dried += dem.scale_liquid(&keep).unwrap();
    }
    let (films, bridges) = dem.liquid();
    let s = dem.wet_stats();
    assert!(s.formed > 100 && s.ruptured > 50, "{s:?}");
    assert!(s.bridges > 0 && bridges > 0.0, "{s:?}");
    assert_eq!(s.bonded > 0, solidify.is_some(), "{s:?}");
    let err = ((films + bridges + dried) - given).abs() / given;
    assert!(err < 1e-12, "liquid balance off by {err:e} of the total");
    assert!(dried > 0.01 * given);
}

/// The same run on 1 and 2 threads gives the same bits (the findings are
/// applied serially in pair order).
#[test]
fn wet_runs_are_bit_identical_for_any_thread_count() {
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut dem = shaken_bed(11);
            wet_with(
                &mut dem,
                Binder::new(0.072, 0.3, 0.05, 1e-6).unwrap(),
                Some(sugar()),
            );
            let keep = vec![0.5; dem.particles.len()];
            for _ in 0..6 {
                dem.run(500).unwrap();
                dem.scale_liquid(&keep).unwrap();
            }
            assert!(dem.wet_stats().bonded > 0);
            let p = &dem.particles;
            let mut bits: Vec<u64> = p
                .position
                .iter()
                .chain(&p.velocity)
                .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                .collect();
            bits.extend(dem.films().unwrap().iter().map(|f| f.to_bits()));
            bits.extend(dem.bridges().map(|b| b.2.to_bits()));
            bits.extend(dem.bonds().map(|b| b.2.to_bits()));
            bits.extend(dem.agglomerates());
            bits
        })
    };
    assert_eq!(go(1), go(2));
}

/// Switching the liquid on and off again leaves a dry engine: the same
/// bits as one that was never wet.
#[test]
fn a_dry_engine_is_unchanged() {
    let mut plain = shaken_bed(3);
    plain.run(2000).unwrap();
    let mut toggled = shaken_bed(3);
    toggled
        .set_wetting(Some(Wetting {
            binder: water(),
            reach: 2e-4,
            solidify: None,
        }))
        .unwrap();
    toggled.set_wetting(None).unwrap();
    toggled.run(2000).unwrap();
    assert_eq!(plain.particles.position, toggled.particles.position);
    assert_eq!(plain.particles.velocity, toggled.particles.velocity);
    assert_eq!(toggled.liquid(), (0.0, 0.0));
}

/// Two particles with films meeting head on. With the capillary force
/// made negligible (contact angle 89.99 degrees: cos 1.7e-4), the pair
/// loses `c/m* (ln(h_0/h_a) + 1/2)` of its closing speed in the bridge
/// on the way in (from the films' touching gap `h_0`), the solids
/// restitute `e_d`, and the way out to the rupture distance `s_r` loses
/// `c/m* (ln(s_r/h_a) + 1/2)`: `e = e_d (1 - A/St) - B/St`, `St = m* v_0
/// / c`, `c = 6 pi mu R*^2`; sticking below `St_c = A + B/e_d`. `e_d` is
/// the engine's own dry restitution of the pair (the same run dry).
#[test]
fn a_wet_impact_follows_the_lubrication_closed_form() {
    let (h_a, v0) = (1e-5, 1.0);
    let film = 0.06 * volume(R); // 30 um thick
    let impact = |mu: Option<f64>| -> (f64, Dem) {
        let mut p = Particles::new();
        p.push(Vector3::new(-R - 2e-4, 0.0, 0.0), R, RHO).unwrap();
        p.push(Vector3::new(R + 2e-4, 0.0, 0.0), R, RHO).unwrap();
        p.velocity[0] = Vector3::new(0.5 * v0, 0.0, 0.0);
        p.velocity[1] = Vector3::new(-0.5 * v0, 0.0, 0.0);
        let mut c = cfg(0.01);
        c.dt = 1e-7;
        let mut dem = Dem::new(p, WallSet::new(), model(), c).unwrap();
        if let Some(mu) = mu {
            let b = Binder::new(0.072, 1.5706218, mu, h_a).unwrap();
            dem.set_wetting(Some(Wetting {
                binder: b,
                reach: 1e-3,
                solidify: None,
            }))
            .unwrap();
            dem.films_mut().unwrap().fill(film);
        }
        dem.run(60_000).unwrap(); // 6 ms: in, contact, out past rupture
        let p = &dem.particles;
        ((p.velocity[1].x - p.velocity[0].x) / v0, dem)
    };
    let e_d = impact(None).0;
    let m = RHO * volume(R);
    let m_eff = 0.5 * m;
    let rs = lubrication::reduced_radius(R, Some(R));
    let h0 = 2.0 * liquid::film_thickness(film, R);
    let v = 2.0 * liquid::facing_fraction(R, Some(R)) * film;
    let b = Binder::new(0.072, 1.5706218, 1.0, h_a).unwrap();
    let s_r = capillary::rupture_distance(&b, v);
    let (a, bb) = ((h0 / h_a).ln() + 0.5, (s_r / h_a).ln() + 0.5);
    let st_c = a + bb / e_d;
    for st_over in [2.0, 4.0, 8.0] {
        let st = st_over * st_c;
        let mu = m_eff * v0 / (6.0 * std::f64::consts::PI * rs * rs * st);
        let (e, dem) = impact(Some(mu));
        let closed = e_d * (1.0 - a / st) - bb / st;
        // The bridge forms within a step of the films touching and
        // breaks within a step of its rupture distance, and the viscous
        // force sees the velocity predicted to the step's end: at 1e-7 s
        // and 1 m/s each is a gap error of 0.1 um, 1 % of h_a. Measured
        // 1.1e-4, 5.6e-5 and 2.6e-5 at 2, 4 and 8 St_c (falling as the
        // loss does); tolerance 1e-3 on e, absolute.
        assert!(
            (e - closed).abs() < 1e-3,
            "St = {st:.2}: e = {e:.4}, closed form {closed:.4} (e_d = {e_d:.4})"
        );
        assert_eq!(dem.wet_stats().ruptured, 1, "St = {st}");
    }
    // Below the critical Stokes number the pair stays bound.
    let mu = m_eff * v0 / (6.0 * std::f64::consts::PI * rs * rs * 0.7 * st_c);
    let (e, dem) = impact(Some(mu));
    assert!(e.abs() < 1e-3, "sticks: e = {e}");
    assert_eq!(dem.wet_stats().bridges, 1);
}

#[test]
fn a_bad_reach_or_drying_factor_is_refused_by_name() {
    let mut dem = shaken_bed(5);
    for reach in [0.0, -1e-4, f64::NAN] {
        let e = dem
            .set_wetting(Some(Wetting {
                binder: water(),
                reach,
                solidify: None,
            }))
            .unwrap_err();
        assert!(e.to_string().contains("reach"), "{e}");
    }
    wet(&mut dem, water());
    let mut keep = vec![1.0; dem.particles.len()];
    keep[3] = 1.5;
    let e = dem.scale_liquid(&keep).unwrap_err();
    assert!(
        e.to_string().contains("keep") && e.to_string().contains("1.5"),
        "{e}"
    );
    let e = dem.scale_liquid(&keep[1..]).unwrap_err();
    assert!(e.to_string().contains("keep"), "{e}");
}

/// Two particles joined by a bridge that dries into a sugar bond: one
/// agglomerate, which holds under a pull of 0.3 times the bond's tensile
/// strength times its section (the dynamic overshoot of a sudden load
/// at most doubles it) and breaks under 3 times it into two.
#[test]
fn a_dried_bridge_bonds_and_breaks_past_its_strength() {
    let pull = |times: f64| -> Dem {
        let mut p = Particles::new();
        p.push(Vector3::new(-R - 2.5e-6, 0.0, 0.0), R, RHO).unwrap();
        p.push(Vector3::new(R + 2.5e-6, 0.0, 0.0), R, RHO).unwrap();
        let mut dem = Dem::new(p, WallSet::new(), model(), cfg(0.05)).unwrap();
        wet_with(&mut dem, water(), Some(sugar()));
        dem.run(10).unwrap();
        assert_eq!(dem.wet_stats().bridges, 1, "films 5 um thick touch at 5 um");
        dem.scale_liquid(&[0.05, 0.05]).unwrap();
        let s = dem.wet_stats();
        assert_eq!((s.bridges, s.bonds, s.bonded), (0, 1, 1), "{s:?}");
        assert_eq!(dem.agglomerates(), vec![0, 0]);
        let (_, _, a) = dem.bonds().next().unwrap();
        let f = times * 1e6 * std::f64::consts::PI * a * a;
        dem.particles.external_force[0] = Vector3::new(-f, 0.0, 0.0);
        dem.particles.external_force[1] = Vector3::new(f, 0.0, 0.0);
        // 10 ms; the pull let go once the bond is gone (the particles
        // would fly out of the domain).
        for _ in 0..5000 {
            dem.step().unwrap();
            if dem.wet_stats().bonds == 0 {
                dem.particles.external_force.fill(Vector3::zeros());
            }
        }
        dem
    };
    let held = pull(0.3);
    assert_eq!(held.wet_stats().bonds, 1);
    assert_eq!(held.agglomerates(), vec![0, 0]);
    let broken = pull(3.0);
    let s = broken.wet_stats();
    assert_eq!((s.bonds, s.bonds_broken), (0, 1), "{s:?}");
    assert_eq!(broken.agglomerates(), vec![0, 1]);
}

#[test]
fn a_bad_solidification_is_refused_by_name() {
    let mut dem = shaken_bed(5);
    for (solids, below, name) in [
        (0.0, 0.1, "solids"),
        (11.0, 0.1, "solids"),
        (0.3, 1.0, "below"),
    ] {
        let solidify = Some(Solidify {
            solids,
            below,
            ..sugar()
        });
        let e = dem
            .set_wetting(Some(Wetting {
                binder: water(),
                reach: 2e-4,
                solidify,
            }))
            .unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}

/// A wet particle settling on a plate forms a bridge to it (its film's
/// half) that holds it; pulled off with twice the bridge's pull at
/// contact it breaks at the rupture distance and the film is whole
/// again, to the bit (the bridge took `f - (f - half)`, exact).
#[test]
fn a_bridge_to_a_wall_holds_and_gives_its_liquid_back() {
    let mut walls = WallSet::new();
    walls.push(
        Wall::primitive(Primitive::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        })
        .unwrap(),
    );
    let mut p = Particles::new();
    p.push(Vector3::new(0.0, 0.0, R + 2e-5), R, RHO).unwrap();
    let mut c = cfg(0.02);
    c.gravity = Vector3::new(0.0, 0.0, -9.81);
    let mut dem = Dem::new(p, walls, model(), c).unwrap();
    let binder = water();
    let film = 0.01 * volume(R); // 5 um thick
    let v = 0.5 * film;
    let reach = capillary::rupture_distance(&binder, v) * 1.01;
    dem.set_wetting(Some(Wetting {
        binder,
        reach,
        solidify: None,
    }))
    .unwrap();
    dem.films_mut().unwrap()[0] = film;
    dem.run(20_000).unwrap(); // 40 ms: lands and settles
    let s = dem.wet_stats();
    assert_eq!(s.wall_bridges, 1, "{s:?}");
    let (films, bridges) = dem.liquid();
    assert_eq!(films + bridges, film);
    assert!(dem.particles.velocity[0].norm() < 1e-3);
    // The pull at contact against a wall: 2 pi (2 r) gamma cos(theta).
    let pull = capillary::force(&binder, capillary::pair_radius(R, None), v, 0.0);
    let m = RHO * volume(R);
    dem.particles.external_force[0] = Vector3::new(0.0, 0.0, 2.0 * pull + m * 9.81);
    for _ in 0..20_000 {
        dem.step().unwrap();
        if dem.wet_stats().wall_bridges == 0 {
            break;
        }
    }
    let s = dem.wet_stats();
    assert_eq!((s.wall_bridges, s.ruptured), (0, 1), "{s:?}");
    assert_eq!(dem.films().unwrap()[0], film);
    assert!(dem.particles.position[0].z > R + capillary::rupture_distance(&binder, v));
}
