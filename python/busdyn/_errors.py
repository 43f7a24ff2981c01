"""The exceptions busdyn raises, one class per kind of failure, so callers can catch precisely.

Every one is a :class:`BusdynError`, itself a :class:`ValueError`, and carries the engine's
message (the offending value, where it came from and what is allowed) as ``str(err)``::

    try:
        busdyn.Params.from_file("bus.toml")
    except busdyn.MissingFileError as err:   # also a FileNotFoundError
        ...
    except busdyn.FileError as err:          # also an OSError; err.path, err.line
        ...
    except busdyn.ParameterError as err:     # err.key, err.value, err.allowed
        ...

Ctrl-C during a long call raises the built-in :class:`KeyboardInterrupt`.
"""

from __future__ import annotations


class BusdynError(ValueError):
    """Every error of busdyn: invalid parameters, runs, roads, signals or files."""


class ParameterError(BusdynError):
    """A value outside what is allowed: a vehicle parameter, a run setting, an argument.

    ``key`` names the value (``"parameter c_fa (..., N/m)"``, ``"speed (km/h)"``), ``value`` is
    the value as given (shortened), ``allowed`` says what would have been accepted."""

    key: str
    value: str
    allowed: str


class FileError(BusdynError, OSError):
    """A file that could not be read or written, or whose content is wrong.

    ``path`` is the file as given, ``line`` the 1-based line of the problem (``None`` when it is
    not tied to a line), ``errno``/``strerror`` are set for operating-system failures."""

    path: str
    line: int | None

    def __str__(self) -> str:
        # OSError would format errno/strerror/filename; busdyn's message already says it all.
        return str(self.args[0]) if self.args else ""


class MissingFileError(FileError, FileNotFoundError):
    """A file that does not exist (also a :class:`FileNotFoundError`)."""


class FilePermissionError(FileError, PermissionError):
    """A file busdyn may not read or write (also a :class:`PermissionError`)."""


class RoadTooShortError(BusdynError):
    """The road profile does not cover the distance the wheels travel.

    ``needed_length_m`` is the length the profile must have; ``profile_from_m`` and
    ``profile_to_m`` the distances it covers."""

    needed_length_m: float
    profile_from_m: float
    profile_to_m: float


class SignalError(BusdynError):
    """A signal unfit for a metric: too short, sampled too coarsely, or otherwise invalid.

    ``what`` names the computation that refused it (e.g. ``"Wk weighting"``)."""

    what: str


class NumericalError(BusdynError):
    """A numerical method failed (e.g. a step-size underflow); ``what`` names the method."""

    what: str


class SweepCaseError(BusdynError):
    """An error in one case of a sweep. ``case`` gives the case's grid coordinates
    (``"stiffness_pct = -50, damping_pct = 25"``), ``cause`` the error in that case."""

    case: str
    cause: BusdynError


# The public name of every class is busdyn.<Name> (they are re-exported there).
for _cls in (
    BusdynError,
    ParameterError,
    FileError,
    MissingFileError,
    FilePermissionError,
    RoadTooShortError,
    SignalError,
    NumericalError,
    SweepCaseError,
):
    _cls.__module__ = "busdyn"

__all__ = [
    "BusdynError",
    "FileError",
    "FilePermissionError",
    "MissingFileError",
    "NumericalError",
    "ParameterError",
    "RoadTooShortError",
    "SignalError",
    "SweepCaseError",
]
