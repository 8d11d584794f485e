"""Validated, frozen configuration of a slabtrack simulation.

A configuration is a TOML file with the sections ``[track]``, ``[rail]``,
``[pads]``, ``[slab]``, ``[bearings]``, ``[vehicle]``, ``[contact]``,
``[irregularity]``, ``[solver]`` and ``[output]``.  Every physical value is a
number in SI units or a string with units (``"80 km/h"``), converted once
here.  Unknown keys are errors, with a suggestion.  A value slabtrack chooses is
spelled ``"auto"`` (``slab.segment_length = "continuous"``); the impossible numbers
that meant it before (``0``, a negative offset) still load, with a
:class:`ConfigDeprecationWarning`.  The defaults are the paper's base case
(theory §7.2).
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import os
import sys
import tomllib
import warnings
from collections.abc import Callable
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    model_validator,
)

from .irregularity import CONFIG_KINDS
from .units import to_si

G = 9.81
"""Gravitational acceleration [m/s^2]."""

PRESETS = ("paper", "hussein-hunt-2006")
"""Names of the shipped presets (``src/slabtrack/presets/*.toml``)."""


class ConfigError(ValueError):
    """A configuration that cannot be used; ``problems`` lists (key, value, message)."""

    def __init__(self, problems: list[tuple[str, Any, str]]):
        self.problems = problems
        lines = [f"{key} = {value!r}: {message}" for key, value, message in problems]
        super().__init__("invalid configuration:\n  " + "\n  ".join(lines))


def _quantity(unit: str) -> Any:
    return Annotated[float, BeforeValidator(partial(to_si, unit=unit))]


def _quantity_list(unit: str) -> Any:
    def convert(values: Any) -> Any:
        if not isinstance(values, list | tuple):
            raise ValueError(f"expected a list of quantities in {unit}, got {values!r}")
        return [to_si(v, unit) for v in values]

    return Annotated[list[float], BeforeValidator(convert)]


Length = _quantity("m")
Mass = _quantity("kg")
Speed = _quantity("m/s")
Time = _quantity("s")
Frequency = _quantity("Hz")
BendingStiffness = _quantity("N*m^2")
MassPerLength = _quantity("kg/m")
LayerStiffness = _quantity("N/m^2")
LayerDamping = _quantity("N*s/m^2")
Stiffness = _quantity("N/m")
Damping = _quantity("N*s/m")
Inertia = _quantity("kg*m^2")
Force = _quantity("N")
Angle = _quantity("rad")


class ConfigDeprecationWarning(UserWarning):
    """A configuration spelling that still loads but will be an error in a later version.

    A :class:`UserWarning` (not a :class:`DeprecationWarning`) so that it is shown by
    default: the person who must act on it is the author of the TOML file.
    """


def _auto_quantity(
    unit: str,
    word: str = "auto",
    *,
    meaning: str = "",
    minimum: float | None = None,
    strict: bool = True,
    legacy: tuple[str, Callable[[float], bool], str] | None = None,
    legacy_error: bool = False,
) -> Any:
    """A quantity in ``unit``, or the string ``word`` (``"auto"``: chosen by slabtrack).

    Parameters
    ----------
    unit : str
        SI unit of the number (:func:`slabtrack.units.to_si`).
    word : str
        The string that stands for the automatic value, e.g. ``"auto"``, ``"continuous"``.
    meaning : str
        What ``word`` means, for the messages.
    minimum : float, optional
        Smallest number allowed (``strict``: the number must exceed it).
    strict : bool
        Whether ``minimum`` itself is excluded.
    legacy : (key, test, spelling), optional
        A number that meant ``word`` before ``word`` existed (``test(number)`` true, e.g.
        ``0``): it loads as ``word`` with a :class:`ConfigDeprecationWarning` naming the
        key ``key`` and the new spelling.
    legacy_error : bool
        The legacy number is an error instead (it is a plausible typing slip).
    """

    def convert(value: Any) -> Any:
        if value == word:
            return word
        number = to_si(value, unit)
        if legacy is not None and legacy[1](number):
            key, _, spelling = legacy
            if legacy_error:
                raise ValueError(
                    f"{spelling} no longer means {meaning}: write {key} = \"{word}\" for "
                    "that, or give a value > 0"
                )
            warnings.warn(
                f"{key} = {value!r}: {spelling} is the old spelling of \"{word}\" ({meaning}); "
                f"it loads as \"{word}\" but will be an error in a later version: write "
                f"{key} = \"{word}\"",
                ConfigDeprecationWarning,
                stacklevel=_caller_level(),
            )
            return word
        if minimum is not None and (number <= minimum if strict else number < minimum):
            bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
            raise ValueError(f"must be {bound}, or \"{word}\" ({meaning})")
        return number

    return Annotated[Literal[word] | float, BeforeValidator(convert)]  # type: ignore[valid-type]


def _caller_level() -> int:
    """``stacklevel`` of the first frame outside slabtrack and pydantic (the user's code)."""
    package, pydantic = str(Path(__file__).parent), f"{os.sep}pydantic{os.sep}"
    frame, level = sys._getframe(1), 1
    while frame is not None and (
        frame.f_code.co_filename.startswith(package) or pydantic in frame.f_code.co_filename
    ):
        frame, level = frame.f_back, level + 1
    return level


def _is_zero(number: float) -> bool:
    return number == 0


def _is_negative(number: float) -> bool:
    return number < 0


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_booleans(cls, data: Any) -> Any:
        """``true``/``false`` is not a number (pydantic would read it as 1 or 0)."""
        if isinstance(data, dict):
            for name, value in data.items():
                field = cls.model_fields.get(name)
                if isinstance(value, bool) and field is not None and field.annotation in (
                    int, float,
                ):  # fmt: skip
                    raise _Problems([(f"{_section_name(cls)}{name}", value,
                                      "must be a number, not true or false")])  # fmt: skip
        return data


def _section_name(cls: type) -> str:
    """``"vehicle."`` for VehicleConfig (the dotted prefix of its keys)."""
    for name, field in SimulationConfig.model_fields.items():
        if field.annotation is cls:
            return f"{name}."
    return ""


Layout = Literal["continuous", "discrete"]


TrackType = Literal["floating_slab", "direct_fixation"]


class TrackConfig(_Section):
    """Geometry and mesh of the finite track."""

    type: TrackType = Field(
        "floating_slab",
        description="floating_slab: rail on pads on a slab on bearings; direct_fixation: the "
        "same rail on the same pads on a rigid invert (no slab; [slab], [bearings] unused)",
    )
    length: Length = Field(50.0, gt=0, description="track length L [m]")
    element_length: Length = Field(0.5, gt=0, description="beam element length l [m]")
    ends: Literal["free", "pinned", "clamped"] = Field(
        "free", description="end conditions of rail and slab: free, pinned or clamped"
    )

    @property
    def n_elements(self) -> int:
        """Number of elements ``L / l``."""
        return round(self.length / self.element_length)


class RailConfig(_Section):
    """The rail beam (all rails the 2-D model stands for)."""

    bending_stiffness: BendingStiffness = Field(6.65e6, gt=0, description="EI1 [N m^2]")
    mass: MassPerLength = Field(60.34, gt=0, description="mass per length m1 [kg/m]")


class PadsConfig(_Section):
    """Rail pads between rail and slab, per metre of track."""

    stiffness: LayerStiffness = Field(40e6, gt=0, description="k1 [N/m per m of track]")
    damping: LayerDamping = Field(6.3e3, ge=0, description="c1 [N s/m per m of track]")
    layout: Layout = Field(
        "continuous",
        description="continuous layer, or discrete pads of k1*spacing, c1*spacing",
    )
    spacing: Length = Field(0.6, gt=0, description="fastener spacing for discrete pads [m]")
    offset: _auto_quantity(
        "m", meaning="the first pad at spacing / 2", minimum=0.0, strict=False,
        legacy=("pads.offset", _is_negative, "a negative offset"),
    ) = Field(
        "auto", description="position of the first discrete pad [m]; auto: spacing / 2"
    )  # fmt: skip


class SlabConfig(_Section):
    """The floating slab; EI and mass scale with thickness from the reference thickness."""

    reference_bending_stiffness: BendingStiffness = Field(
        233.3e6, gt=0, description="EI2 at the reference thickness [N m^2]"
    )
    reference_mass: MassPerLength = Field(
        3500.0, gt=0, description="m2 at the reference thickness [kg/m]"
    )
    reference_thickness: Length = Field(
        0.3, gt=0, description="thickness d0 of the EI2, m2 above [m]"
    )
    thickness: Length = Field(0.3, gt=0, description="slab thickness d: EI2 ~ d^3, m2 ~ d [m]")
    segment_length: _auto_quantity(
        "m", "continuous", meaning="one slab without joints", minimum=0.0,
        legacy=("slab.segment_length", _is_zero, "0"),
    ) = Field(
        "continuous",
        description="length of discontinuous slab segments [m]; continuous: one slab, no joints",
    )  # fmt: skip

    @property
    def bending_stiffness(self) -> float:
        """EI2 at the slab thickness [N m^2]."""
        return self.reference_bending_stiffness * (self.thickness / self.reference_thickness) ** 3

    @property
    def mass(self) -> float:
        """m2 at the slab thickness [kg/m]."""
        return self.reference_mass * self.thickness / self.reference_thickness


class BearingsConfig(_Section):
    """Slab bearings between slab and the tunnel floor, per metre of track."""

    stiffness: LayerStiffness = Field(50e6, gt=0, description="k2 [N/m per m of track]")
    damping: LayerDamping = Field(41.8e3, ge=0, description="c2 [N s/m per m of track]")
    layout: Layout = Field(
        "continuous",
        description="continuous layer, or discrete bearings of k2*spacing, c2*spacing",
    )
    spacing: Length = Field(1.0, gt=0, description="bearing spacing for discrete bearings [m]")
    offset: _auto_quantity(
        "m", meaning="the first bearing at spacing / 2", minimum=0.0, strict=False,
        legacy=("bearings.offset", _is_negative, "a negative offset"),
    ) = Field(
        "auto", description="position of the first discrete bearing [m]; auto: spacing / 2"
    )  # fmt: skip


class VehicleConfig(_Section):
    """The moving load: a train of 10-DOF vehicles, or prescribed moving forces.

    Default data: the Manchester benchmark vehicle (Iwnicki 1998, Vehicle System
    Dynamics 30:295-313) reduced to 2-D by summing both sides (theory §3.2).
    """

    model: Literal["manchester", "wheelset", "moving_load"] = Field(
        "manchester",
        description="manchester: 10-DOF vehicles; wheelset: one unsprung mass wheelset_mass "
        "pressed down by the constant force axle_load * g; moving_load: constant forces",
    )
    speed: Speed = Field(80 / 3.6, ge=0, description="constant speed v [m/s]")
    axle_load: _auto_quantity(
        "kg", meaning="the vehicle data as given, unscaled", minimum=0.0,
        legacy=("vehicle.axle_load", _is_zero, "0"), legacy_error=True,
    ) = Field(
        11000.0,
        description="axle load [kg]; the car body mass and pitch inertia are scaled to give it; "
        "auto: the vehicle data as given, (Mc + 2 Mt + 4 Mw) / 4",
    )  # fmt: skip
    count: int = Field(1, ge=1, le=64, description="number of vehicles in the train")
    spacing: Length = Field(
        0.0, ge=0, description="distance between the centres of consecutive vehicles [m]"
    )
    start_position: Length = Field(
        1.0, ge=0, description="position of the rearmost axle (or load) at t = 0 [m]"
    )
    end_position: _auto_quantity(
        "m", meaning="the track length minus vehicle.start_position", minimum=0.0,
        legacy=("vehicle.end_position", _is_zero, "0"),
    ) = Field(
        "auto",
        description="position of the leading axle (or load) when the run ends [m]; "
        "auto: track length minus start_position",
    )  # fmt: skip
    car_body_mass: Mass = Field(32000.0, gt=0, description="Mc [kg] (before axle-load scaling)")
    car_body_pitch_inertia: Inertia = Field(1.97e6, gt=0, description="Jc [kg m^2]")
    bogie_mass: Mass = Field(2615.0, gt=0, description="Mt [kg]")
    bogie_pitch_inertia: Inertia = Field(1476.0, gt=0, description="Jt [kg m^2]")
    wheelset_mass: Mass = Field(1813.0, gt=0, description="Mw [kg]")
    primary_stiffness: Stiffness = Field(2.4e6, gt=0, description="Kp per wheelset [N/m]")
    primary_damping: Damping = Field(8e3, ge=0, description="Cp per wheelset [N s/m]")
    secondary_stiffness: Stiffness = Field(0.86e6, gt=0, description="Ks per bogie [N/m]")
    secondary_damping: Damping = Field(40e3, ge=0, description="Cs per bogie [N s/m]")
    bogie_semi_spacing: Length = Field(
        9.5, gt=0, description="lc: half the bogie centre distance [m]"
    )
    semi_wheelbase: Length = Field(1.28, gt=0, description="lt: half the bogie wheelbase [m]")
    loads: _quantity_list("N") = Field(
        [1000.0], description="moving_load model: magnitudes of the moving forces [N]"
    )
    load_offsets: _quantity_list("m") = Field(
        [0.0], description="moving_load model: position of each force behind the first [m]"
    )
    load_frequency: Frequency = Field(
        0.0, ge=0, description="moving_load model: forces vary as cos(2 pi f t) [Hz]"
    )

    @property
    def natural_axle_load(self) -> float:
        """(Mc + 2 Mt + 4 Mw) / 4 of the unscaled data [kg]."""
        return (self.car_body_mass + 2 * self.bogie_mass + 4 * self.wheelset_mass) / 4

    @property
    def axle_mass(self) -> float:
        """The axle load in force [kg]: ``axle_load``, or the natural one when it is auto."""
        return self.natural_axle_load if self.axle_load == "auto" else self.axle_load

    @property
    def car_body_scale(self) -> float:
        """Factor on Mc and Jc that gives the requested axle load (1 when axle_load = auto)."""
        if self.axle_load == "auto":
            return 1.0
        return (4 * self.axle_load - 2 * self.bogie_mass - 4 * self.wheelset_mass) / (
            self.car_body_mass
        )

    @property
    def vehicle_length(self) -> float:
        """Distance between the first and the last axle of one vehicle [m]."""
        if self.model == "wheelset":
            return 0.0
        return 2 * (self.bogie_semi_spacing + self.semi_wheelbase)

    @property
    def wheelsets_per_vehicle(self) -> int:
        """Wheelsets of one vehicle: 4 (manchester), 1 (wheelset), 0 (moving loads)."""
        return {"manchester": 4, "wheelset": 1}.get(self.model, 0)

    @property
    def dofs_per_vehicle(self) -> int:
        """Degrees of freedom of one vehicle: 10 (manchester), 1 (wheelset), 0."""
        return {"manchester": 10, "wheelset": 1}.get(self.model, 0)

    @property
    def static_axle_force(self) -> float:
        """Static force of one wheelset on the rail [N] (axle load times g)."""
        return self.axle_mass * G

    @property
    def axle_spread(self) -> float:
        """Distance between the leading and the rearmost axle or load of the train [m]."""
        if self.model == "moving_load":
            return max(self.load_offsets) - min(self.load_offsets)
        return self.vehicle_length + (self.count - 1) * self.spacing


class ContactConfig(_Section):
    """Wheel-rail contact: nonlinear Hertz spring per wheel (theory §4)."""

    wheel_radius: Length = Field(0.46, gt=0, description="wheel rolling radius R [m]")
    profile: Literal["new", "worn"] = Field(
        "new", description="wheel profile for G(R): new conical or worn tread"
    )
    coefficient: _auto_quantity(
        "N/m^1.5", meaning="C_H from wheel_radius and profile", minimum=0.0,
        legacy=("contact.coefficient", _is_zero, "0"),
    ) = Field(
        "auto", description="Hertz constant C_H per wheel [N/m^1.5]; auto: from R and profile"
    )  # fmt: skip
    wheels_per_axle: int = Field(
        2, ge=1, le=2, description="wheels in parallel per axle: 2 (whole track) or 1 (one rail)"
    )


IrregularityType = Literal[CONFIG_KINDS]  # the kind names have one home: irregularity.py


ROUGHNESS_NAMES = ("iso3095", "cnossos_average")
"""Literature rail roughness spectra (``slabtrack.irregularity.ROUGHNESS_SPECTRA``)."""

RoughnessName = Literal["none", "file", "iso3095", "cnossos_average"]


class IrregularityConfig(_Section):
    """Vertical rail surface irregularity r(x), positive downward (theory §5)."""

    type: IrregularityType = Field("smooth", description="kind of irregularity")
    amplitude: Length = Field(0.0, ge=0, description="harmonic: amplitude [m]")
    wavelength: Length = Field(1.0, gt=0, description="harmonic: wavelength [m]")
    depth: Length = Field(0.0, ge=0, description="cosine dip/bump: depth or height [m]")
    length: Length = Field(1.0, gt=0, description="cosine dip/bump, dipped joint: length [m]")
    position: Length = Field(25.0, ge=0, description="defect start (cosine) or centre (joint) [m]")
    angle: Angle = Field(0.0, ge=0, description="dipped joint: total dip angle [rad]")
    track_class: int = Field(4, ge=1, le=6, description="fra: US FRA track class 1..6")
    level: Literal["low", "high"] = Field("low", description="german: low or high disturbance")
    wavelength_min: Length = Field(1.0, gt=0, description="fra, german: shortest wavelength [m]")
    wavelength_max: Length = Field(80.0, gt=0, description="fra, german: longest wavelength [m]")
    n_waves: int = Field(2000, ge=1, le=100000, description="fra, german: number of harmonics")
    seed: int = Field(0, ge=0, description="fra, german, roughness: seed of the phases")
    file: str = Field("", description="csv: path of a profile with columns x [m], r [m]")
    roughness: RoughnessName = Field(
        "none",
        description="short-wave rail roughness added to the profile: none, iso3095, "
        "cnossos_average (literature band levels) or file (roughness_file); with fra or "
        "german it covers the wavelengths below wavelength_min",
    )
    roughness_file: str = Field(
        "", description="roughness = file: CSV of 1/3-octave wavelength band levels "
        "(header wavelength_cm or wavelength_m, level_db) [dB re 1 um], EN 15610 style",
    )  # fmt: skip
    roughness_waves_per_band: int = Field(
        100, ge=1, le=10000,
        description="harmonics per 1/3-octave wavelength band of the synthesised roughness",
    )  # fmt: skip
    roughness_wavelength_min: _auto_quantity("m") = Field(
        "auto", description="shortest roughness wavelength synthesised [m]; auto: the "
        "spectrum's shortest band",
    )  # fmt: skip


class SolverConfig(_Section):
    """Time integration (Newmark) and contact iteration settings."""

    time_step: Time = Field(1e-4, gt=0, description="Newmark time step dt [s]")
    beta: float = Field(0.25, gt=0, le=0.5, description="Newmark beta (1/4: average acceleration)")
    gamma: float = Field(
        0.5, ge=0.5, le=1.0, description="Newmark gamma (1/2: no numerical damping)"
    )
    duration: _auto_quantity(
        "s", meaning="run until the leading axle reaches vehicle.end_position", minimum=0.0,
        legacy=("solver.duration", _is_zero, "0"),
    ) = Field(
        "auto",
        description="simulated time [s]; auto: until the leading axle reaches end_position",
    )  # fmt: skip
    start: Literal["moving", "static"] = Field(
        "moving",
        description="initial state: static equilibrium with the quasi-static velocities of "
        "the moving load (moving), or static equilibrium at rest (static)",
    )
    contact_tolerance: float = Field(
        1e-12, gt=0, lt=1e-3, description="Newton tolerance on the Hertz compression (relative)"
    )
    max_iterations: int = Field(50, ge=1, le=1000, description="Newton iterations per step")
    displacement_limit: Length = Field(
        1.0, gt=0, description="a displacement beyond this [m] stops the run as diverged"
    )
    backend: Literal["numba", "python"] = Field(
        "numba", description="numba: compiled step loop; python: the same loop, interpreted"
    )


class OutputConfig(_Section):
    """What is recorded."""

    sensors: _quantity_list("m") = Field(
        [], description="sensor positions along the track [m]; empty: mid-track"
    )
    sample_interval: _auto_quantity(
        "s", meaning="a sample every time step", minimum=0.0,
        legacy=("output.sample_interval", _is_zero, "0"),
    ) = Field("auto", description="output sampling interval [s]; auto: every time step")
    moment_recovery: Literal["equilibrium", "curvature"] = Field(
        "equilibrium",
        description="bending moments from element equilibrium (end forces and the element's "
        "own loads; accurate to about O(l^4)), or from the Hermite curvature -EI w'' "
        "(mean of the two elements at a node; O(l^2), 4 % low on the rail at 0.5 m), "
        "the rule of slabtrack 0.1.0 and of most beam-element post-processors, kept "
        "for comparison with them",
    )


class IsolationConfig(_Section):
    """Vibration isolation analysis (``slabtrack isolation``): reference, bands, pass-by."""

    reference: str = Field(
        "direct_fixation",
        description="reference track: direct_fixation (the same rail and pads on a rigid "
        "invert), or the path of a TOML file whose track sections are the reference",
    )
    band_min: Frequency = Field(1.0, gt=0, description="lowest 1/3-octave band, nominal [Hz]")
    band_max: Frequency = Field(250.0, gt=0, description="highest 1/3-octave band, nominal [Hz]")
    frequency_step: _auto_quantity("Hz") = Field(
        "auto",
        description="narrow-band resolution [Hz]; auto: min(0.1 Hz, v / (10 x axle spread)), "
        "and at least 16 points in every band",
    )
    roughness: str = Field(
        "literature",
        description="rail roughness used when [irregularity] gives none (a smooth rail): a "
        "spectrum name of irregularity.roughness, or literature (the default spectrum)",
    )
    passby: bool = Field(True, description="also run the time-domain pass-by on both tracks")
    passby_element_length: _auto_quantity("m") = Field(
        "auto",
        description="element length of the pass-by runs [m]; auto: the configured one, refined "
        "so that the mesh-passing frequency v / l lies above the highest band",
    )
    passby_time_step: _auto_quantity("s") = Field(
        "auto",
        description="time step of the pass-by runs [s]; auto: the configured one, enlarged up to "
        "what the contact, the mesh and the highest band allow",
    )
    end_margin: Length = Field(
        5.0, ge=0, description="pass-by spectra use the time when every axle is this far "
        "from both track ends [m]",
    )  # fmt: skip
    welch_segment: _auto_quantity("s") = Field(
        "auto", description="Welch segment of the pass-by spectra [s]; auto: min(window, 2 s)"
    )


class SimulationConfig(_Section):
    """The complete configuration of one run."""

    track: TrackConfig = TrackConfig()
    rail: RailConfig = RailConfig()
    pads: PadsConfig = PadsConfig()
    slab: SlabConfig = SlabConfig()
    bearings: BearingsConfig = BearingsConfig()
    vehicle: VehicleConfig = VehicleConfig()
    contact: ContactConfig = ContactConfig()
    irregularity: IrregularityConfig = IrregularityConfig()
    solver: SolverConfig = SolverConfig()
    output: OutputConfig = OutputConfig()
    isolation: IsolationConfig = IsolationConfig()

    @model_validator(mode="after")
    def _check_consistency(self) -> SimulationConfig:
        problems = _magnitude_problems(self) or _consistency_problems(self) or _step_problems(self)
        if problems:
            raise _Problems(problems)
        return self

    # ---- derived values -------------------------------------------------
    @property
    def sensors(self) -> list[float]:
        """Sensor positions [m] (mid-track when none are given)."""
        return list(self.output.sensors) or [self.track.length / 2]

    @property
    def end_position(self) -> float:
        """Position of the leading axle or load at the end of the run [m]."""
        if self.vehicle.end_position == "auto":
            return self.track.length - self.vehicle.start_position
        return self.vehicle.end_position

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        if self.solver.duration != "auto":
            return self.solver.duration
        travel = self.end_position - self.vehicle.start_position - self.vehicle.axle_spread
        return travel / self.vehicle.speed

    @property
    def sample_interval(self) -> float:
        """Output sampling interval [s] (the time step when ``output.sample_interval`` is
        auto)."""
        if self.output.sample_interval == "auto":
            return self.solver.time_step
        return self.output.sample_interval

    def to_toml(self) -> str:
        """The complete configuration as commented TOML, in SI units."""
        return dump_toml(self)

    def digest(self) -> str:
        """SHA-256 of the configuration's canonical JSON (keys every value)."""
        text = json.dumps(self.model_dump(mode="json"), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def with_updates(self, updates: dict[str, Any]) -> SimulationConfig:
        """A validated copy with dotted keys set, e.g. ``{"slab.thickness": 0.2}``."""
        data = self.model_dump()
        for key, value in updates.items():
            _set_dotted(data, key, value)
        return validate(data)


class _Problems(ValueError):
    """Cross-field problems raised inside the validator (keeps their keys)."""

    def __init__(self, problems: list[tuple[str, Any, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{k}: {m}" for k, _, m in problems))


def _is_multiple(value: float, step: float) -> bool:
    ratio = value / step
    if not math.isfinite(ratio):  # a step of 1e-308 m: no whole number of them
        return False
    n = round(ratio)
    return n >= 1 and math.isclose(n * step, value, rel_tol=1e-9, abs_tol=1e-12)


def _consistency_problems(cfg: SimulationConfig) -> list[tuple[str, Any, str]]:
    """Checks across fields: geometry that must fit, bands that must be ordered."""
    p: list[tuple[str, Any, str]] = []
    trk, veh, irr = cfg.track, cfg.vehicle, cfg.irregularity
    if not _is_multiple(trk.length, trk.element_length):
        p.append(
            (
                "track.length",
                trk.length,
                f"must be a whole number of elements of track.element_length = "
                f"{trk.element_length} m",
            )
        )
    if trk.element_length > trk.length:
        p.append(("track.element_length", trk.element_length, "must not exceed track.length"))
    seg = cfg.slab.segment_length
    if seg != "continuous" and not (_is_multiple(seg, trk.element_length) and seg <= trk.length):
        p.append(
            (
                "slab.segment_length",
                seg,
                f"must be a whole number of elements ({trk.element_length} m) and at most "
                "the track length; \"continuous\" for a slab without joints",
            )
        )
    for i, x in enumerate(cfg.output.sensors):
        if not 0 <= x <= trk.length:
            p.append((f"output.sensors[{i}]", x, f"must lie on the track, 0 .. {trk.length} m"))
    if veh.model == "wheelset":
        if veh.axle_load == "auto":
            p.append(("vehicle.axle_load", "auto", "must be given for vehicle.model = 'wheelset' "
                      "(the wheelset model has no car body to take it from)"))  # fmt: skip
        if veh.count > 1 and veh.spacing <= 0:
            p.append((
                "vehicle.spacing", veh.spacing,
                f"with vehicle.count = {veh.count} wheelsets the distance between them must "
                "be > 0",
            ))  # fmt: skip
    elif veh.model == "manchester":
        if veh.count > 1 and veh.spacing < veh.vehicle_length:
            p.append(
                (
                    "vehicle.spacing",
                    veh.spacing,
                    f"with vehicle.count = {veh.count} the centre distance must be at least "
                    f"the axle spread of one vehicle, {veh.vehicle_length:g} m",
                )
            )
        if veh.axle_load != "auto" and veh.car_body_scale <= 0:
            p.append(
                (
                    "vehicle.axle_load",
                    veh.axle_load,
                    f"too small: bogies and wheelsets alone give "
                    f"{(2 * veh.bogie_mass + 4 * veh.wheelset_mass) / 4:g} kg per axle",
                )
            )
    else:
        if not veh.loads:
            p.append(("vehicle.loads", veh.loads, "give at least one moving force"))
        if len(veh.load_offsets) != len(veh.loads):
            p.append(
                (
                    "vehicle.load_offsets",
                    veh.load_offsets,
                    f"needs one offset per load ({len(veh.loads)} loads)",
                )
            )
    rear = veh.start_position
    front = rear + veh.axle_spread
    if front > trk.length:
        p.append(
            (
                "vehicle.start_position",
                rear,
                f"the train ({veh.axle_spread:g} m of axles) does not fit on the "
                f"{trk.length:g} m track at the start",
            )
        )
    end = cfg.end_position
    if end > trk.length:
        p.append(("vehicle.end_position", end, f"must lie on the track, 0 .. {trk.length} m"))
    if cfg.solver.duration == "auto":
        if veh.speed == 0:
            p.append(("solver.duration", "auto", "must be given (> 0) when vehicle.speed is 0"))
        elif end <= front and front <= trk.length:
            p.append(
                (
                    "vehicle.end_position",
                    end,
                    f"must lie ahead of the leading axle's start at {front:g} m "
                    "(or set solver.duration)",
                )
            )
    elif veh.speed > 0:
        final_front = front + veh.speed * cfg.solver.duration
        if final_front > trk.length:
            p.append(
                (
                    "solver.duration",
                    cfg.solver.duration,
                    f"the leading axle would run off the track (to x = {final_front:g} m)",
                )
            )
    if irr.type in ("fra", "german") and irr.wavelength_min >= irr.wavelength_max:
        p.append(
            (
                "irregularity.wavelength_min",
                irr.wavelength_min,
                f"must be below irregularity.wavelength_max = {irr.wavelength_max} m",
            )
        )
    if irr.type == "csv":
        p += _csv_problems(irr.file, veh.start_position, end)
    if irr.roughness == "file" and not irr.roughness_file:
        p.append(("irregularity.roughness_file", "", "give the path of the roughness CSV"))
    elif irr.roughness == "file":
        p += _roughness_file_problems(irr.roughness_file)
    iso = cfg.isolation
    if iso.roughness not in ("literature", *ROUGHNESS_NAMES):
        p.append(("isolation.roughness", iso.roughness,
                  f"must be literature or one of {', '.join(ROUGHNESS_NAMES)}"))  # fmt: skip
    for layer in ("pads", "bearings"):
        section = getattr(cfg, layer)
        if section.layout == "discrete" and section.offset != "auto" and (
            section.offset > trk.length
        ):  # fmt: skip
            p.append(
                (
                    f"{layer}.offset",
                    section.offset,
                    f"the first discrete support must lie on the track, 0 .. {trk.length} m",
                )
            )
        if section.layout == "discrete" and section.spacing > trk.length:
            p.append(
                (
                    f"{layer}.spacing",
                    section.spacing,
                    f"must not exceed the track length {trk.length} m",
                )
            )
    if cfg.sample_interval < cfg.solver.time_step * (1 - 1e-9):
        p.append(
            (
                "output.sample_interval",
                cfg.output.sample_interval,
                f"must be at least solver.time_step = {cfg.solver.time_step} s (or \"auto\")",
            )
        )
    if not p:
        p += _size_problems(cfg)
    return p


MAX_ELEMENTS = 200_000
"""Largest mesh accepted (800 000 track DOFs)."""

MAX_STEPS = 10**9
"""Largest number of time steps accepted for one run."""

MAX_OUTPUT_BYTES = 4 * 2**30
"""Largest size of the stored time histories of one run."""


def _size_problems(cfg: SimulationConfig) -> list[tuple[str, Any, str]]:
    """Runs too large to be meant: the mesh, the number of steps, the stored output."""
    trk = cfg.track
    if trk.length / trk.element_length > MAX_ELEMENTS:
        return [(
            "track.element_length", trk.element_length,
            f"gives {trk.length / trk.element_length:.3g} elements on the {trk.length:g} m "
            f"track; at most {MAX_ELEMENTS} are allowed",
        )]  # fmt: skip
    try:
        duration = cfg.duration
        steps = duration / cfg.solver.time_step
    except (ZeroDivisionError, OverflowError):
        steps = math.inf
    if not math.isfinite(steps) or steps > MAX_STEPS:
        return [(
            "solver.time_step", cfg.solver.time_step,
            f"the run would take {steps:.3g} steps (duration / time step); at most "
            f"{MAX_STEPS:.0e} are allowed: use a larger time step or a shorter run",
        )]  # fmt: skip
    every = max(1.0, cfg.sample_interval / cfg.solver.time_step)
    veh = cfg.vehicle
    wheels = veh.wheelsets_per_vehicle * veh.count
    per_sample = 8 * (16 * len(cfg.sensors) + 1 + wheels + 2 * veh.dofs_per_vehicle * veh.count)
    size = (steps / every + 1) * per_sample
    if size > MAX_OUTPUT_BYTES:
        return [(
            "output.sample_interval", cfg.output.sample_interval,
            f"storing {steps / every:.3g} samples would need {size / 2**30:.1f} GiB (at most "
            f"{MAX_OUTPUT_BYTES / 2**30:.0f}): sample less often",
        )]  # fmt: skip
    return []


MAX_MAGNITUDE = 1e20
"""Largest magnitude of any number in a configuration (SI units): beyond it a value is
a typing slip, and the run would overflow."""


def _magnitude_problems(cfg: SimulationConfig) -> list[tuple[str, Any, str]]:
    """Every number of every section (lists too) at most :data:`MAX_MAGNITUDE` in size."""
    p: list[tuple[str, Any, str]] = []
    for section_name in type(cfg).model_fields:
        section = getattr(cfg, section_name)
        if not isinstance(section, BaseModel):
            continue
        for name in type(section).model_fields:
            value = getattr(section, name)
            values = value if isinstance(value, list | tuple) else [value]
            for i, v in enumerate(values):
                if isinstance(v, int | float) and not isinstance(v, bool) and (
                    abs(v) > MAX_MAGNITUDE
                ):  # fmt: skip
                    key = f"{section_name}.{name}" + (f"[{i}]" if value is values else "")
                    p.append((key, v, f"out of range: at most {MAX_MAGNITUDE:.0e} in size "
                                      "(SI units)"))  # fmt: skip
    return p


def _step_problems(cfg: SimulationConfig) -> list[tuple[str, Any, str]]:
    """A run that would compute no time step is an input error."""
    dt = cfg.solver.time_step
    try:
        duration = cfg.duration
    except (ZeroDivisionError, OverflowError):
        return []
    if math.floor(duration / dt + 1e-9) >= 1:
        return []
    if cfg.solver.duration != "auto":
        return [("solver.duration", cfg.solver.duration,
                 f"shorter than one time step (solver.time_step = {dt:g} s): the run would "
                 "compute no step")]  # fmt: skip
    return [("solver.time_step", dt,
             f"longer than the run ({duration:.6g} s, the leading axle's travel to "
             "vehicle.end_position): the run would compute no step")]  # fmt: skip


def _csv_problems(file: str, rear: float, front_end: float) -> list[tuple[str, Any, str]]:
    """A CSV profile must exist, parse, and cover every wheel position of the run."""
    if not file:
        return [("irregularity.file", file, "give the path of the CSV profile")]
    from .irregularity import read_profile_csv

    try:
        x, _ = read_profile_csv(file)
    except ValueError as exc:
        return [("irregularity.file", file, str(exc))]
    if x[0] > rear or x[-1] < front_end:
        return [(
            "irregularity.file", file,
            f"the profile covers x = {x[0]:g} .. {x[-1]:g} m but the wheels run over "
            f"{rear:g} .. {front_end:g} m: it is too short for the run",
        )]  # fmt: skip
    return []


def _roughness_file_problems(file: str) -> list[tuple[str, Any, str]]:
    """A roughness file must exist and hold valid 1/3-octave wavelength band levels."""
    from .irregularity import RoughnessSpectrum

    try:
        RoughnessSpectrum.from_csv(file)
    except (ValueError, OSError) as exc:
        return [("irregularity.roughness_file", file, str(exc))]
    return []


# ---- loading ------------------------------------------------------------
def _set_dotted(data: dict, key: str, value: Any) -> None:
    parts = key.split(".")
    node = data
    for part in parts[:-1]:
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            raise ConfigError([(key, value, f"{part!r} is a value, not a section")])
        node = child
    node[parts[-1]] = value


def _deep_merge(base: dict, top: dict) -> dict:
    out = dict(base)
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def _known_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    for part in loc[:-1]:
        field = model.model_fields.get(str(part))
        if field is None or not isinstance(field.annotation, type):
            return []
        if not issubclass(field.annotation, BaseModel):
            return []
        model = field.annotation
    return list(model.model_fields)


def _convert_errors(exc: ValidationError) -> ConfigError:
    problems: list[tuple[str, Any, str]] = []
    for err in exc.errors():
        loc = tuple(err["loc"])
        ctx_error = err.get("ctx", {}).get("error")
        if isinstance(ctx_error, _Problems):
            problems.extend(ctx_error.problems)
            continue
        key = ".".join(str(p) for p in loc if not isinstance(p, int))
        key += "".join(f"[{p}]" for p in loc if isinstance(p, int))
        message = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            known = _known_keys(SimulationConfig, loc)
            close = difflib.get_close_matches(str(loc[-1]), known, n=1)
            message = "unknown key" + (f"; did you mean {close[0]!r}?" if close else "")
            if known:
                message += f" (known keys: {', '.join(known)})"
        problems.append((key, err.get("input"), message))
    return ConfigError(problems)


def validate(data: dict) -> SimulationConfig:
    """Validate a nested dict into a :class:`SimulationConfig`, or raise ConfigError."""
    try:
        return SimulationConfig.model_validate(data)
    except ValidationError as exc:
        raise _convert_errors(exc) from None


def preset_data(name: str) -> dict:
    """The raw TOML data of a shipped preset."""
    if name not in PRESETS:
        close = difflib.get_close_matches(name, PRESETS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ConfigError(
            [("preset", name, f"unknown preset{hint} (known: {', '.join(PRESETS)})")]
        )
    text = resources.files("slabtrack.presets").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


def read_toml(path: str | Path, what: str) -> dict:
    """Read and parse a TOML file; every failure a :class:`ConfigError` naming ``what``.

    Parameters
    ----------
    path : path
        The file.
    what : str
        How the message names it, e.g. ``config file``.

    Returns
    -------
    dict
        The parsed TOML.
    """
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        problem = f"cannot be read ({exc.strerror})"
        raise ConfigError([(what, str(path), problem)]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        problem = (f"is not UTF-8 text (byte 0x{raw[exc.start]:02x} on line {line}): TOML "
                   "files must be UTF-8; save it again as UTF-8")  # fmt: skip
        raise ConfigError([(what, str(path), problem)]) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([(what, str(path), f"is not valid TOML: {exc}")]) from None


def parse_assignment(text: str) -> tuple[str, Any]:
    """Split ``"section.key=value"``; the value is read as TOML, else as a string."""
    if "=" not in text:
        raise ConfigError([(text, text, "expected dotted.key=value")])
    key, raw = (part.strip() for part in text.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def load_config(
    path: str | Path | None = None,
    *,
    preset: str | None = None,
    overrides: dict[str, Any] | None = None,
) -> SimulationConfig:
    """Load a configuration: preset (default ``paper``), then a TOML file, then overrides.

    Parameters
    ----------
    path : str or Path, optional
        A TOML file; its values override the preset's.
    preset : str, optional
        One of :data:`PRESETS`; ``paper`` when neither it nor ``path`` is given.
    overrides : dict, optional
        Dotted keys to set last, e.g. ``{"vehicle.speed": "100 km/h"}``.

    Raises
    ------
    ConfigError
        Naming each offending key, the value given and what is allowed.
    """
    data: dict = preset_data(preset or ("paper" if path is None else "paper"))
    if path is not None:
        path = Path(path)
        file_data = read_toml(path, "config file")
        for section, key in (("irregularity", "file"), ("irregularity", "roughness_file"),
                             ("isolation", "reference")):  # fmt: skip
            name = file_data.get(section, {}).get(key) if isinstance(
                file_data.get(section), dict) else None  # fmt: skip
            if (isinstance(name, str) and name and name != "direct_fixation"
                    and not Path(name).is_absolute()):  # fmt: skip
                file_data[section][key] = str(path.parent / name)
        data = _deep_merge(data, file_data)
    for key, value in (overrides or {}).items():
        _set_dotted(data, key, value)
    return validate(data)


# ---- writing ------------------------------------------------------------
def _toml_value(value: Any) -> str:
    import tomli_w

    return tomli_w.dumps({"v": value}).strip()[len("v = ") :]


def dump_toml(cfg: SimulationConfig) -> str:
    """Commented TOML of every field of ``cfg`` (SI values, unit in the comment)."""
    lines = [
        "# slabtrack configuration (all values in SI units; strings with units such as",
        '# "80 km/h" are accepted too)',
    ]
    for section_name in SimulationConfig.model_fields:
        section = getattr(cfg, section_name)
        doc = (type(section).__doc__ or "").strip().splitlines()[0]
        lines += ["", f"[{section_name}]", f"# {doc}"]
        for name, field in type(section).model_fields.items():
            lines.append(f"{name} = {_toml_value(getattr(section, name))}  # {field.description}")
    return "\n".join(lines) + "\n"
