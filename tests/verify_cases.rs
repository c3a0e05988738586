//! End-to-end: the CLI keeps its interface (JSON lines, --list, exit
//! codes); `each_case.rs` runs every verification case as its own test.

use std::process::Command;

use granflow::verify;

fn granflow(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granflow"))
        .args(args)
        .output()
        .expect("granflow runs")
}

#[test]
fn json_lines_have_the_interface_keys() {
    let out = granflow(&["verify", "hertz-normal-impact", "--quick", "--json"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut n = 0;
    for line in text.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        for key in [
            "case",
            "quantity",
            "reference",
            "value",
            "tolerance",
            "pass",
            "wall_s",
            "params",
        ] {
            assert!(v.get(key).is_some(), "missing {key} in {line}");
        }
        assert!(v.get("rel_error").is_some() || v.get("abs_error").is_some());
        n += 1;
    }
    assert!(n > 10);
}

#[test]
fn list_names_every_case() {
    let out = granflow(&["verify", "--list"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for c in verify::cases() {
        assert!(text.contains(c.name));
    }
}

#[test]
fn unknown_case_is_a_clear_error() {
    let out = granflow(&["verify", "no-such-case"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("\"no-such-case\""), "{err}");
}

#[test]
fn report_writes_atomically_and_rejects_bad_input() {
    let dir = std::env::temp_dir().join(format!("granflow-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.jsonl");
    std::fs::write(&bad, "{\"case\": 1}\n").unwrap();
    let target = dir.join("out.md");
    let out = granflow(&[
        "report",
        bad.to_str().unwrap(),
        "--output",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!target.exists(), "no half-written output on bad input");
    let good = dir.join("good.jsonl");
    let v = granflow(&["verify", "hertz-normal-impact", "--quick", "--json"]);
    std::fs::write(&good, v.stdout).unwrap();
    let out = granflow(&[
        "report",
        good.to_str().unwrap(),
        "--output",
        target.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .contains("hertz-normal-impact")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
