"""Fixtures shared by the map tests: the MAX-1A preset and the toy trim's call log."""

from __future__ import annotations

import pytest

import hyperascent as ha


@pytest.fixture(scope="module")
def vehicle():
    return ha.Vehicle.from_preset("max1a")


@pytest.fixture
def calls(tmp_path, monkeypatch):
    """The toy's call log (one line per trim, across processes)."""
    path = tmp_path / "calls.log"
    monkeypatch.setenv("MAP_TOY_CALLS", str(path))

    def read():
        if not path.exists():
            return []
        rows = []
        for line in path.read_text().splitlines():
            point, start = line.split(" | ")
            rows.append((tuple(float(x) for x in point.split()),
                         None if start == "none" else tuple(float(x) for x in start.split())))
        path.unlink()
        return rows

    return read
