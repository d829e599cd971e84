"""The variables of an operating map: one record per grid point, one array per variable.

The same list defines the columns of the SQLite store
(:mod:`hyperascent.maps.store`) and the data variables of the map dataset
(:mod:`hyperascent.maps.runner`), with their kinds, units (CF/UDUNITS
spelling, ``"1"`` for dimensionless) and long names.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RESIDUALS", "STATUSES", "VARIABLES", "Variable", "empty_record"]


@dataclass(frozen=True)
class Variable:
    """One per-point variable of the map.

    Attributes
    ----------
    name : str
        Column and data-variable name.
    kind : str
        ``"float"``, ``"int"``, ``"bool"`` or ``"str"``.
    units : str
        Units (``"1"`` for dimensionless, ``""`` for flags and text).
    long_name : str
        Description.
    """

    name: str
    kind: str
    units: str
    long_name: str


#: The trim equations whose residuals are kept (flight.trim.EQUATIONS) and their units.
RESIDUALS = (
    ("speed_rate", "m s-2"),
    ("flight_path_rate", "rad s-1"),
    ("heading_rate", "rad s-1"),
    ("roll_acceleration", "rad s-2"),
    ("pitch_acceleration", "rad s-2"),
    ("yaw_acceleration", "rad s-2"),
)

#: Values of the ``status`` variable.
STATUSES = ("trimmed", "infeasible", "failed", "interior")

VARIABLES: tuple[Variable, ...] = (
    Variable("status", "str", "", "trimmed (converged), infeasible (trim did not converge), "
             "failed (the trim raised an error; not stored, retried on resume) or interior "
             "(an envelope-refinement point inside the envelope, not trimmed)"),
    Variable("converged", "bool", "", "trim converged"),
    Variable("reason", "str", "", "why the trim ended (converged, or why not)"),
    Variable("evaluations", "int", "1", "force evaluations used by the trim"),
    Variable("alpha", "float", "rad", "angle of attack"),
    Variable("roll_angle", "float", "rad", "roll (bank) angle"),
    Variable("equivalence_ratio", "float", "1", "fuel equivalence ratio ER"),
    Variable("elevon", "float", "rad", "collective elevon deflection, trailing edge down"),
    Variable("aileron", "float", "rad", "aileron deflection (right minus left elevon, halved)"),
    Variable("rudder", "float", "rad", "collective rudder deflection, trailing edge left"),
    Variable("fuel_mass_flow", "float", "kg s-1", "hydrogen mass flow"),
    Variable("air_mass_flow", "float", "kg s-1", "captured air mass flow"),
    Variable("thrust", "float", "N", "propulsive-surface force along the isolator centreline"),
    Variable("specific_impulse", "float", "s", "thrust / (fuel mass flow g0)"),
    Variable("mode", "str", "", "engine mode: scram, ram or unstart (empty when failed)"),
    Variable("engine_reason", "str", "", "how the engine solution ended"),
    Variable("mach_4", "float", "1", "Mach number at the end of the constant-area combustor "
             "(station 4)"),
    Variable("oxygen_fraction_5", "float", "1", "O2 mass fraction at the combustor exit "
             "(station 5)"),
    Variable("combustion_efficiency", "float", "1", "fraction of the injected fuel burnt by "
             "station 5"),
    Variable("mass_capture_ratio", "float", "1", "captured over shock-on-lip air mass flow"),
    Variable("drag_coefficient", "float", "1", "airframe drag coefficient: minus the external "
             "(non-propulsive) force along the velocity over q S, S the planform area"),
    Variable("net_drag_coefficient", "float", "1", "minus the total non-gravitational force "
             "(thrust included) along the velocity over q S"),
    Variable("flight_path_angle", "float", "rad", "flight-path angle of the trim (Eq. 11)"),
    *(Variable(f"residual_{name}", "float", units, f"trim residual of {name.replace('_', ' ')}")
      for name, units in RESIDUALS),
    Variable("trim_seconds", "float", "s", "wall time of the trim"),
)


def empty_record() -> dict:
    """Return a record with every variable missing (NaN, 0, False or empty text)."""
    missing = {"float": float("nan"), "int": 0, "bool": False, "str": ""}
    return {v.name: missing[v.kind] for v in VARIABLES}
