"""Issue 27: Ctrl-C stops every long call, and no call writes over a file its inputs came from.

The Ctrl-C tests run the call in a child interpreter and send it SIGINT with ``os.kill``, so
the test process's own signal handling stays out of it; they wait generously (a minute) and
check what happened, not how fast.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import busdyn

CHILD = """
import sys, busdyn
{setup}
print("ready", flush=True)
try:
    {call}
    print("finished", flush=True)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
# The engine works again after the interrupt.
print("after", busdyn.simulate(duration=1.0).metrics()["comfort"]["aw"] > 0, flush=True)
"""


def interrupted_child(call: str, setup: str = "") -> str:
    """Run ``call`` in a child interpreter, SIGINT it half a second in, return its output."""
    code = CHILD.format(setup=setup, call=call)
    child = subprocess.Popen(
        [sys.executable, "-c", code],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    os.kill(child.pid, signal.SIGINT)
    try:
        out, err = child.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        out, err = child.communicate()
        pytest.fail(f"{call}: still running a minute after SIGINT: {err}")
    assert child.returncode == 0, err
    return out


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
@pytest.mark.parametrize(
    "setup, call",
    [
        # 7 000 intervals of 10^6 rk4 steps: hours without the check.
        ("", "busdyn.simulate(solver='rk4', substeps=10**6)"),
        # A long dopri5 run on a long generated road.
        (
            "road = busdyn.Road.iso8608('A', length=50000.0)",
            "busdyn.simulate(road=road, duration=2000.0, solver='dopri5', rtol=1e-10, "
            "atol=1e-12)",
        ),
        # The simulation inside validate (7 * 10^8 rk4 steps).
        (
            "run = busdyn.simulate()\n"
            "rec = {'quantity': 'driver', 'values': run['acc_driver_m_s2'], 'fs': run.fs}",
            "busdyn.validate([rec], solver='rk4', substeps=10**5)",
        ),
    ],
)
def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(setup: str, call: str) -> None:
    out = interrupted_child(call, setup)
    assert "KeyboardInterrupt" in out, out
    assert "finished" not in out, out
    assert "after True" in out, out


def test_a_call_never_writes_over_the_file_its_road_came_from(tmp_path: Path) -> None:
    road_csv = tmp_path / "ok.csv"
    busdyn.Road.iso8608("A", length=300.0).to_csv(str(road_csv))
    before = road_csv.read_bytes()
    road = busdyn.Road.from_file(str(road_csv))
    # The example, and the roads made from it, through every call that writes.
    for r in [road, road.bandpass(), road.with_bump(0.01, 2.0, 50.0)]:
        with pytest.raises(busdyn.BusdynError, match="inputs"):
            busdyn.report(str(road_csv), road=r, steps=2)
        with pytest.raises(busdyn.BusdynError, match="inputs"):
            r.to_csv(str(road_csv))
        with pytest.raises(busdyn.BusdynError, match="inputs"):
            r.to_erd(str(road_csv), "t")
        assert road_csv.read_bytes() == before
    # Through a symbolic link too.
    link = tmp_path / "link.csv"
    link.symlink_to(road_csv)
    with pytest.raises(busdyn.BusdynError, match="inputs"):
        road.to_csv(str(link))
    assert road_csv.read_bytes() == before
    # Other files are written as before; a road made in memory writes anywhere.
    other = tmp_path / "other.csv"
    road.to_csv(str(other))
    assert busdyn.Road.from_file(str(other)).length == road.length
    busdyn.Road.iso8608("B", length=300.0).to_csv(str(other))
    assert other.read_bytes() != before


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_a_write_protected_file_is_not_replaced(tmp_path: Path) -> None:
    ro = tmp_path / "ro.csv"
    ro.write_text("keep me\n")
    ro.chmod(0o444)
    # Checked on the mode bits, so also when the tests run as root.
    with pytest.raises(busdyn.BusdynError, match="write-protected"):
        busdyn.Road.iso8608("A", length=300.0).to_csv(str(ro))
    assert ro.read_text() == "keep me\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ro.csv"]


MEMORY_CHILD = """
import resource, busdyn, numpy as np
resource.setrlimit(resource.RLIMIT_AS, (4_000_000 * 1024, resource.RLIM_INFINITY))
{setup}
try:
    {call}
    print("finished", flush=True)
except busdyn.BusdynError as e:
    print("BusdynError", e, flush=True)
"""


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS and /proc are Linux's")
@pytest.mark.parametrize(
    "setup, call",
    [
        ("", "busdyn.Road.iso8608('A', length=4999999.0)"),
        ("x = np.zeros(10**8)", "busdyn.comfort(x, 1000)"),
        ("", "busdyn.recommend(steps=1000)"),
        ("", "busdyn.simulate(duration=10000.0, dt=0.0005)"),
    ],
)
def test_a_request_beyond_the_address_space_limit_raises(setup: str, call: str) -> None:
    # Under a 4 GB address-space limit (ulimit -v 4000000) these used to kill the interpreter.
    code = MEMORY_CHILD.format(setup=setup, call=call)
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("BusdynError"), proc.stdout + proc.stderr
    assert "needed" in proc.stdout, proc.stdout
