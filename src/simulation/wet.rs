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
