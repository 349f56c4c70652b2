//! `docs/cli.md` and the README cannot drift from the binary: the help of
//! every subcommand (as clap prints it) is in `docs/cli.md` verbatim, and the
//! exit-code tables of both list exactly the codes of `src/exit.rs`.
//!
//! After changing a subcommand's arguments, regenerate the help blocks of
//! `docs/cli.md` with `ANML_PLAN_BLESS_DOCS=1 cargo test -p anml-plan --test cli_docs`.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn help(path: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_anml-plan"))
        .args(path)
        .arg("--help")
        .output()
        .expect("the binary runs");
    assert!(out.status.success(), "{path:?} --help fails");
    String::from_utf8(out.stdout).expect("UTF-8 help")
}

/// The subcommands a help text lists under `Commands:` (without `help`).
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| *l != "Commands:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect()
}

/// Every command path of the binary (the root, each subcommand, their
/// subcommands) with its help.
fn all_help() -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut stack: Vec<Vec<String>> = vec![Vec::new()];
    while let Some(path) = stack.pop() {
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let text = help(&args);
        for sub in subcommands(&text).into_iter().rev() {
            let mut p = path.clone();
            p.push(sub);
            stack.push(p);
        }
        let name = std::iter::once("anml-plan")
            .chain(args.iter().copied())
            .collect::<Vec<_>>()
            .join(" ");
        out.push((name, text));
    }
    out
}

const OPEN: &str = "<!-- help: ";
const CLOSE: &str = "<!-- end help -->";

/// The help blocks of `docs/cli.md`: `(command, text)`.
fn documented(doc: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = doc;
    while let Some(at) = rest.find(OPEN) {
        let after = &rest[at + OPEN.len()..];
        let (name, body) = after.split_once(" -->\n").expect("a closed help marker");
        let (block, tail) = body.split_once(CLOSE).expect("an end help marker");
        let text = block
            .strip_prefix("```text\n")
            .and_then(|b| b.strip_suffix("```\n"))
            .unwrap_or(block);
        out.push((name.to_string(), text.to_string()));
        rest = tail;
    }
    out
}

/// `doc` with every help block replaced by the binary's help.
fn blessed(doc: &str, helps: &[(String, String)]) -> String {
    let mut out = String::new();
    let mut rest = doc;
    while let Some(at) = rest.find(OPEN) {
        out.push_str(&rest[..at]);
        let after = &rest[at + OPEN.len()..];
        let (name, body) = after.split_once(" -->\n").expect("a closed help marker");
        let (_, tail) = body.split_once(CLOSE).expect("an end help marker");
        let text = helps
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.as_str())
            .unwrap_or("(no such command)\n");
        out.push_str(&format!("{OPEN}{name} -->\n```text\n{text}```\n{CLOSE}"));
        rest = tail;
    }
    out.push_str(rest);
    out
}

#[test]
fn docs_cli_md_holds_the_help_of_every_subcommand() {
    let path = root().join("docs/cli.md");
    let doc = std::fs::read_to_string(&path).expect("docs/cli.md");
    let helps = all_help();
    if std::env::var_os("ANML_PLAN_BLESS_DOCS").is_some() {
        std::fs::write(&path, blessed(&doc, &helps)).expect("write docs/cli.md");
        return;
    }
    let docs = documented(&doc);
    let commands: BTreeSet<&str> = helps.iter().map(|(n, _)| n.as_str()).collect();
    let listed: BTreeSet<&str> = docs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        commands, listed,
        "docs/cli.md must have one help block per command"
    );
    for (name, text) in &helps {
        let (_, written) = docs.iter().find(|(n, _)| n == name).expect("listed");
        assert_eq!(
            written, text,
            "docs/cli.md: the help of `{name}` differs from the binary's \
             (regenerate: ANML_PLAN_BLESS_DOCS=1 cargo test -p anml-plan --test cli_docs)"
        );
    }
}

/// The exit codes of `src/exit.rs`: `(code, NAME)`.
fn exit_codes() -> BTreeSet<(u8, String)> {
    let source = std::fs::read_to_string(root().join("crates/cli/src/exit.rs")).expect("exit.rs");
    source
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub const "))
        .map(|l| {
            let (name, rest) = l.split_once(": u8 = ").expect("`NAME: u8 = N;`");
            let code = rest.trim_end_matches(';').parse().expect("a number");
            (code, name.to_string())
        })
        .collect()
}

/// The rows `| `N` | `NAME` | ... |` of the exit-code table in `text`.
fn table_codes(text: &str) -> BTreeSet<(u8, String)> {
    text.lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let code = cells.get(1)?.trim_matches('`').parse().ok()?;
            let name = cells.get(2)?.strip_prefix('`')?.strip_suffix('`')?;
            Some((code, name.to_string()))
        })
        .collect()
}

#[test]
fn exit_code_tables_match_exit_rs() {
    let codes = exit_codes();
    assert!(codes.len() >= 4, "{codes:?}");
    for file in ["README.md", "docs/cli.md"] {
        let text = std::fs::read_to_string(root().join(file)).expect("readable");
        assert_eq!(table_codes(&text), codes, "{file}: the exit-code table");
    }
}
