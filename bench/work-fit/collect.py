#!/usr/bin/env python3
"""collect.py BINARY SECONDS OUT: runs `BINARY plan --timeout SECONDS` on each
problem of problems.txt (two at a time, as the corpus benchmark does) and
writes the `MEMBER` lines an instrumented build (instrument.patch) prints,
each prefixed with its problem, to OUT."""
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "..", "..", "..", "shared", "corpus", "fape")


def main():
    binary, seconds, out = sys.argv[1:4]
    problems = [l.strip() for l in open(os.path.join(HERE, "problems.txt")) if l.strip()]

    def one(problem):
        run = subprocess.run(
            [binary, "plan", "--format", "json", "--timeout", seconds, os.path.join(CORPUS, problem)],
            capture_output=True,
            text=True,
        )
        return [f"{problem} {l}" for l in run.stderr.splitlines() if l.startswith("MEMBER")]

    with ThreadPoolExecutor(2) as pool:
        lines = [l for ls in pool.map(one, problems) for l in ls]
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
