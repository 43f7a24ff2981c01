"""The public Python API: Params, Road, Simulation, Model and sweep behave as documented."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

import busdyn

IK301 = {
    "a": 3.55, "b": 2.10, "d": 1.6, "m": 15_399.0, "m_fa": 745.6, "m_ra": 1_355.0,
    "m_d": 70.0, "m_s": 30.0, "j_y": 150_000.0, "c_c": 20_000.0, "b_c": 200.0,
    "c_s": 5_000.0, "b_s": 900.0, "c_fa": 350_000.0, "b_fa": 80_000.0, "c_ra": 800_000.0,
    "b_ra": 90_000.0, "c_ft": 2_000_000.0, "b_ft": 300.0, "c_rt": 4_000_000.0, "b_rt": 600.0,
}  # fmt: skip


# ---------------------------------------------------------------------------------- Params


def test_params_default_is_ik301_table1() -> None:
    p = busdyn.Params()
    assert p.to_dict() == IK301
    assert p == busdyn.Params.ik301() == busdyn.Params.preset("IK-301")
    assert busdyn.Params.names() == list(IK301)
    assert p.wheelbase == pytest.approx(5.65)
    assert busdyn.Params.units()["c_fa"] == "N/m"
    assert "front axle" in busdyn.Params.descriptions()["c_fa"]
    assert busdyn.Params.presets() == ["ik301"]


def test_params_attribute_and_item_access() -> None:
    p = busdyn.Params()
    assert p.c_fa == 350_000.0 and p["b_ra"] == 90_000.0
    p.c_fa = 420_000.0
    p["b_ra"] = 60_000
    assert p.c_fa == 420_000.0 and p.b_ra == 60_000.0
    assert "c_fa" in p and "x" not in p and 5 not in p
    assert len(p) == 21 and list(p) == list(IK301) and p.keys() == list(IK301)
    assert dict(p) == p.to_dict()
    assert "c_fa" in dir(p)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = p.nope  # type: ignore[attr-defined]
    with pytest.raises(KeyError):
        _ = p["nope"]


def test_params_rejected_change_leaves_them_unchanged() -> None:
    p = busdyn.Params()
    with pytest.raises(busdyn.BusdynError, match="positive"):
        p.m = -1.0
    with pytest.raises(busdyn.BusdynError, match="finite"):
        p.c_fa = float("nan")
    with pytest.raises(busdyn.BusdynError, match="within the wheelbase"):
        p.d = 10.0
    with pytest.raises(busdyn.BusdynError, match="a number"):
        p.c_fa = "stiff"  # type: ignore[assignment]
    with pytest.raises(AttributeError, match="one of a, b, d"):
        p.cfa = 1.0  # type: ignore[attr-defined]
    assert p == busdyn.Params()


def test_params_constructor_replace_and_copies() -> None:
    p = busdyn.Params(c_fa=400_000.0, b_fa=60_000.0)
    assert p.c_fa == 400_000.0 and p.b_fa == 60_000.0 and p.m == IK301["m"]
    q = p.replace(m=14_000.0)
    assert q.m == 14_000.0 and p.m == IK301["m"]
    for c in (p.copy(), copy.copy(p), copy.deepcopy(p)):
        assert c == p and c is not p
        c.c_fa = 1.0
        assert p.c_fa == 400_000.0
    with pytest.raises(busdyn.BusdynError, match="parameter name"):
        busdyn.Params(bogus=1.0)
    assert "c_fa=400000.0" in repr(p)


def test_params_dict_round_trip_and_rules() -> None:
    p = busdyn.Params(c_ra=700_000.0)
    assert busdyn.Params.from_dict(p.to_dict()) == p
    assert busdyn.Params.from_dict({"preset": "ik301", "c_ra": 700_000.0}) == p
    with pytest.raises(busdyn.BusdynError, match="missing"):
        busdyn.Params.from_dict({"c_ra": 700_000.0})
    with pytest.raises(busdyn.BusdynError, match="invalid parameter name = cra: one of a, b"):
        busdyn.Params.from_dict({"preset": "ik301", "cra": 1.0})
    with pytest.raises(busdyn.BusdynError, match="preset"):
        busdyn.Params.from_dict({"preset": "bus9000"})
    with pytest.raises(busdyn.BusdynError, match="positive"):
        busdyn.Params.from_dict({"preset": "ik301", "m_d": 0.0})


def test_params_files(tmp_path: Path) -> None:
    p = busdyn.Params(c_fa=380_000.0)
    f = tmp_path / "bus.toml"
    f.write_text(p.to_toml())
    assert busdyn.Params.from_toml(f) == p
    assert busdyn.Params.from_file(f) == p
    assert busdyn.Params.from_toml(str(f)) == p
    j = tmp_path / "bus.json"
    j.write_text('{"preset": "ik301", "c_fa": 380000.0}')
    assert busdyn.Params.from_file(j) == p
    bad = tmp_path / "bad.toml"
    bad.write_text('preset = "ik301"\nc_fa = 1.0\nc_fx = 2.0\n')
    with pytest.raises(busdyn.BusdynError, match="bad.toml:3"):
        busdyn.Params.from_toml(bad)
    with pytest.raises(busdyn.BusdynError, match="cannot read"):
        busdyn.Params.from_toml(tmp_path / "missing.toml")


# ------------------------------------------------------------------------------------ Road


def test_default_road() -> None:
    r = busdyn.Road.default()
    assert r.source == "default road"
    assert r.description == busdyn.DEFAULT_ROAD_LABEL
    assert "synthetic stand-in" in busdyn.DEFAULT_ROAD_LABEL
    assert r.synthetic and not r.two_track
    assert r.distance.shape == r.elevation.shape == (len(r),)
    assert r.distance[0] == 0.0 and r.elevation[0] == 0.0
    assert r.spacing == pytest.approx(0.05) and r.length == pytest.approx(250.0)
    # A 4 cm cosine bump sits at 80 m (on top of the class-A roughness).
    assert r.elevation_at(80.0) - r.elevation_at(70.0) > 0.02


def test_road_from_arrays_converts_and_averages_tracks() -> None:
    x = np.linspace(0.0, 100.0, 201)
    left, right = np.sin(x / 5) * 1e-3, np.cos(x / 7) * 1e-3
    r = busdyn.Road.from_arrays(x, left, right, source="two")
    assert r.two_track and not r.synthetic and r.source == "two"
    assert r.left is not None and r.right is not None
    assert np.array_equal(r.left, left) and np.array_equal(r.right, right)
    np.testing.assert_array_equal(r.elevation, 0.5 * (left + right))
    single = busdyn.Road.from_arrays(list(range(5)), [0, 1, 0, 1, 0])
    assert single.left is None and single.right is None
    assert single.elevation.dtype == np.float64
    assert single.elevation_at(0.5) == 0.5
    assert single.span == (0.0, 4.0)
    # Arrays returned are copies: changing them does not change the road.
    e = single.elevation
    e[:] = 9.0
    assert single.elevation[1] == 1.0


def test_iso8608_is_deterministic_and_scales_with_class() -> None:
    a1 = busdyn.Road.iso8608("A", seed=5)
    assert a1 == busdyn.Road.iso8608("A", seed=5)
    assert a1 != busdyn.Road.iso8608("A", seed=6)
    c = busdyn.Road.iso8608("C", seed=5)
    # Same phases, Gd(n0) 16x larger: elevations 4x larger.
    np.testing.assert_allclose(c.elevation, 4.0 * a1.elevation, rtol=1e-12, atol=1e-15)
    g = busdyn.Road.iso8608(gd_n0=256e-6, seed=5)
    np.testing.assert_array_equal(g.elevation, c.elevation)
    short = busdyn.Road.iso8608(length=100.0, spacing=0.1)
    assert len(short) == 1001 and short.synthetic
    assert busdyn.Road.iso8608() == busdyn.Road.iso8608("A")


def test_bump_and_bandpass() -> None:
    flat = busdyn.Road.from_arrays(np.arange(0.0, 200.0, 0.05), np.zeros(4000))
    bumped = flat.with_bump(0.04, 8.0, 80.0)
    assert bumped.elevation_at(80.0) == pytest.approx(0.04)
    assert bumped.elevation_at(76.0) == pytest.approx(0.0, abs=1e-15)
    assert flat.with_bump(-0.02, 2.0, 50.0).elevation_at(50.0) == pytest.approx(-0.02)
    filtered = bumped.bandpass(0.74, 44.44)
    assert len(filtered) == len(bumped)
    assert abs(filtered.elevation.mean()) < abs(bumped.elevation.mean())
    # Synthetic roads keep a recipe for sweeps through one bump and one band-pass.
    iso = busdyn.Road.iso8608("B")
    assert iso.with_bump(0.03).synthetic and iso.with_bump(0.03).bandpass().synthetic
    assert not iso.bandpass().with_bump(0.03).synthetic
    assert not busdyn.Road.default().with_bump(0.01, 2.0, 150.0).synthetic


def test_road_csv_round_trip(tmp_path: Path) -> None:
    r = busdyn.Road.iso8608("B", seed=2, length=50.0)
    path = tmp_path / "r.csv"
    r.to_csv(path, comment="made by a test\nsecond line")
    text = path.read_text()
    assert text.startswith("# made by a test\n# second line\ndistance_m,elevation_m\n")
    back = busdyn.Road.from_csv(path)
    assert back.source == str(path)
    np.testing.assert_array_equal(back.distance, r.distance)
    np.testing.assert_allclose(back.elevation, r.elevation, atol=1e-12)
    assert busdyn.Road.from_csv_string(r.to_csv_string()).elevation.shape == r.elevation.shape


# ------------------------------------------------------------------------------ Simulation


def test_simulate_defaults_are_the_papers_nominal_run() -> None:
    run = busdyn.simulate()
    assert (run.speed_kmh, run.duration, run.dt, run.fs) == (80.0, 7.0, 0.001, 1000.0)
    assert (run.solver, run.initial) == ("exact", "equilibrium")
    assert run.params == busdyn.Params.ik301()
    assert run.road_description == busdyn.DEFAULT_ROAD_LABEL
    assert run.n_samples == 7001
    np.testing.assert_allclose(run.t, np.arange(7001) * 1e-3, rtol=1e-15)
    # At rest in static equilibrium on the road under the wheels at t = 0 (K q = F_k u(0),
    # solved here with numpy), moving with the run's mean grade: a rigid heave at the rate of
    # the least-squares lines through the two wheels' road inputs (numpy's polyfit).
    model = busdyn.Model()
    q0 = np.linalg.solve(model.stiffness, model.input_stiffness @ run.road[0])
    np.testing.assert_allclose(run.state[0, :6], q0, rtol=1e-12, atol=1e-15)
    rate = np.mean([np.polyfit(run.t, run.road[:, j], 1)[0] for j in (0, 1)])
    heave = [rate, rate, rate, 0.0, rate, rate]
    np.testing.assert_allclose(run.state[0, 6:], heave, rtol=1e-9, atol=1e-15)
    assert run.road[0][1] == 0.0  # elevations referred to the road under the rear wheel
    assert run.static_loads == busdyn.Model().static_loads
    stats = run.solver_stats
    assert stats["accepted_steps"] == 7000 and stats["rejected_steps"] == 0
    assert "7001 samples" in repr(run)


def test_simulation_is_a_mapping_of_columns() -> None:
    run = busdyn.simulate(duration=2.0)
    assert isinstance(run, Mapping)
    cols = run.columns
    assert cols[:3] == ["t_s", "road_front_m", "road_rear_m"]
    assert "acc_driver_m_s2" in cols and cols[-1] == "contact_force_driver_seat_n"
    assert len(cols) == len(set(cols)) == len(run) == 32
    assert list(run) == cols == run.keys()
    assert "acc_driver_m_s2" in run and "nope" not in run and 1.5 not in run
    d = run.to_dict()
    assert list(d) == cols
    for name, values in run.items():
        assert values.dtype == np.float64 and values.shape == (run.n_samples,)
        assert np.array_equal(values, d[name])
    assert np.array_equal(run["t_s"], run.t)
    assert np.array_equal(run["acc_driver_m_s2"], run.acceleration[:, 0])
    assert np.array_equal(run["tyre_load_rear_n"], run.tyre_load[:, 1])
    assert np.array_equal(run["road_front_m"], run.road[:, 0])
    with pytest.raises(KeyError, match="acc_driver_m_s2"):
        _ = run["acc_drvier"]
    # Returned arrays are fresh copies.
    a = run["t_s"]
    a[:] = -1.0
    assert run["t_s"][1] == 0.001
    assert [len(v) for v in run.values()] == [run.n_samples] * 32


def test_simulate_accepts_params_dict_and_model_too() -> None:
    run = busdyn.simulate({"c_fa": 500_000.0}, duration=1.0)
    assert run.params.c_fa == 500_000.0
    assert busdyn.Model({"c_fa": 500_000.0}).params == run.params
    assert run.model.params == run.params
    np.testing.assert_array_equal(run.model.A, busdyn.Model(run.params).A)
    with pytest.raises(TypeError, match="params must be"):
        busdyn.simulate(params=[1, 2, 3])  # type: ignore[arg-type]
    assert busdyn.Model.dof_names() == [
        "driver", "seat", "body", "pitch", "front_axle", "rear_axle",
    ]  # fmt: skip


def test_stiffer_suspension_is_less_comfortable() -> None:
    soft = busdyn.simulate(busdyn.Params(c_fa=175_000.0, c_ra=400_000.0)).metrics()
    stiff = busdyn.simulate(busdyn.Params(c_fa=525_000.0, c_ra=1_200_000.0)).metrics()
    assert stiff["comfort"]["aw"] > soft["comfort"]["aw"]
    assert stiff["front_axle_load"]["dlc"] > soft["front_axle_load"]["dlc"]


def test_metrics_and_warnings_of_a_run() -> None:
    run = busdyn.simulate()
    m = run.metrics()
    assert list(m) == [
        "comfort", "skipped", "driver_acceleration", "front_axle_acceleration",
        "rear_axle_acceleration",
        "front_axle_load", "rear_axle_load", "spatial_damage_95", "seat_contact_min_n",
        "seat_contact_loss_fraction", "dissipation", "events", "road",
    ]  # fmt: skip
    assert m == run.metrics()  # cached, same values
    assert m["comfort"]["weighting"] == "Wk" and m["comfort"]["n_samples"] == 7001
    assert m["front_axle_load"]["static_load_n"] == run.static_loads[0]
    assert m["driver_acceleration"] == busdyn.signal_stats(run.acc_driver)
    assert isinstance(run.warnings(), list)
    # A rough road at speed lifts the front tyre: the run says so.
    rough = busdyn.simulate(road=busdyn.Road.iso8608("F", seed=3), speed_kmh=100.0, duration=5.0)
    assert rough.metrics()["front_axle_load"]["zero_load_fraction"] > 0.0
    assert any("tyre load reaches zero" in w for w in rough.warnings())


# ----------------------------------------------------------------------------------- Sweep


def test_sweep_returns_equal_length_columns_for_pandas() -> None:
    table = busdyn.sweep("stiffness=-50,0,50", duration=2.0, threads=2)
    assert isinstance(table, dict)
    n = len(table["case"])
    assert n == 3
    for name, col in table.items():
        assert isinstance(col, np.ndarray) and col.shape == (n,), name
    assert table["comfort"].dtype.kind == "U"
    assert list(table["stiffness_pct"]) == [-50.0, 0.0, 50.0]
    np.testing.assert_allclose(table["c_fa_n_m"], [175_000.0, 350_000.0, 525_000.0])
    assert np.all(np.diff(table["aw_m_s2"]) > 0)
    nominal = busdyn.simulate(duration=2.0).metrics()
    assert table["aw_m_s2"][1] == nominal["comfort"]["aw"]
    assert table["dlc_rear"][1] == nominal["rear_axle_load"]["dlc"]


def test_sweep_is_deterministic_in_the_thread_count() -> None:
    vary = {"damping": [-50, 50], "seed": [1, 2, 3]}
    one = busdyn.sweep(vary, duration=2.0, threads=1)
    two = busdyn.sweep(vary, duration=2.0, threads=2)
    assert list(one) == list(two)
    for name in one:
        assert np.array_equal(one[name], two[name]), name
    assert list(one["seed"]) == [1.0, 2.0, 3.0, 1.0, 2.0, 3.0]


def test_sweep_over_class_and_speed_of_a_synthetic_road() -> None:
    road = busdyn.Road.iso8608("A", seed=9, length=200.0)
    table = busdyn.sweep(["class=A,C", "speed_kmh=40,70"], road=road, duration=2.0, threads=2)
    assert list(table["class"]) == ["A", "A", "C", "C"]
    assert list(table["speed_kmh"]) == [40.0, 70.0, 40.0, 70.0]
    aw = table["aw_m_s2"]
    assert aw[2] > aw[0] and aw[3] > aw[1]
    # The class-A, 40 km/h case is the plain run on that road.
    run = busdyn.simulate(road=road, speed_kmh=40.0, duration=2.0)
    assert aw[0] == run.metrics()["comfort"]["aw"]


def test_paper_study_grid() -> None:
    table = busdyn.sweep(steps=3, duration=1.5, threads=2)
    assert list(table["stiffness_pct"]) == [-50.0] * 3 + [0.0] * 3 + [50.0] * 3
    assert list(table["damping_pct"]) == [-50.0, 0.0, 50.0] * 3
    assert "spatial_damage95" in table and "comfort" in table
    assert busdyn.sweep_axis_names()[:2] == ["stiffness", "damping"]


def test_the_views_of_the_integration_are_the_columns_of_the_full_outputs() -> None:
    # simulate() only integrates; .t, .state, .displacement, .velocity and .road come from the
    # integration and the columns from the outputs built on first use: the same numbers, for
    # the linear model (exact) and a nonlinear one (dopri5).
    for run in (
        busdyn.simulate(duration=2.0),
        busdyn.simulate(duration=2.0, nonlinear={"tyre_lift_off": True}),
    ):
        t, x, u = run.t, run.state, run.road
        assert x.shape == (run.n_samples, 12) and u.shape == (run.n_samples, 2)
        dofs = ("driver_m", "seat_m", "body_m", "pitch_rad", "front_axle_m", "rear_axle_m")
        names = [f"disp_{d}" for d in dofs] + [f"vel_{d}_s" for d in dofs]
        assert np.array_equal(run["t_s"], t)
        for j, name in enumerate(names):
            assert np.array_equal(run[name], x[:, j]), name
        assert np.array_equal(run.displacement, x[:, :6]) and np.array_equal(run.velocity, x[:, 6:])
        assert np.array_equal(run["road_front_m"], u[:, 0])
        assert np.array_equal(run["road_rear_m"], u[:, 1])
