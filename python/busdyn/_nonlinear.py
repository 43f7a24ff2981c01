"""Vehicles with nonlinear characteristics (docs/nonlinear.md): parameter files with a
``[nonlinear]`` table, the shipped IK-301 example, and the names a sweep may vary.

The nonlinear settings travel as a plain dict shaped like the TOML table, e.g.
``{"tyre_lift_off": True, "front": {"rebound_ratio": 3.0, "bump_stop_gap_m": 0.07, ...}}``;
pass it as ``nonlinear=`` to :func:`busdyn.simulate` and :func:`busdyn.sweep`.
"""

from __future__ import annotations

import os
from typing import Any

from . import _core


def load_vehicle(path: str | os.PathLike[str]) -> tuple[_core.Params, dict[str, Any]]:
    """The parameters and the ``[nonlinear]`` table (a dict; the linear model's neutral
    settings when the file has none) of a TOML or JSON parameter file, checked as
    ``busdyn simulate --params FILE`` checks them; errors name the file and line.

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "bus.toml"
    >>> _ = f.write_text('preset = "ik301"\\n[nonlinear.front]\\nrebound_ratio = 3.0\\n')
    >>> params, nl = load_vehicle(f)
    >>> nl["front"]["rebound_ratio"], nl["tyre_lift_off"]
    (3.0, False)
    """
    return _core.load_vehicle(path)


def vehicle_from_toml(text: str, source: str = "<string>") -> tuple[_core.Params, dict[str, Any]]:
    """:func:`load_vehicle` of TOML text; ``source`` names it in error messages."""
    return _core.vehicle_from_toml(text, source)


def example_vehicle() -> tuple[_core.Params, dict[str, Any]]:
    """The shipped IK-301 with nonlinear characteristics (``data/ik301_nonlinear.toml``:
    tyre lift-off, seat separation, 3:1 rebound/compression dampers with blow-off, polytropic
    air-spring tables, bump and rebound stops 70 mm from ride height).

    >>> import busdyn
    >>> params, nl = example_vehicle()
    >>> run = busdyn.simulate(params, nonlinear=nl, duration=1.0)
    >>> run.solver, run.nonlinear_summary()["events"]["tyre_lift_offs"]
    ('dopri5', (0, 0))
    """
    return _core.vehicle_from_toml(_core.IK301_NONLINEAR_TOML, "ik301_nonlinear.toml")


def nonlinear_names() -> list[str]:
    """Every numeric nonlinear setting a sweep may vary by name (``front_rebound_ratio``, ...;
    the groups ``rebound_ratio``, ``bump_stop_gap_m``, ... change both axles)."""
    return _core.nonlinear_names()


def nonlinear_features(nonlinear: dict[str, Any] | None) -> list[str]:
    """The nonlinear features of a ``[nonlinear]`` dict in words (``tyre lift-off``, ``front
    bump stop``); empty for the linear model.

    >>> nonlinear_features({"tyre_lift_off": True})
    ['tyre lift-off']
    """
    return _core.nonlinear_features(nonlinear)
