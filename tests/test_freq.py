"""``busdyn.modes``, ``frf``, ``spectral``, ``fit_road``, ``recommend`` and
``sweep(method="spectral")``: parity with the CLI's ``--json`` / ``--out`` (the same structure
and numbers), the references the core tests check (the ISO 8608 closed-form road r.m.s.), and
bad inputs raising ``ParameterError`` with the value named."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn
from conftest import Cli


def plain(value: Any) -> Any:
    """``value`` with numpy arrays and tuples as lists (to compare with JSON)."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def read_json(cli: Cli, tmp_path: Path, *args: str) -> Any:
    out = tmp_path / "out.json"
    cli.run(*args, "--json", out)
    return json.loads(out.read_text())


def test_modes_match_the_cli(cli: Cli, tmp_path: Path) -> None:
    m = busdyn.modes()
    assert plain(m) == read_json(cli, tmp_path, "modes")
    assert [x["natural_hz"] for x in m["modes"]] == sorted(x["natural_hz"] for x in m["modes"])
    assert isinstance(m["undamped_hz"], np.ndarray)


def test_spectral_matches_the_cli_and_the_closed_form(cli: Cli, tmp_path: Path) -> None:
    r = busdyn.spectral(road_class="C", speed_kmh=60)
    assert plain(r) == read_json(cli, tmp_path, "spectral", "--class", "C", "--speed", "60")
    # ISO 8608: sigma^2 = Gd(n0) n0^2 (1/n_min - 1/n_max), class C Gd(n0) = 256e-6 m^3.
    closed = math.sqrt(256e-6 * 0.01 * (1 / 0.011 - 1 / 2.83))
    assert r["road_rms_m"] == pytest.approx(closed, rel=1e-3)
    d = busdyn.spectral()
    assert plain(d) == read_json(cli, tmp_path, "spectral")
    assert d["bandpass"] == {"short_m": 0.74, "long_m": 44.44}


def test_frf_matches_the_cli(cli: Cli, tmp_path: Path) -> None:
    r = busdyn.frf(speed_kmh=50, points=40)
    want = read_json(cli, tmp_path, "frf", "--speed", "50", "--points", "40")
    assert plain(r) == want
    assert r["frequency_hz"].shape == (40,)


def test_fit_road_matches_the_cli(cli: Cli, tmp_path: Path) -> None:
    t = "aw=0.418,dlc_front=0.074,dlc_rear=0.070"
    r = busdyn.fit_road(t)
    assert plain(r) == read_json(cli, tmp_path, "road", "fit", "--target", t)
    assert busdyn.fit_road({"aw": 0.418, "dlc_front": 0.074, "dlc_rear": 0.070})["gd_n0_m3"] == (
        pytest.approx(r["gd_n0_m3"], rel=1e-9)
    )


def test_recommend_matches_the_cli(cli: Cli, tmp_path: Path) -> None:
    r = busdyn.recommend(method="spectral", steps=3, threads=2)
    want = read_json(cli, tmp_path, "recommend", "--method", "spectral", "--steps", "3")
    assert plain(r) == want
    assert r["choice"] in r["front"] or r["choice"] is None


def test_spectral_sweep_matches_the_cli(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "sw.csv"
    cli.run("sweep", "--method", "spectral", "--steps", "3", "--out", out)
    rows = [r for r in out.read_text().splitlines() if not r.startswith("#")]
    table = list(csv.DictReader(rows))
    got = busdyn.sweep(steps=3, method="spectral", threads=1)
    assert list(got) == list(table[0])
    assert "cf_front" not in got
    for k, v in got.items():
        col = [row[k] for row in table]
        if v.dtype.kind == "U":
            assert v.tolist() == col
        else:
            np.testing.assert_allclose(v, [float(x) for x in col], rtol=1e-12)


def test_bad_inputs_name_the_value() -> None:
    with pytest.raises(busdyn.ParameterError, match="fourier"):
        busdyn.sweep(method="fourier")
    with pytest.raises(busdyn.ParameterError, match="seed"):
        busdyn.sweep(vary="seed=1,2", method="spectral")
    with pytest.raises(busdyn.ParameterError, match="Gd"):
        busdyn.spectral(gd_n0=-1.0)
    with pytest.raises(busdyn.ParameterError, match="bandpass"):
        busdyn.spectral(bandpass=(1.0,))  # type: ignore[arg-type]
    with pytest.raises(busdyn.ParameterError, match="bogus"):
        busdyn.fit_road("bogus=1")
    with pytest.raises(busdyn.ParameterError, match="travel"):
        busdyn.recommend(travel=True)
