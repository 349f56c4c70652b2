#!/usr/bin/env python3
"""How well the portfolio's work measure follows the time its searches take.

Reads lines `PROBLEM MEMBER i time T expansions E stn S bindings B
pair_checks P` (printed by a build with `instrument.patch` applied, one
`anml-plan plan` per problem, see README.md) and reports, for the committed
measure (S + B + 3 P + 160 E), for the measure before session 21 (S + 64 E)
and for a least-squares refit of the four weights, how far each search's share
of its portfolio's time is from its share of the work. Standard library only.
"""
import math
import re
import sys
from collections import defaultdict

LINE = re.compile(
    r"(\S+) MEMBER (\d+) time (\S+) expansions (\d+) stn (\d+) bindings (\d+) pair_checks (\d+)"
)
MIN_TIME = 0.3  # seconds: shorter searches are dominated by timer noise


def read(path):
    rows = []
    for line in open(path):
        m = LINE.match(line)
        if m and float(m.group(3)) >= MIN_TIME:
            p, _, t, e, s, b, c = m.groups()
            rows.append((p, float(t), [int(s), int(b), int(c), int(e)]))
    return rows


def share_errors(rows, w):
    """|log(time share / work share)| of each search within its problem."""
    by = defaultdict(list)
    for r in rows:
        by[r[0]].append(r)
    errs = []
    for group in by.values():
        work = [sum(a * x for a, x in zip(w, f)) for _, _, f in group]
        total_t, total_w = sum(t for _, t, _ in group), sum(work)
        for (_, t, _), wk in zip(group, work):
            errs.append(abs(math.log((t / total_t) / (wk / total_w))))
    return sorted(errs)


def solve(a, b):
    """Least squares by the normal equations (Gaussian elimination)."""
    n = len(a[0])
    m = [[sum(r[i] * r[j] for r in a) for j in range(n)] for i in range(n)]
    v = [sum(r[i] * y for r, y in zip(a, b)) for i in range(n)]
    for c in range(n):
        piv = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[piv], v[c], v[piv] = m[piv], m[c], v[piv], v[c]
        for r in range(n):
            if r != c and m[c][c]:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
                v[r] -= f * v[c]
    return [v[i] / m[i][i] if m[i][i] else 0.0 for i in range(n)]


def refit(rows):
    """Weights (seconds per unit) minimising the relative error of time ≈ w·f
    up to a factor per problem (only shares within a portfolio matter)."""
    scale = [max(f[j] for _, _, f in rows) or 1 for j in range(4)]
    factor = defaultdict(lambda: 1.0)
    for _ in range(30):
        a = [[f[j] / scale[j] / t for j in range(4)] for _, t, f in rows]
        w = [x / s for x, s in zip(solve(a, [factor[p] for p, _, _ in rows]), scale)]
        logs = defaultdict(list)
        for p, t, f in rows:
            logs[p].append(math.log(max(sum(x * y for x, y in zip(w, f)), 1e-12) / t))
        mean = sum(sum(v) for v in logs.values()) / sum(len(v) for v in logs.values())
        factor = defaultdict(float, {p: math.exp(sum(v) / len(v) - mean) for p, v in logs.items()})
    return w


def report(label, errs):
    n = len(errs)
    within = sum(e < math.log(1.25) for e in errs) / n
    print(
        f"{label:34s} searches {n}: within a factor 1.25 {within:.0%}, "
        f"80th percentile {math.exp(errs[int(0.8 * n)]):.2f}, worst {math.exp(errs[-1]):.2f}"
    )


def main():
    rows = read(sys.argv[1])
    report("committed (S + B + 3 P + 160 E)", share_errors(rows, [1, 1, 3, 160]))
    report("before session 21 (S + 64 E)", share_errors(rows, [1, 0, 0, 64]))
    w = refit(rows)
    unit = w[0] or 1
    print("refit, in units of the network's:", ", ".join(
        f"{n} {x / unit:.2f}" for n, x in zip(["stn", "bindings", "pair_checks", "expansions"], w)
    ), f"(one unit {unit * 1e9:.0f} ns)")
    report("refit", share_errors(rows, w))
    problems = sorted({p for p, _, _ in rows})
    half = set(problems[::2])
    w_half = refit([r for r in rows if r[0] in half])
    report("refit on half, other half", share_errors([r for r in rows if r[0] not in half], w_half))


if __name__ == "__main__":
    main()
