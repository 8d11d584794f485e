"""Field types with units: every physical value is converted to SI once, here.

A value is a number in SI units or a string with units (``"80 km/h"``), checked for
dimension by pint (:func:`slabtrack.config.units.to_si`).  Each type carries its unit as
metadata (:class:`Unit`), which is where tables, reports and figures take a
configuration key's unit from (:func:`field_unit`).  A value slabtrack chooses is spelled
``"auto"`` (:func:`_auto_quantity`); the impossible numbers that meant it before (``0``, a
negative offset) still load, with a :class:`ConfigDeprecationWarning`.
"""

from __future__ import annotations

import os
import re
import sys
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator

from slabtrack.config.units import to_si


@dataclass(frozen=True)
class Unit:
    """The SI unit of a configuration field.

    Attributes
    ----------
    pint : str
        The unit as pint parses it (``"N/m^2"``): what a value is converted to.
    label : str
        The unit as people read it (``"N/m per m of track"``): tables and files.
    """

    pint: str
    label: str


def _unit(unit: str, label: str | None) -> Unit:
    return Unit(unit, label or unit.replace("*", " "))


def _quantity(unit: str, label: str | None = None) -> Any:
    return Annotated[float, BeforeValidator(partial(to_si, unit=unit)), _unit(unit, label)]


def _quantity_list(unit: str) -> Any:
    def convert(values: Any) -> Any:
        if not isinstance(values, list | tuple):
            raise ValueError(f"expected a list of quantities in {unit}, got {values!r}")
        return [to_si(v, unit) for v in values]

    return Annotated[list[float], BeforeValidator(convert), _unit(unit, None)]


Length = _quantity("m")
Mass = _quantity("kg")
Speed = _quantity("m/s")
Time = _quantity("s")
Frequency = _quantity("Hz")
BendingStiffness = _quantity("N*m^2")
MassPerLength = _quantity("kg/m")
LayerStiffness = _quantity("N/m^2", "N/m per m of track")
"""A layer's stiffness per metre of track (pads, bearings) [N/m per m = N/m^2]."""
LayerDamping = _quantity("N*s/m^2", "N s/m per m of track")
"""A layer's damping per metre of track [N s/m per m = N s/m^2]."""
Stiffness = _quantity("N/m")
Damping = _quantity("N*s/m")
Inertia = _quantity("kg*m^2")
Force = _quantity("N")
Angle = _quantity("rad")


SECTION_PARTS = ("pads", "slab", "bearings")
"""The configuration sections a ``[[track.sections]]`` entry may change."""

INDEXED_KEY = re.compile(r"^(?P<name>\w+)\[(?P<index>\d+)\]$")
"""One part of a dotted key naming an entry of a list: ``consist[1]``, ``sections[0]``."""


def stretch_key(key: str) -> tuple[int, str] | None:
    """``(i, "bearings.stiffness")`` for a key a route's stretch changes,
    ``track.sections[i].bearings.stiffness``; None for any other key."""
    parts = key.split(".")
    match = INDEXED_KEY.match(parts[1]) if len(parts) == 4 and parts[0] == "track" else None
    if match is None or match["name"] != "sections" or parts[2] not in SECTION_PARTS:
        return None
    return int(match["index"]), ".".join(parts[2:])


def field_unit(model: type[BaseModel], key: str) -> Unit | None:
    """The :class:`Unit` of the field ``key`` (dotted, ``"bearings.stiffness"``) of
    ``model``, None for a field without a unit (a count, a name) or an unknown key."""
    import typing

    stretch = stretch_key(key)
    if stretch is not None:  # a route's stretch changes the sections' own keys
        return field_unit(model, stretch[1])
    node: Any = model
    *sections, name = [INDEXED_KEY.sub(r"\g<name>", p) for p in key.split(".")]
    for section in sections:
        field = getattr(node, "model_fields", {}).get(section)
        if field is None:
            return None
        node = field.annotation
        if typing.get_origin(node) is list:  # an entry of a list of sections
            node = typing.get_args(node)[0]
    field = getattr(node, "model_fields", {}).get(name)
    if field is None:
        return None
    for item in field.metadata:
        if isinstance(item, Unit):
            return item
    return None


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
    label: str | None = None,
) -> Any:
    """A quantity in ``unit``, or the string ``word`` (``"auto"``: chosen by slabtrack).

    Parameters
    ----------
    unit : str
        SI unit of the number (:func:`slabtrack.config.units.to_si`).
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
    label : str, optional
        The unit as people read it (:class:`Unit`); default ``unit``.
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

    return Annotated[  # type: ignore[valid-type]
        Literal[word] | float, BeforeValidator(convert), _unit(unit, label)
    ]


def _caller_level() -> int:
    """``stacklevel`` of the first frame outside slabtrack and pydantic (the user's code)."""
    package, pydantic = str(Path(__file__).parents[1]), f"{os.sep}pydantic{os.sep}"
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
