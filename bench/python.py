"""The Python package's figures (make bench; docs/BENCHMARKS.md): prints, asserts nothing.

1. The per-call overhead of sleigh.run on a short scenario, against starting a
   `sleigh run` process.
2. Sweep throughput from Python against `sleigh sweep` (target: at least 95%).
3. Two Python threads, each running sweep(threads=1), against one such sweep
   (1.0 when the GIL is released; 2.0 if it were held).
4. Ctrl-C: from SIGINT to KeyboardInterrupt in a sweep (target: within 0.5 s).
5. Dask on 2 local worker processes against the local sweep on 2 threads.

Usage: python bench/python.py PATH/TO/sleigh
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import sleigh

BIN = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("SLEIGH_BIN", "target/release/sleigh")
SHORT = sleigh.scenario("fig-3.4.14", t_end=1.0, samples=[0.0, 1.0])
GRID = {"alpha": (-3.14, 3.14, 32), "a": (-1.0, 1.0, 32)}


def best(reps: int, f) -> float:
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def overhead() -> None:
    import json
    import tempfile

    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(SHORT, f)
    n = 200
    py = best(3, lambda: [sleigh.run(SHORT) for _ in range(n)]) / n
    proc = best(3, lambda: [subprocess.run([BIN, "run", f.name], capture_output=True, check=True) for _ in range(20)]) / 20
    os.unlink(f.name)
    print(f"python: sleigh.run on fig-3.4.14 over [0, 1]: {py * 1e3:.3f} ms a call; a `sleigh run` process {proc * 1e3:.2f} ms ({proc / py:.0f}x)")


def throughput() -> None:
    args = ["sweep", "--preset", "fig-3.4.15", "--observe", "net", "--t-end", "200"]
    for k, (lo, hi, n) in GRID.items():
        args += ["--vary", f"{k}={lo}:{hi}:{n}"]
    cells = 32 * 32
    cli = best(3, lambda: subprocess.run([BIN, *args], capture_output=True, check=True))
    py = best(3, lambda: sleigh.sweep("fig-3.4.15", vary=GRID, observe=["net"], t_end=200.0))
    print(
        f"python: sweep of {cells} cells (fig-3.4.15, net, T = 200, every core): {cells / py:.0f} cells/s from Python, "
        f"{cells / cli:.0f} cells/s by `sleigh sweep`: {cli / py * 100:.0f}% (target >= 95%)"
    )


def gil() -> None:
    def one():
        sleigh.sweep("fig-3.4.15", vary=GRID, observe=["net"], t_end=200.0, threads=1)

    single = best(2, one)

    def two():
        ts = [threading.Thread(target=one) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    both = best(2, two)
    print(f"python: two threads each sweeping on one thread {both:.2f} s against one such sweep {single:.2f} s: {both / single:.2f}x (target < 1.5x)")


def interrupt() -> None:
    code = (
        "import time, sleigh\n"
        "def p(d, n):\n"
        "    if d > 0 and not p.said: p.said = print('started', flush=True) or True\n"
        "p.said = False\n"
        "try:\n"
        "    sleigh.sweep('fig-3.4.15', vary={'alpha': (-3.0, 3.0, 64), 'a': (-1.0, 1.0, 64)}, observe=['net'], t_end=2000.0, progress=p)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', time.time(), flush=True)\n"
    )
    worst = 0.0
    for _ in range(3):
        proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
        proc.stdout.readline()
        sent = time.time()
        proc.send_signal(signal.SIGINT)
        line = proc.stdout.readline().split()
        proc.wait(60)
        worst = max(worst, float(line[1]) - sent)
    print(f"python: SIGINT to KeyboardInterrupt in a sweep on every core: {worst * 1e3:.0f} ms, the worst of 3 (target <= 500 ms)")


def dask() -> None:
    from distributed import Client, LocalCluster

    import sleigh.dask

    local = best(2, lambda: sleigh.sweep("fig-3.4.15", vary=GRID, observe=["net"], t_end=200.0, threads=2))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            sleigh.dask.sweep("fig-3.4.15", vary={"alpha": (0.0, 1.0, 4)}, observe=["net"], t_end=1.0, client=client)
            remote = best(2, lambda: sleigh.dask.sweep("fig-3.4.15", vary=GRID, observe=["net"], t_end=200.0, client=client))
    print(
        f"python: dask on 2 local worker processes {remote:.2f} s against local threads (2) {local:.2f} s: "
        f"efficiency {local / remote * 100:.0f}%"
    )


if __name__ == "__main__":
    overhead()
    throughput()
    gil()
    interrupt()
    dask()
