"""Columns of a CSV the core wrote: NumPy arrays by name, and the exact text."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from . import _core


class Table(Mapping):
    """A table of columns, in the CLI's order: ``t["x"]`` is a NumPy array.

    ``.columns`` lists the names, ``.to_csv()`` gives the CLI's bytes and
    ``.to_pandas()`` a DataFrame (pandas must be installed). A sweep's ``error``
    column is an array of strings (empty where the cell ran).
    """

    def __init__(self, csv: str):
        names, cols = _core.table(csv)
        self._csv = csv
        self._names = list(names)
        self._cols = {}
        for name, col in zip(names, cols):
            self._cols[name] = np.array(col, dtype=str) if isinstance(col, list) else col

    @property
    def columns(self) -> list[str]:
        """The column names, in the CLI's order."""
        return list(self._names)

    @property
    def rows(self) -> int:
        """How many rows."""
        return len(self._cols[self._names[0]]) if self._names else 0

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._cols[name]
        except KeyError:
            raise KeyError(f"{name!r}: not a column; the columns are {', '.join(self._names)}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __getattr__(self, name: str) -> Any:
        cols = self.__dict__.get("_cols", {})
        if name in cols:
            return cols[name]
        raise AttributeError(f"{type(self).__name__!s} has no column or attribute {name!r}")

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | {n for n in self._names if n.isidentifier()})

    def to_csv(self) -> str:
        """The CLI's CSV, byte for byte."""
        return self._csv

    def to_pandas(self):
        """The columns as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({name: self._cols[name] for name in self._names})

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.rows} rows: {', '.join(self._names)})"


class Trajectory(Table):
    """A run's samples (``sleigh run``'s CSV): ``tr.t``, ``tr["x"]``, ..."""
