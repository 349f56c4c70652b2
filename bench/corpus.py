#!/usr/bin/env python3
"""Whole-process benchmark of `anml-plan plan` on FAPE's corpus, beside FAPE.

Runs the release binary on the problems of ../shared/peers/fape-results.csv
(the first 5 problems of every corpus folder; `--all` runs every *.pb.anml of
the corpus instead), one process per problem with a time limit, validates every
plan it finds with `anml-plan validate`, and prints a per-domain Markdown table:
problems, solved, median wall time, median primitive actions (the plan's
actions less its methods' non-primitive ones, as FAPE's `num_primitive`
counts them), beside FAPE's figures.

    cargo build --release -p anml-plan
    python3 bench/corpus.py [--timeout 60] [--all | --list FILE] [--jobs 1]
                            [--csv OUT.csv] [--binary PATH]

`--list` runs the problems a file names, one corpus-relative path a line,
`#` lines being comments (`bench/lists/` holds the lists the README's
figures were measured on); `--binary` runs a saved build instead of
target/release/anml-plan, to compare two builds on the same problems. The
table is followed by the problems FAPE solves and this build does not.

Wall times include process start-up, as FAPE's do (its include the JVM's).
"""

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
CORPUS = os.path.join(SHARED, "corpus", "fape")
FAPE_CSV = os.path.join(SHARED, "peers", "fape-results.csv")
BINARY = os.path.join(ROOT, "target", "release", "anml-plan")
HAS_VALIDATOR = False


def run_one(problem, timeout):
    """Plans one problem in its own process; the row for the CSV."""
    path = os.path.join(CORPUS, problem)
    start = time.monotonic()
    try:
        proc = subprocess.run(
            [BINARY, "plan", "--format", "json", "--timeout", str(timeout), path],
            capture_output=True,
            text=True,
            timeout=timeout + 30,
        )
    except subprocess.TimeoutExpired:
        return {"problem": problem, "status": "killed", "wall_s": time.monotonic() - start}
    wall = time.monotonic() - start
    status = {0: "solved", 1: "unsolvable", 3: "limit"}.get(proc.returncode, "error")
    row = {"problem": problem, "status": status, "wall_s": wall, "exit": proc.returncode}
    if status == "error":
        row["detail"] = (proc.stderr.strip().splitlines() or [""])[-1][:200]
    if status == "solved":
        plan = json.loads(proc.stdout)
        row["actions"] = len(plan["actions"])
        row["primitive_actions"] = sum(1 for a in plan["actions"] if a["primitive"])
        row["makespan"] = plan.get("makespan")
        row["valid"] = validate(path, proc.stdout)
    return row


def has_validator():
    """Whether this build has `anml-plan validate` (plans are then checked)."""
    return subprocess.run([BINARY, "validate", "--help"], capture_output=True).returncode == 0


def validate(path, plan_json):
    """Whether `anml-plan validate --plan PLAN PROBLEM` exits 0 (valid); 1 is
    invalid, 2 an input error. One plan file per problem: `--jobs` runs
    problems in threads of this one process."""
    if not HAS_VALIDATOR:
        return None
    name = os.path.relpath(path, CORPUS).replace(os.sep, "_")
    plan_file = os.path.join("/tmp", "anml-plan-bench-%d-%s.json" % (os.getpid(), name))
    with open(plan_file, "w") as f:
        f.write(plan_json)
    try:
        proc = subprocess.run(
            [BINARY, "validate", "--plan", plan_file, path], capture_output=True, text=True
        )
    finally:
        os.remove(plan_file)
    return proc.returncode == 0


def median(xs):
    return statistics.median(xs) if xs else None


def fmt(x, digits=2):
    return "-" if x is None else ("%.*f" % (digits, x) if isinstance(x, float) else str(x))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=int, default=60)
    ap.add_argument("--all", action="store_true", help="every *.pb.anml of the corpus")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--list", help="the problems named in this file, one a line")
    ap.add_argument("--csv", help="write per-problem results here")
    ap.add_argument("--binary", help="the anml-plan binary to run")
    args = ap.parse_args()
    global BINARY
    if args.binary:
        BINARY = os.path.abspath(args.binary)
    if not os.path.exists(BINARY):
        sys.exit("build first: cargo build --release -p anml-plan")
    global HAS_VALIDATOR
    HAS_VALIDATOR = has_validator()

    fape = {r["file"]: r for r in csv.DictReader(open(FAPE_CSV))}
    if args.all:
        problems = sorted(
            os.path.relpath(os.path.join(d, f), CORPUS)
            for d, _, fs in os.walk(CORPUS)
            for f in fs
            if f.endswith(".pb.anml") and "additional" not in d
        )
    elif args.list:
        lines = (line.strip() for line in open(args.list))
        problems = [line for line in lines if line and not line.startswith("#")]
        missing = [p for p in problems if not os.path.exists(os.path.join(CORPUS, p))]
        if missing:
            sys.exit("not in the corpus: %s" % ", ".join(missing))
    else:
        problems = list(fape)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda p: run_one(p, args.timeout), problems))

    if args.csv:
        keys = ["problem", "status", "exit", "wall_s", "actions", "primitive_actions", "makespan", "valid", "detail"]
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
            w.writeheader()
            w.writerows(results)

    by_domain = {}
    for r in results:
        by_domain.setdefault(r["problem"].split("/")[0], []).append(r)
    print("| domain | problems | solved | invalid | median s | median primitive actions | FAPE solved | FAPE median s | FAPE median primitive actions |")
    print("|---|---|---|---|---|---|---|---|---|")
    total = {"n": 0, "ours": 0, "fape": 0, "invalid": 0}
    both_ours, both_fape = [], []
    for domain, rows in sorted(by_domain.items()):
        solved = [r for r in rows if r["status"] == "solved"]
        invalid = [r for r in solved if r.get("valid") is False]
        frows = [fape[r["problem"]] for r in rows if r["problem"] in fape]
        fsolved = [f for f in frows if f["status"] == "solved"]
        for r in solved:
            f = fape.get(r["problem"])
            if f and f["status"] == "solved":
                both_ours.append(r["wall_s"])
                both_fape.append(float(f["wall_s"]))
        total["n"] += len(rows)
        total["ours"] += len(solved)
        total["fape"] += len(fsolved)
        total["invalid"] += len(invalid)
        print(
            "| %s | %d | %d | %d | %s | %s | %s | %s | %s |"
            % (
                domain,
                len(rows),
                len(solved),
                len(invalid),
                fmt(median([r["wall_s"] for r in solved])),
                fmt(median([r["primitive_actions"] for r in solved]), 1),
                len(fsolved) if frows else "-",
                fmt(median([float(f["wall_s"]) for f in fsolved])),
                fmt(median([int(f["num_primitive"]) for f in fsolved]), 1),
            )
        )
    print(
        "| **all** | %d | %d | %d | | | %d | | |"
        % (total["n"], total["ours"], total["invalid"], total["fape"])
    )
    if not HAS_VALIDATOR:
        print("\n(no `anml-plan validate` in this build: plans were not validated)")
    if both_ours:
        print(
            "\nOn the %d problems both solve: median wall %.2f s (anml-plan) vs %.2f s (FAPE)."
            % (len(both_ours), median(both_ours), median(both_fape))
        )
    missed = [
        r["problem"]
        for r in results
        if r["status"] != "solved" and fape.get(r["problem"], {}).get("status") == "solved"
    ]
    if missed:
        print("\nFAPE solves, anml-plan does not (%d): %s" % (len(missed), ", ".join(missed)))


if __name__ == "__main__":
    main()
