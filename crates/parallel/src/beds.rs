//! Beds for checking and timing ranks: the peer comparison's poured bed
//! read from its file ([`peer_bed`]), and the thrown bed ([`thrown_bed`]),
//! for checking ranks against the one engine: 900 spheres of
//! 1.2-1.8 mm radius (1,500 kg/m3) at random in a 30 x 30 x 60 mm box of
//! six walls of the paper's material, a quarter of it solid, each thrown
//! at up to 1.5 m/s and spinning at up to 50 rad/s, under gravity, with
//! Hertz-Mindlin contacts (e 0.8, friction 0.3), dt 2e-6 s, skin 0.4 mm
//! and a memory re-sort every third list build: in a few thousand steps
//! the particles collide, cross any slab cut, touch the walls and are
//! re-sorted many times. Seeded: the same bed every time.

use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, DampingQuadrature, WallMaterial,
};
use granflow_dem::fill::{Rng, random_fill};
use granflow_dem::{DemConfig, Particles};
use granflow_walls::{Primitive, Wall, WallSet};
use nalgebra::Vector3;

/// The box's side and height (m).
pub const THROWN_BOX: (f64, f64) = (0.03, 0.06);

/// What [`thrown_bed`] gives: the arguments of `Dem::new`.
#[derive(Clone)]
pub struct Bed {
    /// The particles.
    pub particles: Particles,
    /// The six walls.
    pub walls: WallSet,
    /// The contact model.
    pub model: ContactModel,
    /// The engine's settings.
    pub cfg: DemConfig,
}

/// Six plane walls bounding `[0, side]^2 x [0, height]`.
pub fn box_walls(side: f64, height: f64) -> Result<WallSet, Box<dyn std::error::Error>> {
    let mut walls = WallSet::new();
    for (point, normal) in [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::new(0.0, 0.0, height), -Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(side, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, side, 0.0), -Vector3::y()),
    ] {
        walls.push(Wall::primitive(Primitive::Plane { point, normal })?);
    }
    Ok(walls)
}

/// The thrown bed (see the module's docs).
pub fn thrown_bed() -> Result<Bed, Box<dyn std::error::Error>> {
    let (side, height) = THROWN_BOX;
    let walls = box_walls(side, height)?;
    let mut particles = Particles::new();
    random_fill(
        &mut particles,
        &walls,
        Vector3::zeros(),
        Vector3::new(side, side, height),
        900,
        |rng| rng.range(1.2e-3, 1.8e-3),
        1500.0,
        1e-5,
        7,
    )?;
    let mut rng = Rng::new(11);
    for i in 0..particles.len() {
        particles.velocity[i] = Vector3::new(
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
        );
        particles.omega[i] = Vector3::new(rng.range(-50.0, 50.0), 0.0, rng.range(-50.0, 50.0));
    }
    let material = granflow_contact::paper::material();
    let mut cfg = DemConfig::new(
        2e-6,
        4e-4,
        Vector3::repeat(-0.002),
        Vector3::new(side, side, height) + Vector3::repeat(0.002),
        material,
    );
    cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    cfg.wall = WallMaterial::Elastic(material);
    cfg.sort_every = 3;
    let model = ContactModel::new(ContactSpec::hertz_mindlin(0.8, 0.3))?;
    Ok(Bed {
        particles,
        walls,
        model,
        cfg,
    })
}

/// The peer comparison's bed (`benches/peers/liggghts_poured_bed.sh`):
/// `x y z radius` lines (m) of the paper's particles (1,500 kg/m3) in an
/// `side` x `side` box of six walls of their material, twice the bed's
/// height tall (at least 50 mm); Hertz with Mindlin tangential history,
/// e 0.8, friction 0.1, as LIGGGHTS runs it (Tsuji's damping mapping,
/// the damping sampled at the step), dt 2e-6 s, skin 0.6 mm, gravity.
pub fn peer_bed(file: &str, side: f64) -> Result<Bed, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    let mut particles = Particles::new();
    let mut top = 0.0f64;
    for (k, line) in text.lines().enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .filter_map(|s| s.parse().ok())
            .collect();
        if v.len() < 4 {
            continue;
        }
        particles
            .push(Vector3::new(v[0], v[1], v[2]), v[3], 1500.0)
            .map_err(|e| format!("{file} line {}: {e}", k + 1))?;
        top = top.max(v[2] + v[3]);
    }
    let height = (2.0 * top).max(0.05);
    let material = granflow_contact::paper::material();
    let mut cfg = DemConfig::new(
        2e-6,
        6e-4,
        Vector3::repeat(-0.005),
        Vector3::new(side, side, height) + Vector3::repeat(0.005),
        material,
    );
    cfg.gravity = Vector3::new(0.0, 0.0, -9.81);
    cfg.wall = WallMaterial::Elastic(material);
    let mut spec = ContactSpec::hertz_mindlin(0.8, 0.1);
    spec.mapping = DampingMapping::Tsuji;
    spec.damping_quadrature = DampingQuadrature::Pointwise;
    Ok(Bed {
        particles,
        walls: box_walls(side, height)?,
        model: ContactModel::new(spec)?,
        cfg,
    })
}
