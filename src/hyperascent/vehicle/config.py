"""The vehicle file: every design parameter, its unit, its range and its consistency checks.

A vehicle is data: a TOML file validated by the pydantic models below. Lengths
are metres, masses kilograms, angles degrees (the unit is in the name:
``ramp_angles_deg``). Positions along the vehicle are *distances aft of the
nose leading edge* [m] (body x = -distance), depths are *distances below the
nose line* [m] (body z = +depth), heights are distances above it
(body z = -height). See ``docs/vehicle-file.md`` for the format and
``docs/vehicle-design.md`` for how the presets were designed.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = [
    "BodyConfig",
    "CombustorConfig",
    "EngineConfig",
    "InjectorConfig",
    "InletConfig",
    "IsolatorConfig",
    "MassConfig",
    "MeshConfig",
    "NozzleConfig",
    "TailConfig",
    "VehicleConfig",
    "WingConfig",
]

Length = Annotated[float, Field(gt=0.0, lt=200.0, allow_inf_nan=False)]
SmallLength = Annotated[float, Field(gt=0.0, lt=20.0, allow_inf_nan=False)]
Fraction = Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class BodyConfig(_Section):
    """Overall shape of the lifting body (everything outside the engine module)."""

    length: Length = Field(description="Nose leading edge to trailing edge (station 7) [m].")
    nose_width: SmallLength = Field(description="Width of the straight nose leading edge [m].")
    maximum_width: SmallLength = Field(description="Overall span, wing tip to wing tip [m].")
    fuselage_width: SmallLength = Field(description="Chine-to-chine width of the fuselage [m].")
    fuselage_width_distance: Length = Field(
        description="Distance aft of the nose where the planform reaches fuselage_width [m]."
    )
    upper_surface_height: SmallLength = Field(
        description="Largest height of the upper-surface centreline above the nose line [m]."
    )
    upper_crest_start: Length = Field(
        description="Distance aft where the upper surface reaches its largest height [m]."
    )
    upper_crest_end: Length = Field(
        description="Distance aft where the upper surface starts to fall towards the base [m]."
    )
    base_height: float = Field(
        ge=0.0,
        lt=20.0,
        description="Height of the upper-surface centreline above the nose line at the base [m].",
    )
    upper_section_exponent: float = Field(
        default=2.0,
        ge=1.0,
        le=10.0,
        description="Superellipse exponent of the upper cross-section (1 diamond, 2 ellipse) [-].",
    )

    @model_validator(mode="after")
    def _consistent(self):
        if not self.nose_width <= self.fuselage_width < self.maximum_width:
            raise ValueError(
                "widths must satisfy nose_width <= fuselage_width < maximum_width, got "
                f"{self.nose_width} <= {self.fuselage_width} < {self.maximum_width}"
            )
        if not self.fuselage_width_distance < self.length:
            raise ValueError(
                f"fuselage_width_distance = {self.fuselage_width_distance} must be less than "
                f"length = {self.length}"
            )
        if not 0.0 < self.upper_crest_start <= self.upper_crest_end < self.length:
            raise ValueError(
                "upper crest must satisfy 0 < upper_crest_start <= upper_crest_end < length, got "
                f"{self.upper_crest_start}, {self.upper_crest_end}, {self.length}"
            )
        if self.base_height > self.upper_surface_height:
            raise ValueError(
                f"base_height = {self.base_height} exceeds upper_surface_height = "
                f"{self.upper_surface_height}"
            )
        return self


class InletConfig(_Section):
    """External ramps, internal shoulders and the cowl lip (body side of the flowpath)."""

    ramp_angles_deg: list[Annotated[float, Field(gt=0.0, lt=30.0)]] = Field(
        min_length=1,
        max_length=4,
        description="Angles of the external ramps from the body x axis, increasing [deg].",
    )
    ramp_lengths: list[SmallLength] = Field(
        min_length=1, max_length=4, description="Length along x of each external ramp [m]."
    )
    shoulder_angles_deg: list[Annotated[float, Field(ge=-20.0, lt=30.0)]] = Field(
        max_length=4,
        description=(
            "Angle from the body x axis of the body-side wall after each shoulder, down to the "
            "isolator (which is parallel to x); positive descends aft [deg]."
        ),
    )
    shoulder_lengths: list[SmallLength] = Field(
        max_length=4, description="Length along x of each body-side segment after a shoulder [m]."
    )
    cowl_lip_distance: Length = Field(description="Distance aft of the nose of the cowl lip [m].")
    cowl_lip_depth: SmallLength = Field(
        description="Depth of the cowl lip below the nose line [m]."
    )
    cowl_thickness: SmallLength = Field(description="Thickness of the cowl aft of the lip [m].")
    cowl_outer_angle_deg: float = Field(
        gt=0.0, lt=45.0, description="Outer-surface angle of the cowl-lip wedge from x [deg]."
    )

    @model_validator(mode="after")
    def _consistent(self):
        if len(self.ramp_angles_deg) != len(self.ramp_lengths):
            raise ValueError(
                f"ramp_angles_deg has {len(self.ramp_angles_deg)} entries but ramp_lengths has "
                f"{len(self.ramp_lengths)}"
            )
        if len(self.shoulder_angles_deg) != len(self.shoulder_lengths):
            raise ValueError(
                f"shoulder_angles_deg has {len(self.shoulder_angles_deg)} entries but "
                f"shoulder_lengths has {len(self.shoulder_lengths)}"
            )
        if any(
            b <= a for a, b in zip(self.ramp_angles_deg, self.ramp_angles_deg[1:], strict=False)
        ):
            raise ValueError(f"ramp_angles_deg = {self.ramp_angles_deg} must increase")
        return self


class IsolatorConfig(_Section):
    """Constant-area isolator, parallel to the body x axis (stations 2 to 3)."""

    height: SmallLength = Field(description="Duct height between body-side wall and cowl [m].")
    length: SmallLength = Field(description="Length along x [m].")


class CombustorConfig(_Section):
    """Constant-area section (stations 3 to 4), then a diverging section (4 to 5)."""

    constant_area_length: SmallLength = Field(description="Length of the constant-area part [m].")
    divergent_length: SmallLength = Field(description="Length of the diverging part [m].")
    divergence_angle_deg: float = Field(
        gt=0.0, lt=15.0, description="Divergence of the body-side wall from x [deg]."
    )


class InjectorConfig(_Section):
    """One row of sonic hydrogen injectors on one wall."""

    distance_from_combustor_entrance: SmallLength = Field(
        description="Distance of the injector row downstream of station 3 [m], upstream of 5."
    )
    diameter: float = Field(gt=0.0, lt=0.5, description="Port diameter [m].")
    ports_per_metre: float = Field(gt=0.0, lt=1000.0, description="Ports per metre of width [1/m].")
    wall: Literal["body", "cowl"] = Field(description="Wall that carries the injector row.")
    exit_mach: float = Field(default=1.0, ge=1.0, lt=5.0, description="Jet exit Mach number [-].")
    fuel_stagnation_temperature: float = Field(
        gt=20.0, lt=2000.0, description="Stagnation temperature of the hydrogen [K]."
    )


class NozzleConfig(_Section):
    """Internal nozzle between body and cowl (5 to 6), then the open afterbody (6 to 7)."""

    body_angle_deg: float = Field(
        gt=0.0, lt=45.0, description="Body-side wall angle, rising aft, from x [deg]."
    )
    cowl_angle_deg: float = Field(
        ge=0.0, lt=30.0, description="Cowl-side wall angle, descending aft, from x [deg]."
    )
    internal_length: SmallLength = Field(description="Length along x of stations 5 to 6 [m].")
    afterbody_angle_deg: float = Field(
        gt=0.0, lt=45.0, description="Afterbody angle, rising aft, from x, to station 7 [deg]."
    )
    cowl_boattail_angle_deg: float = Field(
        gt=0.0,
        lt=60.0,
        description="Closing angle of the cowl outer surface at its trailing edge [deg].",
    )


class EngineConfig(_Section):
    """The 2-D engine module on the underside, centred on the symmetry plane."""

    width: SmallLength = Field(description="Width of the flowpath between the sidewalls [m].")
    sidewall_thickness: float = Field(gt=0.0, lt=1.0, description="Engine sidewall thickness [m].")
    inlet: InletConfig
    isolator: IsolatorConfig
    combustor: CombustorConfig
    injectors: InjectorConfig
    nozzle: NozzleConfig

    @model_validator(mode="after")
    def _consistent(self):
        # the injector row may sit in either part of the combustor (station 3 to 5): a row
        # in the diverging part burns in a flow already expanded (scram) or diffused (ram)
        combustor_length = self.combustor.constant_area_length + self.combustor.divergent_length
        if self.injectors.distance_from_combustor_entrance >= combustor_length:
            raise ValueError(
                "injectors.distance_from_combustor_entrance = "
                f"{self.injectors.distance_from_combustor_entrance} must lie inside the "
                f"combustor, upstream of station 5 (constant_area_length + divergent_length "
                f"= {combustor_length:g})"
            )
        return self


class WingConfig(_Section):
    """Trapezoidal wings on the fuselage chines, with trailing-edge elevons."""

    root_leading_edge_distance: Length = Field(description="Distance aft of the root LE [m].")
    root_chord: SmallLength = Field(description="Chord at the root [m].")
    tip_chord: SmallLength = Field(description="Chord at the tip [m].")
    leading_edge_sweep_deg: float = Field(ge=0.0, lt=85.0, description="LE sweep [deg].")
    thickness_ratio: Fraction = Field(description="Thickness over chord, diamond section [-].")
    elevon_chord_fraction: Fraction = Field(description="Elevon chord over local chord [-].")
    elevon_chord: SmallLength | None = Field(
        default=None,
        description="Constant elevon chord [m] (hinge at constant x when the trailing edge is "
        "unswept); replaces elevon_chord_fraction when given.",
    )
    elevon_deflection_limit_deg: float = Field(
        gt=0.0, le=45.0, description="Largest elevon deflection either way [deg]."
    )

    @model_validator(mode="after")
    def _elevon_fits(self) -> WingConfig:
        if self.elevon_chord is not None and not self.elevon_chord < self.tip_chord:
            raise ValueError(
                f"elevon_chord = {self.elevon_chord} must be less than tip_chord = "
                f"{self.tip_chord} (the wing keeps a fixed part at the tip)"
            )
        return self


class TailConfig(_Section):
    """Two vertical tails on the fuselage upper surface, with trailing-edge rudders."""

    lateral_position: SmallLength = Field(description="Distance of each tail root from y = 0 [m].")
    root_leading_edge_distance: Length = Field(description="Distance aft of the root LE [m].")
    root_chord: SmallLength = Field(description="Chord at the root [m].")
    tip_chord: SmallLength = Field(description="Chord at the tip [m].")
    height: SmallLength = Field(description="Span of each tail above its root [m].")
    leading_edge_sweep_deg: float = Field(ge=0.0, lt=85.0, description="LE sweep [deg].")
    thickness_ratio: Fraction = Field(description="Thickness over chord, diamond section [-].")
    rudder_chord_fraction: Fraction = Field(description="Rudder chord over local chord [-].")
    rudder_deflection_limit_deg: float = Field(
        gt=0.0, le=45.0, description="Largest rudder deflection either way [deg]."
    )


class MassConfig(_Section):
    """Mass properties (paper Table 1): published masses, cg and specific inertias."""

    empty_mass: float = Field(gt=0.0, lt=1e7, description="Operational empty mass [kg].")
    maximum_fuel_mass: float = Field(gt=0.0, lt=1e7, description="Fuel mass, full tanks [kg].")
    center_of_mass_b: tuple[float, float, float] = Field(
        description="Centre of mass in body axes (x forward, y right, z down) [m]."
    )
    specific_inertia: dict[Literal["xx", "yy", "zz", "xz"], float] = Field(
        description="Inertias over mass, Ixx/m, Iyy/m, Izz/m, Ixz/m [m^2]."
    )

    @model_validator(mode="after")
    def _consistent(self):
        missing = {"xx", "yy", "zz", "xz"} - set(self.specific_inertia)
        if missing:
            raise ValueError(f"specific_inertia is missing {sorted(missing)}")
        xx, yy, zz = (self.specific_inertia[k] for k in ("xx", "yy", "zz"))
        if min(xx, yy, zz) <= 0.0 or xx + yy < zz or yy + zz < xx or zz + xx < yy:
            raise ValueError(
                f"specific_inertia = {dict(self.specific_inertia)} violates the triangle "
                "inequalities of a rigid body (each principal inertia positive and at most "
                "the sum of the other two)"
            )
        if not all(math.isfinite(c) for c in self.center_of_mass_b):
            raise ValueError(f"center_of_mass_b = {self.center_of_mass_b} must be finite")
        return self


class MeshConfig(_Section):
    """Resolution of the surface mesh."""

    panel_length: float = Field(
        default=0.5, gt=0.01, le=10.0, description="Target streamwise panel length [m]."
    )
    section_points: int = Field(
        default=12, ge=3, le=200, description="Points on each upper cross-section quarter [-]."
    )


class VehicleConfig(_Section):
    """A whole vehicle: the contents of one vehicle TOML file."""

    name: str = Field(min_length=1, description="Name shown in reports.")
    description: str = Field(default="", description="Free text.")
    body: BodyConfig
    engine: EngineConfig
    wing: WingConfig
    tail: TailConfig
    mass: MassConfig
    mesh: MeshConfig = MeshConfig()

    @model_validator(mode="after")
    def _consistent(self):
        body, engine, wing, tail = self.body, self.engine, self.wing, self.tail
        if engine.width + 2.0 * engine.sidewall_thickness > body.fuselage_width:
            raise ValueError(
                f"engine.width + 2 sidewall_thickness = "
                f"{engine.width + 2.0 * engine.sidewall_thickness} exceeds body.fuselage_width = "
                f"{body.fuselage_width}"
            )
        if wing.root_leading_edge_distance < body.fuselage_width_distance:
            raise ValueError(
                f"wing.root_leading_edge_distance = {wing.root_leading_edge_distance} lies ahead "
                f"of body.fuselage_width_distance = {body.fuselage_width_distance}, where the "
                "fuselage is still widening"
            )
        if wing.root_leading_edge_distance + wing.root_chord > body.length + 1e-9:
            raise ValueError(
                f"wing root trailing edge at {wing.root_leading_edge_distance + wing.root_chord} "
                f"lies aft of body.length = {body.length}"
            )
        if tail.root_leading_edge_distance + tail.root_chord > body.length + 1e-9:
            raise ValueError(
                f"tail root trailing edge at {tail.root_leading_edge_distance + tail.root_chord} "
                f"lies aft of body.length = {body.length}"
            )
        if tail.lateral_position > 0.5 * body.fuselage_width:
            raise ValueError(
                f"tail.lateral_position = {tail.lateral_position} lies outside the fuselage "
                f"half-width {0.5 * body.fuselage_width}"
            )
        x_cg = self.mass.center_of_mass_b[0]
        if not -body.length < x_cg < 0.0:
            raise ValueError(
                f"mass.center_of_mass_b[0] = {x_cg} must lie on the vehicle, in "
                f"(-{body.length}, 0) m (body x is negative aft of the nose)"
            )
        return self
