//! Bad input to a scene, found from outside: every numeric key of every
//! shipped scene refused with its key named when it is NaN, infinite or of
//! the wrong sign; the output folder's name, the nozzle's momentum radius
//! and its exit speed; and a checkpoint that lists every key its scene
//! differs in, or continues with the scene it carries.

use granflow::checkpoint;
use granflow::{Scene, Simulation};

const TINY: &str = include_str!("data/tiny_wurster.toml");

/// Every shipped scene and the test scenes, with their file names.
const SCENES: [(&str, &str); 8] = [
    (
        "scenes/wurster.toml",
        include_str!("../scenes/wurster.toml"),
    ),
    (
        "scenes/top_spray.toml",
        include_str!("../scenes/top_spray.toml"),
    ),
    (
        "scenes/wurster_quick.toml",
        include_str!("../scenes/wurster_quick.toml"),
    ),
    (
        "scenes/top_spray_quick.toml",
        include_str!("../scenes/top_spray_quick.toml"),
    ),
    (
        "scenes/top_spray_hmt.toml",
        include_str!("../scenes/top_spray_hmt.toml"),
    ),
    (
        "scenes/top_spray_hmt_quick.toml",
        include_str!("../scenes/top_spray_hmt_quick.toml"),
    ),
    ("tests/data/tiny_wurster.toml", TINY),
    (
        "tests/data/tiny_wurster_hmt.toml",
        include_str!("data/tiny_wurster_hmt.toml"),
    ),
];

/// Keys whose values may be negative: Poisson's ratio lies in (-1, 0.5)
/// (auxetic materials have negative ones; its range check refuses the
/// rest, NaN and the infinities included).
const SIGNED: [&str; 1] = ["material.poisson_ratio"];

/// Every numeric leaf of a TOML table as (dotted key, path to it), arrays
/// of tables and of numbers entered by index.
fn numeric_leaves(
    prefix: &str,
    v: &toml::Value,
    path: Vec<Step>,
    out: &mut Vec<(String, Vec<Step>)>,
) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                let mut p = path.clone();
                p.push(Step::Key(k.clone()));
                numeric_leaves(&key, v, p, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let mut p = path.clone();
                p.push(Step::Index(i));
                numeric_leaves(&format!("{prefix}[{i}]"), v, p, out);
            }
        }
        toml::Value::Integer(_) | toml::Value::Float(_) => out.push((prefix.to_string(), path)),
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn leaf<'a>(v: &'a mut toml::Value, path: &[Step]) -> &'a mut toml::Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => v.get_mut(k.as_str()).expect("key"),
        Step::Index(i) => v.get_mut(*i).expect("index"),
    })
}

/// The values a key must refuse: NaN, both infinities and, for a key with
/// a sign, the negated value (or -1 where it is 0).
fn bad_values(key: &str, v: &toml::Value) -> Vec<toml::Value> {
    let x = match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(f) => *f,
        _ => unreachable!(),
    };
    let mut bad = vec![
        toml::Value::Float(f64::NAN),
        toml::Value::Float(f64::INFINITY),
        toml::Value::Float(f64::NEG_INFINITY),
    ];
    if !SIGNED.contains(&key) {
        let neg = if x > 0.0 { -x } else { -1.0 };
        bad.push(match v {
            toml::Value::Integer(_) => toml::Value::Integer(neg as i64),
            _ => toml::Value::Float(neg),
        });
    }
    bad
}

/// The sweep over every key of every scene: each bad value refused, the
/// error naming the key (a parse error names it as the scene file writes
/// it, with its table; a range error with its index).
#[test]
fn every_numeric_key_refuses_nan_inf_and_the_wrong_sign() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for (file, text) in SCENES {
        let scene = Scene::load(text, file).expect("the shipped scene is valid");
        let resolved = toml::Value::Table(scene.resolved_toml().parse().expect("resolved TOML"));
        let mut leaves = Vec::new();
        numeric_leaves("", &resolved, Vec::new(), &mut leaves);
        for (key, path) in leaves {
            let mut doc = resolved.clone();
            let value = leaf(&mut doc, &path).clone();
            for bad in bad_values(&key, &value) {
                *leaf(&mut doc, &path) = bad.clone();
                let text = toml::to_string(&doc).expect("serialises");
                checked += 1;
                match Scene::load(&text, "swept.toml") {
                    Ok(_) => failures.push(format!("{file}: {key} = {bad} accepted")),
                    Err(e) => {
                        // The key with its indices, or the array's key.
                        let msg = e.to_string();
                        let base: String = key.split('[').next().unwrap_or(&key).to_string();
                        let named =
                            msg.contains(&key) || (msg.contains(&base) && key.ends_with(']'));
                        if !named {
                            failures.push(format!(
                                "{file}: {key} = {bad}: the error does not name the key: {msg}"
                            ));
                        }
                    }
                }
            }
            *leaf(&mut doc, &path) = value;
        }
    }
    assert!(checked > 500, "only {checked} values swept");
    assert!(
        failures.is_empty(),
        "{} of {checked} bad values not refused with their key:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn refused(text: &str) -> String {
    Scene::load(text, "bad.toml")
        .expect_err("must be refused")
        .to_string()
}

fn tiny_with(key_line: &str, replacement: &str) -> String {
    assert!(TINY.contains(key_line), "{key_line} not in the tiny scene");
    TINY.replacen(key_line, replacement, 1)
}

/// The name is part of the output folder's path: `../../x` would write
/// the run outside `./granflow-out/`.
#[test]
fn scene_names_stay_inside_the_output_folder() {
    for bad in [
        "../../x",
        "a/b",
        ".hidden",
        "a\\\\b",
        "x y",
        "wurster\\u0000",
    ] {
        let text = tiny_with("name = \"tiny-wurster\"", &format!("name = \"{bad}\""));
        let msg = refused(&text);
        assert!(msg.contains("scene.name"), "{bad}: {msg}");
    }
    for good in ["wurster-2", "run_3.b", "A1"] {
        let text = tiny_with("name = \"tiny-wurster\"", &format!("name = \"{good}\""));
        Scene::load(&text, "good.toml").unwrap_or_else(|e| panic!("{good}: {e}"));
    }
}

#[test]
fn momentum_radius_must_be_positive_and_inside_the_chamber() {
    for bad in ["-0.009", "-2147483648.0", "9.2e18", "0.0"] {
        let text = tiny_with(
            "[apparatus.nozzle]\n",
            &format!("[apparatus.nozzle]\nmomentum_radius = {bad}\n"),
        );
        let msg = refused(&text);
        assert!(
            msg.contains("apparatus.nozzle.momentum_radius"),
            "{bad}: {msg}"
        );
    }
}

/// 7 m3/h through 1.3e-9 m2 is 1.5e6 m/s: no incompressible jet. The
/// refusal gives the speed, the speed of sound and the smallest exit.
#[test]
fn a_supersonic_nozzle_exit_is_refused_with_the_figures() {
    let text = tiny_with("exit_area = 1.0e-7", "exit_area = 1.3e-9");
    let msg = refused(&text);
    assert!(msg.contains("apparatus.nozzle.exit_area"), "{msg}");
    assert!(msg.contains("speed of sound"), "{msg}");
    assert!(msg.contains("Mach"), "{msg}");
}

/// The speed of sound at the paper's 348.15 K: sqrt(1.4 287.05 348.15) =
/// 374.0 m/s (dry air as an ideal gas; the psychrometric tables give
/// 374 m/s at 75 C).
#[test]
fn the_speed_of_sound_is_dry_airs() {
    let s = Scene::load(TINY, "tiny.toml").expect("valid");
    approx::assert_relative_eq!(s.nozzle_sound_speed(), 374.0, max_relative = 1e-3);
}

fn settled_tiny() -> Simulation {
    let scene = Scene::load(TINY, "tiny.toml").expect("valid");
    let mut s = Simulation::new(scene).expect("builds");
    s.settle(|_, _| {}).expect("settles");
    s.start_gas().expect("gas starts");
    s.step().expect("steps");
    s
}

/// A scene that differs from a coupled checkpoint's in several keys is
/// refused with all of them at once, each with both values.
#[test]
fn a_checkpoint_lists_every_key_its_scene_differs_in() {
    let s = settled_tiny();
    let bytes = checkpoint::to_bytes(&s);
    let mut other = s.scene.clone();
    other.material.friction = 0.3;
    other.gas.pressure_relaxation = 1.25;
    other.gas.pressure_coarsening = granflow::scene::CoarseningKey::Connected;
    let msg = checkpoint::from_bytes(&bytes, other, "run.ckpt")
        .err()
        .expect("refused")
        .to_string();
    for key in [
        "material.friction = 0.1 (this scene: 0.3)",
        "gas.pressure_relaxation = 1.0 (this scene: 1.25)",
        "gas.pressure_coarsening = \"blocks\" (this scene: \"connected\")",
    ] {
        assert!(msg.contains(key), "{key} not in: {msg}");
    }
    assert!(msg.contains("differs in 3 keys"), "{msg}");
}

/// The scene a checkpoint carries continues it as it was, bit for bit.
#[test]
fn a_checkpoint_continues_with_its_own_scene() {
    let s = settled_tiny();
    let dir = std::env::temp_dir().join(format!("granflow-stored-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("run.ckpt");
    checkpoint::write(&s, &path).expect("written");
    let stored = checkpoint::stored_scene(&path).expect("its scene");
    assert_eq!(stored.resolved_toml(), s.scene.resolved_toml());
    let mut a = checkpoint::read(&path, stored).expect("restores");
    let mut b = checkpoint::read(&path, s.scene.clone()).expect("restores");
    a.step().expect("steps");
    b.step().expect("steps");
    let bits = |s: &Simulation| -> Vec<u64> {
        s.dem()
            .particles
            .position
            .iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    let _ = std::fs::remove_dir_all(&dir);
}
