"""``busdyn.Run``: the settings of one run as one frozen value.

Its defaults are the engine's (``busdyn.DEFAULTS``), and the engine checks it as it is made
(one conversion in the Rust extension serves every function that runs the bus), so a bad
value raises :class:`busdyn.BusdynError` naming the field.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from . import _core
from ._errors import ParameterError

_D = _core.DEFAULTS


@dataclass(frozen=True)
class Run:
    """The settings of one run: speed (km/h), duration (s), output step ``dt`` (s), solver
    (``"auto"``, ``"exact"``, ``"rk4"`` with ``substeps``, ``"dopri5"`` with ``rtol`` and
    ``atol``), initial state (``"equilibrium"`` or ``"zero"``) and the front wheel's start
    along the profile (m; None puts the rear wheel on the profile's first point).

    Accepted as ``run=`` by :func:`busdyn.simulate`, :func:`busdyn.sweep`,
    :func:`busdyn.validate`, :func:`busdyn.report` and :func:`busdyn.recommend`, in place of
    their run keywords; ``dataclasses.replace(run, dt=5e-4)`` makes a changed copy.

    >>> r = Run(speed_kmh=60.0, duration=2.0)
    >>> r.dt == _D["dt_s"], r.solver
    (True, 'auto')
    """

    speed_kmh: float = _D["speed_kmh"]
    duration: float = _D["duration_s"]
    dt: float = _D["dt_s"]
    solver: str = _D["solver"]
    initial: str = _D["initial"]
    substeps: int = _D["rk4_substeps"]
    rtol: float = _D["rtol"]
    atol: float = _D["atol"]
    front_start: float | None = None

    def __post_init__(self) -> None:
        _core.check_run(self)


_FIELDS = tuple(f.name for f in fields(Run))
_DEFAULT_RUN = Run()


def run_of(run: Run | None, **keywords: Any) -> Run:
    """The run of a call: ``run`` if given, else a :class:`Run` of the run ``keywords``.

    A keyword set away from its default to a value other than ``run``'s is a conflict: an
    error names it, rather than one silently winning.
    """
    if run is None:
        return Run(**keywords)
    if not isinstance(run, Run):
        err = ParameterError(
            f"invalid run = {run!r}: a busdyn.Run (busdyn.Run(speed_kmh=..., duration=...))"
        )
        err.key, err.value, err.allowed = "run", repr(run), "a busdyn.Run"
        raise err
    clash = [
        k for k, v in keywords.items() if v != getattr(_DEFAULT_RUN, k) and v != getattr(run, k)
    ]
    if clash:
        names = ", ".join(f"{k}={keywords[k]!r}" for k in clash)
        err = ParameterError(
            f"invalid run= together with {names}: give the setting in the Run "
            f"(dataclasses.replace(run, {clash[0]}=...)) or as a keyword, not both"
        )
        err.key, err.value, err.allowed = clash[0], repr(keywords[clash[0]]), "run= or the keyword"
        raise err
    return run
