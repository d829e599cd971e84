r"""The mass ratio ν of a constant-q schedule's own turns, and its derivatives in a.

A constant-q schedule a_1..a_n flies sin γ_i = a_i k_i (Eq. 10, k = (dh/dV)_q / V)
and turns at its own rate γ̇_i = a_i (D γ)_i, D the centred chord
(γ_i+1 − γ_i−1) / (V_i+1 − V_i−1), one-sided chords at the ends
(:func:`chord_matrix`), which is Eq. (12) with the acceleration's slope da/dV of
the schedule. The chord is the stencil consistent with Eq. (15)'s trapezoid:
with node weights ½ (V_i+1 − V_i−1) (½ ΔV at the ends) the nodes' turn terms sum
to Σ_segments ½ (w_i + w_i+1) (γ_i+1 − γ_i), a Stieltjes sum of ∫ w dγ, so an
odd–even zigzag of a, which the centred chord does not see inside, gains nothing
at the ends either. (The second-order one-sided formula of :func:`numpy.gradient`
weights the end node's two neighbours 4 : −1, and a direct optimiser found a
zigzag of ±0.03 m/s^2 that pushed its ends over through them: the lesson of the
free-altitude κ, :mod:`~hyperascent.trajectory._free_gravity`.) A map's
trim flies Eq. (12) at constant a: γ̇_q(a) cos γ_q = a² l, l = (h'' − h'/V) / V
(:func:`hyperascent.flight.constant_q.flight_path_rate`). The node's normal
balance is the map's at the mass ratio ν_i (:mod:`~hyperascent.trajectory._free_normal`):

    ν_i Q_i(a_i / ν_i) = P_i(a),
    P_i = V_i γ̇_i + n_0,i(γ_i),    Q_i(x) = V_i l_i x² / cos γ_q(x) + n_0,i(γ_q(x)),

with the free-fall normal of flight due east on the equator, which is exactly
n_0,i(γ) = A_i cos γ + B_i (gravity and the centrifugal terms scale with cos γ,
the Coriolis term 2 ω V does not; A_i and B_i from
:func:`~hyperascent.trajectory._free_normal.free_fall_parts`). ν_i is the
fixed point ν ← P_i / Q_i(a_i / ν), and by the implicit-function theorem

    ∂ν_i/∂a_j = (∂P_i/∂a_j − δ_ij Q_i'(x)) / (Q_i(x) − x Q_i'(x)),   x = a_i / ν_i,
    ∂P_i/∂a_j = V_i (δ_ij (D γ)_i + a_i D_ij γ_j') − δ_ij A_i sin γ_i γ_i',
    γ_j' = k_j / cos γ_j,
    Q_i'(x) = V_i l_i (2 x / c + x³ k_i² / c³) − A_i x k_i² / c,   c = cos γ_q(x).

ν_i depends on a_i−1, a_i, a_i+1 (a_1, a_2 and a_n−1, a_n at the ends): D is tridiagonal.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_path import Path

__all__ = ["ConstantQTurns", "chord_matrix"]

def chord_matrix(speed) -> np.ndarray:
    """D with (D y)_i = (y_i+1 − y_i−1) / (V_i+1 − V_i−1), one-sided chords at the ends [s/m].

    Parameters
    ----------
    speed : array_like
        The nodes' V [m/s], increasing, at least 2.

    Returns
    -------
    numpy.ndarray
        Shape (n, n), tridiagonal.
    """
    speed = np.asarray(speed, dtype=float)
    n = speed.size
    matrix = np.zeros((n, n))
    span = speed[2:] - speed[:-2]
    inside = np.arange(1, n - 1)
    matrix[inside, inside + 1] = 1.0 / span
    matrix[inside, inside - 1] = -1.0 / span
    matrix[0, :2] = np.array([-1.0, 1.0]) / (speed[1] - speed[0])
    matrix[-1, -2:] = np.array([-1.0, 1.0]) / (speed[-1] - speed[-2])
    return matrix


class ConstantQTurns:
    """ν(a) and ∂ν/∂a of schedules on one constant-q path (module docstring).

    Parameters
    ----------
    path : Path
        The nodes (constant q).
    tolerance : float
        Convergence of ν's fixed point [-].
    max_sweeps : int
        Sweeps of the fixed point before it is refused.
    """

    def __init__(self, path: Path, tolerance: float = 1e-13, max_sweeps: int = 60):
        self.climb = MapTurn.at(path.mach, path.speed, path.altitude, path.dynamic_pressure)
        self.speed, self.slope = self.climb.speed, self.climb.slope
        self.chord = chord_matrix(self.speed)
        self.tolerance, self.max_sweeps = tolerance, max_sweeps

    def free_fall(self, angle) -> np.ndarray:
        """n_0 = A cos γ + B at the nodes [m/s^2]."""
        return self.climb.free_fall(angle)

    def angle(self, acceleration) -> np.ndarray:
        """γ_q(a) = arcsin(a k) at the nodes [rad], Eq. (10)."""
        return self.climb.angle(acceleration)

    def path_normal(self, acceleration) -> tuple[np.ndarray, np.ndarray]:
        """(P = V γ̇ + n_0(γ) [m/s^2], ∂P_i/∂a_j [-]) of the schedule ``acceleration`` [m/s^2]."""
        a = np.asarray(acceleration, dtype=float)
        gamma = self.angle(a)
        d_gamma = self.chord @ gamma
        normal = self.speed * a * d_gamma + self.free_fall(gamma)
        gamma_slope = self.slope / np.cos(gamma)
        jacobian = (self.speed * a)[:, None] * self.chord * gamma_slope[None, :]
        jacobian[np.diag_indices_from(jacobian)] += (self.speed * d_gamma
                                                     - self.climb.cosine * np.sin(gamma)
                                                     * gamma_slope)
        return normal, jacobian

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
        if np.any(path_value <= 0.0):
            raise InputError("acceleration", float(a[np.argmin(path_value)]),
                             "a schedule whose turns leave the lift positive "
                             "(V dγ/dt + n_0 > 0 m/s^2 at every node)")
        nu = np.ones_like(a)
        for _ in range(self.max_sweeps):
            new = path_value / self.climb.normal(a / nu)[0]
            settled = bool(np.all(np.abs(new - nu) <= self.tolerance))
            nu = new
            if settled:
                break
        else:
            raise ConvergenceError(f"the mass ratio ν did not settle to {self.tolerance:g} "
                                   f"in {self.max_sweeps} sweeps")
        x = a / nu
        value, derivative = self.climb.normal(x)
        jacobian = path_jacobian.copy()
        jacobian[np.diag_indices_from(jacobian)] -= derivative
        return nu, jacobian / (value - x * derivative)[:, None]
