//! `anml-plan plan`: exit codes, output formats and `--expect` on small models.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus(file: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus/fape");
    assert!(
        dir.is_dir(),
        "the FAPE corpus is missing: expected {}",
        dir.display()
    );
    dir.join(file)
}

/// Writes `text` to a fresh file of this test process and returns its path.
fn model(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("anml-plan-plan-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write model");
    path
}

fn plan(args: &[&str], file: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_anml-plan"))
        .arg("plan")
        .args(args)
        .arg(file)
        .output()
        .expect("the binary runs");
    (
        out.status.code().expect("exit code"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Asserts that `anml-plan validate` accepts `plan` (JSON or IPC text) for `problem`.
fn assert_valid(plan: &str, name: &str, problem: &Path) {
    let path = model(name, plan);
    let out = Command::new(env!("CARGO_BIN_EXE_anml-plan"))
        .arg("validate")
        .arg("--plan")
        .arg(&path)
        .arg(problem)
        .output()
        .expect("the binary runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "the plan does not validate:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

const UNREACHABLE: &str = "type Place;\ninstance Place a, b;\nfluent Place at;\n\
    action go(Place x, Place y) { [all] at == x :-> y; };\n\
    [start] at := a;\n[end] at == b;\n[end] at == a;\n";

#[test]
fn solved_rovers_problem_writes_a_json_plan() {
    let (code, out, err) = plan(
        &["--format", "json"],
        &corpus("rovers_ipc5/rovers_ipc5.p01.pb.anml"),
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    assert_eq!(v["status"], "solved");
    assert_eq!(v["format_version"], 1);
    let actions = v["actions"].as_array().expect("actions");
    assert!(!actions.is_empty());
    for a in actions {
        assert!(a["start"].as_i64().expect("start") <= a["end"].as_i64().expect("end"));
    }
    assert_valid(
        &out,
        "rovers.plan.json",
        &corpus("rovers_ipc5/rovers_ipc5.p01.pb.anml"),
    );
}

#[test]
fn ipc_format_has_one_line_per_primitive_action() {
    let file = corpus("rovers_ipc5/rovers_ipc5.p01.pb.anml");
    let (code, out, err) = plan(&["--format", "ipc"], &file);
    assert_eq!(code, 0, "{err}");
    let (_, json, _) = plan(&["--format", "json"], &file);
    let v: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let primitive = v["actions"]
        .as_array()
        .expect("actions")
        .iter()
        .filter(|a| a["primitive"] == true)
        .count();
    assert_eq!(out.lines().count(), primitive);
    for line in out.lines() {
        let (time, rest) = line.split_once(": (").expect("`start: (name args) [d]`");
        assert!(time.parse::<i64>().is_ok(), "{line}");
        assert!(rest.contains(") ["), "{line}");
    }
    assert_valid(&out, "rovers.plan.ipc", &file);
    assert_valid(&json, "rovers-ipc-test.plan.json", &file);
}

#[test]
fn unsolvable_problem_exits_1_and_expectations_decide() {
    let file = model("unreachable.anml", UNREACHABLE);
    let (code, out, _) = plan(&["--format", "json"], &file);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["status"], "unsolvable");
    assert_eq!(plan(&["--expect", "unsolvable"], &file).0, 0);
    assert_eq!(plan(&["--expect", "solved"], &file).0, 1);
}

#[test]
fn node_limit_exits_3() {
    let file = corpus("rovers_ipc5/rovers_ipc5.p01.pb.anml");
    let (code, out, _) = plan(&["--max-nodes", "1"], &file);
    assert_eq!(code, 3);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["status"], "limit_reached");
}

#[test]
fn model_errors_and_missing_files_exit_2_not_as_unsolvable() {
    let broken = model("broken.anml", "type A;\ninstance B x;\n");
    let (code, _, err) = plan(&[], &broken);
    assert_eq!(code, 2);
    assert!(err.contains("cannot find type `B`"), "{err}");
    let (code, _, _) = plan(&[], Path::new("/nonexistent/model.anml"));
    assert_eq!(code, 2);
}
