//! The road profile behind `busdyn.Road` (core [`Road`]: a profile and, for synthetic roads,
//! the recipe that rebuilds it). The Python class `busdyn.Road` (python/busdyn/_road.py) wraps
//! this one and supplies the keyword defaults, read from `busdyn.DEFAULTS`; every rule lives in
//! the core. Immutable: every operation returns a new road.

use std::path::PathBuf;

use busdyn_core::road::ProfileFormat;
use busdyn_core::road::{
    self, Bump, MovingAverageBandPass, Profile, ProfileFilter, ProfileIri, Road, RoadClass,
    RoadInfo, RoadOptions, RoadPsd,
};
use busdyn_core::sweep::RoadSource;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{CoreResult, array1, int_in, invalid, vec_f64};
use crate::metrics::to_py;

/// A longitudinal road profile (core side of `busdyn.Road`).
#[pyclass(name = "Road", module = "busdyn._core", frozen)]
pub struct PyRoad {
    /// The core road (profile and recipe).
    pub inner: Road,
    /// The files it was read from (canonical paths; kept by the roads derived from it): a
    /// call that writes refuses to replace them ([`crate::convert::write_output`]).
    pub files: Vec<PathBuf>,
}

impl PyRoad {
    fn wrap(inner: Road) -> Self {
        Self {
            inner,
            files: Vec::new(),
        }
    }

    /// A road read from `path`.
    fn read_from(inner: Road, path: &std::path::Path) -> Self {
        Self {
            inner,
            files: std::fs::canonicalize(path).into_iter().collect(),
        }
    }

    /// A road made from this one (same source files).
    fn derived(&self, inner: Road) -> Self {
        Self {
            inner,
            files: self.files.clone(),
        }
    }

    /// The files `road` was read from (none for the default road).
    pub fn files_of(road: Option<&Bound<'_, PyRoad>>) -> Vec<PathBuf> {
        road.map_or_else(Vec::new, |r| r.get().files.clone())
    }

    /// The road to drive: the given one, or the default road.
    pub fn from_arg(road: Option<&Bound<'_, PyRoad>>) -> Road {
        road.map_or_else(Road::default_road, |r| r.get().inner.clone())
    }

    /// The road of a sweep: the recipe when there is one (so seed and class axes can rebuild
    /// it), the fixed profile otherwise; the default road if None.
    pub fn sweep_source(road: Option<&Bound<'_, PyRoad>>) -> RoadSource {
        Self::from_arg(road).sweep_source()
    }

    fn profile(&self) -> &Profile {
        &self.inner.profile
    }

    /// The PSD of the profile on its uniform grid (as `busdyn road psd`), GIL released.
    fn road_psd(&self, py: Python<'_>) -> PyResult<RoadPsd> {
        let p = std::sync::Arc::clone(&self.inner.profile);
        crate::convert::detach(py, move || {
            let (u, _) = p.on_uniform_grid()?;
            RoadPsd::of_profile(&u)
        })
        .py()
    }
}

#[pymethods]
impl PyRoad {
    /// The shipped default road.
    #[staticmethod]
    fn default() -> Self {
        Self::wrap(Road::default_road())
    }

    /// Read a CSV profile file.
    #[staticmethod]
    fn from_csv(path: PathBuf) -> PyResult<Self> {
        Ok(Self::read_from(
            Road::fixed(Profile::from_path(&path).py()?),
            &path,
        ))
    }

    /// Read a profile file, CSV or text ERD (chosen by content).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = path.clone();
        let p = crate::convert::detach(py, move || Profile::from_path(&file)).py()?;
        Ok(Self::read_from(Road::fixed(p), &path))
    }

    /// Parse profile text, CSV or text ERD (chosen by content).
    #[staticmethod]
    fn from_text(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self::wrap(Road::fixed(
            Profile::from_text(text, source).py()?,
        )))
    }

    /// Parse CSV text.
    #[staticmethod]
    fn from_csv_string(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self::wrap(Road::fixed(
            road::profile_from_csv_str(text, source).py()?,
        )))
    }

    /// A profile from arrays (with `right`: two tracks, averaged for the in-plane model).
    #[staticmethod]
    #[pyo3(signature = (distance, elevation, right, source))]
    fn from_arrays(
        distance: &Bound<'_, PyAny>,
        elevation: &Bound<'_, PyAny>,
        right: Option<&Bound<'_, PyAny>>,
        source: &str,
    ) -> PyResult<Self> {
        let x = vec_f64(distance, "distance")?;
        let z = vec_f64(elevation, "elevation")?;
        let p = match right {
            Some(r) if !r.is_none() => {
                let zr = vec_f64(r, "right")?;
                Profile::two_track(x, z, zr, source).py()?
            }
            _ => Profile::new(x, z, source).py()?,
        };
        Ok(Self::wrap(Road::fixed(p)))
    }

    /// A synthetic ISO 8608 road (every setting explicit; `busdyn.Road.iso8608` has the
    /// defaults).
    #[staticmethod]
    #[pyo3(signature = (road_class, gd_n0, waviness, seed, length, spacing, n_min, n_max, tracks, track_width))]
    #[allow(clippy::too_many_arguments)]
    fn iso8608(
        py: Python<'_>,
        road_class: Option<&str>,
        gd_n0: Option<f64>,
        waviness: f64,
        seed: &Bound<'_, PyAny>,
        length: f64,
        spacing: f64,
        n_min: f64,
        n_max: Option<f64>,
        tracks: &Bound<'_, PyAny>,
        track_width: Option<f64>,
    ) -> PyResult<Self> {
        let max_seed = busdyn_core::defaults::MAX_SEED as i64;
        let seed = int_in(seed, "ISO 8608 seed", 0, max_seed)? as u64;
        let tracks = int_in(tracks, "road tracks", 0, u8::MAX.into())? as u8;
        let class = road_class.map(str::parse::<RoadClass>).transpose().py()?;
        let opts = RoadOptions {
            class: class.or((gd_n0.is_none()).then_some(RoadClass::A)),
            gd_n0_m3: gd_n0,
            waviness: Some(waviness),
            seed: Some(seed),
            length_m: Some(length),
            spacing_m: Some(spacing),
            n_min_cycles_m: Some(n_min),
            n_max_cycles_m: n_max,
            tracks: Some(tracks),
            track_width_m: track_width,
            ..Default::default()
        };
        let r = crate::convert::detach(py, move || opts.build()).py()?;
        Ok(Self::wrap(r))
    }

    /// This road with a cosine bump added to every track.
    fn with_bump(&self, height: f64, length: f64, center: f64) -> PyResult<Self> {
        let b = Bump {
            height_m: height,
            length_m: length,
            center_m: center,
        };
        Ok(self.derived(self.inner.with_bump(b).py()?))
    }

    /// This road through the moving-average band-pass `short..long` (m).
    fn bandpass(&self, py: Python<'_>, short: f64, long: f64) -> PyResult<Self> {
        let f = MovingAverageBandPass {
            short_m: short,
            long_m: long,
        };
        let r = self.inner.clone();
        Ok(self.derived(crate::convert::detach(py, move || r.with_bandpass(f)).py()?))
    }

    /// This road through the wavelength filter of `kind` (see `ProfileFilter::of_kind`: lowpass,
    /// highpass, bandpass, butterworth, iri, tyre_footprint); a synthetic road keeps its recipe
    /// and sweeps filter every rebuild.
    #[pyo3(signature = (kind, short, long, order, contact_length))]
    fn filter(
        &self,
        py: Python<'_>,
        kind: &str,
        short: Option<f64>,
        long: Option<f64>,
        order: Option<&Bound<'_, PyAny>>,
        contact_length: Option<f64>,
    ) -> PyResult<Self> {
        let order = order
            .filter(|o| !o.is_none())
            .map(|o| {
                int_in(
                    o,
                    "Butterworth order",
                    1,
                    road::MAX_BUTTERWORTH_ORDER.into(),
                )
            })
            .transpose()?
            .map(|o| o as u32);
        let f = ProfileFilter::of_kind(kind, short, long, order, contact_length).py()?;
        let r = self.inner.clone();
        Ok(self.derived(crate::convert::detach(py, move || r.with_filter(f)).py()?))
    }

    /// The summary `busdyn road info --json` writes (length, IRI, segments, ISO 8608 fit and
    /// class, notes), IRI per segment of `segment_m` m if given.
    fn info<'py>(&self, py: Python<'py>, segment_m: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let p = std::sync::Arc::clone(&self.inner.profile);
        let info = crate::convert::detach(py, move || RoadInfo::of(&p, segment_m)).py()?;
        to_py(py, &info)
    }

    /// IRI (ASTM E1926) of the in-plane track, of each track and MRI/HRI for two tracks, per
    /// segment of `segment_m` m if given; on the uniform grid `info` uses.
    fn iri<'py>(&self, py: Python<'py>, segment_m: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let p = std::sync::Arc::clone(&self.inner.profile);
        let iri = crate::convert::detach(py, move || {
            let (u, _) = p.on_uniform_grid()?;
            ProfileIri::of(&u, segment_m)
        })
        .py()?;
        to_py(py, &iri)
    }

    /// The displacement PSD (Welch bins, one-third-octave bands, ISO 8608 fit and class bands)
    /// with the number lists as numpy arrays.
    fn psd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let psd = self.road_psd(py)?;
        let d = to_py(py, &psd)?;
        let dict = d.cast::<PyDict>()?;
        for (key, v) in [
            ("n_cycles_m", &psd.n_cycles_m),
            ("psd_m3", &psd.psd_m3),
            ("band_n_cycles_m", &psd.band_n_cycles_m),
            ("band_psd_m3", &psd.band_psd_m3),
            ("fit_psd_m3", &psd.fit_psd_m3),
        ] {
            dict.set_item(key, array1(py, v))?;
        }
        dict.set_item("band_in_fit", PyArray1::from_slice(py, &psd.band_in_fit))?;
        Ok(d)
    }

    /// The ISO 8608 fit: Gd(n0), waviness w, class, and the class at w = 2; an error saying why
    /// when the profile allows no fit.
    fn classify<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let fit = self.road_psd(py)?.iso8608_fit().py()?;
        to_py(py, &fit)
    }

    /// The profile as text ERD (elevations in m, exact), `title` as its TITLE.
    fn to_erd_string(&self, title: &str) -> PyResult<String> {
        ProfileFormat::Erd.to_text(self.profile(), title).py()
    }

    /// Write the profile as text ERD (see `to_erd_string`), safely.
    fn to_erd(&self, path: PathBuf, title: &str) -> PyResult<()> {
        let text = ProfileFormat::Erd.to_text(self.profile(), title).py()?;
        crate::convert::write_output(&path, &self.files, text.as_bytes())
    }

    /// Distance along the road, m (a copy).
    #[getter]
    fn distance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.profile().distance_m)
    }

    /// Elevation of the in-plane track (the average of two tracks), m (a copy).
    #[getter]
    fn elevation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.profile().elevation_m)
    }

    /// The left track of a two-track road, m, or None.
    #[getter]
    fn left<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.profile().tracks_m.as_ref().map(|(l, _)| array1(py, l))
    }

    /// The right track of a two-track road, m, or None.
    #[getter]
    fn right<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.profile().tracks_m.as_ref().map(|(_, r)| array1(py, r))
    }

    /// True if sweeps can rebuild this road with another seed or class (a synthetic road made by
    /// `iso8608` or `default`, then at most one bump and one band-pass, in that order).
    #[getter]
    fn synthetic(&self) -> bool {
        self.inner.is_synthetic()
    }

    /// True for a two-track road.
    #[getter]
    fn two_track(&self) -> bool {
        self.profile().tracks_m.is_some()
    }

    /// Where the profile came from.
    #[getter]
    fn source(&self) -> String {
        self.profile().source.clone()
    }

    /// A one-line description (names the synthetic default road as such).
    #[getter]
    fn description(&self) -> String {
        self.inner.describe()
    }

    /// Length covered, m.
    #[getter]
    fn length(&self) -> f64 {
        self.profile().length()
    }

    /// Point spacing, m (the median interval of a non-uniform profile).
    #[getter]
    fn spacing(&self) -> f64 {
        self.profile().spacing()
    }

    /// First and last distance, m.
    #[getter]
    fn span(&self) -> (f64, f64) {
        self.profile().span()
    }

    /// Elevation at distance `x` (m) by linear interpolation; outside the profile is an error.
    fn elevation_at(&self, x: f64) -> PyResult<f64> {
        self.profile().elevation_at(x).ok_or_else(|| {
            let (a, b) = self.profile().span();
            invalid(
                "distance (m)",
                x,
                &format!("within the profile, {a}..{b} m"),
            )
        })
    }

    /// The profile as CSV text (`distance_m,elevation_m[,elevation_right_m]`, elevations to
    /// 1e-12 m), each line of `comment` written as a `#` line first.
    fn to_csv_string(&self, comment: &str) -> String {
        road::profile_to_csv_string(self.profile(), comment)
    }

    /// Write the profile as CSV (see `to_csv_string`), safely (a temporary file renamed into
    /// place).
    fn to_csv(&self, path: PathBuf, comment: &str) -> PyResult<()> {
        let text = road::profile_to_csv_string(self.profile(), comment);
        crate::convert::write_output(&path, &self.files, text.as_bytes())
    }

    fn __len__(&self) -> usize {
        self.profile().distance_m.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyRoad>()
            .is_ok_and(|o| *o.get().inner.profile == *self.inner.profile)
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.profile().span();
        format!(
            "busdyn.Road({:?}, {} points, {a}..{b} m{})",
            self.profile().source,
            self.profile().distance_m.len(),
            if self.profile().tracks_m.is_some() {
                ", two tracks"
            } else {
                ""
            }
        )
    }
}
