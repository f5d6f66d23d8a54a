#!/usr/bin/env python3
"""Steering, old controller against new, on seeded goal sets: one Markdown row per
case and set size, as docs/STEERING.md shows them.

Runs `sleigh steer --random N --seed 1 --planner steer|pump` (distances 5 to 30,
capture 0.5, bounds [-3, 3], rate 1/s, t_max 600 s) for the cases issue 14 names.
Each cell: reached, median time and 90th percentile (a miss counted as t_max), the
median gross work, the median re-plan. Usage: steer_table.py SLEIGH [N,N,...]
"""
import json
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

T_MAX = 600.0


def p90(v):
    v = sorted(v)
    k = 0.9 * (len(v) - 1)
    f = int(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def outcomes(out):
    """A `sleigh steer` run's goals and summary: each goal's time (a miss counted
    as T_MAX) and gross work, and the summary line's fields by name."""
    times, works, summary = [], [], {}
    for line in out.splitlines():
        if line.startswith("goal "):
            m = re.search(r" reached t=([0-9.]+)", line)
            times.append(float(m.group(1)) if m else T_MAX)
            works.append(float(re.search(r" work_gross=([0-9.eE+-]+)", line).group(1)))
        elif line.startswith("steer: "):
            summary = dict(f.split("=") for f in line[len("steer: "):].split())
    return times, works, summary


def main():
    sleigh = sys.argv[1]
    sizes = [int(n) for n in (sys.argv[2] if len(sys.argv) > 2 else "8,16,32").split(",")]
    tmp = Path(tempfile.mkdtemp())
    base = json.loads(subprocess.run([sleigh, "show", "--preset", "fig-4.2.1"], check=True, capture_output=True, text=True).stdout)

    def variant(name, **params):
        s = json.loads(json.dumps(base))
        s["params"].update(params)
        path = tmp / f"{name}.json"
        path.write_text(json.dumps(s))
        return str(path)

    cases = [
        ("fig-4.2.1", ["--preset", "fig-4.2.1"]),
        ("fig-4.2.1 --eps 0", ["--preset", "fig-4.2.1", "--eps", "0"]),
        ("fig-4.4.1", ["--preset", "fig-4.4.1"]),
        ("fig-4.2.1, b = 0.3", [variant("b", b=0.3)]),
        ("fig-4.2.1, alpha = 0.5", [variant("alpha", alpha=0.5)]),
        ("fig-4.2.1, alpha = 0.5, --eps 0", [variant("alpha", alpha=0.5), "--eps", "0"]),
    ]
    print("| case | goals | old (`--planner steer`) | new (`--planner pump`) |")
    print("|------|-------|------|------|")
    for name, args in cases:
        for n in sizes:
            cells = []
            for planner in ["steer", "pump"]:
                out = subprocess.run(
                    [sleigh, "steer", *args, "--random", str(n), "--seed", "1", "--planner", planner],
                    check=True, capture_output=True, text=True).stdout
                times, works, summary = outcomes(out)
                reached = sum(t < T_MAX for t in times)
                median = float(summary["median_time"])
                plan = float(summary["plan_ms"])
                cells.append(f"{reached}/{n}, {median:.1f} s, {p90(times):.0f} s, {statistics.median(works):.0f}, {plan:.2f} ms")
            print(f"| {name} | {n} | {cells[0]} | {cells[1]} |", flush=True)


if __name__ == "__main__":
    main()
