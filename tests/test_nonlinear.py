"""The nonlinear model from Python (issue #13): the same numbers as ``busdyn simulate
--params data/ik301_nonlinear.toml`` and ``busdyn sweep --vary rebound_ratio=...`` (the CLI
as the second path, bit for bit through shortest round-trip floats), the events checked
against the run's own time histories, neutral settings equal to the linear model, and bad
``[nonlinear]`` input raising ``busdyn.ParameterError`` with the engine's message.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "data" / "ik301_nonlinear.toml"


def plain(value: Any) -> Any:
    """A Python result as JSON would hold it: arrays and tuples as lists."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    return value


def pothole() -> busdyn.Road:
    """A class D road with a 6 cm x 0.5 m pothole (the CLI's ``--class D --bump-height -0.06
    --bump-length 0.5``)."""
    return busdyn.Road.iso8608("D").with_bump(-0.06, 0.5)


POTHOLE_ARGS = ["--class", "D", "--bump-height", "-0.06", "--bump-length", "0.5"]


def csv_columns(path: Path) -> dict[str, np.ndarray]:
    """The numeric columns of a busdyn CSV (text columns such as ``comfort`` left out)."""
    with path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(rows[0]):
        try:
            cols[name] = np.array([float(r[j]) for r in rows[1:]], dtype=np.float64)
        except ValueError:
            continue
    return cols


def test_load_vehicle_reads_the_example_as_the_embedded_copy() -> None:
    params, nl = busdyn.load_vehicle(EXAMPLE)
    assert (params, nl) == busdyn.example_vehicle()
    assert params == busdyn.Params()
    assert nl["tyre_lift_off"] and nl["seat_separation"]
    assert nl["front"]["rebound_ratio"] == 3.0
    assert "rear bump stop" in busdyn.nonlinear_features(nl)
    assert busdyn.nonlinear_features(None) == []
    assert "front_rebound_ratio" in busdyn.nonlinear_names()


def test_pothole_run_is_the_clis(cli: Any, tmp_path: Path) -> None:
    js, out = tmp_path / "m.json", tmp_path / "run.csv"
    cli.run(
        "simulate", "--params", EXAMPLE, "--speed", "100", *POTHOLE_ARGS,
        "--metrics-json", js, "--out", out,
    )  # fmt: skip
    params, nl = busdyn.example_vehicle()
    run = busdyn.simulate(params, pothole(), speed_kmh=100.0, nonlinear=nl)
    ref = json.loads(js.read_text())
    assert run.solver == "dopri5"
    assert plain(run.metrics()) == ref["metrics"]
    summary = run.nonlinear_summary()
    assert summary is not None and plain(summary) == ref["nonlinear"]
    cols = csv_columns(out)
    assert list(cols) == run.columns
    for name in ("tyre_contact_front", "damper_force_rear_n", "bump_stop_rear", "seat_contact"):
        np.testing.assert_array_equal(run[name], cols[name])
    # Independent of the event counter: the airborne fraction of the contact flags, and a
    # clipped load that is zero exactly while the tyre is off the road.
    for i, axle in enumerate(("front", "rear")):
        flags = run[f"tyre_contact_{axle}"]
        frac = summary["events"]["tyre_airborne_fraction"][i]
        assert frac == pytest.approx(float(np.mean(flags == 0.0)), abs=1e-15)
        assert frac > 0.0
        load = run[f"tyre_load_{axle}_n"]
        assert load.min() == 0.0
        assert np.all(load[flags == 0.0] == 0.0)
        assert summary[axle]["damper_force_max_n"] == run[f"damper_force_{axle}_n"].max()


def test_the_linear_tyre_pulls_the_road_in_the_pothole() -> None:
    run = busdyn.simulate(None, pothole(), speed_kmh=100.0)
    assert run.solver == "exact" and run.nonlinear_summary() is None
    assert run.metrics()["front_axle_load"]["min_n"] < 0.0
    assert "tyre_contact_front" not in run


def test_neutral_settings_are_the_linear_model() -> None:
    neutral = {"tyre_lift_off": False, "front": {"rebound_ratio": 1.0}}
    a = busdyn.simulate(duration=2.0, nonlinear=neutral)
    b = busdyn.simulate(duration=2.0)
    assert a.solver == "exact"
    np.testing.assert_array_equal(a["tyre_load_front_n"], b["tyre_load_front_n"])


def test_sweep_over_the_rebound_ratio_is_the_clis(cli: Any, tmp_path: Path) -> None:
    out = tmp_path / "sweep.csv"
    cli.run(
        "sweep", "--params", EXAMPLE, "--vary", "rebound_ratio=1:3:3", "--duration", "2",
        "--threads", "2", "--out", out,
    )  # fmt: skip
    params, nl = busdyn.example_vehicle()
    grid = busdyn.sweep("rebound_ratio=1:3:3", params, duration=2.0, threads=2, nonlinear=nl)
    ref = csv_columns(out)
    numeric = [k for k, v in grid.items() if v.dtype.kind == "f"]
    assert numeric == list(ref)
    for k in numeric:
        np.testing.assert_array_equal(grid[k], ref[k], err_msg=k)
    assert grid["rebound_ratio"].tolist() == [1.0, 2.0, 3.0]
    assert "airborne_fraction_front" in grid and "bump_stop_impacts_rear" in grid


def test_bad_nonlinear_input_raises_the_engines_errors() -> None:
    with pytest.raises(busdyn.ParameterError, match="exact solver takes the linear model"):
        busdyn.simulate(solver="exact", nonlinear={"tyre_lift_off": True}, duration=1.0)
    with pytest.raises(busdyn.BusdynError, match="bogus"):
        busdyn.simulate(nonlinear={"front": {"bogus": 1.0}})
    with pytest.raises(busdyn.ParameterError, match="a positive finite ratio"):
        busdyn.simulate(nonlinear={"front": {"rebound_ratio": -2.0}})
    with pytest.raises(busdyn.ParameterError, match="at least two points"):
        busdyn.simulate(
            nonlinear={"front": {"damper_table": {"velocity_m_s": [0.0], "force_n": [0.0]}}}
        )
    soft = (
        'preset = "ik301"\n\n[nonlinear.rear]\n'
        "spring_table = { deflection_m = [-0.1, 0.1], force_n = [0.0, 1000.0] }\n"
    )
    with pytest.raises(busdyn.FileError, match=r"soft\.toml:4: .*no static equilibrium") as err:
        busdyn.vehicle_from_toml(soft, "soft.toml")
    assert err.value.line == 4
    with pytest.raises(busdyn.ParameterError, match="no static equilibrium"):
        table = {"deflection_m": [-0.1, 0.1], "force_n": [0.0, 1e3]}
        busdyn.simulate(nonlinear={"rear": {"spring_table": table}})
