"""The vehicle: a validated vehicle file with its flowpath, mesh and mass properties."""

from __future__ import annotations

import functools
import hashlib
import json
import tomllib
from importlib import resources
from pathlib import Path

from pydantic import ValidationError

from hyperascent.errors import InputError
from hyperascent.vehicle.config import VehicleConfig
from hyperascent.vehicle.flowpath import Flowpath, build_flowpath
from hyperascent.vehicle.mass import MassProperties, mass_properties

__all__ = ["PRESETS", "Vehicle", "VehicleFileError"]

#: Names of the vehicle files shipped with the package (``vehicle/presets/NAME.toml``).
PRESETS = ("max1a", "max1b")


class VehicleFileError(InputError):
    """A vehicle file that cannot be read, or whose contents are invalid.

    Parameters
    ----------
    name : str
        The file and field (``"max1a.toml: engine.inlet.ramp_angles_deg[1]"``).
    value : object
        The offending value.
    allowed : str
        What the field must be.
    message : str, optional
        A full message replacing the default "name = value is outside ..." one
        (for missing and unknown fields).
    """

    def __init__(self, name: str, value: object, allowed: str, message: str | None = None):
        super().__init__(name, value, allowed)
        if message is not None:
            self.args = (message,)

    def __str__(self) -> str:
        return str(self.args[0])


def _field_path(location) -> str:
    parts = []
    for item in location:
        if isinstance(item, int):
            parts[-1] = f"{parts[-1]}[{item}]" if parts else f"[{item}]"
        else:
            parts.append(str(item))
    return ".".join(parts) or "vehicle file"


def _from_validation_error(error: ValidationError, source: str) -> VehicleFileError:
    errors = error.errors()
    # An unknown field (a typo) explains the missing one it usually comes with: report it first.
    errors.sort(key=lambda e: e["type"] != "extra_forbidden")
    first = errors[0]
    name = f"{source}: {_field_path(first['loc'])}"
    more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
    message = first["msg"].removeprefix("Value error, ")
    if first["type"] == "missing":
        return VehicleFileError(name, None, "required", f"{name} is missing: it is required{more}")
    if first["type"] == "extra_forbidden":
        return VehicleFileError(
            name, first["input"], "a known field", f"{name}: no such field (check spelling){more}"
        )
    value = first.get("input")
    if isinstance(value, dict):  # a consistency check across fields: its message says it all
        return VehicleFileError(name, None, message, f"{name}: {message}{more}")
    return VehicleFileError(name, value, message + more)


class Vehicle:
    """A vehicle built from a validated vehicle file.

    Parameters
    ----------
    config : VehicleConfig
        The validated contents of a vehicle file.
    source : str
        Where the configuration came from (file path or preset name), for messages.

    Raises
    ------
    InputError
        If the parameters describe an impossible geometry (see
        :func:`hyperascent.vehicle.flowpath.build_flowpath`).
    """

    def __init__(self, config: VehicleConfig, source: str = "<config>"):
        self.config = config
        self.source = source
        try:
            self._flowpath = build_flowpath(config)
        except InputError as error:
            raise VehicleFileError(f"{source}: {error.name}", error.value, error.allowed) from None

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_file(cls, path) -> Vehicle:
        """Read and validate a vehicle TOML file.

        Parameters
        ----------
        path : str or os.PathLike
            The vehicle file.

        Returns
        -------
        Vehicle
            The vehicle.

        Raises
        ------
        VehicleFileError
            If the file is missing, is not valid TOML, or a field is missing,
            unknown, out of range or inconsistent; the message names the file
            and the field.
        """
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise VehicleFileError("vehicle file", str(path), "an existing file") from None
        except OSError as error:
            raise VehicleFileError(
                "vehicle file", str(path), f"a readable file ({error})"
            ) from None
        return cls.from_toml(text, source=str(path))

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>") -> Vehicle:
        """Build a vehicle from the text of a vehicle TOML file.

        Parameters
        ----------
        text : str
            TOML text.
        source : str
            Name used in error messages.

        Returns
        -------
        Vehicle
            The vehicle.
        """
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise VehicleFileError(f"{source}: TOML syntax", str(error), "valid TOML") from None
        try:
            config = VehicleConfig.model_validate(data)
        except ValidationError as error:
            raise _from_validation_error(error, source) from None
        return cls(config, source)

    @classmethod
    def from_preset(cls, name: str) -> Vehicle:
        """Load a vehicle shipped with the package.

        Parameters
        ----------
        name : str
            ``"max1a"`` (inlet designed for Mach 7-11) or ``"max1b"`` (Mach 5-7).

        Returns
        -------
        Vehicle
            The vehicle.
        """
        key = str(name).lower().replace("-", "").replace("_", "")
        if key not in PRESETS:
            raise VehicleFileError("vehicle preset", name, f"one of {', '.join(PRESETS)}")
        text = resources.files("hyperascent.vehicle.presets").joinpath(f"{key}.toml").read_text(
            encoding="utf-8"
        )
        return cls.from_toml(text, source=f"preset {key}")

    # ------------------------------------------------------------------ derived data

    @property
    def name(self) -> str:
        """Name of the vehicle (from its file)."""
        return self.config.name

    @property
    def flowpath(self) -> Flowpath:
        """The 2-D engine flowpath in the symmetry plane."""
        return self._flowpath

    @functools.cached_property
    def file_hash(self) -> str:
        """SHA-256 of the validated parameters (canonical JSON): the vehicle's identity."""
        canonical = json.dumps(self.config.model_dump(mode="json"), sort_keys=True)
        return hashlib.sha256(canonical.encode()).hexdigest()

    def mass_properties(self, fuel_fraction: float) -> MassProperties:
        """Mass, centre of mass and inertia tensor at a fuel load.

        Parameters
        ----------
        fuel_fraction : float
            Fuel on board over the maximum fuel load [-], in [0, 1].

        Returns
        -------
        MassProperties
            See :func:`hyperascent.vehicle.mass.mass_properties`.
        """
        return mass_properties(self.config.mass, fuel_fraction)

    def mesh(self, panel_length: float | None = None, section_points: int | None = None):
        """Return the closed triangular surface mesh of the whole vehicle.

        The mesh at the file's own resolution (``[mesh]`` section) is built
        once and cached on the vehicle.

        Parameters
        ----------
        panel_length : float, optional
            Largest streamwise and spanwise panel size [m]; default from the file.
        section_points : int, optional
            Points on each upper cross-section quadrant [-]; default from the file.

        Returns
        -------
        hyperascent.vehicle.geometry.SurfaceMesh
            See :func:`hyperascent.vehicle.geometry.build_mesh`.
        """
        from hyperascent.vehicle.geometry import build_mesh

        default = self.config.mesh
        panel_length = default.panel_length if panel_length is None else float(panel_length)
        section_points = default.section_points if section_points is None else section_points
        cache = self.__dict__.setdefault("_mesh_cache", {})
        key = (panel_length, section_points)
        if key in cache:
            return cache[key]
        mesh = build_mesh(self.config, self._flowpath, panel_length, section_points)
        if key == (default.panel_length, default.section_points):
            cache[key] = mesh
        return mesh

    def export_stl(self, path, panel_length: float | None = None) -> Path:
        """Write the surface mesh as a binary STL file (body axes, metres).

        Parameters
        ----------
        path : str or os.PathLike
            File to write.
        panel_length : float, optional
            Largest panel size [m]; default from the file.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        path = Path(path)
        self.mesh(panel_length).to_trimesh().export(path, file_type="stl")
        return path

    def __repr__(self) -> str:
        return f"Vehicle({self.name!r}, source={self.source!r})"


def load_vehicle(reference: str, field: str = "vehicle") -> Vehicle:
    """Load a vehicle named by a preset name or by the path of a TOML vehicle file.

    Parameters
    ----------
    reference : str
        ``"max1a"``, ``"max1b"`` or a path (anything ending in ``.toml``, holding
        a path separator, or naming an existing file).
    field : str
        The name shown in the error (``"--vehicle"`` on the command line).

    Returns
    -------
    Vehicle

    Raises
    ------
    VehicleFileError
        If the name is neither a preset nor a readable, valid vehicle file.
    """
    path = Path(reference)
    if path.suffix.lower() == ".toml" or path.exists() or any(c in reference for c in "/\\"):
        if not path.is_file():
            raise VehicleFileError(
                field, reference,
                f"an existing vehicle file, or a preset name ({', '.join(PRESETS)})")
        return Vehicle.from_file(path)
    try:
        return Vehicle.from_preset(reference)
    except VehicleFileError:
        raise VehicleFileError(
            field, reference,
            f"a preset name ({', '.join(PRESETS)}) or the path of a .toml vehicle file",
        ) from None
