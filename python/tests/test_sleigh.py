"""The Python package against the `sleigh` command line: the same bytes, the
same errors, the GIL released, Ctrl-C, Dask and the example notebook.

SLEIGH_BIN names the CLI (make python sets it to the one the Rust tests built).
"""

from __future__ import annotations

import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import threading

import numpy as np
import pytest

import sleigh

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("SLEIGH_BIN", str(ROOT / "target" / "debug" / "sleigh"))


def cli(*args: str) -> str:
    out = subprocess.run([BIN, *args], capture_output=True, text=True, check=True)
    return out.stdout


def cli_file(args: list[str], scenario: dict) -> str:
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(scenario, f)
    try:
        return cli(args[0], f.name, *args[1:])
    finally:
        os.unlink(f.name)


# --- equality with the CLI ---------------------------------------------------


@pytest.mark.parametrize("preset", ["fig-3.4.14", "fig-4.2.1", "rotor-sleigh"])
def test_run_is_the_cli_byte_for_byte(preset):
    tr = sleigh.run(preset)
    assert tr.to_csv() == cli("run", "--preset", preset)
    # Columns: keys and attributes, one float64 array each, in the CLI's order.
    header = tr.to_csv().splitlines()[0].split(",")
    assert tr.columns == header
    assert tr["x"] is tr.x and tr.x.dtype == np.float64
    last = [float(v) for v in tr.to_csv().splitlines()[-1].split(",")]
    assert [tr[c][-1] for c in tr.columns] == last


def test_run_of_a_dict_with_samples_and_tolerance():
    s = sleigh.scenario("fig-3.4.14", alpha=0.3, **{"initial.p1": 0.25})
    assert s["params"]["alpha"] == 0.3 and s["initial"]["p1"] == 0.25
    tr = sleigh.run(s, rtol=1e-9, samples=[0.0, 1.5, 20.0])
    s2 = dict(s, samples=[0.0, 1.5, 20.0])
    assert tr.to_csv() == cli_file(["run", "--rtol", "1e-9"], s2)
    assert list(tr.t) == [0.0, 1.5, 20.0]
    assert sleigh.run(s, rtol=1e-9, samples=np.array([0.0, 1.5, 20.0])).to_csv() == tr.to_csv(), "NumPy times too"


def test_sweep_is_the_cli_byte_for_byte():
    vary = {"alpha": (-1.0, 1.0, 5), "m": (0.0, 1.0, 3)}
    t = sleigh.sweep("fig-3.4.15", vary=vary, observe=["x", "net", "ftle", "mean_speed"], t_end=20.0, threads=2)
    want = cli(
        "sweep", "--preset", "fig-3.4.15", "--vary", "alpha=-1:1:5", "--vary", "m=0:1:3",
        "--observe", "x,net,ftle,mean_speed", "--t-end", "20", "--threads", "2",
    )
    assert t.to_csv() == want
    # Full paths even for bare keys; row-major, the last key fastest; grid from the core.
    assert t.columns[:2] == ["params.alpha", "params.m"]
    assert list(t["params.m"][:3]) == [0.0, 0.5, 1.0]
    assert t["params.alpha"][0] == -1.0 and t["params.alpha"][3] == -0.5
    assert t["error"].dtype.kind == "U" and all(e == "" for e in t["error"])
    assert t.rows == 15


def test_sweep_default_observables_and_errors_per_cell():
    t = sleigh.sweep("fig-3.4.14", vary={"eps": (0.0, 1.0, 2)}, t_end=1.0)
    assert t.to_csv() == cli("sweep", "--preset", "fig-3.4.14", "--vary", "eps=0:1:2", "--t-end", "1")


def test_section_and_stroboscopic_section_are_the_cli():
    assert sleigh.section("fig-3.4.15", surface="r=0", count=20).to_csv() == cli(
        "section", "--preset", "fig-3.4.15", "--surface", "r=0", "--count", "20"
    )
    assert sleigh.section("rotor-sleigh", surface="phase=0", count=5).to_csv() == cli(
        "section", "--preset", "rotor-sleigh", "--surface", "phase=0", "--count", "5"
    )


def test_shape_equals_the_cli_json_float_for_float():
    assert sleigh.shape("fig-3.4.14") == json.loads(cli("shape", "--preset", "fig-3.4.14"))
    foil = sleigh.scenario("fig-3.4.14", **{"params.body": {"naca4": {"code": "2412", "chord": 4}}})
    got = sleigh.shape(foil)
    assert got == json.loads(cli_file(["shape"], foil))
    assert isinstance(got["F"][0][0], float)


def test_cycle_equals_the_cli_json():
    assert sleigh.cycle("rotor-sleigh") == json.loads(cli("cycle", "--preset", "rotor-sleigh"))


def test_steer_reaches_the_goals_the_cli_reaches():
    got = sleigh.steer("fig-4.2.1", random=1, seed=1)
    summary = cli("steer", "--preset", "fig-4.2.1", "--random", "1", "--seed", "1").splitlines()[-1]
    fields = dict(kv.split("=") for kv in summary.split()[1:])
    assert f"{got['success']}/{got['total']}" == fields["success"]
    assert f"{got['median_time']:.2f}" == fields["median_time"]


def test_presets_and_scenario():
    names = dict(sleigh.presets())
    assert "fig-3.4.14" in names and "rotor-sleigh" in names
    assert sleigh.scenario("fig-3.4.14") == json.loads(cli("show", "--preset", "fig-3.4.14"))
    s = sleigh.scenario("rotor-sleigh", **{"params.rotor.J": 0.2, "rotor_drive.rate.period": 2.0})
    assert s["params"]["rotor"]["J"] == 0.2
    assert s["rotor_drive"]["rate"]["period"] == 2.0


# --- errors name the field ---------------------------------------------------


@pytest.mark.parametrize(
    "call, starts",
    [
        (lambda: sleigh.scenario("fig-3.4.14", A=-1.0), "params.A: "),
        (lambda: sleigh.scenario("fig-3.4.14", **{"params.A": -1.0}), "params.A: "),
        (lambda: sleigh.scenario("fig-3.4.14", alpha=float("nan")), "alpha: "),
        (lambda: sleigh.scenario("fig-3.4.14", bogus=1.0), "bogus: "),
        (lambda: sleigh.scenario("no-such-preset"), "preset: "),
        (lambda: sleigh.run({**sleigh.scenario("fig-3.4.14"), "t_end": -1.0}), "t_end: "),
        (lambda: sleigh.run(dict(sleigh.scenario("fig-3.4.14"), params={**sleigh.scenario("fig-3.4.14")["params"], "A": -1.0})), "params.A: "),
        (lambda: sleigh.run(dict(sleigh.scenario("fig-3.4.14"), params={**sleigh.scenario("fig-3.4.14")["params"], "eps": float("inf")})), "params.eps: "),
        (lambda: sleigh.run("fig-3.4.14", rtol=1.0), "rtol: "),
        (lambda: sleigh.sweep("fig-3.4.14", vary={"A": (-1.0, 1.0, 3)}), "vary: params.A: "),
        (lambda: sleigh.sweep("fig-3.4.14", vary={"alpha": (0.0, 1.0, 0)}), "vary: alpha: "),
        (lambda: sleigh.sweep("fig-3.4.14", vary={"alpha": (0.0, 1.0, 2)}, observe=["nope"]), "observe: "),
        (lambda: sleigh.sweep("fig-3.4.14", vary={"alpha": (0.0, 1.0, 2)}, threads=0), "threads: "),
        (lambda: sleigh.section("fig-3.4.14", surface="phase=x"), "surface: "),
        (lambda: sleigh.cycle("fig-3.4.14"), "mode"),
        (lambda: sleigh.steer("fig-4.2.1", t_max=-1.0), "t_max: "),
    ],
)
def test_errors_are_value_errors_naming_the_field(call, starts):
    with pytest.raises(sleigh.SleighError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith(starts), str(e.value)


# --- long calls ----------------------------------------------------------------


LONG = {"alpha": (-3.0, 3.0, 40), "a": (-1.0, 1.0, 40)}


def test_the_gil_is_released_during_a_sweep():
    """While one thread's sweep computes, another thread's sweep reports
    progress: its callbacks need the GIL, so they could not run if the first
    sweep held it. Deterministic in what it checks: cells of B finished while
    A was inside the core, between two of A's own callbacks."""
    a_inside = threading.Event()
    a_done = threading.Event()
    seen_during_a = []

    def a_progress(done, total):
        if done > 0:
            a_inside.set()

    def run_a():
        sleigh.sweep("fig-3.4.15", vary=LONG, observe=["net"], t_end=200.0, threads=1, progress=a_progress)
        a_done.set()

    ta = threading.Thread(target=run_a)
    ta.start()
    assert a_inside.wait(120)

    def b_progress(done, total):
        if not a_done.is_set():
            seen_during_a.append(done)

    sleigh.sweep("fig-3.4.15", vary={"alpha": (-3.0, 3.0, 40)}, observe=["net"], t_end=200.0, threads=1, progress=b_progress)
    finished_first = not a_done.is_set()
    ta.join()
    assert finished_first, "the second sweep waited for the first: the GIL was held"
    assert any(d > 0 for d in seen_during_a)


def test_keyboard_interrupt_stops_a_sweep():
    import _thread

    calls = []

    def progress(done, total):
        calls.append(done)
        if len(calls) == 1:
            _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        sleigh.sweep("fig-3.4.15", vary=LONG, observe=["net"], t_end=2000.0, threads=1, progress=progress)
    assert calls[-1] < 1600


def test_sigint_interrupts_a_sweep_in_a_process():
    code = (
        "import sys, sleigh\n"
        "def p(d, n):\n"
        "    if d > 0: print('started', flush=True)\n"
        "try:\n"
        f"    sleigh.sweep('fig-3.4.15', vary={LONG!r}, observe=['net'], t_end=2000.0, threads=1, progress=p)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "started"
    proc.send_signal(signal.SIGINT)
    rest = proc.stdout.read()
    proc.wait(60)
    assert "interrupted" in rest and "finished" not in rest


def test_progress_callback_counts_to_the_total():
    seen = []
    sleigh.sweep("fig-3.4.14", vary={"alpha": (0.0, 1.0, 9)}, observe=["x"], t_end=5.0, progress=lambda d, n: seen.append((d, n)))
    assert seen[-1] == (9, 9)
    assert all(n == 9 for _, n in seen) and [d for d, _ in seen] == sorted(d for d, _ in seen)


# --- packaging -----------------------------------------------------------------


def test_import_does_not_import_dask_and_help_shows_docs():
    out = subprocess.run(
        [sys.executable, "-c", "import sys, sleigh; print('dask' in sys.modules, 'distributed' in sys.modules)"],
        capture_output=True, text=True, check=True,
    )
    assert out.stdout.split() == ["False", "False"]
    for f in [sleigh.run, sleigh.sweep, sleigh.scenario, sleigh.section, sleigh.shape, sleigh.cycle, sleigh.steer]:
        assert f.__doc__ and "sleigh" in f.__doc__.lower() or "scenario" in f.__doc__
    pkg = pathlib.Path(sleigh.__file__).parent
    assert (pkg / "_core.pyi").exists() and (pkg / "py.typed").exists()


def test_to_pandas():
    df = sleigh.run("fig-3.4.14", samples=[0.0, 1.0]).to_pandas()
    assert list(df.columns)[:3] == ["t", "x", "y"] and len(df) == 2


# --- Dask and the notebook -------------------------------------------------------


def test_dask_on_a_local_cluster_equals_the_local_sweep():
    from distributed import Client, LocalCluster

    vary = {"alpha": (-2.0, 2.0, 7), "a": (-1.0, 1.0, 5)}
    local = sleigh.sweep("fig-3.4.15", vary=vary, observe=["net", "x"], t_end=50.0)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            remote = sleigh.dask.sweep("fig-3.4.15", vary=vary, observe=["net", "x"], t_end=50.0, client=client, chunk=4)
    assert remote.to_csv() == local.to_csv()
    assert np.array_equal(remote["net"], local["net"])


def test_the_example_notebook_runs(monkeypatch):
    # The kernel's own inline backend draws the figures (Agg would only save them).
    monkeypatch.delenv("MPLBACKEND", raising=False)
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(ROOT / "examples" / "explore.ipynb", as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) >= 3


def test_held_mass_circle_has_the_closed_form_radius():
    s = sleigh.scenario("fig-4.4.1", t_end=20.0)
    limit = sleigh.held_mass(s, t=20.0)
    r20 = sleigh.run(s).r[-1]
    closed = sleigh.sweep(s, vary={"r": (r20, r20, 1)}, observe=["R_limit"])["R_limit"][0]
    # The prediction runs ahead until the osculating circle moves less than 1e-5.
    assert abs(limit["circle"]["radius"] - closed) <= 1e-4 * abs(closed)
    with pytest.raises(sleigh.SleighError, match="^t: "):
        sleigh.held_mass(s, t=-1.0)


def test_the_notebook_is_explore_py():
    sys.path.insert(0, str(ROOT / "examples"))
    import nbformat
    from make_notebook import notebook

    on_disk = nbformat.read(ROOT / "examples" / "explore.ipynb", as_version=4)
    assert [c.source for c in on_disk.cells] == [c.source for c in notebook().cells]
