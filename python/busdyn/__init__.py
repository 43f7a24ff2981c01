"""busdyn: bus ride dynamics from Python.

The 6-DoF in-plane bus model of Sekulic et al. (2021), ISO 2631-1 ride comfort and dynamic
tyre loads, and the assessment chain from suspension to fuel and CO2 (``assess``). Every number comes from the Rust engine (busdyn-core), so Python and the ``busdyn``
command line give identical results for identical inputs.

>>> import busdyn
>>> run = busdyn.simulate()  # the paper's nominal run: IK-301, 80 km/h, 7 s, default road
>>> run["acc_driver_m_s2"].shape
(7001,)
>>> sorted(run.metrics()["comfort"])[:3]
['aw', 'aw_freq', 'basic_method_sufficient']

Errors of every kind raise a subclass of ``busdyn.BusdynError`` (a ``ValueError``):
``ParameterError`` (``.key``, ``.value``, ``.allowed``), ``FileError`` (also an ``OSError``;
``.path``, ``.line``; ``MissingFileError`` is also a ``FileNotFoundError``), ``RoadTooShortError``,
``SignalError``, ``NumericalError`` and ``SweepCaseError`` (``.case``, ``.cause``). Ctrl-C during
a long call raises ``KeyboardInterrupt``. ``DEFAULTS`` holds the engine's defaults.
"""

from __future__ import annotations

from collections.abc import Mapping

from ._api import Record, simulate, sweep, validate
from ._run import Run
from ._dask import SweepChunkError
from ._assess import assess, assess_example
from ._freq import fit_road, frf, modes, recommend, spectral
from ._report import ReportSummary, report
from ._core import (
    DEFAULT_ROAD_LABEL,
    DEFAULTS,
    FILTER_KINDS,
    MEASURED_QUANTITIES,
    SOLVERS,
    WEIGHTINGS,
    Model,
    Params,
    Simulation,
    __version__,
    axle_load_metrics,
    comfort,
    comfort_label,
    comfort_labels,
    crest_factor,
    eisenmann_factor,
    mtvv,
    percentile,
    running_rms,
    signal_stats,
    spatial_damage,
    sweep_axis_names,
    vdv,
    weighted_rms,
    weighted_rms_fft,
    weighting,
    weighting_factor,
    weighting_response,
    weighting_sos,
    welch,
)

from ._errors import (
    BusdynError,
    FileError,
    FilePermissionError,
    MissingFileError,
    NumericalError,
    ParameterError,
    RoadTooShortError,
    SignalError,
    SweepCaseError,
)
from ._nonlinear import (
    example_vehicle,
    load_vehicle,
    nonlinear_features,
    nonlinear_names,
    vehicle_from_toml,
)
from ._road import Road

# A Simulation is a read-only mapping from CSV column name to a numpy array.
Mapping.register(Simulation)

__all__ = [
    "DEFAULTS",
    "DEFAULT_ROAD_LABEL",
    "FILTER_KINDS",
    "MEASURED_QUANTITIES",
    "SOLVERS",
    "WEIGHTINGS",
    "BusdynError",
    "FileError",
    "FilePermissionError",
    "MissingFileError",
    "Model",
    "NumericalError",
    "ParameterError",
    "Params",
    "Record",
    "Run",
    "ReportSummary",
    "Road",
    "RoadTooShortError",
    "SignalError",
    "Simulation",
    "SweepCaseError",
    "SweepChunkError",
    "__version__",
    "assess",
    "assess_example",
    "axle_load_metrics",
    "comfort",
    "comfort_label",
    "comfort_labels",
    "crest_factor",
    "eisenmann_factor",
    "example_vehicle",
    "fit_road",
    "frf",
    "load_vehicle",
    "modes",
    "mtvv",
    "nonlinear_features",
    "nonlinear_names",
    "percentile",
    "recommend",
    "report",
    "running_rms",
    "signal_stats",
    "simulate",
    "spatial_damage",
    "spectral",
    "sweep",
    "sweep_axis_names",
    "validate",
    "vdv",
    "vehicle_from_toml",
    "weighted_rms",
    "weighted_rms_fft",
    "weighting",
    "weighting_factor",
    "weighting_response",
    "weighting_sos",
    "welch",
]
