//! `granflow run` and `granflow check` end to end: the output folder and
//! its files, the refusals (exit code 2), the restart from a run's
//! checkpoint, the quick forms of the paper's two scenes, and ParaView's
//! reader on the VTK files where pvpython is installed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn granflow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granflow"))
        .args(args)
        .output()
        .expect("granflow runs")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granflow-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary is JSON")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn tiny_run_writes_its_outputs_and_restarts() {
    let dir = temp("tiny");
    let d = dir.to_str().unwrap();
    let o = granflow(&["run", "tests/data/tiny_wurster.toml", "--out", d, "--quiet"]);
    assert!(o.status.success(), "{}", text(&o));
    for f in [
        "scene.resolved.toml",
        "timeseries.csv",
        "rtd.csv",
        "residence.csv",
        "cycle_times.csv",
        "pass_durations.csv",
        "rtd.png",
        "timeseries.png",
        "coating_cv.png",
        "passes.png",
        "jet_axis.csv",
        "jet_axis.png",
        "particles.pvd",
        "gas.pvd",
        "particles_0000.vtp",
        "gas_0000.vti",
        "summary.json",
        "settled.ckpt",
        "checkpoint.ckpt",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let s = summary(&dir);
    assert_eq!(s["particles"], 300);
    assert!(s["liquid_imbalance_kg"].as_f64().unwrap().abs() < 1e-15);
    // The spray study's entries: every particle counted once in the
    // passes histogram, quantiles in order, a speed in the zone.
    let hist: u64 = s["passes_histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(hist, 300);
    let q: Vec<f64> = s["pass_duration_p10_p50_p90_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(q[0] <= q[1] && q[1] <= q[2], "{q:?}");
    assert!(s["mean_spray_zone_speed_m_s"].as_f64().unwrap() > 0.0);
    assert!(s.get("injection_depth_m").is_some());
    assert!(s["max_gas_balance_residual"].as_f64().unwrap() < 1e-6);
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert!(series.lines().count() >= 4, "{series}");
    // The coating CV column: a CV, finite and not negative, in every row.
    let header: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let cv = header
        .iter()
        .position(|h| *h == "coating_cv")
        .expect("column");
    for line in series.lines().skip(1) {
        let x: f64 = line.split(',').nth(cv).unwrap().parse().unwrap();
        assert!(x.is_finite() && x >= 0.0, "{line}");
    }
    // The resolved scene parses back to the same scene.
    let resolved = std::fs::read_to_string(dir.join("scene.resolved.toml")).unwrap();
    let again = granflow::Scene::load(&resolved, "resolved").expect("the echo is a valid scene");
    assert_eq!(again.particles.count, 300);
    // A folder that holds results is refused without --force.
    let o = granflow(&["run", "tests/data/tiny_wurster.toml", "--out", d, "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("already holds results"), "{}", text(&o));
    // The run continues from its checkpoint into a new folder.
    let more = temp("tiny-more");
    let ck = dir.join("checkpoint.ckpt");
    let o = granflow(&[
        "run",
        "tests/data/tiny_wurster.toml",
        "--duration",
        "0.006",
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        more.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!((summary(&more)["coupled_time_s"].as_f64().unwrap() - 0.006).abs() < 1e-9);
    // ... and into its own folder: the time series keeps the rows up to
    // the checkpoint, once each, and goes on on the output grid.
    let before = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let o = granflow(&[
        "run",
        "tests/data/tiny_wurster.toml",
        "--duration",
        "0.006",
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        d,
        "--force",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let after = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let times = |t: &str| {
        t.lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    let (tb, ta) = (times(&before), times(&after));
    assert_eq!(ta[..tb.len()], tb[..], "earlier rows lost or replaced");
    assert!(ta.windows(2).all(|w| w[1] > w[0]), "rows repeated: {ta:?}");
    // Every row after the first is on the output grid (0.001 s in the
    // tiny scene; the times are written with 6 decimals).
    for t in &ta[1..] {
        assert!(
            (t * 1e3 - (t * 1e3).round()).abs() < 1e-6,
            "off the grid: {ta:?}"
        );
    }
    assert!(*ta.last().unwrap() > 0.0059, "{ta:?}");
    // The jet profile likewise: one block of layers per row, in order.
    let jet = std::fs::read_to_string(dir.join("jet_axis.csv")).unwrap();
    let mut jt: Vec<f64> = times(&jet);
    let layers = jt.iter().filter(|t| **t == jt[0]).count();
    assert_eq!(jt.len(), layers * ta.len(), "{jet}");
    jt.dedup();
    assert_eq!(jt, ta, "jet rows against the series");
    // The VTK frames likewise: the earlier run's (0, 0.002 s) kept, the
    // restart's (0.004, 0.006 s) numbered after them, not over them.
    for (pvd, stem, ext) in [
        ("particles.pvd", "particles", "vtp"),
        ("gas.pvd", "gas", "vti"),
    ] {
        let text = std::fs::read_to_string(dir.join(pvd)).unwrap();
        let frames = granflow::output::vtk::parse_pvd(&text);
        let t: Vec<f64> = frames.iter().map(|f| f.0).collect();
        let expected = [0.0, 0.002, 0.004, 0.006];
        assert!(
            t.len() == expected.len() && t.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-9),
            "{pvd}: {text}"
        );
        for (k, (_, f)) in frames.iter().enumerate() {
            assert_eq!(*f, format!("{stem}_{k:04}.{ext}"), "{pvd}: {text}");
            assert!(dir.join(f).exists(), "{f} missing");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&more);
}

#[test]
fn bad_input_exits_2_naming_the_key() {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("bad.toml");
    let tiny = std::fs::read_to_string("tests/data/tiny_wurster.toml").unwrap();
    std::fs::write(&scene, tiny.replace("diameter = 3.0e-3", "diameter = 3.0")).unwrap();
    let o = granflow(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("particles.diameter"), "{}", text(&o));
    let o = granflow(&["check", scene.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o = granflow(&["run", "no-such-scene.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("no-such-scene.toml"));
    let junk = dir.join("junk.ckpt");
    std::fs::write(&junk, b"GRANFLOW\x01\x00\x00\x00trunc").unwrap();
    let o = granflow(&[
        "run",
        "tests/data/tiny_wurster.toml",
        "--restart",
        junk.to_str().unwrap(),
        "--out",
        dir.join("o2").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("junk.ckpt"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_prints_the_derived_values() {
    for scene in ["scenes/wurster.toml", "scenes/top_spray.toml"] {
        let o = granflow(&["check", scene, "--no-probe"]);
        assert!(o.status.success(), "{}", text(&o));
        let t = text(&o);
        for k in ["Rayleigh step", "u_mf", "plate flow", "mesh:", "memory:"] {
            assert!(t.contains(k), "{scene}: {k} missing in {t}");
        }
    }
}

/// The pipeline forms (`--quick`: 0.02 s of start-up and of statistics
/// after a settle of at most 0.1 s) of the two quick scenes, each with
/// 1,500 of its 6,000 particles (its geometry, flows and spray as shipped):
/// the settle of 6,000 cost CI about a minute per scene, and every stage
/// runs the same with fewer.
#[test]
fn quick_scenes_run_end_to_end() {
    for (scene, tube) in [
        ("scenes/wurster_quick.toml", true),
        ("scenes/top_spray_quick.toml", false),
    ] {
        let name = scene.rsplit('/').next().unwrap();
        let dir = temp(name);
        let text_in = std::fs::read_to_string(scene).expect(scene);
        assert!(text_in.contains("count = 6000"), "{scene}");
        let copy = temp(&format!("{name}.toml"));
        std::fs::write(&copy, text_in.replace("count = 6000", "count = 1500")).expect("copy");
        let o = granflow(&[
            "run",
            copy.to_str().unwrap(),
            "--quick",
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{scene}: {}", text(&o));
        let s = summary(&dir);
        assert_eq!(s["particles"], 1500, "{scene}");
        assert!(
            s["liquid_imbalance_kg"].as_f64().unwrap().abs()
                <= 1e-12 * s["liquid_sprayed_kg"].as_f64().unwrap()
        );
        assert!(
            s["max_gas_balance_residual"].as_f64().unwrap() < 1e-6,
            "{scene}: {s}"
        );
        assert_eq!(s.get("mean_tube_flux_kg_s").is_some(), tube);
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::remove_file(&copy);
    }
}

/// The quick heat and mass transfer scene in its pipeline form: both
/// balances in the summary to round-off, and its heat files written.
#[test]
fn quick_heat_scene_runs_with_its_balances() {
    let scene = "scenes/top_spray_hmt_quick.toml";
    let dir = temp("hmt-quick");
    let o = granflow(&[
        "run",
        scene,
        "--quick",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{scene}: {}", text(&o));
    let s = summary(&dir);
    let h = &s["heat"];
    // Round-off of the contents' sums (see tests/heat.rs): 1e-10.
    assert!(h["max_water_residual"].as_f64().unwrap() < 1e-10, "{h}");
    assert!(h["max_energy_residual"].as_f64().unwrap() < 1e-10, "{h}");
    assert!(h["exchanges"].as_u64().unwrap() > 0, "{h}");
    for f in [
        "heat_series.csv",
        "moisture.csv",
        "humidity_height_time.csv",
    ] {
        let t = std::fs::read_to_string(dir.join(f)).expect(f);
        assert!(t.lines().count() > 1 || f == "moisture.csv", "{f} is empty");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// ParaView's own reader opens the files: array names and counts. Skipped
/// (with the reason printed) where pvpython is not installed (Debian's
/// `paraview` package has it).
#[test]
fn paraview_reads_the_vtk_files() {
    if Command::new("pvpython").arg("--version").output().is_err() {
        eprintln!("skipped: pvpython not found (apt-get install paraview)");
        return;
    }
    let dir = temp("pv");
    let o = granflow(&[
        "run",
        "tests/data/tiny_wurster.toml",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let script = format!(
        r#"
from paraview.simple import *
p = PVDReader(FileName=r"{d}/particles.pvd"); p.UpdatePipeline()
di = p.GetDataInformation()
print("points", di.GetNumberOfPoints())
print("point arrays", sorted(p.PointData.keys()))
g = PVDReader(FileName=r"{d}/gas.pvd"); g.UpdatePipeline()
print("cells", g.GetDataInformation().GetNumberOfCells())
print("cell arrays", sorted(g.CellData.keys()))
"#,
        d = dir.display()
    );
    let o = Command::new("pvpython")
        .args(["-c", &script])
        .output()
        .expect("pvpython runs");
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("points 300"), "{t}");
    for a in [
        "'id'",
        "'radius'",
        "'velocity'",
        "'residence_time'",
        "'passes'",
        "'liquid'",
        "'eps'",
        "'p'",
        "'u'",
    ] {
        assert!(t.contains(a), "{a} missing: {t}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `duration = 0` runs the start-up only and ends with a checkpoint at the
/// statistics start; a run from it has statistics of its own window only
/// (what `spray-apparatus-contrast` and the sensitivity runs start from).
#[test]
fn startup_only_run_ends_at_the_statistics_start() {
    let text_in = std::fs::read_to_string("tests/data/tiny_wurster.toml").unwrap();
    assert!(text_in.contains("startup = 0.0\n"));
    let scene = temp("startup-only.toml");
    std::fs::write(
        &scene,
        text_in.replace("startup = 0.0\n", "startup = 0.002\n"),
    )
    .unwrap();
    let sc = scene.to_str().unwrap();
    let dir = temp("startup-only");
    let o = granflow(&[
        "run",
        sc,
        "--duration",
        "0",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&dir);
    assert!(
        (s["coupled_time_s"].as_f64().unwrap() - 0.002).abs() < 1e-9,
        "{s}"
    );
    assert_eq!(s["statistics_time_s"].as_f64().unwrap(), 0.0);
    let more = temp("startup-only-more");
    let ck = dir.join("checkpoint.ckpt");
    let o = granflow(&[
        "run",
        sc,
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        more.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&more);
    assert!(
        (s["statistics_time_s"].as_f64().unwrap() - 0.004).abs() < 1e-9,
        "{s}"
    );
    let hist: u64 = s["passes_histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(hist, 300);
    for d in [&dir, &more] {
        let _ = std::fs::remove_dir_all(d);
    }
    let _ = std::fs::remove_file(&scene);
}

/// `--fork` restarts a checkpoint under a scene that changes the keys of a
/// sensitivity study (here the drag law, the pressure solve's tolerance
/// and the spray cone's length): the
/// run goes on and its summary names the changed keys; without `--fork`
/// the same restart is refused naming the first of them; a key outside
/// the fork's list (the gas cells) is refused even with it.
#[test]
fn fork_restarts_with_changed_models() {
    let dir = temp("fork-base");
    let d = dir.to_str().unwrap();
    let o = granflow(&["run", "tests/data/tiny_wurster.toml", "--out", d, "--quiet"]);
    assert!(o.status.success(), "{}", text(&o));
    let ck = dir.join("checkpoint.ckpt");
    let text_in = std::fs::read_to_string("tests/data/tiny_wurster.toml").unwrap();
    assert!(text_in.contains("length = 0.03\n") && text_in.contains("[gas]\n"));
    let variant = text_in
        .replace("length = 0.03\n", "length = 0.025\n")
        .replace(
            "[gas]\n",
            "[gas]\ndrag = \"beetstra\"\npressure_tolerance = 1e-7\n",
        );
    let scene = temp("fork.toml");
    std::fs::write(&scene, &variant).unwrap();
    let sc = scene.to_str().unwrap();
    let more = temp("fork-more");
    let m = more.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec!["run", sc, "--restart", ck.to_str().unwrap(), "--out", m];
        a.extend_from_slice(extra);
        a.push("--quiet");
        a.push("--force");
        granflow(&a)
    };
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("gas.drag"), "{}", text(&o));
    let o = run(&["--fork", "--duration", "0.006"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&more);
    let forked: Vec<&str> = s["forked_with"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(forked.len(), 3, "{forked:?}");
    assert!(
        forked[0].starts_with("gas.drag: ") && forked[0].ends_with("beetstra\""),
        "{forked:?}"
    );
    assert!(
        forked[1].starts_with("gas.pressure_tolerance: "),
        "{forked:?}"
    );
    assert!(
        forked[2].starts_with("spray.length: 0.03 -> 0.025"),
        "{forked:?}"
    );
    assert!((s["coupled_time_s"].as_f64().unwrap() - 0.006).abs() < 1e-9);
    // A doubled DEM step: the clock goes on from the checkpoint's time (it
    // jumped to twice that before: the step count was kept and read in the
    // new step).
    std::fs::write(
        &scene,
        text_in.replace("dem_dt = 2.0e-6", "dem_dt = 4.0e-6"),
    )
    .unwrap();
    let o = run(&["--fork", "--duration", "0.006"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&more);
    assert_eq!(s["forked_with"][0], "scene.dem_dt: 0.000002 -> 0.000004");
    assert!(
        (s["coupled_time_s"].as_f64().unwrap() - 0.006).abs() < 1e-9,
        "{s}"
    );
    std::fs::write(
        &scene,
        variant.replace(
            "cell_size = [0.006, 0.006, 0.006]",
            "cell_size = [0.005, 0.005, 0.006]",
        ),
    )
    .unwrap();
    let o = run(&["--fork"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("gas.cell_size"), "{}", text(&o));
    for x in [&dir, &more] {
        let _ = std::fs::remove_dir_all(x);
    }
    let _ = std::fs::remove_file(&scene);
}

/// A run refused before it starts (here: a checkpoint of another scene)
/// leaves no file behind, so the same `--out` takes the corrected run;
/// `run --restart CKPT` without a scene continues the checkpoint's own
/// scene; the progress line gives the elapsed and the remaining time; and
/// `check --restart CKPT` probes the checkpoint's state.
#[test]
fn restarts_without_a_scene_and_refusals_leave_nothing() {
    let dir = temp("stored");
    let first = dir.join("first");
    let o = granflow(&[
        "run",
        "tests/data/tiny_wurster.toml",
        "--out",
        first.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let ck = first.join("checkpoint.ckpt");
    // Another scene: refused, listing the key with both values.
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string("tests/data/tiny_wurster.toml")
            .unwrap()
            .replace("density = 1500.0", "density = 1600.0"),
    )
    .unwrap();
    let out = dir.join("next");
    let o = granflow(&[
        "run",
        other.to_str().unwrap(),
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("particles.density = 1500.0 (this scene: 1600.0)"),
        "{}",
        text(&o)
    );
    assert!(!out.exists(), "a refused run left {}", out.display());
    // No scene: the checkpoint's own, into the same --out, with progress
    // lines (standard error is not a terminal here: plain lines).
    let o = granflow(&[
        "run",
        "--restart",
        ck.to_str().unwrap(),
        "--duration",
        "0.006",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!((summary(&out)["coupled_time_s"].as_f64().unwrap() - 0.006).abs() < 1e-9);
    let t = text(&o);
    let progress = t
        .lines()
        .find(|l| l.contains("particle-steps/s") && l.contains('%'))
        .unwrap_or_else(|| panic!("no progress line in {t}"));
    assert!(
        progress.contains("elapsed") && progress.contains("left"),
        "{progress}"
    );
    // check from the checkpoint's state: the range of the wall time.
    let o = granflow(&["check", "--restart", ck.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("probe of"), "{t}");
    assert!(t.contains("from the checkpoint's time"), "{t}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The scenes of named parts in their pipeline forms (as
/// `quick_scenes_run_end_to_end`, a quarter of their particles): the
/// Wurster from STL files (their paths made absolute, the copy lying
/// elsewhere), three tubes with three nozzles, and a side-spray lance with
/// a probe. Each runs, balances its liquid and its gas, and reports its
/// tubes and zones by name.
#[test]
fn part_scenes_run_end_to_end() {
    let scenes = std::fs::canonicalize("scenes").expect("scenes");
    for (scene, count, tubes, zones) in [
        ("wurster_stl_quick.toml", 6000, 1, 0),
        ("multi_tube.toml", 18000, 3, 0),
        ("tangential.toml", 6000, 0, 2),
    ] {
        let path = scenes.join(scene);
        let text_in = std::fs::read_to_string(&path).expect(scene);
        let from = format!("count = {count}");
        assert!(text_in.contains(&from), "{scene}");
        let quarter = format!("count = {}", count / 4);
        let absolute = format!("stl = \"{}/", scenes.display());
        let copy = temp(&format!("parts-{scene}"));
        std::fs::write(
            &copy,
            text_in
                .replace(&from, &quarter)
                .replace("stl = \"", &absolute),
        )
        .expect("copy");
        let dir = temp(&format!("parts-{scene}-out"));
        let o = granflow(&[
            "run",
            copy.to_str().unwrap(),
            "--quick",
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{scene}: {}", text(&o));
        let s = summary(&dir);
        assert_eq!(s["particles"], count / 4, "{scene}");
        // The same bounds as the quick scenes': the liquid to round-off of
        // the sprayed mass, the gas balance to the pressure solve's.
        assert!(
            s["liquid_imbalance_kg"].as_f64().unwrap().abs()
                <= 1e-12 * s["liquid_sprayed_kg"].as_f64().unwrap(),
            "{scene}: {s}"
        );
        assert!(s["liquid_sprayed_kg"].as_f64().unwrap() > 0.0, "{scene}");
        assert!(
            s["max_gas_balance_residual"].as_f64().unwrap() < 1e-6,
            "{scene}: {s}"
        );
        assert_eq!(s.get("mean_tube_flux_kg_s").is_some(), tubes > 0, "{scene}");
        if tubes > 1 {
            let t = s["tubes"].as_array().expect("tubes");
            assert_eq!(t.len(), tubes, "{scene}");
            assert!(t.iter().all(|t| t["name"].is_string()), "{scene}");
        }
        if zones > 0 {
            let z = s["zones"].as_array().expect("zones");
            assert_eq!(z.len(), zones, "{scene}: {s}");
            assert!(dir.join("zones.csv").exists(), "{scene}");
        }
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::remove_file(&copy);
    }
}
