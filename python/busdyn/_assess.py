"""The fuel/CO2 assessment chain of busdyn: suspension -> axle loads -> road damage -> IRI ->
fuel -> CO2, every figure with its bounds (see docs/assessment.md).

``assess`` returns exactly what ``busdyn assess --json`` writes, so Python and the command line
agree number for number.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

from . import _core

ScenarioLike = Mapping[str, Any] | str | os.PathLike[str] | None


def _plain(value: Any) -> Any:
    """``value`` with every path in it as ``str`` (a dict may name ``params_file`` or
    ``road.file`` as a ``pathlib.Path``)."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, Sequence) and not isinstance(value, str | bytes):
        return [_plain(v) for v in value]
    return value


def _json_like(value: Any) -> Any:
    """``value`` with tuples as lists (the engine's fixed-size pairs, such as the two axles, come
    out of the extension as tuples), so it equals what ``json.load`` reads from ``--json``."""
    if isinstance(value, dict):
        return {k: _json_like(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_like(v) for v in value]
    return value


def _run(kind: str, scenario: Any) -> dict[str, Any]:
    result: dict[str, Any] = _json_like(_core.assess(kind, scenario))
    return result


def assess(scenario: ScenarioLike = None) -> dict[str, Any]:
    """Run the assessment chain of ``scenario`` and return the result as a dict: the same
    structure, keys and numbers as ``busdyn assess --json``.

    ``scenario`` is a dict with the keys of a scenario file (``years``, ``traffic``,
    ``pavement``, ``cases``, ...; relative paths in it are taken from the working directory), a
    path to a TOML file (JSON for a ``.json`` name; relative paths in it are taken from the
    file's folder), or TOML text (a ``str`` holding a newline or ``=``). None is the example
    scenario (:func:`assess_example`): IK-301 with nominal and with worn dampers.

    Every ranged figure has ``central``, ``lower`` and ``upper``. Errors raise
    ``busdyn.FileError`` for files and text (with ``.path`` and ``.line``) and
    ``busdyn.ParameterError`` for a dict (``.key`` names the key). Releases the GIL.

    >>> a = assess()
    >>> [c["name"] for c in a["cases"]], a["reference"]
    (['nominal', 'worn dampers'], 'nominal')
    >>> round(a["cases"][0]["esal_per_pass"]["static_loads"], 2)
    3.8
    >>> co2 = a["differences"][0]["total"]["delta_co2_kg"]
    >>> co2["lower"] <= co2["central"] <= co2["upper"]
    True
    """
    if scenario is None:
        return _run("example", None)
    if isinstance(scenario, Mapping):
        return _run("mapping", _plain(scenario))
    if isinstance(scenario, os.PathLike):
        return _run("file", os.fspath(scenario))
    if isinstance(scenario, str):
        return _run("toml" if "\n" in scenario or "=" in scenario else "file", scenario)
    raise TypeError(
        "scenario must be a dict, a path, TOML text or None (the example), "
        f"not {type(scenario).__name__}"
    )


def assess_example() -> str:
    """The commented example scenario as TOML text (what ``busdyn assess --example`` writes):
    every key with its default and source, and two cases, IK-301 nominal and with worn dampers.

    >>> text = assess_example()
    >>> text.startswith("# busdyn assess scenario")
    True
    >>> assess(text)["years"]
    10
    """
    return _core.assess_example()
