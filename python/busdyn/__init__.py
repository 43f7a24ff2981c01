"""busdyn: bus ride dynamics from Python.

The 6-DoF in-plane bus model of Sekulic et al. (2021), ISO 2631-1 ride comfort and dynamic
tyre loads. Every number comes from the Rust engine (busdyn-core), so Python and the ``busdyn``
command line give identical results for identical inputs.

>>> import busdyn
>>> run = busdyn.simulate()  # the paper's nominal run: IK-301, 80 km/h, 7 s, default road
>>> run["acc_driver_m_s2"].shape
(7001,)
>>> sorted(run.metrics()["comfort"])[:3]
['aw', 'aw_freq', 'basic_method_sufficient']

Errors of every kind (bad parameters, runs, roads, arrays, files) raise ``busdyn.BusdynError``,
a ``ValueError``. The typed contract is ``busdyn/_core.pyi``.
"""

from __future__ import annotations

from collections.abc import Mapping

from ._core import (
    DEFAULT_ROAD_LABEL,
    SOLVERS,
    WEIGHTINGS,
    BusdynError,
    Model,
    Params,
    Road,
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
    simulate,
    spatial_damage,
    sweep,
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

# A Simulation is a read-only mapping from CSV column name to a numpy array.
Mapping.register(Simulation)

__all__ = [
    "DEFAULT_ROAD_LABEL",
    "SOLVERS",
    "WEIGHTINGS",
    "BusdynError",
    "Model",
    "Params",
    "Road",
    "Simulation",
    "__version__",
    "axle_load_metrics",
    "comfort",
    "comfort_label",
    "comfort_labels",
    "crest_factor",
    "eisenmann_factor",
    "mtvv",
    "percentile",
    "running_rms",
    "signal_stats",
    "simulate",
    "spatial_damage",
    "sweep",
    "sweep_axis_names",
    "vdv",
    "weighted_rms",
    "weighted_rms_fft",
    "weighting",
    "weighting_factor",
    "weighting_response",
    "weighting_sos",
    "welch",
]
