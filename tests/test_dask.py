"""Chunked sweeps: on a Dask ``LocalCluster`` with two worker processes (bit-identical to the
local sweep, a chunk's failure named by its case range, a worker killed mid-sweep), Parquet
partitions read back equal to the table, and Monte Carlo replicates from Python against the
CLI's CSV.
"""

from __future__ import annotations

import csv
import os
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import busdyn

distributed = pytest.importorskip("dask.distributed")
pq = pytest.importorskip("pyarrow.parquet")

# A small but real study: 6 x 5 stiffness x damping, 3 s runs (30 cases).
VARY = {"stiffness": "-50:50:6", "damping": "-50:50:5"}
DURATION = 3.0


def same(a: dict[str, Any], b: dict[str, Any]) -> None:
    """Equal columns, in the same order, bit for bit (NaN where both are NaN)."""
    assert list(a) == list(b)
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
        else:
            assert x.tolist() == y.tolist(), name


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


@pytest.fixture(scope="module")
def local() -> dict[str, Any]:
    return busdyn.sweep(VARY, duration=DURATION, threads=2)


def test_dask_sweep_is_bit_identical_to_the_local_sweep(client: Any, local: dict[str, Any]) -> None:
    for chunk in (1, 7, 30, 1000):
        same(busdyn.sweep(VARY, duration=DURATION, client=client, chunk_size=chunk), local)
    # The default chunk size, and a Params object (sent to the workers as its dict).
    p = busdyn.Params(c_fa=350_000.0)
    same(
        busdyn.sweep(VARY, params=p, duration=DURATION, client=client),
        busdyn.sweep(VARY, params=p, duration=DURATION),
    )


def test_replicates_through_dask_equal_the_local_replicates(client: Any) -> None:
    vary = "stiffness=-50,0,50"
    a = busdyn.sweep(vary, duration=DURATION, replicates=4)
    b = busdyn.sweep(vary, duration=DURATION, replicates=4, client=client, chunk_size=2)
    same(a, b)
    assert {"aw_m_s2_mean", "aw_m_s2_std", "aw_m_s2_ci95_lo", "aw_m_s2_ci95_hi"} <= set(a)
    assert np.all(a["aw_m_s2_ci95_lo"] < a["aw_m_s2_mean"])
    assert np.all(a["aw_m_s2_mean"] < a["aw_m_s2_ci95_hi"])


def test_a_failed_chunk_names_its_cases_and_the_case(client: Any) -> None:
    # A seat 100 m ahead of the CG is a valid axis value that the vehicle check refuses (it
    # must lie within the wheelbase), in the chunk that holds it.
    with pytest.raises(busdyn.SweepChunkError) as e:
        busdyn.sweep("d=abs:0,100", duration=DURATION, client=client, chunk_size=1)
    assert e.value.cases == (1, 2)
    assert "cases 1..1" in str(e.value)
    assert isinstance(e.value.cause, busdyn.SweepCaseError)
    assert "d_m = 100" in str(e.value.cause) and "wheelbase" in str(e.value.cause)


def test_a_killed_worker_does_not_change_the_result(client: Any, local: dict[str, Any]) -> None:
    # Dask re-runs the chunks of a worker that dies (its nanny starts a new one): the sweep
    # completes with the same rows. The kill lands while chunks of 1 case are in flight.
    workers = list(client.scheduler_info()["workers"])
    victim = workers[0]

    def kill_soon() -> None:
        time.sleep(0.3)
        try:
            client.run(os._exit, 1, workers=[victim])
        except Exception:  # noqa: BLE001 - the worker dies under the call, as intended
            pass

    killer = threading.Thread(target=kill_soon)
    killer.start()
    try:
        result = busdyn.sweep(VARY, duration=DURATION, client=client, chunk_size=1)
    finally:
        killer.join()
    same(result, local)
    client.wait_for_workers(2, timeout=60)


def test_parquet_partitions_read_back_as_the_table(
    tmp_path: Path, client: Any, local: dict[str, Any]
) -> None:
    for name, kwargs in [("local", {}), ("dask", {"client": client})]:
        folder = tmp_path / name
        got = busdyn.sweep(VARY, duration=DURATION, chunk_size=8, out=folder, **kwargs)
        assert got == folder
        parts = sorted(folder.glob("part-*.parquet"))
        assert len(parts) == 4  # 30 cases in chunks of 8
        table = pq.read_table(parts).to_pydict()
        same({k: np.asarray(v) for k, v in table.items()}, local)
    with pytest.raises(busdyn.BusdynError, match="already holds part"):
        busdyn.sweep(VARY, duration=DURATION, out=tmp_path / "local")
    with pytest.raises(busdyn.ParameterError, match="chunk_size"):
        busdyn.sweep(VARY, duration=DURATION, chunk_size=4)


def test_replicates_equal_the_cli_and_refuse_a_file_road(cli: Any, tmp_path: Path) -> None:
    csv_path = tmp_path / "rep.csv"
    cli.run(
        "sweep",
        "--vary",
        "stiffness=-50,50",
        "--duration",
        "3",
        "--replicates",
        "3",
        "--threads",
        "2",
        "--out",
        csv_path,
    )
    with csv_path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    py = busdyn.sweep("stiffness=-50,50", duration=DURATION, replicates=3, threads=1)
    assert rows[0] == list(py)
    for j, name in enumerate(rows[0]):
        assert [float(r[j]) for r in rows[1:]] == py[name].tolist(), name
    road = tmp_path / "road.csv"
    cli.run("road", "generate", "--class", "A", "--length", "300", "--out", road)
    bad = cli.run("sweep", "--vary", "stiffness=0", "--road", road, "--replicates", "3", ok=False)
    assert bad.returncode == 2 and "measured" in bad.stderr, bad.stderr
    with pytest.raises(busdyn.ParameterError, match="replicates"):
        busdyn.sweep("stiffness=0", duration=DURATION, replicates=1)
