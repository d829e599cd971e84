"""The |γ| bound of a free-altitude path on every segment at both of its ends (Eq. 10).

Segment i joins nodes i−1 and i; its slope is σ_i = (h_i − h_i−1)/(V_i − V_i−1)
and sin γ = a σ_i / V at each of its ends (Eq. 10 with the node's a and V). The
rows V_e sin γ_max ∓ a_e σ_i >= 0 for e = i−1, i bound |γ| there. They imply the
bound on the node γ a Trajectory reports (:func:`numpy.gradient`'s slope, inside
a positive-weighted mean of the node's two segments' slopes, at an end that
end's segment's); a bound on the node slope alone lets every other segment be
steeper, a zigzag the centred difference does not see.
"""

from __future__ import annotations

import numpy as np

from hyperascent.trajectory._optimize_path import Path

__all__ = ["climb_jacobian", "climb_rows", "segment_climb_violated"]


def climb_rows(speed, altitude, a, sine: float) -> list[np.ndarray]:
    """|γ| <= γ_max on every segment at both of its ends, Eq. (10), as rows >= 0.

    σ_i = (h_i − h_i−1) / (V_i − V_i−1) is segment i's slope; the rows are
    V_e sin γ_max ∓ a_e σ_i at its start e = i−1 and at its end e = i, each (n − 1,).
    They imply the bound on :func:`numpy.gradient`'s node slope (inside a
    positive-weighted mean of two segments' slopes; at an end that end's segment's).
    """
    slope = np.diff(altitude) / np.diff(speed)
    start, end = a[:-1] * slope, a[1:] * slope
    return [speed[:-1] * sine - start, speed[:-1] * sine + start,
            speed[1:] * sine - end, speed[1:] * sine + end]


def climb_jacobian(path: Path, a, speed_slope, height_slope, sine: float
                    ) -> list[np.ndarray]:
    """∂(rows of :func:`climb_rows`)/∂(a, q), each (n − 1, 2n) [q columns per Pa]."""
    n = a.size
    step, rise = np.diff(path.speed), np.diff(path.altitude)
    slope = rise / step
    # ∂σ_i/∂q_i−1 and ∂σ_i/∂q_i from dh/dq and dV/dq of the segment's two nodes
    by_start = (-height_slope[:-1] * step + rise * speed_slope[:-1]) / step**2
    by_end = (height_slope[1:] * step - rise * speed_slope[1:]) / step**2
    segments = np.arange(n - 1)
    blocks = []
    for node in (segments, segments + 1):  # the rows at each segment's start, then end
        for sign in (-1.0, 1.0):
            block = np.zeros((n - 1, 2 * n))
            block[segments, node] = sign * slope
            block[segments, n + node] += speed_slope[node] * sine
            block[segments, n + segments] += sign * a[node] * by_start
            block[segments, n + segments + 1] += sign * a[node] * by_end
            blocks.append(block)
    return blocks


def segment_climb_violated(path: Path, a, sine: float) -> bool:
    """Whether |γ| exceeds γ_max (``sine`` = sin γ_max) at either end of some segment."""
    return bool(min(np.min(row) for row in climb_rows(path.speed, path.altitude, a, sine))
                < -1e-6 * sine * float(np.max(path.speed)))
