//! The assembled granulator through its library API: restart bit
//! identity, the balances of a coupled run, the module switches, and the
//! refusals of bad scenes and checkpoints.

use granflow::checkpoint;
use granflow::{Scene, SceneError, Simulation};

const TINY: &str = include_str!("data/tiny_wurster.toml");

fn tiny() -> Scene {
    Scene::load(TINY, "tests/data/tiny_wurster.toml").expect("the tiny scene is valid")
}

fn settled(scene: Scene) -> Simulation {
    let mut s = Simulation::new(scene).expect("builds");
    s.settle(|_, _| {}).expect("settles");
    s.start_gas().expect("gas starts");
    s
}

fn run(s: &mut Simulation, intervals: usize) {
    for _ in 0..intervals {
        s.step().expect("steps");
    }
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn restart_is_bit_identical() {
    restart_is_bit_identical_for(tiny());
}

/// The same with the pressure multigrid's connected coarse levels (the
/// full Wurster's setting): a restore rebuilds them from the state, and
/// the run goes on in the same bits. The run is checked to use the
/// aggregated levels: their sizes differ from the blocks' levels (which
/// count blocked cells too).
#[test]
fn restart_is_bit_identical_with_connected_coarsening() {
    let text = TINY.replace("[gas]", "[gas]\npressure_coarsening = \"connected\"");
    let scene = Scene::load(&text, "tiny_wurster connected").expect("valid");
    // The pressure multigrid's level sizes after one interval.
    let levels = |scene: Scene| {
        let mut s = settled(scene);
        run(&mut s, 1);
        s.engine
            .gas_mut()
            .unwrap()
            .pressure_solver_mut()
            .level_cells()
    };
    let (blocks, connected) = (levels(tiny()), levels(scene.clone()));
    assert_eq!(blocks[0], connected[0]);
    assert_ne!(blocks[1..], connected[1..], "{blocks:?} {connected:?}");
    restart_is_bit_identical_for(scene);
}

fn restart_is_bit_identical_for(scene: Scene) {
    let mut a = settled(scene.clone());
    let start = checkpoint::to_bytes(&a);
    run(&mut a, 20);
    let mut b = checkpoint::from_bytes(&start, scene.clone(), "start").expect("restores");
    run(&mut b, 10);
    let middle = checkpoint::to_bytes(&b);
    let mut c = checkpoint::from_bytes(&middle, scene, "middle").expect("restores");
    run(&mut c, 10);
    let (pa, pc) = (&a.dem().particles, &c.dem().particles);
    let flat =
        |v: &[nalgebra::Vector3<f64>]| v.iter().flat_map(|x| [x.x, x.y, x.z]).collect::<Vec<_>>();
    assert!(a.dem().stats().contacts > 0, "the test bed has contacts");
    assert!(
        same_bits(&flat(&pa.position), &flat(&pc.position)),
        "positions differ"
    );
    assert!(
        same_bits(&flat(&pa.velocity), &flat(&pc.velocity)),
        "velocities differ"
    );
    assert!(
        same_bits(&flat(&pa.omega), &flat(&pc.omega)),
        "angular velocities differ"
    );
    let (ga, gc) = (a.gas().unwrap(), c.gas().unwrap());
    for k in 0..3 {
        assert!(same_bits(&ga.u[k], &gc.u[k]), "gas velocity {k} differs");
    }
    assert!(same_bits(&ga.p, &gc.p), "pressure differs");
    assert!(same_bits(ga.eps(), gc.eps()), "eps differs");
    let (sa, sc) = (a.spray.as_ref().unwrap(), c.spray.as_ref().unwrap());
    assert!(same_bits(
        sa.tracker.total_times(),
        sc.tracker.total_times()
    ));
    assert!(same_bits(&sa.deposited, &sc.deposited));
    // The whole checkpoint of both, but for the wall-time stage timers.
    assert_eq!(a.time.to_bits(), c.time.to_bits());
    // The summary's state hash says the same in one number, and changes
    // with one bit of one particle's velocity.
    assert_eq!(checkpoint::state_hash(&a), checkpoint::state_hash(&c));
    let h = checkpoint::state_hash(&c);
    let v = &mut c.engine.dem_mut().particles.velocity[7];
    v.x = f64::from_bits(v.x.to_bits() ^ 1);
    assert_ne!(checkpoint::state_hash(&c), h);
}

/// The state hash of a coupled run is the same on one thread and on two
/// (the project's determinism for any thread count, as the summary
/// reports it).
#[test]
fn state_hash_is_the_same_for_any_thread_count() {
    let hash = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        pool.install(|| {
            let mut s = settled(tiny());
            run(&mut s, 10);
            checkpoint::state_hash(&s)
        })
    };
    assert_eq!(hash(1), hash(2));
}

#[test]
fn coupled_run_balances() {
    let mut s = settled(tiny());
    let n = s.dem().particles.len();
    let mut worst = 0.0f64;
    for _ in 0..20 {
        s.step().expect("steps");
        // Gas volume: plate + nozzle = outlet + accumulation, to the
        // pressure solve's tolerance, far above round-off: the balance's
        // relative residual stays below the solve's relative tolerance on
        // the right-hand side (measured: 3.9e-7 at the default 1e-6, 1.9e-9
        // at 1e-8).
        worst = worst.max(s.last.gas.relative_residual().abs());
    }
    let tolerance = s.scene.gas.pressure_tolerance;
    assert!(
        worst < tolerance,
        "gas volume balance off by {worst:e} (solve tolerance {tolerance:e})"
    );
    assert_eq!(s.dem().particles.len(), n, "particle count changed");
    let t = s.spray.as_ref().unwrap().totals;
    assert!(t.sprayed > 0.0);
    // Liquid: sprayed = deposited + overspray (+ refused), to round-off of
    // a few hundred additions.
    assert!(
        t.imbalance().abs() <= 1e-12 * t.sprayed,
        "liquid imbalance {:e}",
        t.imbalance()
    );
    let app = &s.apparatus;
    let exact: f64 = app.zones.iter().map(|z| z.velocity * z.area).sum();
    assert!((app.plate_flow() - exact).abs() <= 1e-12 * exact);
}

#[test]
fn modules_switch_off() {
    let mut scene = tiny();
    scene.gas.enabled = false;
    scene.spray.enabled = false;
    scene.particles.rotation = false;
    let mut s = settled(scene);
    assert!(!s.coupled() && s.spray.is_none());
    run(&mut s, 3);
    assert!(s.dem().particles.omega.iter().all(|w| w.norm() == 0.0));
    assert_eq!(s.timers.gas, 0.0);
    assert_eq!(s.timers.deposition, 0.0);
}

fn err(text: &str) -> SceneError {
    Scene::load(text, "bad.toml").expect_err("must be refused")
}

fn with(key_line: &str, replacement: &str) -> String {
    assert!(TINY.contains(key_line), "{key_line} not in the tiny scene");
    TINY.replacen(key_line, replacement, 1)
}

#[test]
fn bad_scenes_name_the_key() {
    let cases: Vec<(String, &str)> = vec![
        (
            with("count = 300", "count = 300\ncolour = \"red\""),
            "colour",
        ),
        (with("kind = \"wurster\"\n", ""), "kind"),
        (
            with("diameter = 3.0e-3", "diameter = 3.0"),
            "particles.diameter",
        ),
        (
            with("inner_diameter = 0.012", "inner_diameter = 0.05"),
            "apparatus.draft_tube.inner_diameter",
        ),
        (
            with("tip_height = 0.004", "tip_height = 0.5"),
            "apparatus.nozzle.tip_height",
        ),
        (with("dem_dt = 2.0e-6", "dem_dt = 1.0e-5"), "scene.dem_dt"),
        (with("gas_dt = 2.0e-4", "gas_dt = 2.5e-5"), "scene.gas_dt"),
        (with("count = 300", "count = 300000"), "particles.count"),
        (
            with("[gas]", "[gas]\ntemperature = 75.0"),
            "gas.temperature",
        ),
        (
            with("kind = \"wurster\"", "kind = \"top-spray\""),
            "apparatus.draft_tube",
        ),
        (
            with("velocity = 4.0", "velocity = -4.0"),
            "apparatus.distributor.zone[1].velocity",
        ),
        (
            with("outer_radius = 0.02", "outer_radius = 0.015"),
            "apparatus.distributor.zone[1].outer_radius",
        ),
        (with("[gas]", "[gas]\nflow_rate = 1.0"), "gas.flow_rate"),
        (
            with("[gas]", "[gas]\npressure_relaxation = 2.0"),
            "gas.pressure_relaxation",
        ),
        (
            with("[gas]", "[gas]\npressure_coarsening = \"amg\""),
            "pressure_coarsening",
        ),
    ];
    for (text, key) in cases {
        let e = err(&text);
        let msg = e.to_string();
        assert!(msg.contains(key), "error {msg:?} does not name {key}");
        assert_eq!(e.exit_code(), 2, "{msg}");
    }
}

#[test]
fn bad_checkpoints_are_refused() {
    let scene = tiny();
    let s = settled(scene.clone());
    let bytes = checkpoint::to_bytes(&s);
    let truncated = &bytes[..bytes.len() / 2];
    let e = checkpoint::from_bytes(truncated, scene.clone(), "half.ckpt")
        .err()
        .expect("refused");
    assert!(e.to_string().contains("half.ckpt"), "{e}");
    let mut damaged = bytes.clone();
    damaged[100] ^= 0xff;
    let e = checkpoint::from_bytes(&damaged, scene.clone(), "bad.ckpt")
        .err()
        .expect("refused");
    assert!(e.to_string().contains("checksum"), "{e}");
    let e = checkpoint::from_bytes(b"not a checkpoint at all", scene.clone(), "x")
        .err()
        .expect("refused");
    assert!(e.to_string().contains("GRANFLOW"), "{e}");
    let mut other = scene.clone();
    other.material.friction = 0.3;
    let e = checkpoint::from_bytes(&bytes, other, "other.ckpt")
        .err()
        .expect("refused");
    assert!(e.to_string().contains("material.friction"), "{e}");
    let mut longer = scene.clone();
    longer.scene.duration = 1.0;
    assert!(
        checkpoint::from_bytes(&bytes, longer, "ok.ckpt").is_ok(),
        "a longer run continues"
    );
    // A settled bed (before the gas) starts gas of other settings; a
    // coupled checkpoint does not.
    let mut settled_bed = Simulation::new(scene.clone()).expect("builds");
    settled_bed.settle(|_, _| {}).expect("settles");
    let bed = checkpoint::to_bytes(&settled_bed);
    let mut other_gas = scene.clone();
    other_gas
        .apparatus
        .nozzle
        .as_mut()
        .expect("the Wurster preset has a nozzle")
        .momentum_radius = 0.004;
    other_gas.gas.ramp_time = 0.01;
    assert!(checkpoint::from_bytes(&bed, other_gas.clone(), "bed.ckpt").is_ok());
    let e = checkpoint::from_bytes(&bytes, other_gas, "run.ckpt")
        .err()
        .expect("refused");
    assert!(e.to_string().contains("momentum_radius"), "{e}");
    for cut in [0, 8, 12, 40, bytes.len() - 9] {
        assert!(checkpoint::from_bytes(&bytes[..cut], tiny(), "cut").is_err());
    }
}

mod parser_never_panics {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Random text, and the tiny scene with a line cut, a byte
        /// replaced or a number rescaled: an error or a scene, never a
        /// panic.
        #[test]
        fn random_text(s in "\\PC{0,300}") {
            let _ = Scene::load(&s, "random.toml");
        }

        #[test]
        fn mutated_scene(line in 0usize..80, byte in 0usize..4000, c in any::<u8>(), scale in prop::sample::select(vec![0.0, -1.0, 1e-9, 1e9, f64::NAN])) {
            let lines: Vec<&str> = TINY.lines().collect();
            let cut: String = lines.iter().enumerate().filter(|(k, _)| *k != line % lines.len()).map(|(_, l)| format!("{l}\n")).collect();
            let _ = Scene::load(&cut, "cut.toml");
            let mut bytes = TINY.as_bytes().to_vec();
            let k = byte % bytes.len();
            bytes[k] = c;
            if let Ok(t) = String::from_utf8(bytes) {
                let _ = Scene::load(&t, "byte.toml");
            }
            // Rescale the number on one line.
            let l = lines[line % lines.len()];
            if let Some((key, value)) = l.split_once(" = ")
                && let Ok(v) = value.split('#').next().unwrap_or("").trim().parse::<f64>()
            {
                let new = format!("{key} = {:?}", v * scale);
                let text = TINY.replacen(l, &new, 1);
                let _ = Scene::load(&text, "scaled.toml");
            }
        }
    }
}

/// A checkpoint with more particles in the spray zone than bytes after
/// the count restores (the count was read as a length and checked
/// against the bytes left: the quick top-spray's checkpoint at 0.5 s,
/// 1,706 particles in the zone and 10 bytes after, was refused).
#[test]
fn many_particles_in_the_zone_restore() {
    let scene = tiny();
    let mut s = settled(scene.clone());
    run(&mut s, 2);
    let n = 1usize << 40;
    s.spray.as_mut().expect("spray").in_zone = n;
    let bytes = checkpoint::to_bytes(&s);
    let back = checkpoint::from_bytes(&bytes, scene, "zone.ckpt").expect("restores");
    assert_eq!(back.spray.as_ref().expect("spray").in_zone, n);
}
