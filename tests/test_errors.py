"""Bad inputs raise busdyn.BusdynError (a ValueError) with a useful message, never crash;
odd but valid arrays (other dtypes, strides, byte order, lists) are converted."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import busdyn

FS = 1000.0


def signal_1s() -> np.ndarray:
    t = np.arange(0.0, 2.0, 1.0 / FS)
    return np.sin(2 * np.pi * 3.0 * t)


def test_busdyn_error_is_a_value_error() -> None:
    assert issubclass(busdyn.BusdynError, ValueError)
    assert busdyn.BusdynError.__module__ == "busdyn"
    with pytest.raises(ValueError):
        busdyn.simulate(speed_kmh=-1.0)


@pytest.mark.parametrize(
    "bad, match",
    [
        ([0.0, 1.0, float("nan"), 3.0], r"signal\[2\] = NaN: finite numbers"),
        ([0.0, float("inf")], r"signal\[1\] = inf: finite numbers"),
        (np.zeros((100, 2)), r"signal = an array of shape \(100, 2\): a 1-D array"),
        (np.float64(1.0), r"signal = an array of shape \(\): a 1-D array"),
        (np.array([1 + 2j, 3j]), "complex"),
        (np.array(["a", "b"]), "strings"),
        ([1.0, None, 2.0], "Python objects"),
        ("1,2,3", "not a string"),
        (np.array(["2020-01-01"], dtype="datetime64[D]"), "dates"),
        ([], "needs at least"),
        ([[1.0, 2.0], [3.0]], "signal"),
    ],
)
def test_bad_arrays_are_rejected_clearly(bad: Any, match: str) -> None:
    with pytest.raises(busdyn.BusdynError, match=match):
        busdyn.weighting(bad, FS)


def test_odd_but_valid_arrays_are_converted() -> None:
    x = signal_1s()
    ref = busdyn.weighting(x, FS)
    wide = np.zeros(2 * len(x))
    wide[::2] = x
    strided = wide[::2]
    assert not strided.flags.c_contiguous
    assert np.array_equal(busdyn.weighting(strided, FS), ref)
    assert np.array_equal(busdyn.weighting(x.astype(">f8"), FS), ref)
    reversed_view = x[::-1]
    assert np.array_equal(busdyn.weighting(reversed_view, FS), busdyn.weighting(x[::-1].copy(), FS))
    raw = np.zeros(8 * len(x) + 1, dtype=np.uint8)
    unaligned = np.frombuffer(raw.data, dtype=np.float64, count=len(x), offset=1)
    assert not unaligned.flags.aligned
    unaligned[:] = x
    assert np.array_equal(busdyn.weighting(unaligned, FS), ref)
    readonly = x.copy()
    readonly.flags.writeable = False
    assert np.array_equal(busdyn.weighting(readonly, FS), ref)
    assert np.array_equal(busdyn.weighting(list(x), FS), ref)
    fortran_col = np.asfortranarray(np.c_[x, x])[:, 1]
    assert np.array_equal(busdyn.weighting(fortran_col, FS), ref)
    as32 = x.astype(np.float32)
    np.testing.assert_array_equal(
        busdyn.weighting(as32, FS), busdyn.weighting(as32.astype(float), FS)
    )
    ints = (x * 1000).astype(np.int16)
    np.testing.assert_array_equal(
        busdyn.weighting(ints, FS), busdyn.weighting(ints.astype(float), FS)
    )
    assert busdyn.signal_stats(np.array([True, False, True]))["mean"] == pytest.approx(2 / 3)
    # The input is never modified.
    before = x.copy()
    busdyn.comfort(x, FS)
    assert np.array_equal(x, before)


def test_road_array_errors() -> None:
    with pytest.raises(busdyn.BusdynError, match=r"distance\[1\] = NaN"):
        busdyn.Road.from_arrays([0.0, np.nan, 2.0], [0.0, 0.0, 0.0])
    with pytest.raises(busdyn.BusdynError, match="3 distances and 2 elevations"):
        busdyn.Road.from_arrays([0.0, 1.0, 2.0], [0.0, 0.0])
    with pytest.raises(busdyn.BusdynError, match="strictly increasing"):
        busdyn.Road.from_arrays([0.0, 2.0, 1.0], [0.0, 0.0, 0.0])
    with pytest.raises(busdyn.BusdynError, match="at least two points"):
        busdyn.Road.from_arrays([0.0], [0.0])
    with pytest.raises(busdyn.BusdynError, match=r"right = an array of shape \(3, 1\)"):
        busdyn.Road.from_arrays([0.0, 1.0, 2.0], [0.0, 0.0, 0.0], np.zeros((3, 1)))
    with pytest.raises(busdyn.BusdynError, match="within the profile"):
        busdyn.Road.from_arrays([0.0, 10.0], [0.0, 0.0]).elevation_at(11.0)
    with pytest.raises(busdyn.BusdynError, match="bump extent"):
        busdyn.Road.from_arrays([0.0, 10.0], [0.0, 0.0]).with_bump(0.1, 8.0, 80.0)
    with pytest.raises(busdyn.BusdynError, match="band-pass long wavelength"):
        busdyn.Road.from_arrays(np.arange(0.0, 20.0, 0.05), np.zeros(400)).bandpass()
    with pytest.raises(busdyn.BusdynError, match="ISO 8608 road class = Z: one of A"):
        busdyn.Road.iso8608("Z")
    with pytest.raises(busdyn.BusdynError, match="not both"):
        busdyn.Road.iso8608("A", gd_n0=1e-5)
    with pytest.raises(busdyn.BusdynError, match="seed"):
        busdyn.Road.iso8608(seed=-1)
    with pytest.raises(busdyn.BusdynError, match="spacing"):
        busdyn.Road.iso8608(spacing=0.0)


def test_road_file_errors(tmp_path: Any) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("distance_m,elevation_m\n0,0\n1,abc\n")
    with pytest.raises(busdyn.BusdynError, match=r"bad.csv:3: column `elevation_m`: `abc`"):
        busdyn.Road.from_csv(bad)
    with pytest.raises(busdyn.BusdynError, match="cannot read"):
        busdyn.Road.from_csv(tmp_path / "none.csv")
    with pytest.raises(busdyn.BusdynError, match="cannot write"):
        busdyn.Road.default().to_csv(tmp_path / "no" / "such" / "dir.csv")


def test_run_errors() -> None:
    with pytest.raises(
        busdyn.BusdynError, match="invalid solver = euler: one of auto .*, rk4, dopri5, exact"
    ):
        busdyn.simulate(solver="euler")
    with pytest.raises(busdyn.BusdynError, match="initial state = hot: zero or equilibrium"):
        busdyn.simulate(initial="hot")
    with pytest.raises(busdyn.BusdynError, match="speed"):
        busdyn.simulate(speed_kmh=float("nan"))
    with pytest.raises(busdyn.BusdynError, match="whole number of steps"):
        busdyn.simulate(duration=1.0005)
    with pytest.raises(busdyn.BusdynError, match="output step"):
        busdyn.simulate(dt=0.0)
    with pytest.raises(busdyn.BusdynError, match="rk4 substeps"):
        busdyn.simulate(solver="rk4", substeps=0)
    with pytest.raises(busdyn.BusdynError, match="rk4 substeps"):
        busdyn.simulate(solver="rk4", substeps=-3)
    with pytest.raises(busdyn.BusdynError, match="rtol"):
        busdyn.simulate(solver="dopri5", rtol=2.0)
    with pytest.raises(busdyn.BusdynError, match="parameter name = c_x"):
        busdyn.simulate({"c_x": 1.0})
    with pytest.raises(busdyn.BusdynError, match="parameter m_d"):
        busdyn.simulate({"m_d": -70.0})


def test_road_too_short_says_how_long_it_must_be() -> None:
    short = busdyn.Road.from_arrays([0.0, 100.0], [0.0, 0.0])
    with pytest.raises(busdyn.BusdynError) as err:
        busdyn.simulate(road=short)
    msg = str(err.value)
    assert msg.startswith("road profile too short")
    assert "at least 161.206 m long" in msg and "0.000 m to 100.000 m" in msg
    # The same road is long enough for a shorter run.
    assert busdyn.simulate(road=short, duration=4.0).n_samples == 4001


def test_metric_errors() -> None:
    x = signal_1s()
    with pytest.raises(busdyn.BusdynError, match="weighting = Wz: one of Wk, Wd"):
        busdyn.weighting(x, FS, "Wz")
    with pytest.raises(busdyn.BusdynError, match="too low"):
        busdyn.weighting(x, 100.0, "Wk")
    with pytest.raises(busdyn.BusdynError, match="sample rate"):
        busdyn.weighting(x, float("nan"))
    with pytest.raises(busdyn.BusdynError, match="weighting method"):
        busdyn.weighting(x, FS, method="magic")
    with pytest.raises(busdyn.BusdynError, match="needs at least 1000 samples"):
        busdyn.comfort(x[:500], FS)
    with pytest.raises(busdyn.BusdynError, match="identically zero"):
        busdyn.crest_factor(np.zeros(10))
    with pytest.raises(busdyn.BusdynError, match="segment_len"):
        busdyn.welch(x, FS, nperseg=10**6)
    with pytest.raises(busdyn.BusdynError, match="overlap"):
        busdyn.welch(x, FS, nperseg=64, noverlap=64)
    with pytest.raises(busdyn.BusdynError, match="non-negative integer"):
        busdyn.welch(x, FS, nperseg=-4)
    with pytest.raises(busdyn.BusdynError, match="window"):
        busdyn.welch(x, FS, window="kaiser")
    with pytest.raises(busdyn.BusdynError, match="percentile q"):
        busdyn.percentile(x, 101.0)
    with pytest.raises(busdyn.BusdynError, match="static load"):
        busdyn.axle_load_metrics(x, 0.0)
    with pytest.raises(busdyn.BusdynError, match="comfort label"):
        busdyn.comfort_label(-1.0)
    with pytest.raises(busdyn.BusdynError, match="running r.m.s. method"):
        busdyn.running_rms(x, FS, method="square")


def test_sweep_errors() -> None:
    with pytest.raises(busdyn.BusdynError, match="sweep axis name = spring"):
        busdyn.sweep("spring=1,2")
    with pytest.raises(busdyn.BusdynError, match="NAME=VALUES"):
        busdyn.sweep(["stiffness"])
    with pytest.raises(busdyn.BusdynError, match="above -100"):
        busdyn.sweep({"stiffness": [-150.0]})
    with pytest.raises(busdyn.BusdynError, match="only with the paper's study"):
        busdyn.sweep("damping=0,10", steps=3)
    with pytest.raises(busdyn.BusdynError, match="threads"):
        busdyn.sweep(steps=2, threads=0)
    with pytest.raises(busdyn.BusdynError, match="a fixed road profile"):
        busdyn.sweep("seed=1,2", road=busdyn.Road.from_arrays([0.0, 300.0], [0.0, 0.0]))
    with pytest.raises(busdyn.BusdynError, match="road profile too short"):
        busdyn.sweep("damping=0", road=busdyn.Road.from_arrays([0.0, 30.0], [0.0, 0.0]))
    with pytest.raises(busdyn.BusdynError, match="vary"):
        busdyn.sweep(42)  # type: ignore[call-overload]
