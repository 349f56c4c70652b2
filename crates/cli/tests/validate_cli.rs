//! `anml-plan validate` as a user (or `bench/corpus.py`) runs it: exit codes
//! (0 valid, 1 invalid, 2 input error), the IPC round trip of a flat plan,
//! and the rendered failures (insta snapshots, text and JSON).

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

/// A fresh directory for one test, with `files` (name, text) in it.
fn dir_with(test: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("anml-plan-validate-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, text) in files {
        std::fs::write(dir.join(name), text).expect("write");
    }
    dir
}

/// Runs the binary in `dir` (so that relative names print as given).
fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_anml-plan"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().expect("exit code"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const GO: &str = "type Place;\ninstance Place a, b, c;\nfluent Place at;\n\
    constant boolean road(Place x, Place y);\nroad(a, b) := true;\nroad(b, c) := true;\n\n\
    action go(Place x, Place y) {\n  duration := 2;\n  road(x, y);\n  [all] at == x :-> y;\n};\n\n\
    [start] at := a;\n[end] at == c;\n";

/// Too long a first move, a second one that starts while the first is under
/// way, from a place the robot is not at yet.
const BROKEN: &str = "0: (go a b) [3]\n2: (go b c) [2]\n";

#[test]
fn a_plan_of_the_planner_is_valid_as_json_and_as_ipc_text() {
    let problem = corpus("rovers_ipc5/rovers_ipc5.p01.pb.anml");
    let problem = problem.to_str().expect("UTF-8 path");
    let dir = dir_with("rovers", &[]);
    let (code, _, err) = run(
        &dir,
        &["plan", "--format", "json", "-o", "plan.json", problem],
    );
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(
        &dir,
        &["plan", "--format", "ipc", "-o", "plan.ipc", problem],
    );
    assert_eq!(code, 0, "{err}");
    // The validator counts the plan's actions: as many as the JSON lists.
    let json = std::fs::read_to_string(dir.join("plan.json")).expect("JSON plan");
    let actions = serde_json::from_str::<serde_json::Value>(&json).expect("JSON")["actions"]
        .as_array()
        .expect("an actions array")
        .len();
    assert!(actions > 0);
    for plan in ["plan.json", "plan.ipc"] {
        let (code, out, err) = run(&dir, &["validate", "--plan", plan, problem]);
        assert_eq!(code, 0, "{plan}: {err}");
        assert!(
            out.starts_with(&format!("{plan}: valid plan ({actions} actions")),
            "{out}"
        );
        let (code, out, _) = run(
            &dir,
            &["validate", "--format", "json", "--plan", plan, problem],
        );
        assert_eq!(code, 0);
        let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
        assert_eq!(v["valid"], true);
        assert_eq!(v["failures"], serde_json::json!([]));
        assert_eq!(
            v["format"],
            if plan.ends_with("json") {
                "json"
            } else {
                "ipc"
            }
        );
    }
    // The same plan with a line less is invalid in both forms.
    let ipc = std::fs::read_to_string(dir.join("plan.ipc")).expect("IPC plan");
    let shorter: String = ipc.lines().skip(1).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("shorter.ipc"), shorter).expect("write");
    let (code, out, _) = run(&dir, &["validate", "--plan", "shorter.ipc", problem]);
    assert_eq!(code, 1, "{out}");
}

#[test]
fn input_errors_exit_2() {
    let dir = dir_with(
        "input",
        &[("go.anml", GO), ("garbage.json", "{\"status\": ")],
    );
    let (code, _, err) = run(&dir, &["validate", "--plan", "garbage.json", "go.anml"]);
    assert_eq!(code, 2);
    assert!(err.contains("garbage.json:1:"), "{err}");
    let (code, _, err) = run(&dir, &["validate", "--plan", "missing.json", "go.anml"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read `missing.json`"), "{err}");
    std::fs::write(dir.join("broken.anml"), "type A;\ninstance B x;\n").expect("write");
    std::fs::write(dir.join("p.ipc"), "0: (go a b) [2]\n").expect("write");
    let (code, _, err) = run(&dir, &["validate", "--plan", "p.ipc", "broken.anml"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot find type `B`"), "{err}");
    let (code, out, _) = run(
        &dir,
        &[
            "validate",
            "--format",
            "json",
            "--plan",
            "p.ipc",
            "broken.anml",
        ],
    );
    assert_eq!(code, 2);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    assert_eq!(v["valid"], serde_json::Value::Null);
    assert_eq!(v["diagnostics"][0]["severity"], "error");
}

#[test]
fn an_ipc_plan_for_a_hierarchical_problem_is_an_input_error() {
    let problem = corpus("rovers_ipc5-hier/rovers_ipc5-hier.p01.pb.anml");
    let dir = dir_with(
        "hier",
        &[("p.ipc", "0: (navigate rover0 waypoint3 waypoint0) [5]\n")],
    );
    let (code, _, err) = run(
        &dir,
        &[
            "validate",
            "--plan",
            "p.ipc",
            problem.to_str().expect("UTF-8 path"),
        ],
    );
    assert_eq!(code, 2);
    assert!(err.contains("hierarchical"), "{err}");
}

#[test]
fn failures_render_like_diagnostics() {
    let dir = dir_with("broken", &[("go.anml", GO), ("broken.ipc", BROKEN)]);
    let (code, out, err) = run(&dir, &["validate", "--plan", "broken.ipc", "go.anml"]);
    assert_eq!(code, 1);
    insta::assert_snapshot!("validate_text", format!("stdout:\n{out}\nstderr:\n{err}"));
    let (code, out, _) = run(
        &dir,
        &[
            "validate",
            "--format",
            "json",
            "--plan",
            "broken.ipc",
            "go.anml",
        ],
    );
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    insta::assert_json_snapshot!("validate_json", v);
}

#[test]
fn a_broken_json_plan_names_the_action_at_fault() {
    let dir = dir_with("json", &[("go.anml", GO)]);
    let (code, _, err) = run(
        &dir,
        &["plan", "--format", "json", "-o", "plan.json", "go.anml"],
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(dir.join("plan.json")).expect("plan");
    let mut plan: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    // The second move goes back to `a` instead of on to `c`.
    plan["actions"][1]["arguments"][1] = "a".into();
    plan["actions"][1]["instance"]["variables"][1] = "a".into();
    std::fs::write(dir.join("wrong.json"), plan.to_string()).expect("write");
    let (code, out, _) = run(
        &dir,
        &[
            "validate",
            "--format",
            "json",
            "--plan",
            "wrong.json",
            "go.anml",
        ],
    );
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let failures = v["failures"].as_array().expect("failures");
    assert!(
        failures.iter().any(|f| f["kind"] == "constraint"
            && f["subject"]["id"] == 1
            && f["place"]["line"] == 10),
        "{out}"
    );
    assert!(
        failures.iter().any(|f| f["kind"] == "unsupported"
            && f["subject"]["kind"] == "problem"
            && f["expected"] == "at = c"),
        "{out}"
    );
}
