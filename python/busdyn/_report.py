"""The study report of busdyn: the nominal run, the paper's sweep with its tables, every figure,
the frequency domain and the fuel/CO2 assessment of the example scenario, as one self-contained
HTML file (inline SVG and CSS, no scripts, no external references). The same report as
``busdyn report`` on the command line.
"""

from __future__ import annotations

import os
from typing import Any, TypedDict

from . import _core
from ._api import ParamsLike, Vary
from ._road import Road, core_of
from ._run import Run, run_of

_D = _core.DEFAULTS


class ReportSummary(TypedDict):
    """What :func:`report` wrote: the file, its size in bytes, the sweep's cases, the stems of the
    embedded figures and the ids of the tables (page order), and the warnings of the nominal run
    (ISO 2631-1, validity) and of the assessment."""

    path: str
    bytes: int
    sweep_cases: int
    figures: list[str]
    tables: list[str]
    warnings: list[str]


def report(
    path: str | os.PathLike[str] = _D["report_file"],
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
    run: Run | None = None,
) -> ReportSummary:
    """Write the study report to ``path`` (HTML5) and return what it holds.

    The options are those of :func:`busdyn.sweep` (``vary`` or ``steps`` choose the grid; the
    paper's 5 x 5 stiffness x damping study by default) and the base run of
    :func:`busdyn.simulate` (its keywords, or ``run=`` a :class:`busdyn.Run`). Releases the GIL; Ctrl-C raises KeyboardInterrupt.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "study.html"
    >>> summary = report(out, steps=3, duration=2.0, threads=2)
    >>> summary["sweep_cases"], "table4" in summary["tables"], "tyre_loads" in summary["figures"]
    (9, True, True)
    >>> out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    True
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
    args: list[str] = [repr(os.fspath(path))]
    given: dict[str, Any] = {
        "vary": vary,
        "steps": steps,
        "speed_kmh": settings.speed_kmh,
        "duration": settings.duration,
        "dt": settings.dt,
        "solver": settings.solver,
        "threads": threads,
    }
    args += [f"{k}={v!r}" for k, v in given.items() if v is not None]
    if params is not None:
        args.append("params=...")
    if road is not None:
        args.append(f"road=<{road.description}>")
    command = f"busdyn.report({', '.join(args)})"
    result: ReportSummary = _core.report(
        os.fspath(path),
        command,
        vary,
        params,
        core_of(road),
        settings,
        steps,
        threads,
    )
    return result
