"""Duct segments and the ram-mode shooting of the engine (kernel of :mod:`.engine`).

Segments are :func:`~hyperascent.propulsion.combustor.integrate_duct` runs
sharing one :class:`~._engine_closure.DuctClosure` (Eq. (1) sources and the
Van Driest II friction); s [m] is the distance downstream of station 2.

Ram mode (paper §II.E; Heiser & Pratt, *Hypersonic Airbreathing Propulsion*,
AIAA 1994, the dual-mode isolator-combustor analysis). For a trial combustor-
entrance core Mach number M3 (subsonic, between the normal-shock value M3,ns
and 1) the isolator's shock train (:func:`~.isolator.isolator_exit_state`)
delivers p3, T3, u3 and a core of area A3c = (A3c/A) A < A beside a separated
region that carries no mass at the same pressure.

0. *Ahead of the train.* The train stands at the isolator's downstream end with
   its Waltrup & Billig length; ahead of it the flow is attached, with wall
   friction, and the control volume starts from that state
   (:mod:`._isolator_lead_in`). A vanishing train is the scram-mode isolator.

In the combustor:

1. *Separated phase.* A separated region cannot sustain a pressure gradient,
   so the core burns at constant pressure p3 (``constant_pressure=True``: the
   core area follows from mass, momentum gives u, energy T), without wall
   friction (the walls are under separated flow), until its area reaches the
   geometric area (reattachment: a terminal event of the integration, located
   on the solver's dense output). This is our reading of the Heiser & Pratt model, which
   keeps p3 acting over the whole area; it has no free coefficient.
2. *Attached phase.* The full quasi-1-D ODEs in the geometric duct from the
   reattachment point, stopped at M = 1 - ``SONIC_MARGIN``.

*Supersonic core first (dual-mode scram).* The weakest train is tried first:
M3 from just below M2 down to 1 + 2 ``SONIC_MARGIN`` (``SUPERSONIC_SCAN_POINTS``).
A supersonic core burns at constant pressure while separated, then runs
attached; if it reaches station 5 supersonic without choking, bisection finds
the largest such M3 next to a choking one (the weakest train that burns the
fuel: the isolator rises only as far as the combustor needs), and that is the
solution (mode "ram": isolator and combustor coupled, paper §II.B). As M3 falls
the trials go from choking, through reaching station 5 supersonic (a window of
M3), to ending subsonic; a scan step from a choking trial straight to a
subsonic one is bisected (to ``WINDOW_TOLERANCE``) in case it stepped over the
window. If no trial reaches station 5 supersonic, the subsonic shooting below
decides.

A wrong subsonic M3 either reaches station 5 still subsonic (M3 too low: too much
pressure rise) or runs into the singularity at M = 1 (M3 too high, dM/dx > 0
at 1 - eps). The boundary between the two is found by bisection on that sign;
on it the flow passes the saddle point smoothly. The singular point of the
ODEs is the effective Mach number M_e = 1 of a composition that follows the
closure's manifold (``_quasi1d``, "Manifold sources"; within about 0.5 % of the
frozen M near equilibrium, as at the ram sonic points of docs/engine.md), so the
subsonic integration stops at M_e = 1 - ``SONIC_MARGIN``.
The solution is then continued across it by a zero-length step to the
supersonic conjugate state (same mass flow, stream thrust and total
enthalpy, the composition moving along the manifold with p and h: the flow's
own thermodynamics, so the step is symmetric about M_e = 1) and integrated
supersonically to station 5. If even M3 = M3,ns chokes, the required pressure rise exceeds a
normal shock's: incipient unstart.

*Across M3 = 1.* The family of trains is continuous through a sonic core (the
isolator analysis has no singularity there; only the attached ODEs do). If every
subsonic M3 stays subsonic but a supersonic core tried turned subsonic while it
burnt at constant pressure and then choked, the boundary lies between the two
and is bisected the same way: a core that leaves the isolator supersonic and
passes M = 1 smoothly downstream. If the trains on the two sides of the
boundary both fail (a choke from the supersonic side, or a restart that chokes
again), there is no steady solution ("none").

Limitation: the separated core keeps its pressure and area until it fills the
duct, also in a diverging section upstream of the injectors, where a real core
would re-expand; with the injectors in the constant-area section (MAX-1A) the
core fills the duct within centimetres of them, with MAX-1B's 1.2 m into the
divergence even a vanishing train keeps a separated region there (docs/engine.md,
Limitations: the rest of the thrust step at the scram-to-ram handover).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hyperascent.errors import HyperAscentError, InputError
from hyperascent.propulsion.combustor import DuctInlet, DuctSolution, integrate_duct
from hyperascent.propulsion.isolator import isolator_limit

__all__ = ["SONIC_MARGIN", "Segment", "SegmentRunner", "shoot_ram"]

#: Distance from M = 1 at which the subsonic integration stops and the supersonic restarts [-].
SONIC_MARGIN = 0.01
#: Absolute tolerance of the species mass flows in the engine's duct integrations, as a
#: mass fraction [-]. With integrate_duct's default 1e-14, LSODA's step collapsed to
#: 1e-11 m in the steep heat release at flight Mach 6.5, ER 0.419 (MAX-1A, q = 100
#: kPa): the solve ran for more than 20 minutes. At 1e-10 it takes 1.0 s, as with
#: BDF, Radau or RK45, and forces change by 2e-7 to 6e-6 (relative) in scram and
#: ram cases: the relative tolerance (1e-6) governs. 1e-10 of a mass fraction is far
#: below any species that matters to the heat release.
SPECIES_ATOL = 1e-10
#: Choke margin of the supersonic integrations [-].
SUPERSONIC_MARGIN = 1e-3
#: Bisection tolerance on M3 [-].
M3_TOLERANCE = 1e-5
#: Trial M3 of the coarse scan before the bisection.
SCAN_POINTS = 4
#: Trial M3 of the supersonic-core scan, from M2 down to 1 (dual-mode scram).
SUPERSONIC_SCAN_POINTS = 5
#: Narrowest window of supersonic cores looked for between a choking and a subsonic
#: trial [-] (in M3; the solution inside a window found is then bisected to M3_TOLERANCE).
WINDOW_TOLERANCE = 1e-3
#: Largest trial M3 [-] (subsonic, away from the isolator's M3 = 1 point).
M3_HIGHEST = 1.0 - 2.0 * SONIC_MARGIN


@dataclass
class Segment:
    """One integrated piece of the duct and what it is (for the profiles and forces)."""

    solution: DuctSolution
    kind: str  # "attached", "separated"
    friction: bool


@dataclass
class RamOutcome:
    """Result of one ram-mode trial or of the converged shooting."""

    mach_3: float
    segments: list = field(default_factory=list)
    choked: bool = False
    reason: str = ""
    isolator: object = None
    sonic_s: float = math.nan
    slopes: tuple = (math.nan, math.nan)
    supersonic: bool = False  # reached station 5 supersonic without choking
    subsonic_choke: bool = False  # choked while subsonic (a sonic passage's "M3 too high")
    train: object = None  # where the shock train starts (_isolator_lead_in.TrainStart)


class SegmentRunner:
    """Runs duct segments with the shared closure, fuel injection and settings.

    Parameters
    ----------
    closure : DuctClosure
        Sources and friction.
    area : DuctArea
        The duct from station 2 (s = 0) to station 5.
    mechanism : str
        Cantera mechanism.
    fuel : list of MassAddition
        The fuel stream ([] for ER = 0).
    grid : numpy.ndarray
        Output positions s [m].
    friction : bool
        Wall friction on/off.
    rtol : float
        Solver tolerance.
    """

    def __init__(self, closure, area, mechanism, fuel, grid, friction, rtol):
        self.closure = closure
        self.area = area
        self.mechanism = mechanism
        self.fuel = fuel
        self.grid = grid
        self.friction = friction
        self.rtol = rtol
        self.n_rhs = 0
        self.prepare = lambda T, p, u, Y: None  # set-up of a ram trial (engine.py)

    def _grid(self, a: float, b: float) -> np.ndarray:
        g = self.grid[(self.grid > a) & (self.grid < b)]
        return np.concatenate([[a], g, [b]])

    def run(self, inlet: DuctInlet, a: float, b: float, *, attached: bool = True,
            core_area: float | None = None, margin: float = SUPERSONIC_MARGIN) -> DuctSolution:
        """Integrate from s = a to b [m], attached (geometric duct) or separated (constant p).

        A separated run stops where its core reattaches (fills the geometric duct).
        """
        use_friction = self.friction and attached
        kwargs = {}
        if attached:
            kwargs = {"friction_coefficient": self.closure.friction if use_friction else 0.0}
            area = self.area
        else:
            area = core_area
            kwargs = {"reattachment_area": self.area}
        self.closure.walls_on = use_friction
        sol = integrate_duct(
            inlet, area, (a, b), gas=self.mechanism, source_terms=self.closure.source,
            mass_addition=self.fuel, constant_pressure=not attached, choke_margin=margin,
            rtol=self.rtol, species_atol=SPECIES_ATOL, s_eval=self._grid(a, b),
            state_observer=self.closure.observe,
            **kwargs,
        )
        self.n_rhs += sol.n_rhs
        return sol


def _trial(runner: SegmentRunner, lead_in, Y_air, s3, s5, M3, duct_mass_flow):
    """One ram-mode trial at core Mach number M3 (module docstring, steps 0-2)."""
    train = lead_in.train(M3)
    iso = train.isolator
    out = RamOutcome(mach_3=M3, isolator=iso, train=train)
    ahead = lead_in.cut(train.distance)
    if ahead is not None:
        out.segments.append(Segment(ahead, "attached", runner.friction))
    runner.prepare(iso.temperature_3, iso.pressure_3, iso.velocity_3, Y_air)
    A3 = float(runner.area(s3)[0])
    inlet = DuctInlet(iso.temperature_3, iso.pressure_3, iso.velocity_3, Y_air)
    start = s3
    if iso.core_area_fraction < 1.0 - 1e-9:
        sep = runner.run(inlet, s3, s5, attached=False, core_area=iso.core_area_fraction * A3)
        out.segments.append(Segment(sep, "separated", False))
        if not sep.reattached:
            if sep.completed:
                out.reason = "stays subsonic and separated to station 5"
            else:
                out.reason = f"separated phase: {sep.reason}"
                out.choked = True
            return out
        # the reattachment: the event state on the solver's dense output, where the core
        # area meets the duct's (integrate_duct's reattachment_area)
        start = float(sep.distance[-1])
        T, p, Y = float(sep.temperature[-1]), float(sep.pressure[-1]), sep.mass_fractions[-1]
        u = float(sep.mass_flow[-1]) / (float(sep.density[-1]) * float(runner.area(start)[0]))
        inlet = DuctInlet(T, p, u, _realisable(Y))
    try:
        att = runner.run(inlet, start, s5, attached=True, margin=SONIC_MARGIN)
    except InputError as error:
        if error.name != "inlet.velocity":
            raise
        # the core fills the duct within SONIC_MARGIN of M = 1: the attached ODEs cannot
        # start at their singular point; still heated there, the flow chokes (M3 too high)
        out.choked = True
        out.reason = f"reattaches at M = 1 -/+ {SONIC_MARGIN:g} at s = {start:.4g} m"
        return out
    out.segments.append(Segment(att, "attached", runner.friction))
    if att.choked:
        out.choked = True
        out.subsonic_choke = bool(att.mach[-1] < 1.0)
        out.sonic_s = att.choke_position
        out.reason = f"reaches M = 1 - {SONIC_MARGIN:g} at s = {att.choke_position:.4g} m"
    elif att.completed:
        out.supersonic = bool(att.mach[-1] > 1.0)
        out.reason = (f"reaches station 5 supersonic (M5 = {att.mach[-1]:.4g}) without "
                      f"choking" if out.supersonic
                      else f"stays subsonic to station 5 (M5 = {att.mach[-1]:.4g})")
    else:
        out.choked = True
        out.reason = att.reason
    return out


def _realisable(Y: np.ndarray) -> np.ndarray:
    """Y with its round-off negatives (> -1e-10) set to zero, renormalised [-].

    The closure keeps the composition on the manifold, so larger negatives are a
    defect: they are left for :class:`DuctInlet` to reject.
    """
    Y = np.asarray(Y, dtype=float)
    if Y.min() < -1e-10:
        return Y
    Y = np.clip(Y, 0.0, None)
    return Y / Y.sum()


def _conjugate(gas, area: float, mdot: float, thrust: float, h0: float, Y, T: float,
               p: float, u: float, composition=None) -> tuple[float, float, float, np.ndarray]:
    """Supersonic state of the same mass flow, stream thrust and h0 [K, Pa, m/s, -].

    At area A: p = (I - mdot u)/A, rho = mdot/(u A), h = h0 - u^2/2, the
    composition Y(p, h) = ``composition(p, h)`` (the manifold of the closure:
    the flow's own thermodynamics, whose sonic point is that of the ODEs) or
    the frozen Y, T = p/(rho R(Y)) and h(T, Y) = h, solved for u above the sonic
    velocity. Returns (T, p, u, Y).
    """
    from scipy.optimize import brentq

    def state(v):
        pv = (thrust - mdot * v) / area
        Yv = Y if composition is None else composition(max(pv, 1.0), h0 - 0.5 * v * v)
        gas.TPY = T, p, Yv
        R = gas.cp_mass - gas.cv_mass
        return pv, pv * v * area / (mdot * R), Yv

    def enthalpy_excess(v):
        pv, Tv, Yv = state(v)
        gas.TPY = max(Tv, 60.0), max(pv, 1.0), Yv
        return gas.enthalpy_mass + 0.5 * v * v - h0

    offset = enthalpy_excess(u)  # round-off of the subsonic state itself

    def residual(v):
        return enthalpy_excess(v) - offset

    # residual(u) = 0 at the subsonic state; it keeps one sign up to the supersonic root
    lo = u * (1.0 + 1e-4)
    f_lo = residual(lo)
    hi = lo
    for _ in range(400):
        hi = hi * 1.002
        if thrust - mdot * hi <= 0.0 or residual(hi) * f_lo < 0.0:
            break
        lo = hi
    v = brentq(residual, lo, hi, xtol=1e-10 * u)
    pv, Tv, Yv = state(v)
    return Tv, pv, v, np.asarray(Yv, dtype=float)


def _cross_sonic(runner: SegmentRunner, out: RamOutcome, s5: float) -> RamOutcome:
    """Step across M = 1 to the supersonic branch and integrate to station 5.

    At the stop point (M_e = 1 - eps) the flow is replaced by its supersonic
    conjugate: the state of the same mass flow, stream thrust p A + mdot u and
    total enthalpy at the same position, with the composition changed as the
    closure's manifold changes with p and h (a zero-length step, M_e -> about
    1 + eps; the elements and C = Y_H2O are kept), then integrated supersonically.
    """
    att = out.segments[-1].solution
    M, s = att.mach, att.distance
    last = len(s) - 1
    candidates = np.nonzero(M <= 1.0 - 3.0 * SONIC_MARGIN)[0]
    k = int(candidates[-1]) if len(candidates) else max(last - 1, 0)
    up = (M[last] - M[k]) / (s[last] - s[k]) if last > k else math.nan
    s_new = float(s[last])
    A = float(runner.area(s_new)[0])
    mdot = float(att.mass_flow[last])
    Y = att.mass_fractions[last]
    T, p, u = float(att.temperature[last]), float(att.pressure[last]), float(att.velocity[last])
    thrust = p * A + mdot * u

    # the flow's composition moves along the closure's manifold (its change, so that an
    # offset of the transported mean from the manifold is kept, as the ODEs keep it)
    h0 = float(att.total_enthalpy[last])
    base = runner.closure.manifold_at(s_new, p, h0 - 0.5 * u * u, Y)

    def composition(pv, hv):
        return Y + (runner.closure.manifold_at(s_new, pv, hv, Y) - base)

    T1, p1, u1, Y = _conjugate(runner.closure.gas, A, mdot, thrust, h0, Y, T, p, u,
                               composition)
    Y = _realisable(Y)
    sup = runner.run(DuctInlet(T1, p1, u1, Y), s_new, s5, attached=True,
                     margin=0.1 * SONIC_MARGIN)
    knots = [k for k in getattr(runner.area, "breakpoints", ()) if k > s_new]
    gap = ""
    if not sup.completed and sup.choked and knots and \
            abs(float(runner.area(knots[0])[0]) - A) <= 1e-9 * A:
        # the flow cannot turn supersonic in the constant-area part: the sonic point is the
        # geometric throat at the start of the divergence (dA/ds jumps there)
        gap = f" (sonic at the area kink, {knots[0] - s_new:.2g} m downstream of the stop)"
        s_new = float(knots[0])
        sup = runner.run(DuctInlet(T1, p1, u1, Y), s_new, s5, attached=True,
                         margin=0.1 * SONIC_MARGIN)
    out.segments.append(Segment(sup, "attached", runner.friction))
    out.sonic_s = s_new
    n = int(np.searchsorted(sup.mach, 1.0 + 3.0 * SONIC_MARGIN)) if sup.mach[-1] > sup.mach[0] \
        else min(len(sup.distance) - 1, 3)
    n = min(max(n, 1), len(sup.distance) - 1)
    down = (sup.mach[n] - sup.mach[0]) / (sup.distance[n] - sup.distance[0]) if n else math.nan
    out.slopes = (float(up), float(down))
    if sup.completed:
        out.reason = (f"ram mode: sonic point at x_b = {runner.area.body_x(s_new):.4g} m{gap}, "
                      f"M3 = {out.mach_3:.6g}")
    else:
        out.reason = f"supersonic branch after the sonic point: {sup.reason}"
    return out


def _supersonic_core(trial, mach_top: float):
    """Weakest shock train with a supersonic core that burns the fuel without choking.

    Trials M3 from just below ``mach_top`` (the attached isolator flow's Mach
    number at station 3) down to 1 + 2 ``SONIC_MARGIN`` (module docstring,
    dual-mode scram). As the train strengthens (M3 falls) a trial chokes, then
    reaches station 5 supersonic, then stays subsonic: the supersonic cores form a
    window of M3. A scan step that goes straight from a choking trial to a subsonic
    one may have stepped over the window, so that bracket is bisected until a
    trial lands in it or the bracket is narrower than ``WINDOW_TOLERANCE`` (no window).
    Returns (RamOutcome or None, the trials run).
    """
    top, bottom = mach_top * (1.0 - 1e-3), 1.0 + 2.0 * SONIC_MARGIN
    tried = []
    if top <= bottom:
        return None, tried

    def run(M3):
        tried.append(trial(float(M3)))
        return tried[-1]

    def weakest(high, low):
        """Largest supersonic M3 between a choking trial (high) and a supersonic one (low)."""
        while abs(high.mach_3 - low.mach_3) > M3_TOLERANCE:
            mid = run(0.5 * (high.mach_3 + low.mach_3))
            if mid.supersonic:
                low = mid
            elif mid.choked:
                high = mid
            else:
                break
        return low

    previous = None
    for M3 in np.linspace(top, bottom, SUPERSONIC_SCAN_POINTS):
        out = run(M3)
        if out.supersonic:
            if previous is None:
                return out, tried  # the weakest train tried already burns it
            return weakest(previous, out), tried
        if not out.choked:
            if previous is None:
                return None, tried  # subsonic to 5: the subsonic shooting decides
            high, low = previous, out  # choked above, subsonic below: a window between?
            while abs(high.mach_3 - low.mach_3) > WINDOW_TOLERANCE:
                mid = run(0.5 * (high.mach_3 + low.mach_3))
                if mid.supersonic:
                    return weakest(high, mid), tried
                if mid.choked:
                    high = mid
                else:
                    low = mid
            return None, tried
        previous = out
    return None, tried


def _dual_mode(outcome: RamOutcome) -> RamOutcome:
    outcome.reason = (f"ram mode (dual-mode, supersonic core): a shock train to M3 = "
                      f"{outcome.mach_3:.6g} (p3 over p at its start = "
                      f"{outcome.isolator.pressure_ratio:.4g}) "
                      f"lets the core burn at "
                      f"constant pressure; supersonic from station 3 to 5 (M5 = "
                      f"{outcome.segments[-1].solution.mach[-1]:.4g})")
    return outcome


def shoot_ram(runner: SegmentRunner, air_tp, state2, Y_air, s3: float, s5: float,
              duct_mass_flow: float, lead_in):
    """Shooting on M3 (module docstring). Returns (status, RamOutcome, iterations).

    ``lead_in`` (:class:`~._isolator_lead_in.IsolatorLeadIn`) is the attached
    isolator flow ahead of the shock train, where each trial's train starts.
    status is ``"ram"`` (converged: a supersonic core behind the weakest shock
    train that does not choke, or a smooth sonic passage and supersonic to 5),
    ``"unstart"`` (M3,ns chokes), or ``"infeasible"`` (no sonic passage).
    """
    limit = isolator_limit(air_tp, state2.mach, state2.temperature)
    lo, hi = limit.mach_3 * (1.0 + 1e-12), M3_HIGHEST
    if lo >= hi:
        raise HyperAscentError(f"normal-shock Mach number {limit.mach_3:.4g} is not subsonic "
                               f"enough for ram mode")

    def trial(M3):
        return _trial(runner, lead_in, Y_air, s3, s5, M3, duct_mass_flow)

    # the weakest train first: a supersonic core behind a shock train (dual-mode scram),
    # weaker than the attached isolator flow at station 3 (friction slows it from M2)
    dual, tried = _supersonic_core(trial, lead_in.exit_mach)
    iterations = len(tried)
    if dual is not None:
        return "ram", _dual_mode(dual), iterations
    # coarse scan from the weakest subsonic train (M3 near 1) down to the normal shock;
    # bisect on the first change of outcome
    scan = np.linspace(hi, lo, SCAN_POINTS)
    outcomes = []
    for M3 in scan:
        outcomes.append(trial(float(M3)))
        if len(outcomes) > 1 and outcomes[-1].choked != outcomes[-2].choked:
            break
    iterations += len(outcomes)
    if len(outcomes) == SCAN_POINTS and len({o.choked for o in outcomes}) == 1:
        last = outcomes[-1]
        if last.choked:
            last.reason = (f"incipient unstart: every shock train up to the normal shock at "
                           f"M2 = {state2.mach:.4g} (M3 = {limit.mach_3:.5g}, p3/p2 = "
                           f"{limit.pressure_ratio:.4g}) chokes: {last.reason}")
            return "unstart", last, iterations
        # every subsonic M3 stays subsonic: the passage may need a train whose core leaves
        # the isolator supersonic and turns subsonic while it burns at constant pressure
        # (module docstring); bracket it with the lowest such core that then chokes
        first = outcomes[0]
        chokes = [o for o in tried if o.subsonic_choke and o.mach_3 > first.mach_3]
        if not chokes:
            first.reason = (f"no sonic passage for any M3 in [{lo:.4g}, {hi:.3g}]: "
                            f"{first.reason}")
            return "infeasible", first, iterations
        a, b = min(chokes, key=lambda o: o.mach_3), first
    else:
        a, b = outcomes[-2], outcomes[-1]
    high, low = (a, b) if a.choked else (b, a)
    while abs(high.mach_3 - low.mach_3) > M3_TOLERANCE:
        out = trial(0.5 * (high.mach_3 + low.mach_3))
        iterations += 1
        if out.supersonic:  # a supersonic core the scan stepped over burns the fuel
            return "ram", _dual_mode(out), iterations
        if out.choked:
            high = out
        else:
            low = out
    if not high.subsonic_choke:
        high.reason = (f"no sonic passage: the trains on either side of M3 = "
                       f"{high.mach_3:.6g} choke supersonic or stay subsonic: {high.reason}")
        return "infeasible", high, iterations
    high = _cross_sonic(runner, high, s5)
    ok = high.segments[-1].solution.completed
    return ("ram" if ok else "infeasible"), high, iterations
