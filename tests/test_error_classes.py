"""Errors a user can catch precisely: each kind of core error arrives as its own subclass of
``busdyn.BusdynError`` with the details as attributes; integers the engine cannot hold are
errors with the allowed range (the same range as on the command line); out-of-domain inputs to
the metric helpers are errors, never NaN; Ctrl-C stops a long sweep promptly."""

from __future__ import annotations

import inspect
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn


def test_parameter_errors_carry_key_value_allowed() -> None:
    with pytest.raises(busdyn.ParameterError) as err:
        busdyn.simulate(speed_kmh=-5.0)
    e = err.value
    assert (e.key, e.value) == ("speed (km/h)", "-5")
    assert "(0, 400]" in e.allowed
    assert isinstance(e, busdyn.BusdynError) and isinstance(e, ValueError)
    with pytest.raises(busdyn.ParameterError) as err:
        busdyn.Params(c_fa=-1.0)
    assert err.value.key.startswith("parameter c_fa")


def test_a_missing_file_is_a_file_not_found_error(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(FileNotFoundError) as err:
        busdyn.Params.from_file(missing)
    e = err.value
    assert isinstance(e, busdyn.MissingFileError)
    assert isinstance(e, busdyn.FileError) and isinstance(e, OSError)
    assert isinstance(e, busdyn.BusdynError)
    assert e.path == str(missing) and e.line is None and e.errno == 2
    assert str(e).startswith(f"cannot read {missing}")
    with pytest.raises(busdyn.MissingFileError):
        busdyn.Road.from_csv(tmp_path / "road.csv")
    # A write into a folder that does not exist: the same class, the path named.
    with pytest.raises(busdyn.MissingFileError, match="does not exist"):
        busdyn.Road.default().to_csv(tmp_path / "no" / "dir" / "r.csv")


def test_a_bad_file_names_its_path_and_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text('preset = "ik301"\nc_fa = 1.0\nc_fx = 2.0\n')
    with pytest.raises(busdyn.FileError) as err:
        busdyn.Params.from_file(bad)
    assert (err.value.path, err.value.line) == (str(bad), 3)
    assert "c_fx" in str(err.value)
    road = tmp_path / "r.csv"
    road.write_text("distance_m,elevation_m\n0,0\n1,oops\n")
    with pytest.raises(busdyn.FileError) as err2:
        busdyn.Road.from_csv(road)
    assert err2.value.line == 3 and "oops" in str(err2.value)
    assert not isinstance(err2.value, FileNotFoundError)


def test_folders_and_devices_are_refused_as_file_errors(tmp_path: Path) -> None:
    with pytest.raises(busdyn.FileError, match="is a folder"):
        busdyn.Road.from_csv(tmp_path)
    with pytest.raises(busdyn.FileError, match="not a regular file"):
        busdyn.Params.from_file("/dev/zero")


def test_road_too_short_signal_numerical_and_sweep_case_errors() -> None:
    short = busdyn.Road.from_arrays([0.0, 100.0], [0.0, 0.0])
    with pytest.raises(busdyn.RoadTooShortError) as err:
        busdyn.simulate(road=short)
    assert err.value.needed_length_m == pytest.approx(161.206, abs=1e-3)
    assert (err.value.profile_from_m, err.value.profile_to_m) == (0.0, 100.0)
    with pytest.raises(busdyn.SignalError) as serr:
        busdyn.comfort(np.ones(100), 1000.0)
    assert "comfort" in serr.value.what
    # A value outside the parameter file's range is the axis's error, before any case runs;
    # a seat behind the front axle (d > a) is a case's error (it needs the whole vehicle).
    with pytest.raises(busdyn.ParameterError, match="sweep axis c_fa value = -5"):
        busdyn.sweep("c_fa=abs:-5")
    with pytest.raises(busdyn.SweepCaseError) as cerr:
        busdyn.sweep("d=abs:100")
    assert cerr.value.case == "d_m = 100"
    assert isinstance(cerr.value.cause, busdyn.ParameterError)


@pytest.mark.parametrize("big", [2**70, -(2**70), 2**63])
def test_integers_too_large_for_the_engine_name_the_range(big: int) -> None:
    with pytest.raises(busdyn.ParameterError, match="from 1 to 1024"):
        busdyn.sweep(steps=2, threads=big)
    with pytest.raises(busdyn.ParameterError, match="from 2 to 1000"):
        busdyn.sweep(steps=big)
    with pytest.raises(busdyn.ParameterError, match="from 0 to 9007199254740991"):
        busdyn.Road.iso8608("A", seed=big)
    with pytest.raises(busdyn.ParameterError, match="from 1 to 4294967295"):
        busdyn.simulate(solver="rk4", substeps=big)


def test_seed_range_is_the_command_lines(cli: Any) -> None:
    top = busdyn.DEFAULTS["max_seed"]
    assert top == 2**53 - 1
    assert len(busdyn.Road.iso8608("A", seed=top)) == 5001
    proc = cli.run("road", "generate", "--class", "A", "--seed", str(top + 1), ok=False)
    assert "from 0 to 9007199254740991" in proc.stderr
    with pytest.raises(busdyn.ParameterError, match="from 0 to 9007199254740991"):
        busdyn.Road.iso8608("A", seed=top + 1)
    for bad in [True, 1.5, "3"]:
        with pytest.raises(busdyn.ParameterError):
            busdyn.Road.iso8608("A", seed=bad)  # type: ignore[arg-type]


def test_metric_helpers_refuse_inputs_outside_their_domain() -> None:
    with pytest.raises(busdyn.ParameterError, match="dynamic load coefficient"):
        busdyn.eisenmann_factor(-0.1)
    with pytest.raises(busdyn.ParameterError, match="dynamic load coefficient"):
        busdyn.eisenmann_factor(float("nan"))
    with pytest.raises(busdyn.ParameterError, match="frequency"):
        busdyn.weighting_factor(float("nan"))
    with pytest.raises(busdyn.ParameterError, match="frequency"):
        busdyn.weighting_response(float("inf"))
    with pytest.raises(busdyn.BusdynError, match="NaN"):
        busdyn.weighting_factor(np.array([1.0, np.nan]))
    with pytest.raises(busdyn.BusdynError):
        busdyn.spatial_damage(np.ones(1000), 1.0, np.ones(500), 1.0, 0.001, 0.1)


def test_python_defaults_are_the_engines(cli: Any) -> None:
    d = busdyn.DEFAULTS
    sim = inspect.signature(busdyn.simulate).parameters
    assert sim["speed_kmh"].default == d["speed_kmh"] == 80.0
    assert sim["duration"].default == d["duration_s"] == 7.0
    assert sim["dt"].default == d["dt_s"] == 0.001
    assert sim["rtol"].default == d["rtol"] and sim["atol"].default == d["atol"]
    iso = inspect.signature(busdyn.Road.iso8608).parameters
    assert iso["length"].default == d["road_length_m"] == 250.0
    assert iso["spacing"].default == d["road_spacing_m"] == 0.05
    bump = inspect.signature(busdyn.Road.with_bump).parameters
    assert bump["length"].default == d["bump_length_m"] == 8.0
    assert bump["center"].default == d["bump_at_m"] == 80.0
    # The command line's --help shows the same values.
    helptext = cli.run("simulate", "--help").stdout
    for flag, value in [
        ("--speed", "80"),
        ("--duration", "7"),
        ("--dt", "0.001"),
        ("--length", "250"),
        ("--bump-length", "8"),
    ]:
        line = next(ln for ln in helptext.splitlines() if flag in ln)
        rest = helptext[helptext.index(line) :].split("\n  -")[0]
        assert f"[default: {value}]" in rest, (flag, rest)


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
def test_ctrl_c_stops_a_long_sweep_promptly() -> None:
    # About 40 000 cases: well over ten seconds; Ctrl-C after half a second.
    def interrupt() -> None:
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGINT)

    # Python's own Ctrl-C handler: an earlier test's Dask cluster may have installed another.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Thread(target=interrupt, daemon=True).start()
        started = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            busdyn.sweep(steps=200, threads=2)
        assert time.perf_counter() - started < 5.0
    finally:
        signal.signal(signal.SIGINT, previous)
    # The interpreter and the engine are fine afterwards.
    assert busdyn.sweep(steps=2, threads=2)["aw_m_s2"].shape == (4,)
