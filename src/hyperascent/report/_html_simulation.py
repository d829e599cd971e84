"""The report's time-domain check: an optimised schedule flown with a trim at every sample.

No physics here: :func:`simulation_section` shows a
:class:`hyperascent.trajectory.simulate.Simulation` (the schedule flown in
time, re-trimming the whole vehicle) beside the surrogate's prediction.
"""

from __future__ import annotations

import math

import numpy as np

from hyperascent.report._html_page import NOT_COMPUTED, number, paragraph, table

__all__ = ["simulation_section"]


def _percent(value: float) -> str:
    return f"{100.0 * value:+.2f} %" if math.isfinite(value) else NOT_COMPUTED


def simulation_section(simulation, message: str = "") -> str:
    """Show the simulated fuel and time beside the schedule's, and every sample's trim.

    Parameters
    ----------
    simulation : Simulation or None
        The result of :func:`hyperascent.simulate`; None if it was not run.
    message : str
        Why it was not run, or what stopped it.

    Returns
    -------
    str
        Escaped HTML.
    """
    if simulation is None:
        return paragraph(message or "No time-domain check was run for this study "
                         "(hyperascent demo runs one; ha.simulate(vehicle, trajectory) "
                         "runs one for any schedule).", "note")
    sim = simulation
    parts = [paragraph(
        "The schedule flown in time with the full vehicle model: a fresh trim at every node "
        "and segment midpoint, the fuel integrated by Simpson's rule in time, beside what "
        "the surrogate and the time-free fuel integral (Eq. 15) predicted.")]
    if message:
        parts.append(paragraph(message, "note"))
    summary = [
        ["fuel used [kg]", number(sim.fuel_used, 1), number(sim.predicted_fuel_used, 1),
         _percent(sim.predicted_fuel_used / sim.fuel_used - 1.0)],
        ["time [s]", number(sim.total_time, 1), number(sim.predicted_total_time, 1),
         _percent(sim.predicted_total_time / sim.total_time - 1.0)],
        ["trims converged", f"{int(np.sum(sim.converged))} of {sim.converged.size}", "", ""],
    ]
    parts.append(table(["quantity", "simulated", "surrogate", "surrogate − simulated"],
                       summary, table_id="simulation-summary"))
    predicted = np.full(sim.time.size, np.nan)
    predicted[sim.is_node] = sim.predicted_fuel_mass_flow
    rows = []
    for i in range(sim.time.size):
        rows.append([number(float(sim.time[i]), 1), number(float(sim.mach[i]), 3),
                     number(float(sim.acceleration[i]), 3),
                     number(float(sim.fuel_fraction[i]), 4),
                     number(float(sim.fuel_mass_flow[i]), 3),
                     number(float(predicted[i]), 3) if sim.is_node[i] else "",
                     "node" if sim.is_node[i] else "midpoint",
                     "yes" if sim.converged[i] else f"no: {sim.reasons[i]}"])
    parts.append(table(["t [s]", "Mach", "a [m/s^2]", "fuel fraction", "trimmed mdot [kg/s]",
                        "surrogate mdot [kg/s]", "sample", "converged"], rows,
                       table_id="simulation-samples"))
    return "\n".join(parts)
