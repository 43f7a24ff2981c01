"""Metric functions on plain numpy arrays: the Wk weighting against the ISO 2631-1 table,
the digital filter against scipy, Welch against scipy, statistics against numpy, and the
comfort and road-load figures against their definitions."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from scipy import signal

import busdyn

# ISO 2631-1 Table 3, Wk factors x 1000 at the nominal one-third-octave frequencies of the
# 0.5-80 Hz band (ISO 2631-1:1997 Table 3; docs/metrics.md, "Tables the weightings are checked
# against").
WK_TABLE = {
    0.5: 418, 0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531, 2.5: 631,
    3.15: 804, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 12.5: 902, 16.0: 768,
    20.0: 636, 25.0: 513, 31.5: 405, 40.0: 314, 50.0: 246, 63.0: 186, 80.0: 132,
}  # fmt: skip
FS = 1000.0


@pytest.mark.parametrize("f", list(WK_TABLE))
def test_wk_analog_factor_matches_iso_table(f: float) -> None:
    factor = busdyn.weighting_factor(f, "Wk")
    assert isinstance(factor, float)
    assert factor * 1000 == pytest.approx(WK_TABLE[f], rel=3e-3)


@pytest.mark.parametrize("f", list(WK_TABLE))
def test_wk_digital_filter_gain_matches_iso_table(f: float) -> None:
    # Steady-state gain of busdyn.weighting on a sine at 1 kHz (the simulation's rate),
    # by a least-squares fit of the second half of a record of at least 20 periods.
    t = np.arange(0.0, max(40.0, 20.0 / f), 1.0 / FS)
    y = busdyn.weighting(np.sin(2 * np.pi * f * t), FS, "Wk")
    half = len(t) // 2
    basis = np.c_[np.sin(2 * np.pi * f * t[half:]), np.cos(2 * np.pi * f * t[half:])]
    coef, *_ = np.linalg.lstsq(basis, y[half:], rcond=None)
    assert math.hypot(*coef) * 1000 == pytest.approx(WK_TABLE[f], rel=3e-3)


def test_weighting_factor_accepts_arrays_and_matches_response() -> None:
    f = np.array([0.5, 4.0, 80.0])
    factors = busdyn.weighting_factor(f)
    assert isinstance(factors, np.ndarray) and factors.shape == (3,)
    np.testing.assert_allclose(factors, np.abs(busdyn.weighting_response(f)), rtol=1e-15)
    assert busdyn.weighting_factor(0.0) == 0.0
    assert busdyn.WEIGHTINGS == ["Wk", "Wd", "Wc", "We", "Wf", "Wj", "Wb"]


def test_weighting_equals_scipy_sosfilt_of_its_sections() -> None:
    rng = np.random.default_rng(1)
    x = rng.standard_normal(5000)
    for w in ("Wk", "Wd", "Wf"):
        sos = busdyn.weighting_sos(FS, w)
        assert sos.shape[1] == 6 and np.all(sos[:, 3] == 1.0)
        # The filter starts at the record's mean (every weighting blocks DC): the same as
        # removing the mean and filtering from rest, which is what scipy's sosfilt does.
        np.testing.assert_allclose(
            busdyn.weighting(x, FS, w), signal.sosfilt(sos, x - x.mean()), rtol=1e-7, atol=1e-10
        )


def test_fft_weighting_of_a_periodic_sine_is_exact() -> None:
    # A whole number of periods: the FFT route applies H(j 2 pi f) exactly.
    fs, f, amp = 500.0, 6.0, 0.3
    t = np.arange(0.0, 8.0, 1.0 / fs)
    y = busdyn.weighting(amp * np.sin(2 * np.pi * f * t), fs, "Wk", method="fft")
    h = busdyn.weighting_response(f, "Wk")
    assert isinstance(h, complex)
    expected = amp * abs(h) * np.sin(2 * np.pi * f * t + np.angle(h))
    np.testing.assert_allclose(y, expected, atol=1e-12)
    assert busdyn.weighted_rms_fft(amp * np.sin(2 * np.pi * f * t), fs) == pytest.approx(
        amp * abs(h) / math.sqrt(2), rel=1e-3
    )


def test_filter_and_fft_routes_agree_on_a_run() -> None:
    run = busdyn.simulate()
    a = run["acc_driver_m_s2"]
    filt = busdyn.weighted_rms(busdyn.weighting(a, run.fs))
    fft = busdyn.weighted_rms(busdyn.weighting(a, run.fs, method="fft"))
    # They differ by the filter's start-up transient, design error and FFT leakage only.
    assert filt == pytest.approx(fft, rel=0.02)
    assert filt == pytest.approx(busdyn.weighted_rms_fft(a, run.fs), rel=0.02)


def test_comfort_bundle_is_consistent_with_the_single_functions() -> None:
    run = busdyn.simulate()
    a = run.acc_driver
    c = busdyn.comfort(a, run.fs, "Wk")
    aw = busdyn.weighting(a, run.fs, "Wk")
    assert c["weighting"] == "Wk" and c["n_samples"] == len(a)
    assert c["aw"] == busdyn.weighted_rms(aw)
    assert c["aw_freq"] == busdyn.weighted_rms_fft(a, run.fs)
    assert c["mtvv"] == busdyn.mtvv(aw, run.fs)
    assert c["mtvv_exp"] == busdyn.mtvv(aw, run.fs, method="exponential")
    assert c["vdv"] == busdyn.vdv(aw, run.fs)
    assert c["crest_factor"] == busdyn.crest_factor(aw)
    assert c["comfort_label"] == busdyn.comfort_label(c["aw"])
    assert c["comfort_labels"] == busdyn.comfort_labels(c["aw"])
    assert busdyn.mtvv(aw, run.fs) == pytest.approx(busdyn.running_rms(aw, run.fs).max(), rel=1e-12)
    # The run's own metrics are the same computation on the driver's acceleration.
    assert run.metrics()["comfort"] == c


def test_metric_definitions_on_a_sine() -> None:
    fs, f, amp = 1000.0, 5.0, 0.7
    t = np.arange(0.0, 10.0, 1.0 / fs)
    x = amp * np.sin(2 * np.pi * f * t)
    assert busdyn.weighted_rms(x) == pytest.approx(amp / math.sqrt(2), rel=1e-9)
    assert busdyn.crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-6)
    # VDV of a sine: (T * 3 A^4 / 8)^(1/4).
    assert busdyn.vdv(x, fs) == pytest.approx((10.0 * 3 * amp**4 / 8) ** 0.25, rel=1e-9)
    r = busdyn.running_rms(x, fs, tau=1.0)
    assert r.shape == x.shape
    assert r[-1] == pytest.approx(amp / math.sqrt(2), rel=1e-9)


def test_comfort_labels_as_the_paper_reports() -> None:
    assert busdyn.comfort_label(0.502) == "fairly uncomfortable"
    assert busdyn.comfort_labels(0.502) == ["a little uncomfortable", "fairly uncomfortable"]
    assert busdyn.comfort_label(0.476) == "a little uncomfortable"
    assert busdyn.comfort_label(0.2) == "not uncomfortable"
    assert busdyn.comfort_label(3.0) == "extremely uncomfortable"


def test_welch_matches_scipy() -> None:
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.standard_normal(4096)) * 1e-3 + rng.standard_normal(4096)
    cases: list[dict[str, Any]] = [
        {},
        {"nperseg": 512, "noverlap": 128, "nfft": 1024, "detrend": "linear"},
        {"window": "hamming", "nperseg": 300, "detrend": "none"},
    ]
    for kwargs in cases:
        f, p = busdyn.welch(x, 200.0, **kwargs)
        sp_kwargs = dict(kwargs)
        if sp_kwargs.get("detrend") == "none":
            sp_kwargs["detrend"] = False
        if sp_kwargs.get("window") == "hamming":
            sp_kwargs["window"] = signal.get_window("hamming", 300, fftbins=False)
        f2, p2 = signal.welch(x, 200.0, **sp_kwargs)
        np.testing.assert_allclose(f, f2, rtol=1e-14)
        np.testing.assert_allclose(p, p2, rtol=1e-10, atol=1e-14 * p2.max())


def test_signal_stats_and_percentile_match_numpy() -> None:
    rng = np.random.default_rng(3)
    x = 64_000 + 5_000 * rng.standard_normal(10_001)
    s = busdyn.signal_stats(x)
    assert list(s) == ["max", "min", "mean", "dispersion", "std", "rms"]
    assert s["max"] == x.max() and s["min"] == x.min()
    assert s["mean"] == pytest.approx(x.mean(), rel=1e-14)
    assert s["dispersion"] == pytest.approx(x.var(), rel=1e-12)
    assert s["std"] == pytest.approx(x.std(), rel=1e-12)
    assert s["rms"] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-14)
    for q in (0.0, 5.0, 50.0, 95.0, 99.9, 100.0):
        assert busdyn.percentile(x, q) == pytest.approx(np.percentile(x, q), rel=1e-13)


def test_axle_load_and_damage_figures() -> None:
    run = busdyn.simulate()
    zf, zr = run["tyre_load_front_n"], run["tyre_load_rear_n"]
    stf, str_ = run.static_loads
    m = busdyn.axle_load_metrics(zf, stf)
    dlc = zf.std() / stf
    assert m["dlc"] == pytest.approx(dlc, rel=1e-12)
    assert m["crest_factor"] == pytest.approx(zf.max() / stf, rel=1e-15)
    assert m["eisenmann"] == pytest.approx(1 + 6 * dlc**2 + 3 * dlc**4, rel=1e-12)
    assert busdyn.eisenmann_factor(dlc) == pytest.approx(m["eisenmann"], rel=1e-12)
    assert m["power_mean_factor"] == pytest.approx(np.mean((zf / stf) ** 4), rel=1e-12)
    assert m["zero_load_fraction"] == 0.0
    assert busdyn.axle_load_metrics(zf, stf, n=2.0)["power_mean_factor"] == pytest.approx(
        np.mean((zf / stf) ** 2), rel=1e-12
    )
    metrics = run.metrics()
    assert metrics["front_axle_load"] == m
    assert metrics["rear_axle_load"] == busdyn.axle_load_metrics(zr, str_)
    delay = run.params.wheelbase / (run.speed_kmh / 3.6)
    sd = busdyn.spatial_damage(zf, stf, zr, str_, run.dt, delay)
    assert sd == metrics["spatial_damage_95"]
    # Static loads everywhere: every location carries exactly the static aggregate force.
    flat = busdyn.spatial_damage(np.full(500, stf), stf, np.full(500, str_), str_, 0.01, 0.5)
    assert flat == pytest.approx(1.0, rel=1e-14)
