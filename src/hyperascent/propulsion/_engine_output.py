"""Assembly of :class:`~.engine.EngineResult`: profiles, stations, wall forces.

Wall forces. Each named wall segment of the flowpath between stations 2 and 5
(body side: ``isolator``, ``combustor constant area``, ``combustor divergent``;
cowl: ``cowl duct``) is cut at the profile points and integrated by
:func:`~hyperascent.propulsion.surfaces.wall_force` with the profile's wall
pressure and shear at the piece midpoints. The wall pressure is the duct's
static pressure (in ram mode the separated region shares the core pressure);
the shear tau_w = cf rho u^2/2 with the Van Driest II cf of that wall
(zero under separated flow and in the ram-mode shock train, whose friction
the Heiser & Pratt control volume neglects). The two sidewalls are one more
surface, ``"isolator and combustor sidewalls"``, with their friction only
(their pressure forces cancel).

Ram-mode isolator profile. Ahead of the shock train the profile is the
attached flow with its wall friction (:mod:`._isolator_lead_in`); the
one-dimensional mean of the train itself is not resolved: the profiles ramp
linearly from the state at its leading edge to the isolator exit state over the
train length of the Waltrup & Billig (1973) correlation
(:func:`~.isolator.shock_train_length`, momentum thickness of the Van Driest II
plate there, D the isolator height), without shear. A train longer than the
isolator starts at station 2 and the reason says so.
"""

from __future__ import annotations

import math
import time

import numpy as np

from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion.surfaces import SurfaceForce, sum_surfaces, wall_force
from hyperascent.propulsion.waves.states import FlowState

__all__ = ["SIDEWALLS", "assemble"]

#: Name of the sidewall friction surface (both sidewalls, stations 2 to 5).
SIDEWALLS = "isolator and combustor sidewalls"

_DUCT_BODY = ("isolator", "combustor constant area", "combustor divergent")


def _profile_arrays(segments):
    keys = ("distance", "mach", "pressure", "temperature", "velocity", "density", "area",
            "mass_flow", "total_enthalpy")
    out = {k: [] for k in keys}
    Y, shear_on = [], []
    last = -math.inf
    for seg in segments:
        sol = seg.solution
        keep = sol.distance > last + 1e-12
        for k in keys:
            out[k].append(getattr(sol, k)[keep])
        Y.append(sol.mass_fractions[keep])
        shear_on.append(np.full(int(keep.sum()), seg.friction and seg.kind == "attached"))
        if keep.any():
            last = float(sol.distance[keep][-1])
    arrays = {k: np.concatenate(v) for k, v in out.items()}
    arrays["mass_fractions"] = np.concatenate(Y)
    arrays["shear_on"] = np.concatenate(shear_on)
    return arrays


def _isolator_ramp(context, outcome, runner):
    """Profile points of the ram-mode shock train (module docstring), a note and its length.

    The train runs from its leading edge s_t (the end of the attached flow ahead
    of it, :mod:`._isolator_lead_in`) to station 3; the points lie strictly
    between the two, on the profile grid.
    """
    train = outcome.train
    iso = train.isolator
    fp = context["flowpath"]
    s3 = context["x2"] - fp.stations[3]
    s_start, length = train.distance, train.length
    note = f"shock train {length:.3g} m (Waltrup-Billig)"
    if length > s3:
        note += f", longer than the isolator ({s3:.3g} m): it would stand in the inlet"
    s = runner.grid[(runner.grid > s_start) & (runner.grid < s3)]
    if s_start <= 0.0:
        s = np.concatenate([[0.0], s])
    t = (s - s_start) / max(s3 - s_start, 1e-12)
    A = float(context["area"](s_start)[0])
    two = {"mach": iso.mach_2, "pressure": iso.pressure_2, "temperature": iso.temperature_2,
           "velocity": iso.velocity_2, "density": iso.density_2, "area": A}
    three = {"mach": iso.mach_3, "pressure": iso.pressure_3, "temperature": iso.temperature_3,
             "velocity": iso.velocity_3, "density": iso.density_3,
             "area": A * iso.core_area_fraction}
    arrays = {k: (1.0 - t) * two[k] + t * three[k] for k in two}
    arrays["distance"] = s
    return arrays, note, length


def _insert(arrays, ramp):
    """Insert the shock train's points into the segments' profile arrays, in s order."""
    n = len(ramp["distance"])
    if n == 0:
        return arrays
    at = int(np.searchsorted(arrays["distance"], ramp["distance"][0]))
    before = max(at - 1, 0)
    fill = {"mass_fractions": np.tile(arrays["mass_fractions"][before], (n, 1)),
            "mass_flow": np.full(n, arrays["mass_flow"][before]),
            "total_enthalpy": np.full(n, arrays["total_enthalpy"][before]),
            "shear_on": np.zeros(n, bool)}
    out = {}
    for k, v in arrays.items():
        extra = ramp[k] if k in ramp else fill[k]
        out[k] = np.concatenate([v[:at], extra, v[at:]])
    return out


def _wall_pieces(x_wall, z_wall, xa, xb, x_profile):
    """Vertices of the wall between body x xa > xb, cut at the profile points."""
    inside = x_profile[(x_profile < xa) & (x_profile > xb)]
    x = np.concatenate([[xa], inside[::-1] if inside.size and inside[0] < inside[-1]
                        else inside, [xb]])
    x = np.sort(x)[::-1]
    z = np.interp(-x, -x_wall, z_wall)
    return x, z


def _surfaces(context, x_prof, p_prof, tau_body, tau_cowl):
    fp = context["flowpath"]
    x2, x5 = fp.stations[2], fp.stations[5]
    width, p_ref = fp.width, context["reference_pressure"]
    order = np.argsort(-x_prof)  # x_prof is decreasing already; keep it safe
    xs, ps = -x_prof[order], p_prof[order]
    out = {}
    walls = ((fp.body_side, fp.body_side_names, "below", tau_body),
             (fp.cowl_inner, fp.cowl_inner_names, "above", tau_cowl))
    for poly, names, side, tau in walls:
        for k, name in enumerate(names):
            xa, xb = float(poly[k, 0]), float(poly[k + 1, 0])
            lo, hi = max(xb, x5), min(xa, x2)
            if hi - lo <= 1e-9:
                continue
            x, z = _wall_pieces(poly[:, 0], poly[:, 1], hi, lo, x_prof)
            xm = 0.5 * (x[1:] + x[:-1])
            p = np.interp(-xm, xs, ps)
            shear = np.interp(-xm, xs, tau[order])
            out[name] = wall_force(name, x, z, p, shear, width=width, gas_side=side,
                                   reference_pressure=p_ref)
    return out


def _sidewalls(fp, x_prof, tau_side) -> SurfaceForce:
    """Friction of the two sidewalls between stations 2 and 5 (their pressure forces cancel).

    F_x = -sum 2 h tau_s dx over the pieces between profile points (the flow runs
    towards -x), acting at mid-height z; M_y = z F_x about the body origin.
    """
    order = np.argsort(-x_prof)
    x, tau = x_prof[order], tau_side[order]
    xm = 0.5 * (x[1:] + x[:-1])
    dx = -np.diff(x)
    h = np.asarray(fp.duct_height(xm), dtype=float)
    zm = 0.5 * (np.asarray(fp.body_side_z(xm)) + np.asarray(fp.cowl_inner_z(xm)))
    fx = -0.5 * (tau[1:] + tau[:-1]) * 2.0 * h * dx
    return SurfaceForce(name=SIDEWALLS, pressure_force_b=np.zeros(3),
                        friction_force_b=np.array([float(fx.sum()), 0.0, 0.0]),
                        moment_b=np.array([0.0, float(np.sum(zm * fx)), 0.0]))


def _station(context, name_x, s, arrays, species):
    from hyperascent.propulsion.engine import StationState

    d = arrays["distance"]
    f = {k: float(np.interp(s, d, arrays[k])) for k in
         ("temperature", "pressure", "velocity", "mach", "density")}
    Y = np.array([np.interp(s, d, arrays["mass_fractions"][:, k])
                  for k in range(len(species))])
    return StationState(x_b=name_x, mass_fractions=Y, species=species, **f)


def assemble(context, status, reason, segments, outcome, iterations, runner):
    """Build the EngineResult from the integrated segments (module docstring)."""
    from hyperascent.propulsion.engine import EngineProfiles, EngineResult, StationState

    fp, dc = context["flowpath"], context["closure"]
    species = context["species"]
    x2 = context["x2"]
    feasible = status in ("scram", "ram")
    arrays = _profile_arrays(segments) if segments else None
    iso_arrays, note, train = None, "", math.nan
    if outcome is not None and outcome.train is not None and arrays is not None:
        iso_arrays, note, train = _isolator_ramp(context, outcome, runner)
        arrays = _insert(arrays, iso_arrays)
    profiles, surfaces, states = None, {}, {}
    st = fp.stations
    if arrays is not None:
        s = arrays["distance"]
        x = x2 - s
        n = len(s)
        tau_b, tau_c, tau_s = np.zeros(n), np.zeros(n), np.zeros(n)
        if context["walls"] is not None:
            for i in np.nonzero(arrays["shear_on"])[0]:
                Y = np.clip(arrays["mass_fractions"][i], 0.0, None)
                cf = context["walls"].wall_cf(x[i], arrays["velocity"][i], arrays["pressure"][i],
                                              arrays["temperature"][i], Y / Y.sum())
                q = 0.5 * arrays["density"][i] * arrays["velocity"][i] ** 2
                tau_b[i], tau_c[i], tau_s[i] = cf[0] * q, cf[1] * q, cf[2] * q
        eta = dc.efficiency(arrays["mass_fractions"])
        profiles = EngineProfiles(
            x_b=x, mach=arrays["mach"], pressure=arrays["pressure"],
            temperature=arrays["temperature"], velocity=arrays["velocity"],
            density=arrays["density"], area=arrays["area"],
            water_fraction=arrays["mass_fractions"][:, dc.i_h2o], efficiency=eta,
            mass_fractions=arrays["mass_fractions"], shear_body=tau_b, shear_cowl=tau_c,
            mass_flow=arrays["mass_flow"], total_enthalpy=arrays["total_enthalpy"],
        )
        if feasible:
            surfaces = _surfaces(context, x, arrays["pressure"], tau_b, tau_c)
            surfaces[SIDEWALLS] = _sidewalls(fp, x, tau_s)
        for k in (2, 3, 4, 5):
            sk = x2 - st[k]
            if sk <= s[-1] + 1e-9:
                states[k] = _station(context, float(st[k]), sk, arrays, species)
        if iso_arrays is not None:
            iso = outcome.isolator
            states[3] = StationState(
                x_b=float(st[3]), temperature=iso.temperature_3, pressure=iso.pressure_3,
                velocity=iso.velocity_3, mach=iso.mach_3, density=iso.density_3,
                mass_fractions=arrays["mass_fractions"][0], species=species)
    if not feasible:
        states.pop(5, None)
    station_5, gas_5 = None, None
    if 5 in states:
        s5 = states[5]
        station_5 = FlowState(mach=s5.mach, temperature=s5.temperature, pressure=s5.pressure,
                              flow_angle=0.0)
        # the duct's composition is realisable (>= 0 to the ODE's round-off: the closure
        # keeps it on the manifold), so this clip removes round-off only
        Y5 = np.clip(s5.mass_fractions, 0.0, None)
        gas_5 = ThermallyPerfectGas.from_mass_fractions(Y5 / Y5.sum(), context["mechanism"])
    force, moment = sum_surfaces(surfaces)  # zeros when there are no surfaces

    def mach_at(k):
        return states[k].mach if k in states else math.nan

    i_o2 = species.index("O2")
    ratio = 1.0
    if outcome is not None and outcome.isolator is not None:  # p3 over station 2's p
        ratio = outcome.isolator.pressure_3 / context["pressure_2"]
    mode = status if status in ("scram", "ram", "unstart") else "none"
    if note:
        reason = f"{reason} ({note})"
    return EngineResult(
        mode=mode, reason=reason, feasible=feasible,
        converged=feasible or status == "unstart", states=states,
        station_5=station_5, gas_5=gas_5, mach_3=mach_at(3), mach_4=mach_at(4),
        mach_5=mach_at(5) if feasible else math.nan,
        oxygen_fraction_5=float(states[5].mass_fractions[i_o2]) if 5 in states else math.nan,
        combustion_efficiency=float(dc.efficiency(states[5].mass_fractions)[0])
        if 5 in states else math.nan,
        heat_release_fraction=float(dc.heat_release(states[5].mass_fractions)[0])
        if 5 in states else math.nan,
        fuel_mass_flow=context["fuel_mass_flow"], air_mass_flow=context["air_mass_flow"],
        equivalence_ratio=context["equivalence_ratio"], isolator_pressure_ratio=ratio,
        sonic_x=(x2 - outcome.sonic_s) if outcome is not None and status == "ram"
        else math.nan,
        sonic_slopes=outcome.slopes if outcome is not None else (math.nan, math.nan),
        profiles=profiles, surfaces=surfaces, force_b=force, moment_b=moment,
        n_rhs=runner.n_rhs, n_table_lookups=dc.n_lookups, iterations=iterations,
        wall_time=time.perf_counter() - context["start"],
        mass_flow_mismatch=context["mismatch"],
        shock_train_length=float(train),
        isolator_length=float(x2 - st[3]),
    )
