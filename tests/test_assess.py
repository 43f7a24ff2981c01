"""``busdyn.assess``: the fuel/CO2 chain from a dict, a file or TOML text; its errors; and parity
with ``busdyn assess --json`` (the same structure and the same numbers, bit for bit)."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import Any

import pytest

import busdyn


@pytest.fixture(scope="module")
def example() -> dict[str, Any]:
    """The assessment of the example scenario."""
    return busdyn.assess()


def example_dict() -> dict[str, Any]:
    return tomllib.loads(busdyn.assess_example())


def edited_example(tmp_path: Path, name: str, old: str, new: str) -> tuple[Path, int]:
    """The example with ``old`` replaced by ``new`` in ``tmp_path/name``, and the line of it."""
    text = busdyn.assess_example()
    at = text.index(old)
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path, text[:at].count("\n") + 1


def ranges(value: Any) -> list[dict[str, float]]:
    """Every ``{central, lower, upper}`` inside ``value``."""
    found: list[dict[str, float]] = []
    if isinstance(value, dict):
        if set(value) == {"central", "lower", "upper"}:
            found.append(value)
        for v in value.values():
            found.extend(ranges(v))
    elif isinstance(value, list):
        for v in value:
            found.extend(ranges(v))
    return found


def test_example_has_both_cases_the_difference_and_ordered_bounds(
    example: dict[str, Any],
) -> None:
    assert [c["name"] for c in example["cases"]] == ["nominal", "worn dampers"]
    (d,) = example["differences"]
    assert (d["candidate"], d["reference"]) == ("worn dampers", "nominal")
    assert len(d["years"]) == example["years"] == 10
    found = ranges(example)
    assert len(found) > 100
    for r in found:
        assert r["lower"] <= r["central"] <= r["upper"], r
    # The difference is the candidate's minus the reference's, year by year (same traffic).
    ref, cand = example["cases"]
    for y, (yr, yc) in enumerate(zip(ref["years"], cand["years"], strict=True)):
        got = d["years"][y]["delta_fuel_l"]["central"]
        want = yc["delta_fuel_l"]["central"] - yr["delta_fuel_l"]["central"]
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12)
    # Static ESAL per pass by hand, 4th power against 80 kN, from the static loads it reports.
    static = sum((a["static_load_n"] / 80e3) ** 4 for a in ref["axles"])
    assert ref["esal_per_pass"]["static_loads"] == pytest.approx(static, rel=1e-12)


def test_dict_file_and_text_give_the_same_assessment(
    example: dict[str, Any], tmp_path: Path
) -> None:
    assert busdyn.assess(example_dict()) == example
    path = tmp_path / "example.toml"
    path.write_text(busdyn.assess_example())
    assert busdyn.assess(path) == example
    assert busdyn.assess(str(path)) == example
    assert busdyn.assess(busdyn.assess_example()) == example


def test_a_dict_may_name_files_as_paths(tmp_path: Path) -> None:
    # A softer front suspension from a parameter file, given as a pathlib.Path.
    params = tmp_path / "soft.toml"
    params.write_text('preset = "ik301"\nc_fa = 175000.0\n')
    s = example_dict()
    s["cases"][1] = {"name": "soft front", "params_file": params}
    a = busdyn.assess(s)
    soft = a["cases"][1]
    assert soft["name"] == "soft front"
    assert soft["axles"][0]["dlc"] != a["cases"][0]["axles"][0]["dlc"]


def test_dict_errors_are_parameter_errors_naming_the_key() -> None:
    s = example_dict()
    s["traffic"]["bus_passes_per_lane_per_day"] = -5.0
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.assess(s)
    assert e.value.key == "traffic.bus_passes_per_lane_per_day"
    assert "-5" in str(e.value) and "≥ 0" in str(e.value)

    s = example_dict()
    s["years"] = 0
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.assess(s)
    assert e.value.key == "years"
    assert "1 to 100" in str(e.value)

    s = example_dict()
    s["traffic"]["growth_pct_per_yr"] = 1.0
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.assess(s)
    assert "growth_pct_per_yr" in str(e.value)

    s = example_dict()
    s["cases"][0]["set"] = {"b_fa": -1.0}
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.assess(s)
    assert "nominal" in e.value.key and "b_fa" in e.value.key

    # A set value that the case's scale changes too is ambiguous: named by its key.
    s = example_dict()
    s["cases"][1]["set"] = {"b_fa": 1e4}
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.assess(s)
    assert e.value.key == "cases[1].set.b_fa"


def test_file_and_text_errors_are_file_errors_at_the_line(tmp_path: Path) -> None:
    path, line = edited_example(
        tmp_path, "unknown.toml", "growth_pct_per_year", "growth_pct_per_yr"
    )
    with pytest.raises(busdyn.FileError) as e:
        busdyn.assess(path)
    assert (e.value.path, e.value.line) == (str(path), line)
    assert "growth_pct_per_yr" in str(e.value)

    path, line = edited_example(tmp_path, "zero.toml", "years = 10", "years = 0")
    with pytest.raises(busdyn.FileError) as e:
        busdyn.assess(path)
    assert (e.value.path, e.value.line) == (str(path), line)
    assert "years = 0" in str(e.value)

    text = busdyn.assess_example().replace(
        "bus_passes_per_lane_per_day = 200.0", "bus_passes_per_lane_per_day = -5.0"
    )
    with pytest.raises(busdyn.FileError) as e:
        busdyn.assess(text)
    assert e.value.path == "<string>"
    assert "traffic.bus_passes_per_lane_per_day = -5" in str(e.value)

    with pytest.raises(busdyn.MissingFileError):
        busdyn.assess(tmp_path / "missing.toml")
    with pytest.raises(TypeError):
        busdyn.assess(42)  # type: ignore[arg-type]


def cli_json(cli: Any, tmp_path: Path, *args: str | Path) -> Any:
    out = tmp_path / "cli.json"
    cli.run("assess", *args, "--json", out)
    return json.loads(out.read_text())


def test_parity_with_the_cli_json(cli: Any, tmp_path: Path, example: dict[str, Any]) -> None:
    # json.loads reads the CLI's shortest round-trip floats exactly: no tolerance.
    assert cli_json(cli, tmp_path) == example
    path, _ = edited_example(tmp_path, "fast.toml", "speed_kmh = 80.0", "speed_kmh = 120.0")
    from_cli = cli_json(cli, tmp_path, path)
    from_py = busdyn.assess(path)
    assert from_cli == from_py
    assert any("road.speed_kmh" in w for w in from_py["warnings"])
