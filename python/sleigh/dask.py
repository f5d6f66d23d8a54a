"""Sweeps on a Dask cluster: the grid in chunks of cells, the same table.

    import sleigh.dask
    from distributed import Client
    table = sleigh.dask.sweep("fig-3.4.15", vary={"alpha": (-3.14, 3.14, 256)},
                              observe=["net"], client=Client("tcp://scheduler:8786"))

Each chunk is a range of rows that one worker runs on one thread; the chunks
are joined in row order, so the table (and ``to_csv()``) is the local sweep's,
bit for bit. The workers need this package installed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Optional, Union

from . import _core, _json, _observe, _vary
from ._table import Table


def _rows(job: tuple) -> str:
    """One chunk's CSV lines (runs on a worker)."""
    text, vary, observe, t_end, rtol, atol, start, end = job
    return _core.sweep(text, vary, observe, t_end, rtol, atol, 1, start, end, header=False)


def sweep(
    scenario: Any = None,
    vary: Mapping[str, Sequence[float]] = None,
    observe: Union[None, str, Sequence[str]] = None,
    t_end: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    client: Any = None,
    chunk: int = 64,
) -> Table:
    """:func:`sleigh.sweep` on a Dask cluster, in chunks of `chunk` cells.

    `client` is a ``distributed.Client``; without one a LocalCluster is
    started for the call (and closed after it).
    """
    from distributed import Client, LocalCluster

    if vary is None:
        raise _core.SleighError("vary: give at least one key, e.g. vary={'alpha': (-3.14, 3.14, 64)}")
    if not isinstance(chunk, int) or chunk < 1:
        raise _core.SleighError(f"chunk: must be a whole number >= 1, got {chunk!r}")
    text, v, obs = _json(scenario), _vary(vary), _observe(observe)
    n, header = _core.sweep_len(text, v, obs, t_end, rtol, atol)
    jobs = [(text, v, obs, t_end, rtol, atol, s, min(s + chunk, n)) for s in range(0, n, chunk)]
    own = client is None
    cluster = None
    if own:
        cluster = LocalCluster(processes=True, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        parts = client.gather(client.map(_rows, jobs, pure=False))
    finally:
        if own:
            client.close()
            cluster.close()
    return Table(header + "\n" + "".join(parts))
