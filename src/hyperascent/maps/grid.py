"""The grid of an operating map: dynamic pressure x fuel fraction x Mach x acceleration.

A :class:`MapGrid` holds four strictly increasing axes of exact float values
(SI: dynamic pressure [Pa], fuel fraction [-], Mach number [-], acceleration
[m/s^2]). The dimension order is fixed, ``DIMS = ("dynamic_pressure",
"fuel_fraction", "mach", "acceleration")``, and is the order of every array
the maps package builds. :func:`parse_axis` reads the command line's axis
specifications (``"start:stop:num"``, a number, or a comma-separated list).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from hyperascent.atmosphere import altitude_for_dynamic_pressure
from hyperascent.errors import InputError, require_in_range

__all__ = ["DIMS", "MAX_ENVELOPE_LEVELS", "MapGrid", "parse_axis", "refine_axis"]

#: The map's dimensions, in the order of every array (outermost first).
DIMS = ("dynamic_pressure", "fuel_fraction", "mach", "acceleration")

#: Allowed range of each axis: (low, high, low inclusive, unit, words).
_RANGES = {
    "dynamic_pressure": (0.0, None, False, "Pa"),
    "fuel_fraction": (0.0, 1.0, True, ""),
    "mach": (1.0, None, False, ""),
    "acceleration": (None, None, True, "m/s^2"),
}

#: Most values one ``start:stop:num`` axis specification may ask for.
MAX_AXIS_POINTS = 100_000

#: Significant digits kept by :func:`parse_axis` (so 0:1:11 gives 0.3, not 0.30000000000000004).
_DIGITS = 12


def _tidy(values) -> np.ndarray:
    """Round to 12 significant digits and turn -0.0 into 0.0 (exact, reproducible values)."""
    out = np.array([float(f"{float(v):.{_DIGITS}g}") for v in np.ravel(values)], dtype=float)
    return out + 0.0


#: Most bisection levels of :func:`refine_axis` (2^4 - 1 = 15 values inside each interval).
MAX_ENVELOPE_LEVELS = 4


def refine_axis(values, levels: int) -> tuple[tuple[float, ...], frozenset[float]]:
    """Insert 2^levels - 1 evenly spaced values inside each interval of an axis.

    The values a bisection of each interval ``levels`` times deep can reach,
    for :func:`~hyperascent.maps.build_map`'s ``refine_envelope``: the map's
    envelope along acceleration resolved to a step of (a_i+1 - a_i) / 2^levels.

    Parameters
    ----------
    values : sequence of float
        The axis, strictly increasing [its unit].
    levels : int
        Bisection levels [-], 0 to :data:`MAX_ENVELOPE_LEVELS`; 0 returns the axis.

    Returns
    -------
    tuple of float, frozenset of float
        The refined axis (rounded to 12 significant digits, like
        :func:`parse_axis`) and the values of it that were inserted.

    Raises
    ------
    InputError
        If ``levels`` is not an integer in 0 to :data:`MAX_ENVELOPE_LEVELS`.
    """
    if isinstance(levels, bool) or not isinstance(levels, (int, np.integer)) or not (
            0 <= levels <= MAX_ENVELOPE_LEVELS):
        raise InputError("refine_envelope", levels,
                         f"an integer from 0 to {MAX_ENVELOPE_LEVELS} (bisection levels)")
    axis = np.asarray(values, dtype=float).ravel()
    parts = [axis[:1]]
    for low, high in itertools.pairwise(axis):
        parts.append(np.linspace(low, high, 2**levels + 1)[1:])
    refined = _tidy(np.concatenate(parts))
    inserted = frozenset(float(v) for v in refined) - {float(v) for v in _tidy(axis)}
    return tuple(float(v) for v in refined), inserted


def parse_axis(name: str, text: str, scale: float = 1.0) -> np.ndarray:
    """Parse one axis specification of the command line.

    Parameters
    ----------
    name : str
        The option being parsed (``"--mach"``), used in error messages.
    text : str
        ``"start:stop:num"`` (``num`` evenly spaced values from ``start`` to
        ``stop``, both included, as :func:`numpy.linspace`), a single number
        (``"8"``) or a comma-separated list (``"7,8,9.5"``).
    scale : float, optional
        Factor applied to every value (1e3 for ``--q-kpa``: kPa to Pa).

    Returns
    -------
    numpy.ndarray
        The values times ``scale``, rounded to 12 significant digits so that
        decimal specifications give the decimal values (``0:1:11`` gives 0.3
        exactly as Python writes it); -0.0 becomes 0.0.

    Raises
    ------
    InputError
        If the text is not one of the forms above, ``num`` is not an integer
        in [1, 100000], ``start:stop:1`` has ``start != stop``, or a value is not finite.
        The message names ``name`` and the text.

    Examples
    --------
    >>> parse_axis("--mach", "7:13:13")[:3].tolist()
    [7.0, 7.5, 8.0]
    >>> parse_axis("--q-kpa", "50,100", scale=1e3).tolist()
    [50000.0, 100000.0]
    """
    forms = "start:stop:num (num an integer >= 1), a number, or a comma-separated list"
    if not isinstance(text, str) or not text.strip():
        raise InputError(name, text, forms)
    spec = text.strip()
    try:
        if ":" in spec:
            parts = spec.split(":")
            if len(parts) != 3:
                raise ValueError(spec)
            start, stop = float(parts[0]), float(parts[1])
            num = int(parts[2])
            if num < 1 or (num == 1 and start != stop) or num > MAX_AXIS_POINTS:
                raise InputError(name, text, f"start:stop:num with 2 <= num <= "
                                 f"{MAX_AXIS_POINTS}, or start:start:1")
            values = np.linspace(start, stop, num)
        else:
            values = np.array([float(part) for part in spec.split(",")])
    except (TypeError, ValueError) as error:
        if isinstance(error, InputError):
            raise
        raise InputError(name, text, forms) from None
    values = values * float(scale)
    if not np.all(np.isfinite(values)):
        raise InputError(name, text, f"finite values: {forms}")
    return _tidy(values)


def _axis(name: str, values) -> tuple[float, ...]:
    """Validate one axis: a non-empty, finite, strictly increasing 1-D sequence in range."""
    low, high, low_inclusive, unit = _RANGES[name]
    if isinstance(values, str):
        raise InputError(name, values, "a number or a 1-D sequence of numbers (not a string)")
    array = np.atleast_1d(require_in_range(name, values, unit=unit))
    if array.ndim != 1 or array.size == 0:
        raise InputError(name, values, "a non-empty 1-D sequence of numbers")
    array = require_in_range(name, _tidy(array), low, high, low_inclusive=low_inclusive,
                             unit=unit)
    steps = np.diff(array)
    if np.any(steps <= 0.0):
        i = int(np.argmax(steps <= 0.0))
        raise InputError(name, float(array[i + 1]),
                         f"strictly increasing values (it follows {float(array[i]):.10g})")
    return tuple(float(v) for v in array)


@dataclass(frozen=True)
class MapGrid:
    """The four axes of an operating map, validated.

    Attributes
    ----------
    dynamic_pressure : tuple of float
        q [Pa], > 0.
    fuel_fraction : tuple of float
        Fuel on board over the maximum fuel load [-], in [0, 1].
    mach : tuple of float
        Flight Mach number [-], > 1.
    acceleration : tuple of float
        Target dV/dt [m/s^2], finite.

    Notes
    -----
    Each axis is strictly increasing. Values are rounded to 12 significant
    digits (-0.0 becomes 0.0), as :func:`parse_axis` does, so the Python API
    and the command line name the same grid points (``numpy.linspace(0, 1,
    11)`` and ``0:1:11`` both give 0.3) and share a store. Every (q, M) pair must have an altitude
    in the US 1976 range [-5000, 86000] m (q = gamma p M^2 / 2, gamma = 1.4).
    Use :meth:`from_axes` to build one from scalars or sequences.
    """

    dynamic_pressure: tuple[float, ...]
    fuel_fraction: tuple[float, ...]
    mach: tuple[float, ...]
    acceleration: tuple[float, ...]

    def __post_init__(self) -> None:
        for name in DIMS:
            object.__setattr__(self, name, _axis(name, getattr(self, name)))
        q = np.asarray(self.dynamic_pressure)[:, None]
        m = np.asarray(self.mach)[None, :]
        altitude_for_dynamic_pressure(q, m)  # raises InputError naming dynamic_pressure and mach

    @classmethod
    def from_axes(cls, *, mach, acceleration, fuel_fraction, dynamic_pressure) -> MapGrid:
        """Build a grid from four axes, each a number or a 1-D sequence.

        Parameters
        ----------
        mach : float or sequence of float
            Mach numbers [-], > 1.
        acceleration : float or sequence of float
            Accelerations [m/s^2].
        fuel_fraction : float or sequence of float
            Fuel fractions [-], in [0, 1].
        dynamic_pressure : float or sequence of float
            Dynamic pressures [Pa], > 0.

        Returns
        -------
        MapGrid
            The validated grid.

        Raises
        ------
        InputError
            If an axis is empty, not finite, out of range or not strictly
            increasing; the message names the axis, the value and the range.
        """
        return cls(dynamic_pressure=dynamic_pressure, fuel_fraction=fuel_fraction,
                   mach=mach, acceleration=acceleration)

    @property
    def axes(self) -> dict[str, tuple[float, ...]]:
        """The axes by name, in :data:`DIMS` order."""
        return {name: getattr(self, name) for name in DIMS}

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values of each axis, in :data:`DIMS` order."""
        return tuple(len(getattr(self, name)) for name in DIMS)

    @property
    def size(self) -> int:
        """Number of grid points."""
        return math.prod(self.shape)

    def altitude(self) -> np.ndarray:
        """Return the altitude of each (q, M) pair [m], shape (len(q), len(M)) (US 1976)."""
        q = np.asarray(self.dynamic_pressure)[:, None]
        m = np.asarray(self.mach)[None, :]
        return np.asarray(altitude_for_dynamic_pressure(q, m), dtype=float)

    def points(self) -> Iterator[tuple[float, float, float, float]]:
        """Iterate over the grid points (q, fuel fraction, M, a) in C order of :data:`DIMS`."""
        return itertools.product(*(getattr(self, name) for name in DIMS))

    def index(self, point: tuple[float, float, float, float]) -> tuple[int, int, int, int]:
        """Return the array index of a grid point (exact values) in :data:`DIMS` order."""
        return tuple(getattr(self, name).index(value)
                     for name, value in zip(DIMS, point, strict=True))

    def lines(self, along: str = "acceleration") -> list[list[tuple[float, float, float, float]]]:
        """Split the grid into lines along one axis, each in increasing order of that axis.

        Parameters
        ----------
        along : str
            The axis the lines follow: one of :data:`DIMS`.

        Returns
        -------
        list of list of tuple
            One list of points (q, fuel fraction, M, a) per combination of the
            other three axes, in C order of those axes.

        Raises
        ------
        InputError
            If ``along`` is not one of :data:`DIMS`.
        """
        if along not in DIMS:
            raise InputError("line", along, f"one of {', '.join(DIMS)}")
        k = DIMS.index(along)
        others = [getattr(self, name) for name in DIMS if name != along]
        lines = []
        for fixed in itertools.product(*others):
            line = []
            for value in getattr(self, along):
                point = list(fixed)
                point.insert(k, value)
                line.append(tuple(point))
            lines.append(line)
        return lines
