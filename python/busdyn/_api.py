"""The run and sweep functions of busdyn, with the engine's defaults in their signatures.

The defaults come from ``busdyn.DEFAULTS`` (the Rust core's one home for them), so these
signatures, ``busdyn simulate --help`` and the core always agree.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Required, TypedDict, overload

from numpy.typing import NDArray

from . import _core
from ._errors import ParameterError
from ._road import Road, core_of
from ._run import Run, run_of

_D = _core.DEFAULTS

ParamsLike = _core.Params | Mapping[str, float] | None
NonlinearLike = Mapping[str, Any] | None
Vary = str | Sequence[str] | Mapping[str, str | Sequence[float | str]] | None


class Record(TypedDict, total=False):
    """A measured record for :func:`validate`: ``quantity`` (``"driver"``, ``"front_axle"`` or
    ``"rear_axle"``; a vertical acceleration in m/s^2) and either ``file`` (a CSV file with a
    header line; ``column`` defaults to the simulation's column of the quantity, ``fs`` to the
    rate of a uniform ``t_s`` column) or ``values`` with ``fs`` (Hz) and a ``source`` name."""

    quantity: Required[str]
    file: str | os.PathLike[str]
    column: str
    values: Any
    fs: float
    source: str


def simulate(
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    *,
    substeps: int = _D["rk4_substeps"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    front_start: float | None = None,
    nonlinear: NonlinearLike = None,
    run: Run | None = None,
) -> _core.Simulation:
    """Simulate the bus: ``params`` (IK-301 if None; a dict is a set of overrides on IK-301) on
    ``road`` (the default road if None) at ``speed_kmh`` for ``duration`` s with output step
    ``dt`` s, solver ``"exact"``, ``"rk4"`` (with ``substeps``) or ``"dopri5"`` (with ``rtol``,
    ``atol``), initial state ``"equilibrium"`` (default: at rest on the road under the wheels,
    moving with its mean grade) or ``"zero"`` (the paper's), front wheel at ``front_start`` m
    (default: rear wheel on the profile's first point). Releases the GIL. ``run=`` (a
    :class:`busdyn.Run`) gives all of these run settings in one value instead; a keyword that
    contradicts it is an error.

    ``nonlinear`` (a dict shaped like a parameter file's ``[nonlinear]`` table, see
    :func:`busdyn.load_vehicle`) gives the bus tyre lift-off, asymmetric or tabulated dampers,
    spring tables, bump and rebound stops and seat separation; the default solver ``"auto"``
    then integrates with dopri5, and ``run.nonlinear_summary()`` holds the events.

    ``busdyn.simulate()`` is the paper's nominal run:

    >>> run = simulate()
    >>> run.n_samples, [round(z, 1) for z in run.static_loads]
    (7001, [64104.5, 108547.6])
    >>> round(run.metrics()["comfort"]["aw"], 3)
    0.268
    """
    settings = run_of(
        run,
        speed_kmh=speed_kmh,
        duration=duration,
        dt=dt,
        solver=solver,
        initial=initial,
        substeps=substeps,
        rtol=rtol,
        atol=atol,
        front_start=front_start,
    )
    return _core.simulate(params, core_of(road), settings, nonlinear)


@overload
def sweep(
    vary: Vary = None,
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    *,
    steps: int | None = None,
    threads: int | None = None,
    substeps: int = _D["rk4_substeps"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    front_start: float | None = None,
    nonlinear: NonlinearLike = None,
    method: str = "time",
    replicates: int | None = None,
    client: Any | None = None,
    chunk_size: int | None = None,
    out: None = None,
    run: Run | None = None,
) -> dict[str, NDArray[Any]]: ...


@overload
def sweep(
    vary: Vary = None,
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    *,
    steps: int | None = None,
    threads: int | None = None,
    substeps: int = _D["rk4_substeps"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    front_start: float | None = None,
    nonlinear: NonlinearLike = None,
    method: str = "time",
    replicates: int | None = None,
    client: Any | None = None,
    chunk_size: int | None = None,
    out: str | os.PathLike[str],
    run: Run | None = None,
) -> Path: ...


def sweep(
    vary: Vary = None,
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    *,
    steps: int | None = None,
    threads: int | None = None,
    substeps: int = _D["rk4_substeps"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    front_start: float | None = None,
    nonlinear: NonlinearLike = None,
    method: str = "time",
    replicates: int | None = None,
    client: Any | None = None,
    chunk_size: int | None = None,
    out: str | os.PathLike[str] | None = None,
    run: Run | None = None,
) -> dict[str, NDArray[Any]] | Path:
    """Run a sweep and return its table as ``{column: numpy array}`` (numbers as float64,
    labels as str), in the CLI's ``busdyn sweep --out`` column order; ``pandas.DataFrame(result)``
    is the table.

    ``vary`` chooses the grid: None gives the paper's stiffness x damping study at ``steps``
    values from -50 % to +50 % (5 by default); otherwise one ``"NAME=VALUES"`` string, a list of
    them, or a dict ``{name: values}``. NAME: ``stiffness``, ``damping``, ``tyre_stiffness``,
    ``seat_stiffness``, ``seat_damping``, any parameter (``c_fa``, ...), a nonlinear setting
    (``rebound_ratio``, ``front_bump_stop_gap_m``, ...: :func:`busdyn.nonlinear_names`; they
    change the ``nonlinear`` table, whose runs add event columns), ``speed_kmh``, ``seed``,
    ``class``. VALUES: ``-50,0,50`` or ``-50:50:5`` (per cent; prefix ``scale:`` for factors or
    ``abs:`` for SI values), or a list of numbers, or class letters. The other arguments are
    those of :func:`simulate` (the base case, or ``run=``); ``threads`` workers (default: all cores). The rows
    do not depend on the thread count. Releases the GIL; Ctrl-C raises KeyboardInterrupt.

    >>> grid = sweep(steps=3, threads=2)
    >>> grid["stiffness_pct"].tolist()
    [-50.0, -50.0, -50.0, 0.0, 0.0, 0.0, 50.0, 50.0, 50.0]
    >>> bool(grid["aw_m_s2"][8] > grid["aw_m_s2"][2])  # stiffer is less comfortable
    True

    ``method="spectral"`` evaluates each case by the stationary response to the road's ISO 8608
    spectrum (a_w, DLC and r.m.s. columns only; CF, MTVV and VDV need the time domain; the road
    must be synthetic, one track); duration, dt and the solver are then unused.

    ``replicates=N`` runs every grid point on N realisations of the synthetic road (seeds
    derived from the road's seed, docs/sweeps.md) and gives per metric ``<metric>_mean``,
    ``_std``, ``_ci95_lo`` and ``_ci95_hi`` (Student t); a measured road is refused.
    ``client=`` (a ``dask.distributed.Client``) runs the grid in chunks of ``chunk_size``
    grid points on the cluster, bit-identical to the local sweep; ``out="dir/"`` writes the
    rows as Parquet partitions into that folder (pyarrow) and returns its path instead of the
    table (``pyarrow.parquet.read_table(dir)`` reads it back in grid order).
    """
    settings = run_of(
        run,
        speed_kmh=speed_kmh,
        duration=duration,
        dt=dt,
        solver=solver,
        initial=initial,
        substeps=substeps,
        rtol=rtol,
        atol=atol,
        front_start=front_start,
    )
    if _core.sweep_method(method) == "spectral":
        if nonlinear is not None or replicates is not None or client is not None or out is not None:
            err = ParameterError(
                "invalid option with method = spectral: the frequency domain is the linear "
                "model's exact stationary response (no nonlinear=, replicates=, client= or out=); "
                'use method="time" for those'
            )
            err.key, err.value, err.allowed = "method", "spectral", 'method="time"'
            raise err
        return _core.spectral_sweep(vary, params, core_of(road), settings.speed_kmh, steps, threads)
    args = (vary, params, core_of(road), settings, steps, threads, nonlinear)
    if client is None and out is None:
        if chunk_size is not None:
            raise ParameterError(
                f"chunk_size {chunk_size!r}: only with client= or out= (a local sweep in "
                "memory is not chunked)"
            )
        return _core.sweep(*args, replicates=replicates)
    from ._dask import chunked_sweep

    total = _core.sweep_size(vary, steps)
    return chunked_sweep(args, replicates, total, client, chunk_size, out)


def validate(
    records: Sequence[Record],
    params: ParamsLike = None,
    road: Road | None = None,
    speed_kmh: float = _D["speed_kmh"],
    duration: float = _D["duration_s"],
    dt: float = _D["dt_s"],
    solver: str = _D["solver"],
    initial: str = _D["initial"],
    *,
    substeps: int = _D["rk4_substeps"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    front_start: float | None = None,
    run: Run | None = None,
) -> dict[str, Any]:
    """Measured records next to a simulation of the same run (the paper's Table 3): simulate as
    :func:`simulate` does, then for each record the statistics (max, min, mean, dispersion,
    std, r.m.s.) measured and simulated, their differences (simulated - measured), a_w for the
    driver and both Welch PSDs. Returns what ``busdyn validate --json`` writes, with the PSDs
    as numpy arrays. A record at another sample rate is resampled onto the run's grid
    (band-limited interpolation, ``resampling`` says how); one shorter than the run is an error.

    >>> run = simulate(duration=2.0)
    >>> rec: Record = {"quantity": "driver", "values": run["acc_driver_m_s2"], "fs": run.fs}
    >>> v = validate([rec], duration=2.0)
    >>> v["records"][0]["difference"]["rms"], v["records"][0]["resampling"]
    (0.0, None)
    """
    settings = run_of(
        run,
        speed_kmh=speed_kmh,
        duration=duration,
        dt=dt,
        solver=solver,
        initial=initial,
        substeps=substeps,
        rtol=rtol,
        atol=atol,
        front_start=front_start,
    )
    return _core.validate(records, params, core_of(road), settings)
