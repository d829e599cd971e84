"""The summary of an operating map: trimmed, infeasible by reason, failed."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

__all__ = ["MapSummary", "format_summary", "summarize"]


@dataclass(frozen=True)
class MapSummary:
    """Counts of a map's points by outcome.

    Attributes
    ----------
    total : int
        Grid points.
    trimmed : int
        Points whose trim converged.
    infeasible : dict of str to int
        Points whose trim did not converge, by reason (most frequent first).
    failed : dict of str to int
        Points whose trim raised an error, by message (not stored; retried on resume).
    computed : int
        Points trimmed by the run that built the map.
    from_store : int
        Points read back from the store instead.
    wall_seconds : float
        Wall time of the run [s].
    interior : int
        Envelope-refinement points inside the envelope, not trimmed
        (``build_map(refine_envelope=...)``).
    """

    total: int
    trimmed: int
    infeasible: dict = field(default_factory=dict)
    failed: dict = field(default_factory=dict)
    computed: int = 0
    from_store: int = 0
    wall_seconds: float = float("nan")
    interior: int = 0

    def as_dict(self) -> dict:
        """Return the summary as plain JSON-ready values."""
        return {"total": self.total, "trimmed": self.trimmed,
                "infeasible": sum(self.infeasible.values()),
                "infeasible_by_reason": dict(self.infeasible),
                "failed": sum(self.failed.values()), "failed_by_reason": dict(self.failed),
                "interior": self.interior, "computed": self.computed, "from_store": self.from_store,
                "wall_seconds": self.wall_seconds}


def summarize(ds) -> MapSummary:
    """Count a map's points by outcome.

    Parameters
    ----------
    ds : xarray.Dataset
        A map from :func:`~hyperascent.maps.runner.build_map` or
        :func:`~hyperascent.maps.netcdf.load_map`.

    Returns
    -------
    MapSummary
        The counts (``computed``, ``from_store`` and ``wall_seconds`` from the
        dataset's attributes).
    """
    status = np.asarray(ds["status"].values, dtype=str).ravel()
    reason = np.asarray(ds["reason"].values, dtype=str).ravel()

    def by_reason(kind: str) -> dict:
        return dict(Counter(reason[status == kind].tolist()).most_common())

    return MapSummary(
        total=int(status.size), trimmed=int(np.sum(status == "trimmed")),
        infeasible=by_reason("infeasible"), failed=by_reason("failed"),
        computed=int(ds.attrs.get("points_computed", 0)),
        from_store=int(ds.attrs.get("points_from_store", 0)),
        wall_seconds=float(ds.attrs.get("wall_seconds", float("nan"))),
        interior=int(np.sum(status == "interior")),
    )


def format_summary(summary: MapSummary) -> str:
    """Format a :class:`MapSummary` for people (a few lines)."""
    infeasible, failed = sum(summary.infeasible.values()), sum(summary.failed.values())
    interior = f", {summary.interior} interior (not trimmed)" if summary.interior else ""
    lines = [f"{summary.total} points: {summary.trimmed} trimmed, {infeasible} infeasible, "
             f"{failed} failed{interior} ({summary.computed} computed now, "
             f"{summary.from_store} from the store, {summary.wall_seconds:.1f} s)"]
    lines += [f"  infeasible {n:>6}  {reason}" for reason, n in summary.infeasible.items()]
    lines += [f"  failed     {n:>6}  {reason}" for reason, n in summary.failed.items()]
    return "\n".join(lines)
