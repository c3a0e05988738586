//! Apparatus from named parts: a preset is the same simulation as its
//! parts listed (the same bits), STL walls block the gas and bound the
//! particles, probes record without depositing and survive a restart, and
//! every bad part is refused with its key and, for an STL, its file.

use std::path::PathBuf;

use granflow::apparatus::Apparatus;
use granflow::apparatus::export;
use granflow::{Scene, SceneError, Simulation, checkpoint};
use granflow_walls::stl::{self, TriangleSoup};
use nalgebra::Vector3;

const TINY: &str = include_str!("data/tiny_wurster.toml");

/// The tiny Wurster's preset nozzle, tube and zone as listed parts.
const TINY_PARTS: &str = r#"
[[tube]]
name = "tube"
inner_diameter = 0.012
wall_thickness = 0.002
length = 0.05
gap = 0.006

[[nozzle]]
name = "jet"
tip = [0.0, 0.0, 0.004]
direction = [0.0, 0.0, 1.0]
flow_rate = 2.0e-5
exit_area = 1.0e-7
momentum_length = 0.01
suspension_rate = 1.0e-6

[[zone]]
name = "spray"
nozzle = "jet"
length = 0.03
deposit = true
"#;

/// The tiny scene as a custom one: `[apparatus]` without its nozzle and
/// tube, then `parts`.
fn custom(parts: &str) -> String {
    let start = TINY.find("[apparatus.draft_tube]").unwrap();
    let end = TINY.find("[spray]").unwrap();
    let mut t = format!("{}{}", &TINY[..start], &TINY[end..]);
    t = t.replace("kind = \"wurster\"", "kind = \"custom\"");
    t.push_str(parts);
    t
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granflow-parts-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn settled(scene: Scene) -> Simulation {
    let mut s = Simulation::new(scene).expect("builds");
    s.settle(|_, _| {}).expect("settles");
    s.start_gas().expect("gas starts");
    s
}

fn state_bits(s: &Simulation) -> Vec<u64> {
    let p = &s.dem().particles;
    let mut v: Vec<u64> = p
        .position
        .iter()
        .chain(&p.velocity)
        .flat_map(|x| [x.x, x.y, x.z])
        .map(f64::to_bits)
        .collect();
    if let Some(g) = s.gas() {
        v.extend(g.p.iter().map(|x| x.to_bits()));
    }
    if let Some(sp) = &s.spray {
        v.extend(sp.deposited.iter().map(|x| x.to_bits()));
    }
    v
}

/// The preset is its parts: the Wurster preset and the same nozzle, tube
/// and deposit zone listed in a custom scene run in the same bits (the
/// walls come in the same order, the zone takes the nozzle's suspension).
#[test]
fn a_preset_and_its_parts_run_the_same_bits() {
    let preset = Scene::load(TINY, "tiny preset").unwrap();
    let parts = Scene::load(&custom(TINY_PARTS), "tiny parts").unwrap();
    let (mut a, mut b) = (settled(preset), settled(parts));
    for _ in 0..5 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(
        a.apparatus.walls.walls().len(),
        b.apparatus.walls.walls().len()
    );
    assert!(state_bits(&a) == state_bits(&b), "the two forms differ");
    let (sa, sb) = (a.spray.as_ref().unwrap(), b.spray.as_ref().unwrap());
    assert!(sa.totals.sprayed > 0.0);
    assert_eq!(sa.totals.sprayed.to_bits(), sb.totals.sprayed.to_bits());
    // The resolved echo of the custom scene lists its parts and reads back
    // as the same scene.
    let text = b.scene.resolved_toml();
    assert!(text.contains("# The parts this scene builds"), "{text}");
    let again = Scene::load(&text, "resolved").unwrap();
    assert_eq!(again.nozzle, b.scene.nozzle);
    assert_eq!(again.zone, b.scene.zone);
}

/// Probes record residence without depositing, and a restart continues
/// them in the same bits; a restart that adds probes starts them there.
#[test]
fn probes_record_and_continue_through_a_restart() {
    let probes = "\n[[zone]]\nname = \"short\"\nlength = 0.01\n\n[[zone]]\nname = \"wide\"\nangle = 1.2\nlength = 0.03\n";
    let text = TINY.replace("[output]", &format!("{probes}\n[output]"));
    let scene = Scene::load(&text, "tiny probes").unwrap();
    let mut a = settled(scene.clone());
    for _ in 0..3 {
        a.step().unwrap();
    }
    assert_eq!(a.probes.len(), 2);
    let bytes = checkpoint::to_bytes(&a);
    let mut b = checkpoint::from_bytes(&bytes, scene.clone(), "mem").unwrap();
    for _ in 0..3 {
        a.step().unwrap();
        b.step().unwrap();
    }
    for (p, q) in a.probes.iter().zip(&b.probes) {
        assert!(
            p.tracker.total_times().iter().any(|&t| t > 0.0),
            "{}",
            p.name
        );
        let bits = |t: &[f64]| t.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(p.tracker.total_times()), bits(q.tracker.total_times()));
    }
    // The wide probe holds the spray zone's particles and more; deposit
    // goes only to the spray zone, as without probes.
    let plain = {
        let mut s = settled(Scene::load(TINY, "tiny").unwrap());
        for _ in 0..6 {
            s.step().unwrap();
        }
        s
    };
    assert!(
        state_bits(&plain) == state_bits(&a),
        "probes changed the run"
    );
    // A checkpoint without probes restarted with them: they start there.
    let bytes = checkpoint::to_bytes(&plain);
    let c = checkpoint::from_bytes(&bytes, scene, "mem").unwrap();
    assert!(c.probes.iter().all(|p| p.start == plain.time));
}

/// Two tubes, three patches of the plate: the flows add up, each tube is
/// tracked, and the outputs carry both.
#[test]
fn two_tubes_and_plate_patches() {
    let parts = r#"
[[tube]]
name = "left"
centre = [-0.009, 0.0]
inner_diameter = 0.0092
wall_thickness = 0.0009
length = 0.05
gap = 0.006

[[tube]]
name = "right"
centre = [0.009, 0.0]
inner_diameter = 0.0092
wall_thickness = 0.0009
length = 0.05
gap = 0.006

[[nozzle]]
name = "jet"
tip = [0.0, 0.0, 0.004]
direction = [0.0, 0.0, 1.0]
flow_rate = 2.0e-5
exit_area = 1.0e-7
suspension_rate = 1.0e-6
"#;
    let text = custom(parts).replace(
        "[[apparatus.distributor.zone]]\nouter_radius = 0.006\nvelocity = 11.0\n",
        "[[apparatus.distributor.zone]]\ncentre = [-0.009, 0.0]\nouter_radius = 0.0045\nvelocity = 11.0\n\n[[apparatus.distributor.zone]]\ncentre = [0.009, 0.0]\nouter_radius = 0.0045\nvelocity = 11.0\n\n[[apparatus.distributor.zone]]\nouter_radius = 0.006\nvelocity = 4.0\n",
    );
    let scene = Scene::load(&text, "two tubes").unwrap();
    let app = Apparatus::build(&scene).unwrap();
    assert_eq!(app.tubes.len(), 2);
    // Each zone passes velocity x area to round-off (the faces scaled).
    for z in &app.zones {
        assert!(
            (z.flow - z.velocity * z.area).abs() <= 1e-12 * z.flow.max(1e-30),
            "{z:?}"
        );
    }
    let areas: f64 = app.zones.iter().map(|z| z.area).sum();
    let plate = std::f64::consts::PI * 0.02f64.powi(2);
    assert!((areas - plate).abs() < 1e-15, "{areas} {plate}");
    let mut s = settled(scene);
    for _ in 0..3 {
        s.step().unwrap();
    }
    assert_eq!(s.tube_trackers.len(), 2);
}

fn write_soup(dir: &std::path::Path, name: &str, soup: &TriangleSoup) -> String {
    std::fs::write(dir.join(name), stl::write_binary(soup)).unwrap();
    name.to_string()
}

/// The tiny Wurster's chamber and tube as STL files in `dir`.
fn tiny_stl(dir: &std::path::Path) -> (String, String) {
    let preset = Scene::load(TINY, "tiny").unwrap();
    let parts = export::revolved(&preset, 64, 0.003).unwrap();
    let c = write_soup(dir, "chamber.stl", &parts[0].soup);
    let t = write_soup(dir, "tube.stl", &parts[1].soup);
    (c, t)
}

fn stl_scene(dir: &std::path::Path, chamber: &str, tube: &str, extra: &str) -> String {
    custom(&format!(
        r#"
[[walls]]
name = "chamber"
stl = "{chamber}"
role = "vessel"

[[walls]]
name = "tube wall"
stl = "{tube}"

[[tube]]
name = "tube"
inner_diameter = 0.012
wall_thickness = 0.002
length = 0.05
gap = 0.006
walls = false

[[nozzle]]
name = "jet"
tip = [0.0, 0.0, 0.004]
direction = [0.0, 0.0, 1.0]
flow_rate = 2.0e-5
exit_area = 1.0e-7
momentum_length = 0.01
suspension_rate = 1.0e-6
{extra}
"#,
        chamber = dir.join(chamber).display(),
        tube = dir.join(tube).display(),
    ))
    .replace(
        "chamber = [[0.0, 0.04], [0.06, 0.06], [0.12, 0.06]]",
        "chamber = [[0.0, 0.04], [0.06, 0.06], [0.12, 0.06]]\nchamber_walls = false",
    )
}

/// The STL form of the tiny Wurster blocks the gas cells the analytic
/// form blocks, to within a cell layer, and keeps its particles in.
#[test]
fn stl_walls_block_the_gas_and_hold_the_particles() {
    let dir = temp("stl");
    let (c, t) = tiny_stl(&dir);
    let scene = Scene::load(&stl_scene(&dir, &c, &t, ""), "tiny stl").unwrap();
    let app = Apparatus::build(&scene).unwrap();
    let analytic = Apparatus::build(&Scene::load(TINY, "tiny").unwrap()).unwrap();
    assert!(app.triangles > 1000, "{}", app.triangles);
    let (m, a) = (&app.mesh, &analytic.mesh);
    let mut differ = 0;
    for cell in m.interior_cells() {
        if m.is_solid(cell) != a.is_solid(cell) {
            differ += 1;
            // Within one cell of a cell the other form blocks the same way.
            let x = m.coords(cell);
            let near = (-1..=1).any(|dx| {
                (-1..=1).any(|dy| {
                    let c2 = a.idx(x[0] + dx, x[1] + dy, x[2]);
                    a.is_solid(c2) == m.is_solid(cell)
                })
            });
            assert!(near, "cell {x:?} more than a layer off");
        }
    }
    assert!(
        differ * 50 <= m.cells(),
        "{differ} of {} cells differ",
        m.cells()
    );
    assert_eq!(app.closed_faces > 0, analytic.closed_faces > 0);
    let mut s = settled(scene);
    for _ in 0..5 {
        s.step().unwrap();
    }
    let p = &s.dem().particles;
    assert!(
        p.position
            .iter()
            .all(|x| x.z > 0.0 && x.x.hypot(x.y) < 0.031)
    );
}

fn refused(text: &str) -> String {
    match Scene::load(text, "scene").and_then(|s| Apparatus::build(&s).map(|_| ())) {
        Err(e) => e.to_string(),
        Ok(()) => panic!("accepted:\n{text}"),
    }
}

/// Every bad part named by its key, and an STL by its file.
#[test]
fn bad_parts_are_refused_with_key_and_file() {
    let dir = temp("bad");
    let (c, t) = tiny_stl(&dir);
    let good = stl_scene(&dir, &c, &t, "");
    assert!(
        Scene::load(&good, "good")
            .and_then(|s| Apparatus::build(&s))
            .is_ok()
    );
    let expect = |text: &str, needles: &[&str]| {
        let msg = refused(text);
        for n in needles {
            assert!(msg.contains(n), "{n:?} not in: {msg}");
        }
    };
    // A missing file.
    expect(
        &good.replace("tube.stl", "missing.stl"),
        &["walls[1].stl", "missing.stl", "cannot read"],
    );
    // An insert that is not closed: the tube without its last triangles.
    let mut open = stl::parse(&std::fs::read(dir.join(&t)).unwrap(), "t").unwrap();
    open.triangles.truncate(open.triangles.len() - 10);
    let o = write_soup(&dir, "open.stl", &open);
    expect(
        &stl_scene(&dir, &c, &o, ""),
        &["walls[1].stl", "open.stl", "not watertight"],
    );
    // Inverted normals, of an insert and of a vessel.
    let mut inv = stl::parse(&std::fs::read(dir.join(&t)).unwrap(), "t").unwrap();
    inv.flip();
    let i = write_soup(&dir, "inverted.stl", &inv);
    expect(
        &stl_scene(&dir, &c, &i, ""),
        &["walls[1].stl", "inverted.stl", "inverted normals"],
    );
    let mut cinv = stl::parse(&std::fs::read(dir.join(&c)).unwrap(), "c").unwrap();
    cinv.flip();
    let ci = write_soup(&dir, "chamber_inverted.stl", &cinv);
    expect(
        &stl_scene(&dir, &ci, &t, ""),
        &["walls[0].stl", "chamber_inverted.stl", "inverted normals"],
    );
    // One triangle turned over: not consistently oriented.
    let mut mixed = stl::parse(&std::fs::read(dir.join(&t)).unwrap(), "t").unwrap();
    mixed.triangles[0].swap(1, 2);
    let mx = write_soup(&dir, "mixed.stl", &mixed);
    expect(
        &stl_scene(&dir, &c, &mx, ""),
        &["walls[1].stl", "mixed.stl", "consistently oriented"],
    );
    // Outside the gas mesh: millimetres read as metres.
    expect(
        &good.replace(
            "name = \"tube wall\"",
            "name = \"tube wall\"\nunits = \"m\"\nscale = 1000.0",
        ),
        &["walls[1].stl", "outside the gas mesh"],
    );
    // A nozzle tip inside the tube's wall.
    expect(
        &good.replace("tip = [0.0, 0.0, 0.004]", "tip = [0.007, 0.0, 0.02]"),
        &["nozzle[0].tip", "inside a wall"],
    );
    // A tube whose gap is under two diameters.
    expect(
        &good.replace("gap = 0.006", "gap = 0.005"),
        &["tube[0].gap", "2 particle diameters"],
    );
    // Two tubes on top of each other.
    let second = "\n[[tube]]\nname = \"twin\"\ncentre = [0.004, 0.0]\ninner_diameter = 0.012\nwall_thickness = 0.002\nlength = 0.05\ngap = 0.006\n";
    expect(&format!("{good}{second}"), &["tube[1].centre", "overlaps"]);
    // A zone hung from a nozzle that does not exist, two deposit zones on
    // one nozzle, a deposit zone with the spray off.
    expect(
        &format!("{good}\n[[zone]]\nname = \"z\"\nnozzle = \"nope\"\n"),
        &["zone[0].nozzle", "\"nope\""],
    );
    let two =
        "\n[[zone]]\nname = \"a\"\ndeposit = true\n\n[[zone]]\nname = \"b\"\ndeposit = true\n";
    expect(
        &format!("{good}{two}"),
        &["zone[1].deposit", "already feeds"],
    );
    // Names unique; a custom scene without the preset's tables.
    expect(
        &format!(
            "{good}\n[[nozzle]]\nname = \"jet\"\ntip = [0.0, 0.0, 0.05]\ndirection = [0.0, 0.0, -1.0]\n"
        ),
        &["nozzle[1].name", "unique"],
    );
    expect(
        &good.replace(
            "[spray]",
            "[apparatus.nozzle]\ntip_height = 0.004\ndirection = \"up\"\n\n[spray]",
        ),
        &["apparatus.nozzle", "custom scene"],
    );
    // A wall part with no source, a zero direction, a bad primitive.
    expect(
        &format!("{good}\n[[walls]]\nname = \"nothing\"\n"),
        &["walls[2]", "exactly one of"],
    );
    expect(
        &good.replace("direction = [0.0, 0.0, 1.0]", "direction = [0.0, 0.0, 0.0]"),
        &["nozzle[0].direction", "non-zero"],
    );
    expect(
        &format!(
            "{good}\n[[walls]]\nname = \"post\"\nprimitive = \"cylinder\"\nradius = -0.001\nlength = 0.01\n"
        ),
        &["walls[2].radius"],
    );
    // Plate patches that overlap, or reach past the plate's edge.
    let patch = |c: &str, r: &str| {
        good.replace(
            "[[apparatus.distributor.zone]]\nouter_radius = 0.006",
            &format!("[[apparatus.distributor.zone]]\ncentre = {c}\nouter_radius = {r}\nvelocity = 4.0\n\n[[apparatus.distributor.zone]]\nouter_radius = 0.006"),
        )
    };
    expect(
        &patch("[0.018, 0.0]", "0.004"),
        &["zone[0].centre", "past the plate's edge"],
    );
    let two_patches = patch("[0.01, 0.0]", "0.004").replace(
        "[[apparatus.distributor.zone]]\nouter_radius = 0.006",
        "[[apparatus.distributor.zone]]\ncentre = [0.012, 0.0]\nouter_radius = 0.004\nvelocity = 4.0\n\n[[apparatus.distributor.zone]]\nouter_radius = 0.006",
    );
    expect(&two_patches, &["distributor.zone[1]", "overlaps"]);
}

/// A probe that differs, or is added, may join any restart; a deposit
/// zone may not.
#[test]
fn probes_may_join_a_restart_deposit_zones_may_not() {
    let mut s = settled(Scene::load(TINY, "tiny").unwrap());
    s.step().unwrap();
    let bytes = checkpoint::to_bytes(&s);
    let probe = TINY.replace(
        "[output]",
        "[[zone]]\nname = \"p\"\nlength = 0.02\n\n[output]",
    );
    assert!(checkpoint::from_bytes(&bytes, Scene::load(&probe, "p").unwrap(), "mem").is_ok());
    let nozzle = "\n[[nozzle]]\nname = \"second\"\ntip = [0.0, 0.0, 0.08]\ndirection = [0.0, 0.0, -1.0]\nsuspension_rate = 1e-6\n";
    let deposit = TINY.replace(
        "[output]",
        &format!(
            "{nozzle}\n[[zone]]\nname = \"d\"\nnozzle = \"second\"\ndeposit = true\n\n[output]"
        ),
    );
    let e = checkpoint::from_bytes(&bytes, Scene::load(&deposit, "d").unwrap(), "mem")
        .err()
        .expect("refused");
    assert!(matches!(e, SceneError::Checkpoint { .. }), "{e}");
    assert!(e.to_string().contains("zone"), "{e}");
}

/// The STL inside test: a point in the tube's wall is behind the mesh, the
/// bore and the annulus are in front.
#[test]
fn a_revolved_tube_knows_its_inside() {
    let preset = Scene::load(TINY, "tiny").unwrap();
    let parts = export::revolved(&preset, 64, 0.003).unwrap();
    let m = granflow_walls::MeshWall::new("tube", &parts[1].soup, true).unwrap();
    assert!(m.signed_volume() > 0.0);
    assert!(m.is_behind(&Vector3::new(0.007, 0.0, 0.03)));
    assert!(!m.is_behind(&Vector3::new(0.0, 0.0, 0.03)));
    assert!(!m.is_behind(&Vector3::new(0.012, 0.0, 0.03)));
    assert!(!m.is_behind(&Vector3::new(0.007, 0.0, 0.003)));
}
