r"""The mass ratio ν of a schedule's own turns, and its derivatives in a.

A schedule a_1..a_n on fixed nodes (V_i, h_i) flies sin γ_i = a_i k_i at the
nodes (Eq. 10: at constant q k = (dh/dV)_q / V, on a free path that plus the
chord difference of :func:`free_path_slope`) and sin Γ_j = ā_j σ_j / V̄_j on the
segments (σ_j the segment's chord of h, ā_j and V̄_j its nodes' means,
:func:`segment_angles`). It turns at the rate γ̇_i = a_i (dγ/dV)_i with

    (dγ/dV)_i = (Γ_i − Γ_i−1) / (½ (V_i+1 − V_i−1)),   ends: (Γ_1 − γ_1) / (½ ΔV_1)
    and (γ_n − Γ_n−1) / (½ ΔV_n−1)

(:func:`turn_stencil`), which at constant q is Eq. (12) with the schedule's own
da/dV. The stencil is consistent with Eq. (15)'s trapezoid: with node weights
½ (V_i+1 − V_i−1) (½ ΔV at the ends) the nodes' dγ/dV sum to γ_n − γ_1 exactly,
a Stieltjes sum of ∫ w dγ, so no schedule turns for free inside. It is compact: an
odd–even zigzag of the altitudes bends every segment against the next and is seen
at every node (a zigzag of a alone is not: the segments' mean a holds still, and
only the node's γ̇ = a_i dγ/dV follows a_i). Its two predecessors were not: session 23's centred
chord of the node angles, (γ_i+1 − γ_i−1) / (V_i+1 − V_i−1), is blind to that mode
inside, and on free paths the (a, q) optimiser zigzagged q between 76 and 93 kPa
on MAX-1B's map (11 nodes, ends free) with turns it did not pay for; the
second-order one-sided formula of :func:`numpy.gradient` before it weights an end
node's two neighbours 4 : −1, which a direct optimiser used to push its ends over
(the lesson of the free-altitude κ, :mod:`~hyperascent.trajectory._free_gravity`).

A map's trim flies Eq. (12) at constant a: γ̇_q(a) cos γ_q = a² l,
l = (h'' − h'/V) / V (:func:`hyperascent.flight.constant_q.flight_path_rate`). The
node's normal balance is the map's at the mass ratio ν_i
(:mod:`~hyperascent.trajectory._free_normal`):

    ν_i Q_i(κ_i a_i / ν_i) = P_i(a),
    P_i = V_i γ̇_i + n_0,i(γ_i),    Q_i(x) = V_i l_i x² / cos γ_q(x) + n_0,i(γ_q(x)),

with the free-fall normal of flight due east on the equator, which is exactly
n_0,i(γ) = A_i cos γ + B_i (gravity and the centrifugal terms scale with cos γ,
the Coriolis term 2 ω V does not; A_i and B_i from
:func:`~hyperascent.trajectory._free_normal.free_fall_parts`). ν_i is the
fixed point ν ← P_i / Q_i(κ_i a_i / ν), and by the implicit-function theorem

    ∂ν_i/∂a_j = (∂P_i/∂a_j − δ_ij κ_i Q_i'(x)) / (Q_i(x) − x Q_i'(x)),   x = κ_i a_i / ν_i,
    ∂P_i/∂a_j = V_i (δ_ij (dγ/dV)_i + a_i ∂(dγ/dV)_i/∂a_j) − δ_ij A_i sin γ_i γ_i',
    γ_j' = k_j / cos γ_j,   ∂Γ_j/∂a_j = ∂Γ_j/∂a_j+1 = ½ σ_j / (V̄_j cos Γ_j),
    Q_i'(x) = V_i l_i (2 x / c + x³ k_i² / c³) − A_i x k_i² / c,   c = cos γ_q(x),

κ the tangential factor (1 at constant q, :func:`tangential_factor`). ν_i depends on
a_i−1, a_i, a_i+1 (a_1, a_2 and a_n−1, a_n at the ends): its Jacobian is tridiagonal.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_gravity import gravity, level_slope, node_slope
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_path import Path

__all__ = ["PathTurns", "free_path_slope", "path_turn_rate", "segment_angles",
           "tangential_factor", "turn_stencil"]


def segment_angles(speed, altitude, acceleration) -> tuple[np.ndarray, np.ndarray]:
    """(Γ_j [rad], ∂Γ_j/∂a_j = ∂Γ_j/∂a_j+1 [s^2/m]) of the segments between the nodes.

    sin Γ_j = ā_j σ_j / V̄_j (Eq. 10 on the segment): σ_j = (h_j+1 − h_j) / (V_j+1 − V_j)
    the segment's chord, ā_j and V̄_j its nodes' means.

    Parameters
    ----------
    speed, altitude, acceleration : array_like
        The nodes' V [m/s], h [m] and a [m/s^2], shape (n,), n >= 2.

    Raises
    ------
    InputError
        If |sin Γ| >= 1 on a segment.
    """
    v, h, a = (np.asarray(x, dtype=float) for x in (speed, altitude, acceleration))
    chord = np.diff(h) / np.diff(v)
    mid_speed = 0.5 * (v[1:] + v[:-1])
    sine = 0.5 * (a[1:] + a[:-1]) * chord / mid_speed
    if np.any(np.abs(sine) >= 1.0):
        raise InputError("acceleration", float(np.max(np.abs(a))),
                         "|a (dh/dV) / V| < 1 on every segment (sin γ of Eq. 10)")
    angle = np.arcsin(sine)
    return angle, 0.5 * chord / (mid_speed * np.cos(angle))


def turn_stencil(speed) -> tuple[np.ndarray, np.ndarray]:
    """(S [s/m], E [s/m]) with dγ/dV at the nodes = S Γ + E γ (module docstring).

    Node i's rate is the difference of its two segments' angles over its trapezoid
    weight ½ (V_i+1 − V_i−1); at the ends the segment's angle less the node's own over
    ½ ΔV. Shapes (n, n − 1) and (n, n) (E nonzero at the two ends only).
    """
    v = np.asarray(speed, dtype=float)
    n = v.size
    width = np.empty(n)
    width[1:-1] = 0.5 * (v[2:] - v[:-2])
    width[0], width[-1] = 0.5 * (v[1] - v[0]), 0.5 * (v[-1] - v[-2])
    segments, nodes = np.zeros((n, n - 1)), np.zeros((n, n))
    segments[np.arange(n - 1), np.arange(n - 1)] += 1.0
    segments[np.arange(1, n), np.arange(n - 1)] -= 1.0
    nodes[0, 0], nodes[-1, -1] = -1.0, 1.0
    return segments / width[:, None], nodes / width[:, None]


def path_turn_rate(speed, altitude, acceleration, path_angle) -> np.ndarray:
    """dγ/dV at the nodes of a path [rad s/m]: :func:`turn_stencil` of its segments.

    Parameters
    ----------
    speed, altitude, acceleration : array_like
        The nodes' V [m/s], h [m] and a [m/s^2], shape (n,), n >= 2.
    path_angle : array_like
        The nodes' γ [rad] (used at the two ends).

    Returns
    -------
    numpy.ndarray
        γ̇ / a at each node; γ̇ = a dγ/dV.
    """
    segments, nodes = turn_stencil(speed)
    return segments @ segment_angles(speed, altitude, acceleration)[0] \
        + nodes @ np.asarray(path_angle, dtype=float)


class PathTurns:
    """ν(a) and ∂ν/∂a of schedules on fixed nodes (module docstring).

    Node i flies sin γ_i = a_i k_i with the path's slope k_i and is priced at the
    map's trim at a'_i = κ_i a_i / ν_i on its own constant-q climb (``climb``):
    ν_i Q_i(κ_i a_i / ν_i) = P_i(a), and by the implicit-function theorem

        ∂ν_i/∂a_j = (∂P_i/∂a_j − δ_ij κ_i Q_i'(x)) / (Q_i(x) − x Q_i'(x)),   x = κ_i a_i / ν_i.

    At constant q, k is the climb's own and κ = 1 (:meth:`on_path`).

    Parameters
    ----------
    climb : MapTurn
        Each node's constant-q climb at its own q (the map's trims there).
    path_slope : array_like
        k_i = (dh/dV)_i / V_i of the path [s^2/m].
    factor : array_like or float
        κ_i, the tangential factor (:mod:`~hyperascent.trajectory._free_gravity`) [-].
    tolerance : float
        Convergence of ν's fixed point [-].
    max_sweeps : int
        Sweeps of the fixed point before it is refused.
    """

    def __init__(self, climb: MapTurn, path_slope, factor, altitude,
                 tolerance: float = 1e-13, max_sweeps: int = 60):
        self.climb = climb
        self.speed = climb.speed
        self.altitude = np.asarray(altitude, dtype=float)
        self.slope = np.asarray(path_slope, dtype=float)
        self.factor = np.broadcast_to(np.asarray(factor, dtype=float), self.speed.shape)
        self.segments, self.nodes = turn_stencil(self.speed)
        self.tolerance, self.max_sweeps = tolerance, max_sweeps

    @classmethod
    def on_path(cls, path: Path, **options) -> PathTurns:
        """Return the turns of a :class:`Path`'s nodes.

        At constant q (no ``acceleration_factor``) the path's slope is the climb's,
        k = (dh/dV)_q / V. On a free-altitude path it is that plus the difference of
        the chords s − s_q (:func:`~._free_gravity.node_slope` of the nodes less
        :func:`~._free_gravity.level_slope`, the stencil of κ): so a free path that
        holds q flies exactly the constant-q path's γ, and the discretisation error is
        that of the difference, not of the chord alone; κ is :func:`tangential_factor`'s.
        """
        climb = MapTurn.at(path.mach, path.speed, path.altitude, path.dynamic_pressure)
        if path.acceleration_factor is None:
            return cls(climb, climb.slope, 1.0, path.altitude, **options)
        level = level_slope(path.mach, path.dynamic_pressure, path.speed, path.altitude)
        slope = free_path_slope(path.speed, path.altitude, level, climb.slope)
        return cls(climb, slope, tangential_factor(path.altitude, slope, climb.slope),
                   path.altitude, **options)

    def free_fall(self, angle) -> np.ndarray:
        """n_0 = A cos γ + B at the nodes [m/s^2]."""
        return self.climb.free_fall(angle)

    def angle(self, acceleration) -> np.ndarray:
        """γ_i = arcsin(a_i k_i) at the nodes [rad], Eq. (10).

        Raises
        ------
        InputError
            If |a k| >= 1 somewhere.
        """
        sine = np.asarray(acceleration, dtype=float) * self.slope
        if np.any(np.abs(sine) >= 1.0):
            raise InputError("acceleration", float(np.max(np.abs(acceleration))),
                             "|a (dh/dV) / V| < 1 (sin γ of Eq. 10)")
        return np.arcsin(sine)

    def path_normal(self, acceleration) -> tuple[np.ndarray, np.ndarray]:
        """(P = V γ̇ + n_0(γ) [m/s^2], ∂P_i/∂a_j [-]) of the schedule ``acceleration`` [m/s^2]."""
        a = np.asarray(acceleration, dtype=float)
        gamma = self.angle(a)
        angle, angle_slope = segment_angles(self.speed, self.altitude, a)
        d_gamma = self.segments @ angle + self.nodes @ gamma
        normal = self.speed * a * d_gamma + self.free_fall(gamma)
        gamma_slope = self.slope / np.cos(gamma)
        n = a.size
        angles = np.zeros((n - 1, n))  # ∂Γ_j/∂a: the segment's two nodes
        angles[np.arange(n - 1), np.arange(n - 1)] = angle_slope
        angles[np.arange(n - 1), np.arange(1, n)] = angle_slope
        rate = self.segments @ angles + self.nodes * gamma_slope[None, :]
        jacobian = (self.speed * a)[:, None] * rate
        jacobian[np.diag_indices_from(jacobian)] += (self.speed * d_gamma
                                                     - self.climb.cosine * np.sin(gamma)
                                                     * gamma_slope)
        return normal, jacobian

    def mass_ratio(self, acceleration, path_value=None) -> np.ndarray:
        """ν [-] of a schedule [m/s^2] (``path_value``: its P, if known).

        Raises
        ------
        InputError
            If the schedule needs negative lift somewhere (P <= 0).
        ConvergenceError
            If ν's fixed point does not settle or diverges.
        """
        a = np.asarray(acceleration, dtype=float)
        if path_value is None:
            path_value = self.path_normal(a)[0]
        if np.any(path_value <= 0.0):
            raise InputError("acceleration", float(a[np.argmin(path_value)]),
                             "a schedule whose turns leave the lift positive "
                             "(V dγ/dt + n_0 > 0 m/s^2 at every node)")
        tangential = self.factor * a
        nu = np.ones_like(a)
        for _ in range(self.max_sweeps):
            try:
                new = path_value / self.climb.normal(tangential / nu)[0]
            except InputError as error:  # a' = κ a / ν left every constant-q climb
                raise ConvergenceError(f"the mass ratio ν diverged (a' = κ a / ν reached "
                                       f"{error.value}, beyond any constant-q climb)") from None
            settled = bool(np.all(np.abs(new - nu) <= self.tolerance))
            nu = new
            if settled:
                return nu
        raise ConvergenceError(f"the mass ratio ν did not settle to {self.tolerance:g} "
                               f"in {self.max_sweeps} sweeps")

    def node_ratio(self, node: int, previous, current, following) -> np.ndarray:
        """ν at one node for many (a_i−1, a_i, a_i+1) at once [-], NaN where there is none.

        The same P and fixed point as :meth:`mass_ratio`, node ``node``'s row of the
        stencil alone, on arrays that broadcast together (a grid of the three
        accelerations, :mod:`~hyperascent.trajectory._dynamic_programming_turns`).

        Parameters
        ----------
        node : int
            The node i, 0 <= i < n.
        previous, current, following : array_like or None
            a_i−1, a_i and a_i+1 [m/s^2], > 0; ``previous`` is None at the first node
            and ``following`` at the last.

        Returns
        -------
        numpy.ndarray
            ν, NaN where the turn needs negative lift (P <= 0), |sin γ| >= 1 somewhere,
            or ν's fixed point leaves every constant-q climb or does not settle.
        """
        i, n = int(node), self.speed.size
        v, h = self.speed, self.altitude
        a = np.asarray(current, dtype=float)
        climb, kappa = self.climb.node(i), self.factor[i]
        with np.errstate(invalid="ignore"):
            gamma = np.arcsin(a * self.slope[i])

            def segment(j, other):
                chord = (h[j + 1] - h[j]) / (v[j + 1] - v[j])
                return np.arcsin(0.5 * (a + np.asarray(other, dtype=float)) * chord
                                 / (0.5 * (v[j + 1] + v[j])))

            later = gamma if following is None else segment(i, following)
            earlier = gamma if previous is None else segment(i - 1, previous)
            width = 0.5 * (v[min(i + 1, n - 1)] - v[max(i - 1, 0)])
            path_value = v[i] * a * (later - earlier) / width + climb.free_fall(gamma)
        valid = np.isfinite(path_value) & (path_value > 0.0)
        path_value = np.where(valid, path_value, np.nan)
        nu = np.ones(np.broadcast(path_value, a).shape)
        for _ in range(self.max_sweeps):
            new = path_value / climb.normal_value(kappa * a / nu)
            change = np.abs(new - nu)
            nu = new
            if not np.any(change > self.tolerance):  # NaN entries stay NaN and do not count
                return nu
        return np.where(change <= self.tolerance, nu, np.nan)

    def ratio(self, acceleration) -> tuple[np.ndarray, np.ndarray]:
        """Return (ν [-], ∂ν_i/∂a_j [s^2/m]) of a schedule ``acceleration`` [m/s^2].

        Raises
        ------
        InputError
            If the schedule needs negative lift somewhere (P <= 0).
        ConvergenceError
            If ν's fixed point does not settle.
        """
        a = np.asarray(acceleration, dtype=float)
        path_value, path_jacobian = self.path_normal(a)
        nu = self.mass_ratio(a, path_value)
        x = self.factor * a / nu
        value, derivative = self.climb.normal(x)
        jacobian = path_jacobian.copy()
        jacobian[np.diag_indices_from(jacobian)] -= self.factor * derivative
        return nu, jacobian / (value - x * derivative)[:, None]


def free_path_slope(speed, altitude, level, climb_slope) -> np.ndarray:
    """k_i = (dh/dV)_q,i / V_i + (s_i − s_q,i) / V_i of a free path's nodes [s^2/m].

    Parameters
    ----------
    speed, altitude : numpy.ndarray
        The nodes' V [m/s] and h [m], shape (n,), n >= 2.
    level : numpy.ndarray
        s_q, the chord of node i's own constant-q path through its neighbours'
        Mach numbers [s] (:func:`~._free_gravity.level_slope`).
    climb_slope : numpy.ndarray
        (dh/dV)_q / V of each node's constant-q climb [s^2/m] (``MapTurn.slope``).

    Returns
    -------
    numpy.ndarray
        With s the nodes' own chord (:func:`~._free_gravity.node_slope`).
    """
    last = speed.size - 1
    before = np.concatenate([[0], np.arange(last)])
    after = np.concatenate([np.arange(1, last + 1), [last]])
    chord = node_slope(speed, altitude, speed[before], altitude[before], speed[after],
                       altitude[after])
    return climb_slope + (chord - level) / speed


def tangential_factor(altitude, path_slope, climb_slope) -> np.ndarray:
    """κ = (1 + g k) / (1 + g k_q): a' (1 + g k_q) ν = a (1 + g k) per unit mass [-].

    The map point at a' on its climb (sin γ_q = a' k_q) has the tangential force per
    unit of its mass a' + g sin γ_q = a' (1 + g k_q); the node's is a (1 + g k)
    (sin γ = a k), so equal forces at the mass ratio ν give a' = κ a / ν. g is the
    US 1976 gravity at the node (:func:`~._free_gravity.gravity`). With k from
    :func:`free_path_slope` this is 1 + g (s − s_q) / (V (1 + g k_q)), the chord
    difference of :func:`~._free_gravity.gravity_factor` over the analytic rather than
    the chord level slope: the same to second order in the node spacing, and exactly the
    force balance of the γ the node is priced with (so ``normal_balance`` of the
    trajectory is the solver's fuel).

    Parameters
    ----------
    altitude : array_like
        h [m].
    path_slope, climb_slope : array_like
        k and k_q [s^2/m].
    """
    g = gravity(np.asarray(altitude, dtype=float))
    return (1.0 + g * np.asarray(path_slope)) / (1.0 + g * np.asarray(climb_slope))
