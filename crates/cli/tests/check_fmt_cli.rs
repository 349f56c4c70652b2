//! `anml-plan check` and `anml-plan fmt` as a user runs them: exit codes
//! (0 ok, 1 errors, 2 usage or I/O), JSON output, `fmt --check`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_anml-plan"))
}

/// A fresh directory for one test, with `files` (name, text) in it.
fn dir_with(test: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("anml-plan-cli-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().expect("parent")).expect("sub dir");
        std::fs::write(path, text).expect("write");
    }
    dir
}

fn run(cmd: &mut Command) -> (i32, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().expect("anml-plan runs");
    (
        status.code().expect("exit code"),
        String::from_utf8_lossy(&stdout).into_owned(),
        String::from_utf8_lossy(&stderr).into_owned(),
    )
}

const DOMAIN: &str = "type Robot;\nfluent boolean ok(Robot r);\n";
const PROBLEM: &str = "instance Robot r1;\n[start] ok(r1) := true;\n";

#[test]
fn check_exits_0_on_a_good_model_and_reads_the_domain_first() {
    let dir = dir_with("good", &[("x.dom.anml", DOMAIN), ("x.1.pb.anml", PROBLEM)]);
    let (code, _, stderr) = run(bin().arg("check").arg(dir.join("x.1.pb.anml")));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn check_exits_1_on_errors_and_names_the_place() {
    let dir = dir_with("bad", &[("m.anml", "type A\ntype B;\n")]);
    let (code, _, stderr) = run(bin().arg("check").arg(dir.join("m.anml")));
    assert_eq!(code, 1);
    assert!(
        stderr.contains("error[syntax]: expected `;` at the end of the statement"),
        "{stderr}"
    );
    assert!(stderr.contains("m.anml:1:7"), "{stderr}");
}

#[test]
fn check_exits_1_without_the_domain_file() {
    let dir = dir_with("nodomain", &[("x.1.pb.anml", PROBLEM)]);
    let (code, _, stderr) = run(bin().arg("check").arg(dir.join("x.1.pb.anml")));
    assert_eq!(code, 1);
    let expected = dir.join("x.dom.anml");
    assert!(stderr.contains("no domain file"), "{stderr}");
    assert!(stderr.contains(&expected.display().to_string()), "{stderr}");
}

#[test]
fn a_named_domain_replaces_the_convention() {
    let dir = dir_with(
        "named",
        &[("h.dom.anml", DOMAIN), ("sub/h.9.pb.anml", PROBLEM)],
    );
    let (code, _, stderr) = run(bin()
        .arg("check")
        .arg(dir.join("h.dom.anml"))
        .arg(dir.join("sub/h.9.pb.anml")));
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn check_exits_2_on_a_missing_file_and_on_no_file() {
    let (code, _, stderr) = run(bin().args(["check", "/nonexistent/nothing.anml"]));
    assert_eq!(code, 2);
    assert!(
        stderr.contains("cannot read `/nonexistent/nothing.anml`"),
        "{stderr}"
    );
    let (code, _, _) = run(bin().arg("check"));
    assert_eq!(code, 2);
    let (code, _, _) = run(bin().args(["check", "--format", "xml", "a.anml"]));
    assert_eq!(code, 2);
}

#[test]
fn warnings_pass_unless_denied() {
    let dir = dir_with("warn", &[("w.anml", "type A;;\n")]);
    let file = dir.join("w.anml");
    let (code, _, stderr) = run(bin().arg("check").arg(&file));
    assert_eq!(code, 0);
    assert!(stderr.contains("warning[empty-statement]"), "{stderr}");
    let (code, _, _) = run(bin().arg("check").arg("--deny-warnings").arg(&file));
    assert_eq!(code, 1);
}

#[test]
fn json_output_has_places_and_hints() {
    let dir = dir_with("json", &[("j.anml", "type A;\ninstance A start;\n")]);
    let (code, stdout, _) = run(bin()
        .args(["check", "--format", "json"])
        .arg(dir.join("j.anml")));
    assert_eq!(code, 1);
    let value: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    let d = &value[0];
    assert_eq!(d["severity"], "error");
    assert_eq!(d["code"], "keyword");
    assert_eq!(
        d["message"],
        "`start` is a keyword and cannot be used as a name"
    );
    assert!(d["file"].as_str().unwrap().ends_with("j.anml"));
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(2), Some(12))
    );
    assert_eq!(
        (d["end"]["line"].as_u64(), d["end"]["column"].as_u64()),
        (Some(2), Some(17))
    );
    assert_eq!(d["hint"], "rename it, e.g. `start_`");
    assert_eq!(value.as_array().unwrap().len(), 1);
}

#[test]
fn json_output_of_a_good_model_is_an_empty_array() {
    let dir = dir_with("json-ok", &[("ok.anml", DOMAIN)]);
    let (code, stdout, _) = run(bin()
        .args(["check", "--format", "json"])
        .arg(dir.join("ok.anml")));
    assert_eq!(code, 0);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&stdout).unwrap(),
        serde_json::json!([])
    );
}

#[test]
fn fmt_prints_canonical_text_and_check_tells_formatted_from_not() {
    let messy =
        "type   Robot ;\n\n\n// keep me\nfluent boolean ok( Robot r ) ;\n[start]ok(r1):=true ;\n";
    let dir = dir_with("fmt", &[("m.anml", messy)]);
    let file = dir.join("m.anml");
    let (code, stdout, stderr) = run(bin().arg("fmt").arg(&file));
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stdout,
        "type Robot;\n\n// keep me\nfluent boolean ok(Robot r);\n[start] ok(r1) := true;\n"
    );
    let (code, _, stderr) = run(bin().args(["fmt", "--check"]).arg(&file));
    assert_eq!(code, 1);
    assert!(stderr.contains("not formatted"), "{stderr}");
    std::fs::write(&file, &stdout).expect("write");
    let (code, stdout, _) = run(bin().args(["fmt", "--check"]).arg(&file));
    assert_eq!((code, stdout.as_str()), (0, ""));
}

#[test]
fn fmt_reports_files_as_json() {
    let messy = "type   Robot ;\n";
    let dir = dir_with(
        "fmt-json",
        &[("m.anml", messy), ("ok.anml", "type Robot;\n")],
    );
    let (m, ok) = (dir.join("m.anml"), dir.join("ok.anml"));
    let (code, stdout, _) = run(bin().args(["fmt", "--format", "json"]).arg(&m).arg(&ok));
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert_eq!(v["files"][0]["canonical"], false);
    assert_eq!(v["files"][0]["formatted"], "type Robot;\n");
    assert_eq!(v["files"][1]["canonical"], true);
    assert_eq!(v["diagnostics"], serde_json::json!([]));
    let (code, stdout, _) = run(bin().args(["fmt", "--check", "--format", "json"]).arg(&m));
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert_eq!(v["files"][0]["canonical"], false);
    assert!(v["files"][0].get("formatted").is_none(), "{stdout}");
    std::fs::write(&m, "type A\n").expect("write");
    let (code, stdout, _) = run(bin().args(["fmt", "--format", "json"]).arg(&m));
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert_eq!(v["diagnostics"][0]["code"], "syntax");
}

#[test]
fn fmt_refuses_broken_files() {
    let dir = dir_with("fmt-bad", &[("b.anml", "type A\n")]);
    let (code, stdout, stderr) = run(bin().arg("fmt").arg(dir.join("b.anml")));
    assert_eq!(code, 1);
    assert!(stdout.is_empty());
    assert!(stderr.contains("not formatted"), "{stderr}");
}

#[test]
fn the_readme_example_checks() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/dwr/dwr.pb.anml");
    let (code, _, stderr) = run(bin().arg("check").arg(example));
    assert_eq!(code, 0, "{stderr}");
}
