"""Parity: the same run through the ``busdyn`` CLI and through Python gives identical numbers.

The CLI writes floats in Rust's shortest round-trip ``{:e}`` form, so every parsed value must be
bit-identical to the Python array (no tolerance anywhere in this file).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a CSV file written by the CLI."""
    with path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def numeric_columns(path: Path) -> dict[str, np.ndarray]:
    """Every column of a CLI CSV as float64 (exact: Python's float() is correctly rounded)."""
    header, rows = read_csv(path)
    data = np.array([[float(x) for x in r] for r in rows], dtype=np.float64)
    return {name: data[:, j] for j, name in enumerate(header)}


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape, what
    assert a.dtype == b.dtype == np.float64, what
    # Compare the bit patterns, so even -0.0 vs 0.0 or NaN payloads would count as different.
    same = a.view(np.uint64) == b.view(np.uint64)
    if not same.all():
        i = int(np.flatnonzero(~same)[0])
        pytest.fail(f"{what}: sample {i} differs: CLI {a[i]!r} vs Python {b[i]!r}")


def assert_simulation_parity(csv_path: Path, json_path: Path, run: busdyn.Simulation) -> None:
    header, _ = read_csv(csv_path)
    assert header == run.columns
    cols = numeric_columns(csv_path)
    for name in run.columns:
        assert_bit_identical(cols[name], run[name], name)
    summary: dict[str, Any] = json.loads(json_path.read_text())
    # json.loads parses both sides the same way; equality of the parsed trees is exact.
    assert summary["metrics"] == run.metrics()
    assert summary["warnings"] == run.warnings()
    assert tuple(summary["static_loads_n"]) == run.static_loads


def test_nominal_run_is_bit_identical(cli: Any, tmp_path: Path) -> None:
    out, js = tmp_path / "nominal.csv", tmp_path / "nominal.json"
    cli.run("simulate", "--out", out, "--metrics-json", js)
    run = busdyn.simulate()
    assert run.n_samples == 7001
    assert_simulation_parity(out, js, run)


@pytest.mark.parametrize(
    "solver, extra_cli, extra_py",
    [
        ("exact", [], {}),
        ("rk4", ["--substeps", "3"], {"substeps": 3}),
        ("dopri5", ["--rtol", "1e-7", "--atol", "1e-9"], {"rtol": 1e-7, "atol": 1e-9}),
    ],
)
def test_custom_run_is_bit_identical(
    cli: Any,
    tmp_path: Path,
    solver: str,
    extra_cli: list[str],
    extra_py: dict[str, Any],
) -> None:
    # Parameters from a TOML file, a synthetic class-B road with a bump and a band-pass,
    # another speed, duration and step, and the equilibrium initial state.
    params = busdyn.Params(c_fa=420_000.0, b_ra=70_000.0, m=14_000.0)
    toml = tmp_path / "bus.toml"
    toml.write_text(params.to_toml())
    out, js = tmp_path / "run.csv", tmp_path / "run.json"
    cli.run(
        "simulate",
        "--params", toml,
        "--class", "B",
        "--seed", "7",
        "--length", "200",
        "--bump-height", "0.03",
        "--bump-length", "6",
        "--bump-at", "60",
        "--bandpass", "0.5,30",
        "--speed", "60",
        "--duration", "4",
        "--dt", "0.002",
        "--solver", solver,
        "--initial", "equilibrium",
        *extra_cli,
        "--out", out,
        "--metrics-json", js,
    )  # fmt: skip
    road = busdyn.Road.iso8608("B", seed=7, length=200.0).with_bump(0.03, 6.0, 60.0)
    road = road.bandpass(0.5, 30.0)
    run = busdyn.simulate(
        busdyn.Params.from_toml(toml),
        road,
        speed_kmh=60.0,
        duration=4.0,
        dt=0.002,
        solver=solver,
        initial="equilibrium",
        **extra_py,
    )
    assert run.params == params
    assert_simulation_parity(out, js, run)


def test_road_file_two_tracks_is_bit_identical(cli: Any, tmp_path: Path) -> None:
    x = np.arange(0.0, 220.0, 0.1)
    left = 0.004 * np.sin(2 * np.pi * x / 7.3) + 0.002 * np.sin(2 * np.pi * x / 1.9)
    right = 0.003 * np.cos(2 * np.pi * x / 5.1)
    road = busdyn.Road.from_arrays(x, left, right)
    path = tmp_path / "road.csv"
    road.to_csv(path, comment="two-track test road")
    out, js = tmp_path / "run.csv", tmp_path / "run.json"
    cli.run("simulate", "--road", path, "--duration", "6", "--out", out, "--metrics-json", js)
    from_file = busdyn.Road.from_csv(path)
    assert from_file.two_track
    assert_simulation_parity(out, js, busdyn.simulate(road=from_file, duration=6.0))


def test_sweep_table_is_bit_identical(cli: Any, tmp_path: Path) -> None:
    out = tmp_path / "sweep.csv"
    cli.run(
        "sweep", "--vary", "stiffness=-50,0,50", "--vary", "damping=-25:25:2",
        "-j", "2", "--out", out,
    )  # fmt: skip
    table = busdyn.sweep(["stiffness=-50,0,50", "damping=-25:25:2"], threads=2)
    header, rows = read_csv(out)
    assert header == list(table)
    for j, name in enumerate(header):
        column = table[name]
        cells = [r[j] for r in rows]
        if column.dtype.kind == "U":
            assert list(column) == cells, name
        else:
            assert_bit_identical(np.array([float(c) for c in cells]), column, name)
    # The dict form gives the same table.
    as_dict = busdyn.sweep({"stiffness": [-50, 0, 50], "damping": "-25:25:2"}, threads=1)
    assert list(as_dict) == header
    for name in header:
        assert np.array_equal(as_dict[name], table[name]), name


def test_paper_sweep_default_matches_cli(cli: Any, tmp_path: Path) -> None:
    out = tmp_path / "paper.csv"
    cli.run("sweep", "--duration", "3", "-j", "2", "--out", out)
    table = busdyn.sweep(duration=3.0, threads=2)
    assert len(table["case"]) == 25
    for name, values in numeric_columns_or_text(out).items():
        if isinstance(values, list):
            assert list(table[name]) == values
        else:
            assert_bit_identical(values, table[name], name)


def numeric_columns_or_text(path: Path) -> dict[str, np.ndarray | list[str]]:
    header, rows = read_csv(path)
    out: dict[str, np.ndarray | list[str]] = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        try:
            out[name] = np.array([float(c) for c in cells], dtype=np.float64)
        except ValueError:
            out[name] = cells
    return out


def test_params_output_round_trips(cli: Any) -> None:
    printed = cli.run("params").stdout
    assert busdyn.Params.from_toml_string(printed) == busdyn.Params.ik301()
    # The CLI prints the same TOML body as Params.to_toml() after its comment line.
    body = [line for line in printed.splitlines() if not line.startswith("#")]
    assert body == busdyn.Params().to_toml().splitlines()


def test_error_messages_match_cli(cli: Any, tmp_path: Path) -> None:
    proc = cli.run("simulate", "--solver", "euler", ok=False)
    assert proc.returncode != 0
    with pytest.raises(busdyn.BusdynError) as err:
        busdyn.simulate(solver="euler")
    assert proc.stderr.strip() == f"error: {err.value}"

    short = busdyn.Road.from_arrays([0.0, 50.0], [0.0, 0.0])
    path = tmp_path / "short.csv"
    short.to_csv(path)
    proc = cli.run("simulate", "--road", path, ok=False)
    with pytest.raises(busdyn.BusdynError) as err:
        busdyn.simulate(road=busdyn.Road.from_csv(path))
    assert proc.stderr.strip() == f"error: {err.value}"
    assert "road profile too short" in str(err.value)
