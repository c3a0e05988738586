//! The binder in the granulator: the heat model's films as the DEM's wet
//! contacts (`granflow-dem`'s wetting), kept in step at each exchange,
//! and the agglomerates the bonds make.
//!
//! The heat model holds each particle's water (`film_mass`); the DEM holds
//! where it is between exchanges: on the particle's film or in a bridge
//! (each bridge counted half to each of its particles). At an exchange:
//! 1. the DEM's account goes to the heat model: each particle's water is
//!    its film and its halves of its bridges. Bridges move water between
//!    particles (a bridge takes each film's facing cap and gives back
//!    halves); what particles lost is pooled with its enthalpy, and those
//!    that gained take it at the pool's temperature, mixed into their
//!    film's: water and enthalpy both conserved, to rounding;
//! 2. the heat model deposits and dries as without the binder;
//! 3. its change goes back to the DEM: a particle whose water fell keeps
//!    the fraction that stays (its film and bridges scaled,
//!    `Dem::scale_liquid`, where dried bridges may become bonds), one
//!    whose water rose gets the rise on its film.

use granflow_dem::{Dem, Solidify, Wetting};
use granflow_pbe::{KernelEstimate, classes};
use granflow_psychro::FilmParams;

use crate::error::SceneError;
use crate::heat::Heat;
use crate::scene::Scene;

/// The DEM's wetting of a scene with a binder (`None` without one): its
/// reach the rupture distance of the largest bridge the films can make
/// (1 % beyond it), its bonds of the suspension's solids.
pub fn wetting(scene: &Scene) -> Result<Option<Wetting>, SceneError> {
    let Some(b) = &scene.binder else {
        return Ok(None);
    };
    let binder = b.binder()?;
    let reach =
        1.01 * granflow_contact::wet::capillary::rupture_distance(&binder, scene.largest_bridge());
    let solidify = match &b.bonds {
        Some(bonds) => Some(Solidify {
            material: bonds.material()?,
            solids: bonds.solids_per_liquid(
                scene.heat.solids_fraction,
                FilmParams::paper().liquid_density,
            ),
            below: bonds.below,
        }),
        None => None,
    };
    Ok(Some(Wetting {
        binder,
        reach,
        solidify,
    }))
}

/// Step 1: the DEM's account of each particle's water (kg, by particle
/// id) set into the heat model, the moved water's enthalpy pooled; the
/// heat model's water per id after it, for step 3.
pub fn films_to_heat(dem: &Dem, heat: &mut Heat) -> Option<Vec<f64>> {
    let films = dem.films()?;
    let rho = heat.film.liquid_density;
    let ids = &dem.particles.id;
    let mut held: Vec<f64> = films.to_vec();
    for (i, j, v) in dem.bridges() {
        let half = 0.5 * v;
        held[i as usize] += half;
        held[j as usize] += v - half;
    }
    let (mut pool_m, mut pool_mt) = (0.0, 0.0);
    for (i, &id) in ids.iter().enumerate() {
        let p = &heat.particles[id as usize];
        let m = rho * held[i];
        if m < p.film_mass {
            pool_m += p.film_mass - m;
            pool_mt += (p.film_mass - m) * p.film_temperature;
        }
    }
    let t_pool = if pool_m > 0.0 { pool_mt / pool_m } else { 0.0 };
    let mut now = vec![0.0; heat.particles.len()];
    for (i, &id) in ids.iter().enumerate() {
        let p = &mut heat.particles[id as usize];
        let m = rho * held[i];
        if m > p.film_mass {
            let gain = m - p.film_mass;
            p.film_temperature = if p.film_mass > 0.0 {
                (p.film_mass * p.film_temperature + gain * t_pool) / m
            } else {
                t_pool
            };
        }
        p.film_mass = m;
        now[id as usize] = m;
    }
    Some(now)
}

/// Step 3: the heat model's change of each particle's water since
/// `before` (by id, from [`films_to_heat`]) back to the DEM.
pub fn films_from_heat(dem: &mut Dem, heat: &Heat, before: &[f64]) -> Result<(), SceneError> {
    let rho = heat.film.liquid_density;
    let ids = dem.particles.id.clone();
    let (mut keep, mut add) = (vec![1.0; ids.len()], vec![0.0; ids.len()]);
    for (i, &id) in ids.iter().enumerate() {
        let (was, is) = (before[id as usize], heat.particles[id as usize].film_mass);
        if is < was {
            keep[i] = (is / was).clamp(0.0, 1.0);
        } else {
            add[i] = (is - was) / rho;
        }
    }
    dem.scale_liquid(&keep)
        .map_err(|e| SceneError::physics("binder", e))?;
    if let Some(films) = dem.films_mut() {
        for (f, a) in films.iter_mut().zip(&add) {
            *f += a;
        }
    }
    Ok(())
}

/// The agglomerates now: each one's volume-equivalent diameter (m), the
/// diameter of a sphere of its primaries' volume, in the order of their
/// smallest particle id; single particles included.
pub fn agglomerate_diameters(dem: &Dem) -> Vec<f64> {
    let labels = dem.agglomerates();
    let p = &dem.particles;
    // By label, then particle id: the sums in an order of the particles'
    // own, whatever their memory order.
    let mut by: Vec<(u64, u64, f64)> = labels
        .iter()
        .zip(&p.id)
        .zip(&p.radius)
        .map(|((&l, &id), &r)| (l, id, 8.0 * r * r * r))
        .collect();
    by.sort_unstable_by_key(|b| (b.0, b.1));
    let mut out = Vec::new();
    let mut k = 0;
    while k < by.len() {
        let (l, _, mut d3) = by[k];
        k += 1;
        while k < by.len() && by[k].0 == l {
            d3 += by[k].2;
            k += 1;
        }
        out.push(d3.cbrt());
    }
    out
}

/// The size classes of the coalescence kernel: volumes from the smallest
/// particle's to 2^16 times it (the last class takes all beyond).
pub const COALESCENCE_CLASSES: usize = 16;

/// An empty kernel estimate over [`COALESCENCE_CLASSES`].
pub(super) fn new_estimate() -> KernelEstimate {
    KernelEstimate::new(COALESCENCE_CLASSES).expect("16 classes")
}

/// The agglomerates now: each particle's label (`Dem::agglomerates`) and,
/// by label in ascending order, the agglomerate's volume (m3, summed by
/// particle id) with the smallest particle's volume.
pub struct Groups {
    labels: Vec<u64>,
    volumes: std::collections::BTreeMap<u64, f64>,
    v0: f64,
}

/// The agglomerates of `dem` now.
pub fn groups(dem: &Dem) -> Groups {
    let labels = dem.agglomerates();
    let p = &dem.particles;
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let mut order: Vec<usize> = (0..labels.len()).collect();
    order.sort_unstable_by_key(|&i| p.id[i]);
    let mut volumes = std::collections::BTreeMap::new();
    for i in order {
        *volumes.entry(labels[i]).or_insert(0.0) += vol(p.radius[i]);
    }
    let v0 = vol(p.radius.iter().cloned().fold(f64::INFINITY, f64::min));
    Groups {
        labels,
        volumes,
        v0,
    }
}

/// The exchange's coalescence: `dt` seconds of exposure of the
/// agglomerates `before` (the classes' counts), and, where the drying
/// made bonds (`dem`'s bond count above `bonded`), each set of earlier
/// agglomerates a new bond joined counted as events, one at a time in
/// label order (the first with the second, their sum with the third...).
pub(super) fn count_coalescence(
    est: &mut KernelEstimate,
    dem: &Dem,
    before: &Groups,
    bonded: u64,
    dt: f64,
) {
    let class = |v: f64| classes::of(v, before.v0);
    let mut counts = vec![0u64; est.classes()];
    for &v in before.volumes.values() {
        counts[class(v).min(est.classes() - 1)] += 1;
    }
    est.expose(&counts, dt);
    if dem.wet_stats().bonded == bonded {
        return;
    }
    let after = dem.agglomerates();
    let mut joined: Vec<(u64, u64)> = after
        .into_iter()
        .zip(before.labels.iter().copied())
        .collect();
    joined.sort_unstable();
    joined.dedup();
    for run in joined.chunk_by(|a, b| a.0 == b.0) {
        let mut olds = run.iter().map(|&(_, old)| before.volumes[&old]);
        let Some(mut sum) = olds.next() else {
            continue;
        };
        for v in olds {
            est.record(class(sum), class(v));
            sum += v;
        }
    }
}
