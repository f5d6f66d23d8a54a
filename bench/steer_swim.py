#!/usr/bin/env python3
"""Steering a swimmer (issue 27): `sleigh steer --random 8 --seed 1 --t-max 600` on the
swimming presets, the controller moving the gait's mean. One Markdown row per preset, as
docs/STEERING.md shows them: goals reached, the median and 90th percentile time (a miss
counted as t_max), the median gross work and the median re-plan time.
Usage: steer_swim.py SLEIGH
"""
import statistics
import subprocess
import sys

from steer_table import T_MAX, outcomes, p90

PRESETS = [
    ("rotor-sleigh", "the rotor's rate mean, +-1000 rad/s at 200 rad/s^2"),
    ("ellipse-rudder", "the mass gait's mean, [-3, 3] at 1/s"),
    ("ellipse-swimmer", "the mass gait's mean, [-3, 3] at 1/s"),
]


def main():
    sleigh = sys.argv[1]
    print("| preset | lever | reached | median time | p90 time | median gross work | median re-plan |")
    print("|--------|-------|---------|-------------|----------|-------------------|----------------|")
    for name, lever in PRESETS:
        out = subprocess.run(
            [sleigh, "steer", "--preset", name, "--random", "8", "--seed", "1", "--t-max", str(T_MAX)],
            check=True, capture_output=True, text=True).stdout
        times, works, summary = outcomes(out)
        print(f"| {name} | {lever} | {summary['success']} | {statistics.median(times):.1f} s | "
              f"{p90(times):.1f} s | {statistics.median(works):.1f} | {float(summary['plan_ms']):.1f} ms |",
              flush=True)


if __name__ == "__main__":
    main()
