"""The Chaplygin sleigh's simulation core, for notebooks and scripts.

The same contract as the ``sleigh`` command line: a scenario is the JSON the CLI
reads (here a dict), and every result has the CLI's numbers to the last bit::

    import sleigh
    s = sleigh.scenario("fig-3.4.14", alpha=0.3)
    tr = sleigh.run(s)               # tr.x, tr["theta"], tr.columns, tr.to_csv()
    m = sleigh.sweep(s, vary={"alpha": (-3.14, 3.14, 64)}, observe=["net"])

A scenario argument may be a dict, JSON text or a preset's name. Bad input
raises :class:`SleighError` (a ``ValueError``) whose message starts with the
field's full path, e.g. ``params.A: must be in ...``. Long calls release the
GIL and stop on Ctrl-C. ``sleigh.dask.sweep`` runs a sweep on a Dask cluster
(``import sleigh`` itself does not import dask).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Optional, Union

from . import _core
from ._core import IntegrationError, SleighError
from ._table import Table, Trajectory

__all__ = [
    "IntegrationError",
    "SleighError",
    "Table",
    "Trajectory",
    "cycle",
    "held_mass",
    "presets",
    "run",
    "scenario",
    "section",
    "shape",
    "steer",
    "sweep",
]

ScenarioLike = Union[Mapping[str, Any], str]
Progress = Union[None, bool, Callable[[int, int], Any]]


def presets() -> list[tuple[str, str]]:
    """The presets as (name, title) pairs, in ``sleigh presets``'s order."""
    return [tuple(p) for p in _core.presets()]


def _finite(value: Any, path: str) -> None:
    """Raises SleighError naming the first NaN or infinity in `value`."""
    if isinstance(value, float) and not math.isfinite(value):
        raise SleighError(f"{path}: must be a finite number, got {value}")
    if isinstance(value, Mapping):
        for k, v in value.items():
            _finite(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _finite(v, f"{path}[{i}]")


def _json(s: ScenarioLike, default: str = "run") -> str:
    """The scenario as JSON text: a dict, JSON text, a preset's name or None."""
    if s is None:
        return _core.preset(_core.default_preset(default))
    if isinstance(s, str):
        return s if s.lstrip().startswith("{") else _core.preset(s)
    if isinstance(s, Mapping):
        _finite(s, "")
        # repr-exact floats: json writes the shortest text that reads back as
        # the same double, and the core parses it with float_roundtrip.
        return json.dumps(s, allow_nan=False)
    raise SleighError(f"scenario: expected a dict, JSON text or a preset name, got {type(s).__name__}")


def _has_path(d: Any, path: str) -> bool:
    for k in path.split("."):
        if not (isinstance(d, dict) and k in d):
            return False
        d = d[k]
    return True


def _set_path(d: dict, path: str, value: Any) -> None:
    keys = path.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
        if not isinstance(d, dict):
            raise SleighError(f"{path}: {k} is not an object")
    d[keys[-1]] = value


def scenario(preset: Optional[str] = None, **values: Any) -> dict:
    """A scenario as a dict, in the JSON the CLI reads.

    Starts from `preset` (default: the CLI's default preset) and sets each of
    `values`: a number by its bare key or its path (``alpha=0.3``,
    ``**{"mode.driven.wn": 4}``), anything else (``samples=[0, 10]``,
    ``rotor_drive={"rate": {...}}``) at its path. The result is checked as the
    CLI checks a file; bad values raise SleighError naming the field.
    """
    text = _json(preset)
    for key, value in values.items():
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if isinstance(value, float) and not math.isfinite(value):
                raise SleighError(f"{key}: must be a finite number, got {value}")
            try:
                text = _core.set_number(text, key, float(value))
                continue
            except SleighError as e:
                # t_start, t_end and other numbers outside the parameter tables
                # are set at their path, where the scenario has one.
                if not (str(e).startswith(f"{key}: not a scenario number") and _has_path(json.loads(text), key)):
                    raise
        d = json.loads(text)
        _finite(value, key)
        _set_path(d, key, value)
        text = json.dumps(d, allow_nan=False)
    # Checked once every value is in: one may only make sense with the next.
    return json.loads(_core.check(text))


def _with_samples(text: str, samples: Any) -> str:
    if samples is None:
        return text
    d = json.loads(text)
    if hasattr(samples, "tolist"):  # a NumPy array of times
        samples = [float(v) for v in samples.tolist()]
    elif isinstance(samples, tuple):
        samples = list(samples)
    _finite(samples, "samples")
    d["samples"] = samples
    return json.dumps(d, allow_nan=False)


def run(
    scenario: ScenarioLike = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    samples: Any = None,
) -> Trajectory:
    """Integrates a scenario, as ``sleigh run``: a :class:`Trajectory`.

    `samples` replaces the scenario's sample times: a list of times or
    ``{"from": .., "to": .., "every": ..}``. `rtol` and `atol` default to the
    CLI's 1e-10 and 1e-12. Columns: t, x, y, theta, r, r_dot, omega, u, p1, p2,
    energy, then r_target, F (driven), psi, psi_dot, tau (a rotor), work,
    dissipated, as the CLI writes them.
    """
    return Trajectory(_core.run(_with_samples(_json(scenario), samples), rtol, atol))


def _progress(progress: Progress, what: str) -> Optional[Callable[[int, int], Any]]:
    """A callback for `progress`: a callable as given, True for a tqdm bar."""
    if progress is None or progress is False:
        return None
    if callable(progress):
        return progress
    try:
        from tqdm.auto import tqdm
    except ImportError as e:
        raise ImportError("progress=True needs tqdm: pip install tqdm (or pass a callback(done, total))") from e
    bar = {}

    def update(done: int, total: int) -> None:
        if "bar" not in bar:
            bar["bar"] = tqdm(total=total, desc=what, unit="cell")
        b = bar["bar"]
        b.update(done - b.n)
        if done >= total:
            b.close()

    return update


def _vary(vary: Mapping[str, Sequence[float]]) -> list[str]:
    """`vary` as the CLI's NAME=FROM:TO:N, the numbers as exact text."""
    if not isinstance(vary, Mapping):
        raise SleighError("vary: expected a dict {key: (from, to, n)}")
    out = []
    for key, spec in vary.items():
        try:
            lo, hi, n = spec
        except (TypeError, ValueError):
            raise SleighError(f"vary: {key}: expected (from, to, n), got {spec!r}") from None
        if isinstance(n, float) and n.is_integer():
            n = int(n)
        if not isinstance(n, int) or isinstance(n, bool):
            raise SleighError(f"vary: {key}: n must be a whole number >= 1, got {n!r}")
        out.append(f"{key}={float(lo)!r}:{float(hi)!r}:{n}")
    return out


def _observe(observe: Union[None, str, Sequence[str]]) -> Optional[str]:
    if observe is None or isinstance(observe, str):
        return observe
    return ",".join(observe)


def sweep(
    scenario: ScenarioLike = None,
    vary: Mapping[str, Sequence[float]] = None,
    observe: Union[None, str, Sequence[str]] = None,
    t_end: Optional[float] = None,
    threads: Optional[int] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    progress: Progress = None,
) -> Table:
    """Runs a grid of scenarios, as ``sleigh sweep``: one row per cell.

    `vary` maps keys (bare or paths) to ``(from, to, n)``: n values from `from`
    to `to` inclusive, computed by the core. Cells come row-major, the last key
    fastest. Columns: the varied keys by their full path (``params.alpha``),
    the observables (default: the run's columns at T; or e.g. ``["net",
    "ftle", "mean_u"]``), then ``error``. `threads` defaults to every core.
    `progress` is a callback ``(done, total)`` or True for a tqdm bar.
    """
    if vary is None:
        raise SleighError("vary: give at least one key, e.g. vary={'alpha': (-3.14, 3.14, 64)}")
    text = _core.sweep(
        _json(scenario),
        _vary(vary),
        _observe(observe),
        t_end,
        rtol,
        atol,
        threads,
        progress=_progress(progress, "sweep"),
    )
    return Table(text)


def section(
    scenario: ScenarioLike = None,
    surface: str = "r=0",
    direction: str = "up",
    count: int = 100,
    t_end: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> Trajectory:
    """A Poincaré section, as ``sleigh section``: the states where the run
    crosses ``NAME=VALUE`` (`direction` up, down or both), or once a gait
    period with ``surface="phase=PHI"``; in the run's columns."""
    return Trajectory(_core.section(_json(scenario), surface, direction, count, t_end, rtol, atol))


def shape(scenario: ScenarioLike = None) -> dict:
    """The body's numbers (area, centroid, M, I_C, F, ...), as ``sleigh shape``."""
    return json.loads(_core.shape(_json(scenario)))


def cycle(
    scenario: ScenarioLike = None,
    transient: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> dict:
    """The periodic steady state of a gait-driven sleigh, as ``sleigh cycle``:
    period, mean_u, mean_omega, radius, the state at phase 0, the Floquet
    multipliers, stable, residual. Defaults: the rotor sleigh; 20 periods of
    transient; rtol 1e-12, atol 1e-14."""
    return json.loads(_core.cycle(_json(scenario, "cycle"), transient, rtol, atol))


def held_mass(
    scenario: ScenarioLike = None,
    t: float = 0.0,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> Optional[dict]:
    """The held-mass circle the app draws: run the scenario to `t`, hold the
    mass at its r from then on, and see where the sleigh settles.

    ``{"circle": {"center": [x, y], "radius": R}}`` (R signed: positive turns
    counter-clockwise), ``{"line": {"point": [x, y], "direction": [dx, dy]}}``,
    or None when it is at rest or has not settled within 600 time units.
    """
    return json.loads(_core.held_mass(_json(scenario), t, rtol, atol))


def steer(
    scenario: ScenarioLike = None,
    goals: Optional[Sequence[Sequence[float]]] = None,
    route: bool = False,
    random: int = 8,
    seed: int = 1,
    capture: float = 0.5,
    t_max: float = 600.0,
    r_min: Optional[float] = None,
    r_max: Optional[float] = None,
    rate: Optional[float] = None,
    max_work: Optional[float] = None,
    planner: str = "pump",
    progress: Progress = None,
) -> dict:
    """Steers the sleigh to goals by the internal mass alone, as ``sleigh steer``.

    A swimmer (a gait on the mass or the rotor) is steered by its gait's
    mean. `r_min`, `r_max` and `rate` bound the level the controller sets;
    left out, they are the CLI's defaults for the scenario (the mass's -3, 3
    and 1/s; a rotor gait's mean +- 10 amplitudes at 2 amplitudes/s).

    Each goal from the start again (or, with ``route=True``, `goals` as
    waypoints of one run); without `goals`, `random` seeded goals. Returns
    ``{"goals": [...], "success", "total", "median_time", "plan_ms"}``, each
    goal with its time (``reached``, None if missed), closest approach,
    re-plans and work.
    """
    g = None if goals is None else [(float(x), float(y)) for x, y in goals]
    text = _core.steer(
        _json(scenario, "steer"),
        g,
        route,
        random,
        seed,
        capture,
        t_max,
        r_min,
        r_max,
        rate,
        max_work,
        planner,
        _progress(progress, "steer"),
    )
    return json.loads(text)


def __getattr__(name: str) -> Any:
    # `sleigh.dask` on first use, so `import sleigh` does not import dask.
    if name == "dask":
        import importlib

        return importlib.import_module(".dask", __name__)
    raise AttributeError(f"module 'sleigh' has no attribute {name!r}")
