"""The frequency domain and the design recommendation: modes, frequency responses, the
stationary response to an ISO 8608 road spectrum, the road fitted to target figures, and the
recommended suspension design. Each returns what the matching ``busdyn`` command writes with
``--json``, with the long lists of numbers as numpy arrays. Defaults come from the Rust core.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from . import _core
from ._api import ParamsLike, Vary
from ._road import Road, core_of
from ._run import Run, run_of

_D = _core.DEFAULTS

Bandpass = str | tuple[float, float] | None


def _arrays(obj: Any) -> Any:
    """``obj`` with every list of numbers (of two or more) as a float64 numpy array."""
    if isinstance(obj, dict):
        return {k: _arrays(v) for k, v in obj.items()}
    if isinstance(obj, list):
        if len(obj) > 1 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in obj
        ):
            return np.asarray(obj, dtype=np.float64)
        return [_arrays(v) for v in obj]
    return obj


def modes(params: ParamsLike = None) -> dict[str, Any]:
    """Modal analysis of the bus (``busdyn modes --json``): ``modes`` (sorted by natural
    frequency, each with eigenvalue, natural and damped frequency in Hz, damping ratio,
    dominant coordinate and shape), ``undamped_hz`` and the EU road-friendly criteria
    ``road_friendly`` (Directive 96/53/EC Annex II: body bounce at most 2.0 Hz, damping ratio
    at least 20 %).

    >>> m = modes()
    >>> [x["dominant_dof"] for x in m["modes"]][:3]
    ['driver', 'pitch', 'body bounce']
    >>> m["road_friendly"]["road_friendly"]
    True
    """
    return dict(_arrays(_core.modes(params)))


def frf(
    params: ParamsLike = None,
    speed_kmh: float = _D["speed_kmh"],
    *,
    f_min_hz: float = _D["frf_f_min_hz"],
    f_max_hz: float = _D["frf_f_max_hz"],
    points: int = _D["frf_points"],
) -> dict[str, Any]:
    """Frequency responses from the road (both wheels, the rear delayed by l/V) to every output
    at ``points`` log-spaced frequencies (``busdyn frf --json``): ``frequency_hz``,
    ``wk_magnitude`` and ``outputs``, a list of ``{name, unit, magnitude, phase_deg}``.

    >>> r = frf(points=50)
    >>> r["frequency_hz"].shape, r["outputs"][0]["magnitude"].shape
    ((50,), (50,))
    """
    return dict(_arrays(_core.frf(params, speed_kmh, f_min_hz, f_max_hz, points)))


def spectral(
    params: ParamsLike = None,
    road_class: str | None = None,
    *,
    gd_n0: float | None = None,
    waviness: float | None = None,
    n_min: float | None = None,
    n_max: float | None = None,
    bandpass: Bandpass = None,
    speed_kmh: float = _D["speed_kmh"],
) -> dict[str, Any]:
    """The stationary response to an ISO 8608 road spectrum (``busdyn spectral --json``):
    ``aw_m_s2``, ``acc_driver_rms_m_s2``, ``dlc_front``, ``dlc_rear``, r.m.s. suspension travel
    and the inputs. The road: ``road_class`` ("A".."H") or ``gd_n0`` (m^3) with waviness 2 over
    0.011-2.83 cycles/m and no band-pass; neither gives the default road's spectrum (class A,
    band-passed 0.74-44.44 m). ``bandpass`` is ``"none"`` or ``(short_m, long_m)``.

    >>> r = spectral(road_class="A")
    >>> round(r["road_rms_m"] * 1e3, 2)  # ISO 8608 closed form: 3.81 mm
    3.81
    """
    return dict(
        _core.spectral(params, road_class, gd_n0, waviness, n_min, n_max, bandpass, speed_kmh)
    )


def fit_road(
    targets: str | Mapping[str, float],
    params: ParamsLike = None,
    speed_kmh: float = _D["speed_kmh"],
    *,
    fix_waviness: float | None = None,
    n_min: float | None = None,
    n_max: float | None = None,
    bandpass: Bandpass = None,
) -> dict[str, Any]:
    """The ISO 8608 road (Gd(n0), w) whose spectral response best matches ``targets``
    (``"aw=0.418,dlc_front=0.074"`` or a dict; ``busdyn road fit --json``): the fitted road,
    its class, the residual per target and every spectral figure on it.

    >>> r = fit_road({"aw": 0.418})
    >>> r["iso8608_class"], r["waviness_fixed"]
    ('C', True)
    """
    return dict(_core.fit_road(targets, params, speed_kmh, fix_waviness, n_min, n_max, bandpass))


def spectral_sweep(
    vary: Vary = None,
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    *,
    steps: int | None = None,
    threads: int | None = None,
) -> dict[str, Any]:
    """The grid of :func:`busdyn.sweep` by the spectral route (what ``sweep(method="spectral")``
    returns): ``{column: numpy array}`` with a_w, DLC and r.m.s. columns; CF, MTVV and VDV are
    absent (they need the time domain)."""
    return dict(_core.spectral_sweep(vary, params, core_of(road), speed_kmh, steps, threads))


def recommend(
    params: ParamsLike = None,
    road: Road | None = None,
    method: str = "time",
    *,
    vary: Vary = None,
    steps: int | None = None,
    dlc_tolerance_pct: float = _D["dlc_tolerance_pct"],
    require_road_friendly: bool = True,
    travel: bool = False,
    threads: int | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    run: Run | None = None,
) -> dict[str, Any]:
    """The recommended design over a stiffness x damping grid (default: the paper's +-50 % in 5
    steps on the default road; ``busdyn recommend --json``): every design with its flags, the
    Pareto ``front``, the ``choice`` under the stated ``rule`` and a plain-language
    ``summary``. ``method`` is ``"time"`` (a_w, DLC, CF) or ``"spectral"`` (a_w, DLC).

    >>> r = recommend(method="spectral", steps=3)
    >>> len(r["designs"]), r["method"]
    (9, 'spectral')
    """
    return dict(
        _core.recommend(
            params,
            core_of(road),
            method,
            vary,
            steps,
            dlc_tolerance_pct,
            require_road_friendly,
            travel,
            threads,
            run_of(
                run, speed_kmh=speed_kmh, duration=duration, dt=dt, solver=solver, initial=initial
            ),
        )
    )
