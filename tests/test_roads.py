"""Real road profiles from Python: ``Road.from_file`` (CSV or ERD by content), ``to_erd``,
two-track ISO 8608 roads, ``filter``, ``info``/``iri``/``psd``/``classify`` and
``busdyn.validate`` -- each against the ``busdyn`` CLI (the same numbers, bit for bit: both
print or write shortest round-trip floats), against closed forms where there are any, and
every bad input raising the right ``busdyn`` error class with the engine's message.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn


def plain(value: Any) -> Any:
    """A Python result as JSON would hold it: arrays and tuples as lists."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    return value


def read_json(path: Path) -> Any:
    return json.loads(path.read_text())


def csv_columns(path: Path) -> dict[str, np.ndarray]:
    with path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=np.float64)
    return {name: data[:, j] for j, name in enumerate(rows[0])}


def test_info_is_the_clis_json(cli: Any, tmp_path: Path) -> None:
    js = tmp_path / "info.json"
    cli.run("road", "info", "--segment", "50", "--json", js)
    info = busdyn.Road.default().info(segment_m=50.0)
    assert plain(info) == read_json(js)
    # docs/roads.md: 2.29 m/km; class C by the fitted line (the 4 cm bump bends the spectrum
    # to w = 3.9), B at the class table's w = 2.
    assert round(info["iri_m_km"], 2) == 2.29
    assert (info["iso8608_class"], info["iso8608_class_w2"]) == ("C", "B")
    assert [round(s["iri_m_km"], 2) for s in info["segments"]] == [1.61, 4.35, 1.95, 1.79, 1.77]
    assert any("far from the class table's w = 2" in n for n in info["notes"])
    # iri() and classify() give the same figures as info().
    iri = busdyn.Road.default().iri(segment_m=50.0)
    assert iri["iri_m_km"] == info["iri_m_km"]
    assert [s["iri_m_km"] for s in iri["segments"]] == [s["iri_m_km"] for s in info["segments"]]
    assert iri["mri_m_km"] is None and iri["hri_m_km"] is None
    fit = busdyn.Road.default().classify()
    assert (fit["gd_n0_m3"], fit["waviness"], fit["class"]) == (
        info["gd_n0_m3"],
        info["waviness"],
        info["iso8608_class"],
    )


def test_two_track_roads_through_erd_match_the_cli(cli: Any, tmp_path: Path) -> None:
    erd = tmp_path / "b.erd"
    cli.run("road", "generate", "--class", "B", "--tracks", "2", "--track-width", "1.8",
            "--out", erd)  # fmt: skip
    road = busdyn.Road.iso8608("B", tracks=2, track_width=1.8)
    back = busdyn.Road.from_file(erd)
    assert back.two_track and road.two_track
    assert road.left is not None and road.right is not None
    assert back.left is not None and back.right is not None
    # ERD keeps the shortest exact decimal: the tracks come back bit for bit.
    assert np.array_equal(back.left, road.left) and np.array_equal(back.right, road.right)
    assert np.array_equal(back.elevation, road.elevation)
    # The in-plane track is the average of the two (docs/roads.md).
    assert np.array_equal(road.elevation, 0.5 * (road.left + road.right))
    # The left track is the one-track road of the same seed.
    assert np.array_equal(road.left, busdyn.Road.iso8608("B").elevation)
    # Python's own ERD is the CLI's file, and content decides the format (a .txt name).
    own = tmp_path / "own.txt"
    road.to_erd(own, title="t")
    assert own.read_text().startswith("ERDFILEV2.00\n")
    own_right = busdyn.Road.from_file(own).right
    text_left = busdyn.Road.from_text(road.to_erd_string("t")).left
    assert own_right is not None and np.array_equal(own_right, road.right)
    assert text_left is not None and np.array_equal(text_left, road.left)
    # Two tracks: MRI is the mean of the tracks' IRI, HRI the IRI of their average.
    js = tmp_path / "i.json"
    cli.run("road", "info", erd, "--json", js)
    info = back.info()
    assert plain(info) == read_json(js)
    assert info["mri_m_km"] == 0.5 * (info["iri_left_m_km"] + info["iri_right_m_km"])
    assert info["hri_m_km"] == info["iri_m_km"] < min(info["iri_left_m_km"], info["iri_right_m_km"])


def test_psd_arrays_are_the_clis_csv(cli: Any, tmp_path: Path) -> None:
    out = tmp_path / "p.csv"
    cli.run("road", "psd", "--class", "C", "--length", "1000", "--out", out)
    road = busdyn.Road.iso8608("C", length=1000.0)
    psd = road.psd()
    cols = csv_columns(out)
    assert isinstance(psd["n_cycles_m"], np.ndarray)
    assert np.array_equal(cols["n_cycles_m"], psd["n_cycles_m"])
    assert np.array_equal(cols["psd_m3"], psd["psd_m3"])
    fit = psd["fit"]
    assert fit["class"] == road.classify()["class"] == "C"
    # The fitted line at each bin, Gd(n0) (n/n0)^-w.
    line = fit["gd_n0_m3"] * (psd["n_cycles_m"] / 0.1) ** -fit["waviness"]
    assert np.allclose(cols["fit_psd_m3"], line, rtol=1e-12, atol=0.0)
    # ISO 8608 class limits: the geometric means 16e-6 * 4^k m^3 x/÷ 2.
    c = next(b for b in psd["class_bands"] if b["class"] == "C")
    assert (c["lower_gd_n0_m3"], c["upper_gd_n0_m3"]) == (128e-6, 512e-6)
    assert psd["band_in_fit"].dtype == np.bool_


@pytest.mark.parametrize("road_class", ["A", "C", "E"])
def test_generated_roads_classify_as_their_class(road_class: str) -> None:
    fit = busdyn.Road.iso8608(road_class, length=1000.0, seed=4).classify()
    assert fit["class"] == road_class
    assert abs(fit["waviness"] - 2.0) < 0.15


def test_filters_match_the_cli_and_their_closed_forms(cli: Any, tmp_path: Path) -> None:
    x = np.arange(0.0, 200.0 + 1e-9, 0.01)
    lam = 1.657
    sine = busdyn.Road.from_arrays(x, np.sin(2 * np.pi * x / lam), source="sine")
    src = tmp_path / "sine.erd"
    sine.to_erd(src)
    for flags, kind, kwargs in [
        (["--lowpass", "1"], "lowpass", {"short": 1.0}),
        (["--highpass", "1"], "highpass", {"long": 1.0}),
        (["--bandpass", "0.5,50"], "bandpass", {"short": 0.5, "long": 50.0}),
        (["--butterworth", "1,", "--order", "3"], "butterworth", {"short": 1.0, "order": 3}),
        (["--iri-filter"], "iri", {}),
        (["--tyre-contact-length", "0.3"], "tyre_footprint", {"contact_length": 0.3}),
    ]:
        out = tmp_path / f"{kind}.erd"
        cli.run("road", "filter", src, out, *flags)
        mine = busdyn.Road.from_file(src).filter(kind, **kwargs)  # type: ignore[arg-type]
        assert np.array_equal(busdyn.Road.from_file(out).elevation, mine.elevation), kind
    # The moving average of the 101 points within +-0.5 m passes the Dirichlet kernel
    # sin(pi N dx / lam) / (N sin(pi dx / lam)), about 0.5 at lam = 1.657 B (docs/roads.md).
    n, dx = 101, 0.01
    gain = np.sin(np.pi * n * dx / lam) / (n * np.sin(np.pi * dx / lam))
    low = sine.filter("lowpass", short=1.0).elevation
    middle = low[len(low) // 4 : 3 * len(low) // 4]
    assert abs(np.abs(middle).max() - gain) < 2e-3
    assert abs(gain - 0.5) < 0.02


def test_tyre_footprint_and_two_tracks_reach_simulate_and_sweep(cli: Any, tmp_path: Path) -> None:
    js = tmp_path / "m.json"
    cli.run("simulate", "--class", "B", "--tracks", "2", "--tyre-contact-length", "0.25",
            "--metrics-json", js)  # fmt: skip
    road = busdyn.Road.iso8608("B", tracks=2).filter("tyre_footprint", contact_length=0.25)
    assert road.synthetic
    run = busdyn.simulate(road=road)
    assert read_json(js)["metrics"] == run.metrics()
    # A sweep over seeds filters every rebuilt road: seed 1 is the run above.
    out = tmp_path / "s.csv"
    cli.run("sweep", "--class", "B", "--tracks", "2", "--tyre-contact-length", "0.25",
            "--vary", "seed=1,5", "-j", "2", "--out", out)  # fmt: skip
    table = busdyn.sweep("seed=1,5", road=road, threads=2)
    cols = csv_columns_text(out)
    assert np.array_equal(np.array([float(v) for v in cols["aw_m_s2"]]), table["aw_m_s2"])
    assert table["aw_m_s2"][0] == run.metrics()["comfort"]["aw"]
    assert table["aw_m_s2"][1] != table["aw_m_s2"][0]


def csv_columns_text(path: Path) -> dict[str, list[str]]:
    with path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}


def test_validate_is_the_clis_json_and_zero_on_the_runs_own_record(
    cli: Any, tmp_path: Path
) -> None:
    rec = tmp_path / "sim.csv"
    cli.run("simulate", "--duration", "3", "--out", rec)
    # A record without its t_s column, whose rate is given (a given rate must agree with a
    # time column, so the column goes).
    untimed = tmp_path / "untimed.csv"
    lines = [ln for ln in rec.read_text().splitlines() if not ln.startswith("#")]
    untimed.write_text("\n".join(ln.split(",", 1)[1] for ln in lines) + "\n")
    js = tmp_path / "v.json"
    cli.run("validate", "--duration", "3", "--measured", rec, "--quantity", "driver",
            "--measured", untimed, "--quantity", "front_axle", "--fs", "500",
            "--json", js)  # fmt: skip
    records: list[busdyn.Record] = [
        {"quantity": "driver", "file": rec},
        {"quantity": "front_axle", "file": str(untimed), "fs": 500.0},
    ]
    v = busdyn.validate(records, duration=3.0)
    want = read_json(js)
    # The sources are the file names as given (a Path and its str print the same).
    assert plain(v) == want
    driver, front = v["records"]
    assert set(driver["difference"].values()) == {0.0}
    assert driver["aw_measured_m_s2"] == driver["aw_simulated_m_s2"] > 0.0
    assert isinstance(driver["psd"]["freq_hz"], np.ndarray)
    assert front["resampled"] and "band-limited" in front["resampling"]
    # Arrays in memory: the run's own samples differ by exactly zero.
    run = busdyn.simulate(duration=3.0)
    mem: busdyn.Record = {"quantity": "rear_axle", "values": run["acc_rear_axle_m_s2"],
                          "fs": run.fs, "source": "memory"}  # fmt: skip
    r = busdyn.validate([mem], duration=3.0)["records"][0]
    assert set(r["difference"].values()) == {0.0} and r["source"] == "memory"
    assert r["aw_measured_m_s2"] is None


def test_bad_road_inputs_raise_with_the_engines_message(tmp_path: Path) -> None:
    trunc = tmp_path / "t.erd"
    trunc.write_text("ERDFILEV2.00\n1, 3, -1, 1, 5, 0.1, -1,\nUNITSNAMmm\nXUNITS  m\nEND\n1\n2\n")
    with pytest.raises(busdyn.FileError, match="after 2 of 3 numbers") as err:
        busdyn.Road.from_file(trunc)
    assert err.value.path == str(trunc) and err.value.line is not None
    fake = tmp_path / "fake.erd"
    fake.write_text("distance_m,elevation_m\n0,0\n1,0\n")
    with pytest.raises(busdyn.FileError, match="not an ERD file"):
        busdyn.Road.from_file(fake)
    with pytest.raises(busdyn.MissingFileError):
        busdyn.Road.from_file(tmp_path / "none.erd")
    with pytest.raises(busdyn.ParameterError, match="1 \\(one track\\) or 2"):
        busdyn.Road.iso8608("A", tracks=3)
    with pytest.raises(busdyn.ParameterError, match="only together with two tracks"):
        busdyn.Road.iso8608("A", track_width=1.5)
    with pytest.raises(busdyn.ParameterError, match="\\(0, 10\\] m"):
        busdyn.Road.iso8608("A", tracks=2, track_width=0.0)
    with pytest.raises(busdyn.ParameterError, match="from 0 to 255"):
        busdyn.Road.iso8608("A", tracks=-1)
    road = busdyn.Road.iso8608("A")
    with pytest.raises(busdyn.ParameterError, match="lowpass, highpass, bandpass") as perr:
        road.filter("median")  # type: ignore[arg-type]
    assert perr.value.value == "median"
    with pytest.raises(busdyn.ParameterError, match="setting short = missing"):
        road.filter("lowpass")
    with pytest.raises(busdyn.ParameterError, match="setting order = given: only short"):
        road.filter("lowpass", short=1.0, order=2)
    with pytest.raises(busdyn.ParameterError, match="Butterworth order"):
        road.filter("butterworth", short=1.0, order=11)
    with pytest.raises(busdyn.ParameterError, match="two point spacings"):
        road.filter("tyre_footprint", contact_length=0.01)
    with pytest.raises(busdyn.ParameterError, match="IRI segment length"):
        road.info(segment_m=0.0)
    short = busdyn.Road.iso8608("A", length=6.3, spacing=0.1)
    with pytest.raises(busdyn.SignalError, match="at least 3 needed"):
        short.classify()
    uneven = busdyn.Road.from_arrays([0.0, 1.0, 3.0], [0.0, 0.0, 0.0])
    with pytest.raises(busdyn.ParameterError, match="non-uniform point spacing"):
        uneven.to_erd(tmp_path / "u.erd")
    assert not (tmp_path / "u.erd").exists()


def test_bad_validation_inputs_raise(tmp_path: Path) -> None:
    run = busdyn.simulate(duration=1.0)
    ok: dict[str, Any] = {"quantity": "driver", "values": run["acc_driver_m_s2"], "fs": 1000.0}
    cases: list[tuple[Any, type[Exception], str]] = [
        (ok, busdyn.ParameterError, "a list of records"),
        ([], busdyn.ParameterError, "at least one record"),
        ([3], busdyn.ParameterError, "a dict with quantity"),
        ([{**ok, "rate": 1}], busdyn.ParameterError, "key = rate"),
        ([{k: v for k, v in ok.items() if k != "quantity"}], busdyn.ParameterError, "missing"),
        ([{**ok, "quantity": "wheel"}], busdyn.ParameterError, "driver, front_axle or rear_axle"),
        ([{**ok, "fs": None}], busdyn.ParameterError, "fs = missing"),
        ([{**ok, "file": "x.csv"}], busdyn.ParameterError, "both file and values"),
        ([{"quantity": "driver"}], busdyn.ParameterError, "neither file nor values"),
        ([{**ok, "column": "a"}], busdyn.ParameterError, "only with a file"),
        ([{**ok, "values": run["acc_driver_m_s2"][:500]}], busdyn.SignalError, "shorter than"),
        ([{**ok, "values": [1.0, float("nan")] * 600}], busdyn.ParameterError, "finite"),
        ([{"quantity": "driver", "file": tmp_path / "no.csv"}], busdyn.MissingFileError, "no.csv"),
    ]
    for records, cls, needle in cases:
        with pytest.raises(cls, match=needle):
            busdyn.validate(records, duration=1.0)
    bare = tmp_path / "bare.csv"
    bare.write_text("a\n1\n2\n")
    with pytest.raises(busdyn.FileError, match="no sample rate"):
        busdyn.validate([{"quantity": "driver", "file": bare, "column": "a"}], duration=1.0)
    with pytest.raises(busdyn.FileError, match="no column `b`"):
        busdyn.validate([{"quantity": "driver", "file": bare, "column": "b"}], duration=1.0)


def test_new_defaults_are_the_engines() -> None:
    d = busdyn.DEFAULTS
    assert (d["road_tracks"], d["track_width_m"], d["butterworth_order"]) == (1, 2.0, 2)
    assert busdyn.FILTER_KINDS == [
        "lowpass", "highpass", "bandpass", "butterworth", "iri", "tyre_footprint"
    ]  # fmt: skip
    assert busdyn.MEASURED_QUANTITIES == ["driver", "front_axle", "rear_axle"]
