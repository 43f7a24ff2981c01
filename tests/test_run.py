"""busdyn.Run: one frozen value for the run settings, the same numbers as the keywords."""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np
import pytest

import busdyn


def test_defaults_are_the_engines() -> None:
    d = busdyn.DEFAULTS
    r = busdyn.Run()
    assert (r.speed_kmh, r.duration, r.dt) == (d["speed_kmh"], d["duration_s"], d["dt_s"])
    assert (r.solver, r.initial, r.substeps) == (d["solver"], d["initial"], d["rk4_substeps"])
    assert (r.rtol, r.atol, r.front_start) == (d["rtol"], d["atol"], None)
    # The engine's own nominal run: 80 km/h, 7 s at 1 kHz.
    assert busdyn.simulate(run=r).n_samples == 7001


def test_run_is_frozen_and_replace_makes_a_checked_copy() -> None:
    r = busdyn.Run(speed_kmh=60.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.speed_kmh = 70.0  # type: ignore[misc]
    s = dataclasses.replace(r, dt=5e-4)
    assert (s.speed_kmh, s.dt, r.dt) == (60.0, 5e-4, busdyn.DEFAULTS["dt_s"])
    assert s == busdyn.Run(speed_kmh=60.0, dt=5e-4) and hash(s) == hash(busdyn.Run(60.0, dt=5e-4))
    with pytest.raises(busdyn.BusdynError, match="dt"):
        dataclasses.replace(r, dt=0.0)


def test_run_gives_the_numbers_of_the_keywords() -> None:
    kw = dict(speed_kmh=60.0, duration=2.0, dt=2e-3, solver="rk4", substeps=2, initial="zero")
    a = busdyn.simulate(**kw)  # type: ignore[arg-type]
    b = busdyn.simulate(run=busdyn.Run(**kw))  # type: ignore[arg-type]
    assert np.array_equal(a.state, b.state)
    assert a.metrics() == b.metrics()
    dopri = dict(duration=1.0, solver="dopri5", rtol=1e-6, atol=1e-9, front_start=10.0)
    a = busdyn.simulate(**dopri)  # type: ignore[arg-type]
    b = busdyn.simulate(run=busdyn.Run(**dopri))  # type: ignore[arg-type]
    assert np.array_equal(a["acc_driver_m_s2"], b["acc_driver_m_s2"])
    s1 = busdyn.sweep(steps=2, threads=1, duration=1.0, speed_kmh=50.0)
    s2 = busdyn.sweep(steps=2, threads=1, run=busdyn.Run(duration=1.0, speed_kmh=50.0))
    assert s1.keys() == s2.keys()
    for k in s1:
        assert np.array_equal(s1[k], s2[k]), k
    run = busdyn.simulate(duration=2.0)
    rec: busdyn.Record = {"quantity": "driver", "values": run["acc_driver_m_s2"], "fs": run.fs}
    v1 = busdyn.validate([rec], duration=2.0)
    v2 = busdyn.validate([rec], run=busdyn.Run(duration=2.0))
    assert v1["records"][0]["simulated"] == v2["records"][0]["simulated"]
    r1 = busdyn.recommend(steps=2, duration=1.0)
    r2 = busdyn.recommend(steps=2, run=busdyn.Run(duration=1.0))
    assert r1 == r2
    out = Path(tempfile.mkdtemp()) / "study.html"
    summary = busdyn.report(out, steps=2, threads=1, run=busdyn.Run(duration=1.0))
    assert summary["sweep_cases"] == 4


def test_a_keyword_contradicting_run_is_refused() -> None:
    r = busdyn.Run(speed_kmh=60.0)
    with pytest.raises(busdyn.ParameterError, match="speed_kmh=70") as e:
        busdyn.simulate(run=r, speed_kmh=70.0)
    assert e.value.key == "speed_kmh"
    with pytest.raises(busdyn.ParameterError, match="duration"):
        busdyn.sweep(steps=2, run=r, duration=1.0)
    # The same value twice is no conflict.
    assert busdyn.simulate(run=busdyn.Run(duration=1.0), duration=1.0).n_samples == 1001
    with pytest.raises(busdyn.ParameterError, match="busdyn.Run"):
        busdyn.simulate(run={"speed_kmh": 60.0})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "field, value",
    [
        ("speed_kmh", -5.0),
        ("duration", 0.0),
        ("dt", 0.5),
        ("solver", "euler"),
        ("initial", "moving"),
        ("substeps", 0),
        ("rtol", 2.0),
        ("atol", -1.0),
        ("front_start", float("nan")),
        ("speed_kmh", "fast"),
        ("substeps", 1.5),
    ],
)
def test_bad_values_raise_busdyn_errors_naming_the_field(field: str, value: object) -> None:
    with pytest.raises(busdyn.BusdynError) as e:
        busdyn.Run(**{field: value})  # type: ignore[arg-type]
    assert getattr(e.value, "field") == field
    # The message is the core's (the CLI's) wording, which names the setting too.
    words = {"speed_kmh": "speed", "dt": "step dt", "front_start": "front-wheel start"}
    assert words.get(field, field) in str(e.value)
    # The keywords go through the same check.
    with pytest.raises(busdyn.BusdynError) as e:
        busdyn.simulate(**{field: value})  # type: ignore[arg-type]
    assert getattr(e.value, "field") == field


def test_the_core_key_of_a_bad_value_is_kept() -> None:
    with pytest.raises(busdyn.ParameterError) as e:
        busdyn.Run(speed_kmh=-5.0)
    assert (e.value.key, e.value.value) == ("speed (km/h)", "-5")
