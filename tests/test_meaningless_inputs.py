"""Inputs that would change nothing or be read wrongly are refused by name (issue 27): sweep
axes the model does not read, profiles with gaps, bools as numbers and numpy masked arrays."""

from __future__ import annotations

import numpy as np
import pytest

import busdyn


def test_sweep_axes_the_model_does_not_read_are_refused() -> None:
    with pytest.raises(busdyn.BusdynError, match="front_blowoff_ratio changes nothing"):
        busdyn.sweep("blowoff_ratio=0.2,0.5,5", duration=1.0, threads=1)
    with pytest.raises(busdyn.BusdynError, match="leaves front_rebound_ratio unset"):
        busdyn.sweep("rebound_ratio=pct:-50,50", duration=1.0, threads=1)
    nl = {
        "front": {"blowoff_velocity_m_s": 0.3},
        "rear": {"blowoff_velocity_m_s": 0.3},
    }
    with pytest.raises(busdyn.BusdynError, match=r"value = 5.*\[0, 1\]"):
        busdyn.sweep("blowoff_ratio=0.2,0.5,5", duration=1.0, threads=1, nonlinear=nl)


def test_a_gap_in_arrays_is_refused_naming_the_point() -> None:
    x = np.concatenate([np.arange(0, 1000) * 0.05, 149.95 + np.arange(0, 200) * 0.05])
    with pytest.raises(
        busdyn.BusdynError, match=r"point 1000.*a gap of 100 m.*median spacing 0.05 m"
    ):
        busdyn.Road.from_arrays(x, np.zeros_like(x))


@pytest.mark.parametrize("flag", [True, False])
def test_a_bool_is_no_parameter_value(flag: bool) -> None:
    with pytest.raises(busdyn.BusdynError, match="parameter c_fa.*not a bool"):
        busdyn.Params(c_fa=flag)
    p = busdyn.Params()
    with pytest.raises(busdyn.BusdynError, match="parameter b_s.*not a bool"):
        p.b_s = flag
    with pytest.raises(busdyn.BusdynError, match="not a bool"):
        p["m"] = flag
    assert p == busdyn.Params()
    # numpy's bool scalar is no number either; its ints and floats are.
    with pytest.raises(busdyn.BusdynError, match="not a bool"):
        busdyn.Params(c_fa=np.bool_(flag))  # type: ignore[arg-type]
    assert busdyn.Params(c_fa=np.float64(4e5)).c_fa == 4e5
    assert busdyn.Params(c_fa=np.int64(400000)).c_fa == 4e5  # type: ignore[arg-type]


def test_masked_arrays_are_refused_not_read_unmasked() -> None:
    x = np.arange(0.0, 50.0, 0.05)
    z = np.ma.masked_array(np.zeros_like(x), mask=x > 25.0)
    with pytest.raises(busdyn.BusdynError, match="masked array: .*fill or compress"):
        busdyn.Road.from_arrays(x, z)
    sig = np.ma.masked_array(np.sin(np.arange(2000) * 0.01), mask=False)
    with pytest.raises(busdyn.BusdynError, match="signal.*masked array"):
        busdyn.comfort(sig, fs=1000.0)
    # Filled, the same data are read.
    assert busdyn.Road.from_arrays(x, z.filled(0.0)).length == pytest.approx(x[-1])
