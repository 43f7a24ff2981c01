#!/usr/bin/env python3
"""Time busdyn against SciPy on the same work: the nominal run (IK-301, default road, 80 km/h,
7 s, 1 kHz output), same model matrices, same piecewise-linear road input, same output grid.

Peers (docs/solvers.md, "Choosing a solver"): ``scipy.signal.lsim`` (exact first-order hold, a
Python loop per step) and ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6, ``max_step = dt``).
Prints the wall times, busdyn's speed-up over each and the largest state difference, so the
comparison checks accuracy as well as speed.

Run inside the test environment (``bash scripts/test_python.sh`` builds it):
    .venv/bin/python benches/peer_compare.py
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.signal import lsim

import busdyn

STATE_COLUMNS = [
    f"{kind}_{name}_{unit}"
    for kind, units in (("disp", ("m", "rad")), ("vel", ("m_s", "rad_s")))
    for name, unit in zip(
        ["driver", "seat", "body", "pitch", "front_axle", "rear_axle"],
        [units[0], units[0], units[0], units[1], units[0], units[0]],
    )
]


def best_of(fn: Callable[[], object], repeat: int) -> tuple[float, object]:
    """Smallest wall time of `repeat` calls, in seconds, and the last result."""
    best = float("inf")
    out: object = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    run = busdyn.simulate()
    t = np.asarray(run["t_s"])
    u = np.column_stack([run["road_front_m"], run["road_rear_m"]])
    x_busdyn = np.column_stack([run[c] for c in STATE_COLUMNS])
    model = busdyn.Model()
    a, b0, b1 = model.A, model.B0, model.B1
    dt = float(t[1] - t[0])

    # busdyn.simulate is lazy: the call samples the road and integrates; the state array comes
    # straight from the integration, the 32 output columns only when one is read.
    t_busdyn, _ = best_of(lambda: busdyn.simulate().state, 50)
    t_busdyn_call, _ = best_of(lambda: busdyn.simulate(), 50)
    t_busdyn_all, _ = best_of(lambda: busdyn.simulate().to_dict(), 50)
    t_busdyn_dp, _ = best_of(lambda: busdyn.simulate(solver="dopri5").state, 20)

    # lsim on the shifted state x~ = x - B1 u (removes the road-rate input), then back.
    b_shift = b0 + a @ b1
    c = np.eye(12)
    d = np.zeros((12, 2))

    def run_lsim() -> np.ndarray:
        # busdyn starts from x = 0, i.e. x~(0) = -B1 u(0).
        _, _, xs = lsim((a, b_shift, c, d), u, t, X0=-b1 @ u[0], interp=True)
        return xs + u @ b1.T

    t_lsim, x_lsim = best_of(run_lsim, 10)

    # solve_ivp RK45 on the original system with the same piecewise-linear input.
    rates = np.vstack([np.diff(u, axis=0) / dt, (u[-1] - u[-2]) / dt])

    def rhs(tt: float, x: np.ndarray) -> np.ndarray:
        k = min(int(tt / dt), len(t) - 2)
        frac = tt - k * dt
        uk = u[k] + rates[k] * frac
        return a @ x + b0 @ uk + b1 @ rates[k]

    def run_ivp() -> np.ndarray:
        sol = solve_ivp(
            rhs,
            (0.0, t[-1]),
            np.zeros(12),
            method="RK45",
            t_eval=t,
            rtol=1e-6,
            atol=1e-9,
            max_step=dt,
        )
        return sol.y.T

    t_ivp, x_ivp = best_of(run_ivp, 1)

    scale = float(np.max(np.abs(x_busdyn)))
    err_lsim = float(np.max(np.abs(np.asarray(x_lsim) - x_busdyn)))
    err_ivp = float(np.max(np.abs(np.asarray(x_ivp) - x_busdyn)))
    print(
        f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()} "
        f"numpy {np.__version__} scipy {scipy.__version__} busdyn {busdyn.__version__}"
    )
    print(f"work: nominal run, {len(t)} samples, 12 states, 2 inputs (max |x| {scale:.3e})")
    print(f"{'method':<34} {'time':>12} {'time / busdyn':>16} {'max |dx| vs busdyn':>20}")
    print(f"{'busdyn.simulate().state (exact)':<34} {t_busdyn * 1e3:>9.3f} ms {'1x':>16} {'-':>20}")
    print(
        f"{'busdyn.simulate() (exact, lazy)':<34} {t_busdyn_call * 1e3:>9.3f} ms {t_busdyn_call / t_busdyn:>15.2f}x {'-':>20}"
    )
    print(
        f"{'busdyn.simulate().to_dict() (32 col)':<34} {t_busdyn_all * 1e3:>9.3f} ms {t_busdyn_all / t_busdyn:>15.2f}x {'-':>20}"
    )
    print(
        f"{'busdyn.simulate(dopri5).state':<34} {t_busdyn_dp * 1e3:>9.3f} ms {t_busdyn_dp / t_busdyn:>15.1f}x {'-':>20}"
    )
    print(
        f"{'scipy.signal.lsim (FOH)':<34} {t_lsim * 1e3:>9.3f} ms {t_lsim / t_busdyn:>15.0f}x {err_lsim:>20.2e}"
    )
    print(
        f"{'scipy solve_ivp RK45 rtol 1e-6':<34} {t_ivp * 1e3:>9.1f} ms {t_ivp / t_busdyn:>15.0f}x {err_ivp:>20.2e}"
    )
    print(f"lsim / busdyn.simulate().to_dict(): {t_lsim / t_busdyn_all:.0f}x")
    print("targets: >= 120x lsim (simulate, lazy), >= 1000x solve_ivp")


if __name__ == "__main__":
    main()
