"""``busdyn.Road``: a longitudinal road profile, with the keyword defaults of the engine.

Every rule (what a synthetic road is made of, when an edited road can still be rebuilt from its
recipe, file formats) lives in the Rust core; this class only names the arguments and supplies
their defaults from ``busdyn.DEFAULTS``.
"""

from __future__ import annotations

import os
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core

_D = _core.DEFAULTS
_Path = str | os.PathLike[str]

#: The kinds of profile filter (as ``busdyn road filter --lowpass`` etc. name them).
FilterKind = Literal["lowpass", "highpass", "bandpass", "butterworth", "iri", "tyre_footprint"]


class Road:
    """A longitudinal road profile: elevation against distance (one track, or two whose average
    drives the in-plane model). Immutable; ``with_bump`` and ``bandpass`` return new roads.

    >>> road = Road.iso8608("C", seed=3)
    >>> road.length, len(road), road.synthetic
    (250.0, 5001, True)
    """

    __slots__ = ("_core",)

    def __init__(self, core: _core.Road) -> None:
        """Wrap a road of the extension module (use the constructors below)."""
        self._core = core

    @staticmethod
    def default() -> Road:
        """The shipped default road: a synthetic stand-in for the paper's measured road (ISO 8608
        class A, seed 2021, 4 cm x 8 m cosine bump at 80 m, band-pass 0.74-44.44 m)."""
        return Road(_core.Road.default())

    @staticmethod
    def from_csv(path: _Path) -> Road:
        """Read a CSV profile ``distance_m,elevation_m[,elevation_right_m]`` (header required)."""
        return Road(_core.Road.from_csv(path))

    @staticmethod
    def from_file(path: _Path) -> Road:
        """Read a profile file, CSV or UMTRI ERD text, the format told by content (an
        ``ERDFILEV`` first line is ERD); two elevation channels are the left and right tracks.
        Errors name the file and line."""
        return Road(_core.Road.from_file(path))

    @staticmethod
    def from_text(text: str, source: str = "<string>") -> Road:
        """Parse profile text, CSV or ERD (told by content); ``source`` names it in errors."""
        return Road(_core.Road.from_text(text, source))

    @staticmethod
    def from_csv_string(text: str, source: str = "<string>") -> Road:
        """Parse CSV text (the format of ``from_csv``); ``source`` names it in errors."""
        return Road(_core.Road.from_csv_string(text, source))

    @staticmethod
    def from_arrays(
        distance: ArrayLike,
        elevation: ArrayLike,
        right: ArrayLike | None = None,
        source: str = "arrays",
    ) -> Road:
        """A profile from arrays: strictly increasing ``distance`` (m) and ``elevation`` (m);
        with ``right``, ``elevation`` is the left track and the model is driven by their
        average."""
        return Road(_core.Road.from_arrays(distance, elevation, right, source))

    @staticmethod
    def iso8608(
        road_class: str | None = None,
        *,
        gd_n0: float | None = None,
        waviness: float = _D["waviness"],
        seed: int = _D["road_seed"],
        length: float = _D["road_length_m"],
        spacing: float = _D["road_spacing_m"],
        n_min: float = _D["n_min_cycles_m"],
        n_max: float | None = None,
        tracks: int = _D["road_tracks"],
        track_width: float | None = None,
    ) -> Road:
        """A synthetic ISO 8608 road: class ``"A"``..``"H"`` (its geometric-mean Gd(n0)) or an
        explicit ``gd_n0`` (m^3), waviness w, seed (0 to 2^53 - 1), length and point spacing (m),
        band ``n_min..n_max`` (cycles/m; ``n_max`` defaults to min(2.83, 1/(2 spacing))).
        Neither class nor gd_n0: class A. ``tracks=2`` makes correlated left and right tracks
        ``track_width`` m apart (default ``DEFAULTS["track_width_m"]``, 2.0 m; isotropic
        coherence), whose average drives the model; the left track is the one-track road.

        >>> two = Road.iso8608("B", tracks=2)
        >>> two.two_track, bool((two.left == Road.iso8608("B").elevation).all())
        (True, True)
        """
        return Road(
            _core.Road.iso8608(
                road_class,
                gd_n0,
                waviness,
                seed,
                length,
                spacing,
                n_min,
                n_max,
                tracks,
                track_width,
            )
        )

    def with_bump(
        self,
        height: float,
        length: float = _D["bump_length_m"],
        center: float = _D["bump_at_m"],
    ) -> Road:
        """This road with a cosine bump of ``height`` (m; negative: a pothole) and base
        ``length`` (m) centred at ``center`` (m along the profile) added to every track."""
        return Road(self._core.with_bump(height, length, center))

    def bandpass(
        self,
        short: float = _D["bandpass_short_m"],
        long: float = _D["bandpass_long_m"],
    ) -> Road:
        """This road through the moving-average band-pass that keeps wavelengths ``short..long``
        (m); the paper's band is 0.74-44.44 m."""
        return Road(self._core.bandpass(short, long))

    def filter(
        self,
        kind: FilterKind,
        *,
        short: float | None = None,
        long: float | None = None,
        order: int | None = None,
        contact_length: float | None = None,
    ) -> Road:
        """This road through a wavelength filter (every track; cut-offs are wavelengths in m):

        - ``"lowpass"`` (``short``): centred moving average of base ``short``;
        - ``"highpass"`` (``long``): the profile minus its moving average of base ``long``;
        - ``"bandpass"`` (``short``, ``long``): both (the paper's: 0.74, 44.44);
        - ``"butterworth"`` (``short`` and/or ``long``, ``order`` per pass, default
          ``DEFAULTS["butterworth_order"]``): zero-phase, gain 0.5 at each cut-off;
        - ``"iri"``: the IRI 250 mm moving average;
        - ``"tyre_footprint"`` (``contact_length``): the fixed-footprint tyre enveloping model.

        A setting the kind does not take is an error. A synthetic road stays synthetic: sweeps
        filter every road they rebuild.

        >>> smooth = Road.iso8608("C").filter("tyre_footprint", contact_length=0.25)
        >>> smooth.synthetic, "tyre footprint 0.25 m" in smooth.description
        (True, True)
        """
        return Road(self._core.filter(kind, short, long, order, contact_length))

    def info(self, segment_m: float | None = None) -> dict[str, Any]:
        """What ``busdyn road info --json`` writes: length, spacing, points, tracks, IRI
        (``iri_m_km``; ``iri_left_m_km``, ``iri_right_m_km``, ``mri_m_km``, ``hri_m_km`` for two
        tracks), ``segments`` of ``segment_m`` m, the ISO 8608 fit (``gd_n0_m3``, ``waviness``,
        ``iso8608_class``, the class at w = 2), elevation statistics and notes. A non-uniform
        profile is resampled at its median spacing (noted).

        >>> info = Road.default().info(segment_m=50.0)
        >>> round(info["iri_m_km"], 2), info["iso8608_class"], info["iso8608_class_w2"]
        (2.29, 'C', 'B')
        """
        return self._core.info(segment_m)

    def iri(self, segment_m: float | None = None) -> dict[str, Any]:
        """International Roughness Index (ASTM E1926, m/km): ``iri_m_km`` of the in-plane
        track, ``iri_left_m_km``/``iri_right_m_km``, ``mri_m_km`` and ``hri_m_km`` for two tracks
        (None for one), and ``segments`` of ``segment_m`` m (the car runs on across them). The
        same numbers as :meth:`info`."""
        return self._core.iri(segment_m)

    def psd(self) -> dict[str, Any]:
        """The displacement PSD of the in-plane track (Welch, spatial frequency): numpy arrays
        ``n_cycles_m``/``psd_m3`` (bins, m^3), ``band_n_cycles_m``/``band_psd_m3`` (one-third
        octave bands), ``band_in_fit``, ``fit_psd_m3``; ``fit`` (as :meth:`classify`, or None),
        ``class_bands`` (ISO 8608 limits), ``segment_m``, ``segments``, ``note``."""
        return self._core.psd()

    def classify(self) -> dict[str, Any]:
        """The ISO 8608 fit of the PSD: ``gd_n0_m3``, ``waviness``, ``class``, ``gd_n0_w2_m3``
        and ``class_w2`` (at the table's w = 2), ``band_cycles_m``, ``n_bands``. A profile too
        short for a fit raises :class:`busdyn.SignalError` saying why.

        >>> Road.iso8608("D", length=1000.0).classify()["class"]
        'D'
        """
        return self._core.classify()

    def to_erd_string(self, title: str = "") -> str:
        """The profile as UMTRI ERD text in metres (one channel, or Left and Right for two
        tracks), numbers that read back exactly; needs a uniformly spaced profile."""
        return self._core.to_erd_string(title)

    def to_erd(self, path: _Path, title: str = "") -> None:
        """Write the profile as ERD (see ``to_erd_string``), safely: a temporary file renamed
        into place."""
        self._core.to_erd(path, title)

    def elevation_at(self, x: float) -> float:
        """Elevation at distance ``x`` (m) by linear interpolation; outside the profile is an
        error."""
        return self._core.elevation_at(x)

    def to_csv_string(self, comment: str = "") -> str:
        """The profile as CSV text, each line of ``comment`` written as a ``#`` line first."""
        return self._core.to_csv_string(comment)

    def to_csv(self, path: _Path, comment: str = "") -> None:
        """Write the profile as CSV (see ``to_csv_string``), safely: a temporary file renamed
        into place."""
        self._core.to_csv(path, comment)

    @property
    def distance(self) -> NDArray[np.float64]:
        """Distance along the road, m (a copy)."""
        return self._core.distance

    @property
    def elevation(self) -> NDArray[np.float64]:
        """Elevation of the in-plane track (the average of two tracks), m (a copy)."""
        return self._core.elevation

    @property
    def left(self) -> NDArray[np.float64] | None:
        """The left track of a two-track road, m, or None."""
        return self._core.left

    @property
    def right(self) -> NDArray[np.float64] | None:
        """The right track of a two-track road, m, or None."""
        return self._core.right

    @property
    def two_track(self) -> bool:
        """True for a two-track road."""
        return self._core.two_track

    @property
    def synthetic(self) -> bool:
        """True if sweeps can rebuild this road with another seed or class (made by ``iso8608``
        or ``default``, then at most one bump and one band-pass, in that order)."""
        return self._core.synthetic

    @property
    def source(self) -> str:
        """Where the profile came from."""
        return self._core.source

    @property
    def description(self) -> str:
        """A one-line description (names the synthetic default road as such)."""
        return self._core.description

    @property
    def length(self) -> float:
        """Length covered, m."""
        return self._core.length

    @property
    def spacing(self) -> float:
        """Point spacing, m: the grid's, or the median interval of a non-uniform profile."""
        return self._core.spacing

    @property
    def span(self) -> tuple[float, float]:
        """First and last distance, m."""
        return self._core.span

    def __len__(self) -> int:
        return len(self._core)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Road) and self._core == other._core

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return repr(self._core)


def core_of(road: Road | None) -> _core.Road | None:
    """The extension's road behind ``road`` (None stays None: the default road)."""
    if road is None:
        return None
    if not isinstance(road, Road):
        raise TypeError(f"road must be busdyn.Road or None, not {type(road).__name__}")
    return road._core
