"""Independent checks of the exported model and of the exact solver against SciPy.

The model is dx/dt = A x + B0 u + B1 du/dt with u = road under the front/rear wheel, linear
between the samples. ``lsim`` cannot take du/dt, so the state is shifted, x~ = x - B1 u, which
gives dx~/dt = A x~ + (B0 + A B1) u; lsim (first-order hold) runs on (A, B0 + A B1, I, 0) and
x = x~ + B1 u.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

import busdyn

# IK-301 reference values (docs/model.md, "Natural frequencies and eigenvalues"), computed from
# the paper's equations (1)-(6) independently of busdyn.
NATURAL_HZ = [1.008, 1.080, 1.287, 5.218, 8.946, 9.490]
EIGENVALUES = [
    -86.72,
    -18.45,
    -34.44 + 43.81j,
    -34.44 - 43.81j,
    -15.64 + 25.42j,
    -15.64 - 25.42j,
    -7.309 + 6.363j,
    -7.309 - 6.363j,
    -4.056 + 5.943j,
    -4.056 - 5.943j,
    -3.255 + 7.565j,
    -3.255 - 7.565j,
]


def lsim_state(model: busdyn.Model, run: busdyn.Simulation) -> np.ndarray:
    """The physical state history by scipy.signal.lsim on the shifted system."""
    a, b0, b1 = model.A, model.B0, model.B1
    u = run.road
    x0 = run.state[0]
    sys = (a, b0 + a @ b1, np.eye(12), np.zeros((12, 2)))
    _, _, xs = signal.lsim(sys, U=u, T=run.t, X0=x0 - b1 @ u[0], interp=True)
    x: np.ndarray = xs + u @ b1.T
    return x


def max_relative_error(x: np.ndarray, ref: np.ndarray) -> float:
    """Largest error of each state, relative to that state's peak magnitude."""
    scale = np.max(np.abs(ref), axis=0)
    return float(np.max(np.max(np.abs(x - ref), axis=0) / scale))


@pytest.mark.parametrize(
    "kwargs",
    [
        {},  # the paper's nominal run on the default road
        {
            "road": busdyn.Road.iso8608("C", seed=11, length=180.0),
            "speed_kmh": 50.0,
            "duration": 9.0,
            "dt": 0.0025,
            "initial": "equilibrium",
        },
    ],
    ids=["nominal", "class-C-equilibrium"],
)
def test_exact_solver_matches_lsim(kwargs: dict[str, object]) -> None:
    params = busdyn.Params(c_ra=650_000.0) if kwargs else busdyn.Params()
    run = busdyn.simulate(params, **kwargs)  # type: ignore[arg-type]
    ref = lsim_state(busdyn.Model(params), run)
    err = max_relative_error(run.state, ref)
    print(f"exact vs lsim, max relative state error: {err:.3e}")
    assert err < 1e-9
    # The displacement and velocity columns are the same numbers as .state.
    assert np.array_equal(run.state[:, :6], run.displacement)
    assert np.array_equal(run.state[:, 6:], run.velocity)


def test_rk4_and_dopri5_approach_lsim() -> None:
    ref = lsim_state(busdyn.Model(), busdyn.simulate())
    rk4 = busdyn.simulate(solver="rk4", substeps=4)
    dp = busdyn.simulate(solver="dopri5", rtol=1e-10, atol=1e-12)
    assert max_relative_error(rk4.state, ref) < 1e-6
    assert max_relative_error(dp.state, ref) < 1e-6


def test_output_columns_follow_from_the_state() -> None:
    run = busdyn.simulate()
    model = run.model
    p = run.params
    x, u = run.state, run.road
    du = np.c_[run["road_rate_front_m_s"], run["road_rate_rear_m_s"]]
    # Accelerations: the second half of dx/dt = A x + B0 u + B1 du/dt.
    xdot = x @ model.A.T + u @ model.B0.T + du @ model.B1.T
    np.testing.assert_allclose(run.acceleration, xdot[:, 6:], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(run["acc_driver_m_s2"], run.acc_driver, rtol=0, atol=0)
    # The road rate is the slope of the piecewise-linear input ahead of each sample.
    np.testing.assert_allclose(du[:-1], np.diff(u, axis=0) / run.dt, rtol=1e-12, atol=1e-12)
    # Tyre loads Z = Z_st + c_t (zeta - z_axle) + b_t (dzeta/dt - dz_axle/dt).
    zst = np.array(run.static_loads)
    ct, bt = np.array([p.c_ft, p.c_rt]), np.array([p.b_ft, p.b_rt])
    axle, axle_v = x[:, [4, 5]], x[:, [10, 11]]
    z = zst + ct * (u - axle) + bt * (du - axle_v)
    np.testing.assert_allclose(run.tyre_load, z, rtol=1e-12)
    # Driver-seat contact force m_d (g + acc_driver).
    np.testing.assert_allclose(
        run["contact_force_driver_seat_n"], p.m_d * (9.81 + run.acc_driver), rtol=1e-12
    )


def test_model_matrices_and_reference_values() -> None:
    m = busdyn.Model()
    assert m.A.shape == (12, 12) and m.B0.shape == (12, 2) and m.B1.shape == (12, 2)
    k, c, mass = m.stiffness, m.damping, m.mass
    assert np.array_equal(k, k.T) and np.array_equal(c, c.T)
    assert np.array_equal(mass, np.diag(np.diag(mass)))
    # A = [[0, I], [-M^-1 K, -M^-1 C]] and B0, B1 carry M^-1 F_k, M^-1 F_c.
    minv = np.linalg.inv(mass)
    np.testing.assert_allclose(m.A[:6, 6:], np.eye(6))
    np.testing.assert_allclose(m.A[6:, :6], -minv @ k, rtol=1e-14)
    np.testing.assert_allclose(m.A[6:, 6:], -minv @ c, rtol=1e-14)
    np.testing.assert_allclose(m.B0[6:], minv @ m.input_stiffness, rtol=1e-14)
    np.testing.assert_allclose(m.B1[6:], minv @ m.input_damping, rtol=1e-14)
    np.testing.assert_allclose(m.natural_frequencies_hz(), NATURAL_HZ, rtol=6e-4)
    # Undamped frequencies also from scipy's generalised symmetric eigensolver.
    from scipy.linalg import eigh

    w2 = eigh(k, mass, eigvals_only=True)
    np.testing.assert_allclose(np.sqrt(w2) / (2 * np.pi), m.natural_frequencies_hz(), rtol=1e-10)
    ev = np.linalg.eigvals(m.A)
    key = np.lexsort((ev.imag, ev.real))
    np.testing.assert_allclose(ev[key], m.eigenvalues(), rtol=1e-9)
    ref = np.array(EIGENVALUES)
    ref = ref[np.lexsort((ref.imag, ref.real))]
    np.testing.assert_allclose(m.eigenvalues(), ref, rtol=2e-3)
    front, rear = m.static_loads
    assert front == pytest.approx(64_104.5, abs=0.05)
    assert rear == pytest.approx(108_547.6, abs=0.05)


def test_equilibrium_initial_state_is_static_deflection() -> None:
    run = busdyn.simulate(initial="equilibrium", road=busdyn.Road.iso8608("B", seed=4))
    u0 = run.road[0]
    q = run.model.static_deflection(u0[0], u0[1])
    np.testing.assert_allclose(run.state[0, :6], q, rtol=0, atol=0)
    np.testing.assert_allclose(run.model.stiffness @ q, run.model.input_stiffness @ u0, atol=1e-6)
