//! `busdyn.Road`: a longitudinal road profile (core [`Profile`]) from CSV, arrays, ISO 8608 or
//! the shipped default road, with features and filters. Immutable: every operation returns a
//! new `Road`.

use std::path::PathBuf;
use std::sync::Arc;

use busdyn_core::road::{self, Bump, Iso8608, MovingAverageBandPass, Profile, RoadClass, RoadSpec};
use busdyn_core::sweep::RoadSource;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{CoreResult, array1, core_err, invalid, vec_f64};

/// A longitudinal road profile: elevation against distance (one track, or two whose average
/// drives the in-plane model). Immutable; `with_bump` and `bandpass` return new roads.
#[pyclass(name = "Road", module = "busdyn", frozen)]
pub struct PyRoad {
    /// The core profile (shared, never mutated).
    pub inner: Arc<Profile>,
    /// The synthetic recipe that rebuilds this profile (ISO 8608 track, then an optional bump,
    /// then an optional band-pass), so sweeps can vary its seed or class; `None` for measured
    /// or array profiles and for edits the recipe cannot express.
    pub spec: Option<RoadSpec>,
}

impl PyRoad {
    fn wrap(p: Profile, spec: Option<RoadSpec>) -> Self {
        Self {
            inner: Arc::new(p),
            spec,
        }
    }

    /// The road to drive: the given one, or the default road.
    pub fn from_arg(road: Option<&Bound<'_, PyRoad>>) -> Arc<Profile> {
        match road {
            Some(r) => Arc::clone(&r.get().inner),
            None => default_profile(),
        }
    }

    /// The road of a sweep: the recipe when there is one (so seed and class axes can rebuild
    /// it), the fixed profile otherwise; the default road if None.
    pub fn sweep_source(road: Option<&Bound<'_, PyRoad>>) -> RoadSource {
        match road {
            None => RoadSource::default_road(),
            Some(r) => match &r.get().spec {
                Some(s) => RoadSource::Synthetic(s.clone()),
                None => RoadSource::Fixed((*r.get().inner).clone()),
            },
        }
    }
}

/// The default road, parsed once and shared.
fn default_profile() -> Arc<Profile> {
    static ROAD: std::sync::OnceLock<Arc<Profile>> = std::sync::OnceLock::new();
    Arc::clone(ROAD.get_or_init(|| Arc::new(road::default_road().clone())))
}

#[pymethods]
impl PyRoad {
    /// The shipped default road: a synthetic stand-in for the paper's measured road (ISO 8608
    /// class A, seed 2021, 4 cm x 8 m cosine bump at 80 m, band-pass 0.74-44.44 m).
    #[staticmethod]
    fn default() -> Self {
        Self {
            inner: default_profile(),
            spec: Some(RoadSpec::default_road()),
        }
    }

    /// Read a CSV profile `distance_m,elevation_m[,elevation_right_m]` (header required).
    #[staticmethod]
    fn from_csv(path: PathBuf) -> PyResult<Self> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            core_err(busdyn_core::BusdynError::Io {
                action: "read".into(),
                file: source.clone(),
                message: e.to_string(),
            })
        })?;
        Ok(Self::wrap(
            road::profile_from_csv_str(&text, &source).py()?,
            None,
        ))
    }

    /// Parse CSV text (the format of `from_csv`).
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_csv_string(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self::wrap(
            road::profile_from_csv_str(text, source).py()?,
            None,
        ))
    }

    /// A profile from arrays: strictly increasing `distance` (m) and `elevation` (m); with
    /// `right`, `elevation` is the left track and the model is driven by their average.
    #[staticmethod]
    #[pyo3(signature = (distance, elevation, right = None, source = "arrays"))]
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
        Ok(Self::wrap(p, None))
    }

    /// A synthetic ISO 8608 road: class `"A"`..`"H"` (geometric-mean Gd(n0)) or an explicit
    /// `gd_n0` (m^3); waviness w; seed; length and point spacing (m); band `n_min..n_max`
    /// (cycles/m, `n_max` defaults to min(2.83, 1/(2 spacing))). Neither class nor gd_n0: class A.
    #[staticmethod]
    #[pyo3(signature = (road_class = None, *, gd_n0 = None, waviness = 2.0, seed = 1, length = 250.0, spacing = 0.05, n_min = 0.011, n_max = None))]
    #[allow(clippy::too_many_arguments)]
    fn iso8608(
        py: Python<'_>,
        road_class: Option<&str>,
        gd_n0: Option<f64>,
        waviness: f64,
        seed: i64,
        length: f64,
        spacing: f64,
        n_min: f64,
        n_max: Option<f64>,
    ) -> PyResult<Self> {
        let class = road_class.map(str::parse::<RoadClass>).transpose().py()?;
        let gd = match (class, gd_n0) {
            (Some(c), None) => c.gd_n0(),
            (None, Some(g)) => g,
            (None, None) => RoadClass::A.gd_n0(),
            (Some(c), Some(g)) => {
                return Err(invalid(
                    "ISO 8608 road",
                    format!("class {c} and gd_n0 {g}"),
                    "either a class or gd_n0, not both",
                ));
            }
        };
        if seed < 0 {
            return Err(invalid("ISO 8608 seed", seed, "a non-negative integer"));
        }
        let mut iso = Iso8608::class(RoadClass::A, length, spacing, seed as u64);
        iso.gd_n0 = gd;
        iso.waviness = waviness;
        iso.n_min = n_min;
        iso.n_max = match n_max {
            Some(n) => n,
            None => iso.n_max.min(0.5 / spacing),
        };
        let p = py.detach(move || iso.generate()).py()?;
        let spec = RoadSpec {
            iso,
            class,
            bump: None,
            bandpass: None,
            zero_start: false,
        };
        Ok(Self::wrap(p, Some(spec)))
    }

    /// This road with a cosine bump of `height` (m; negative: a pothole) and base `length` (m)
    /// centred at `center` (m along the profile) added to every track.
    #[pyo3(signature = (height, length = 8.0, center = 80.0))]
    fn with_bump(&self, height: f64, length: f64, center: f64) -> PyResult<Self> {
        let b = Bump {
            height_m: height,
            length_m: length,
            center_m: center,
        };
        let spec = self
            .spec
            .as_ref()
            .filter(|s| s.bump.is_none() && s.bandpass.is_none())
            .map(|s| RoadSpec {
                bump: Some(b),
                ..s.clone()
            });
        Ok(Self::wrap(b.apply(&self.inner).py()?, spec))
    }

    /// This road through the moving-average band-pass that keeps wavelengths `short..long` (m);
    /// the paper's band is 0.74-44.44 m (1-30 Hz at 80 km/h).
    #[pyo3(signature = (short = 0.74, long = 44.44))]
    fn bandpass(&self, py: Python<'_>, short: f64, long: f64) -> PyResult<Self> {
        let f = MovingAverageBandPass {
            short_m: short,
            long_m: long,
        };
        let p = Arc::clone(&self.inner);
        let spec = self
            .spec
            .as_ref()
            .filter(|s| s.bandpass.is_none())
            .map(|s| RoadSpec {
                bandpass: Some(f),
                ..s.clone()
            });
        Ok(Self::wrap(py.detach(move || f.apply(&p)).py()?, spec))
    }

    /// Distance along the road, m (a copy).
    #[getter]
    fn distance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.distance_m)
    }

    /// Elevation of the in-plane track (the average of two tracks), m (a copy).
    #[getter]
    fn elevation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.elevation_m)
    }

    /// The left track of a two-track road, m, or None.
    #[getter]
    fn left<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.tracks_m.as_ref().map(|(l, _)| array1(py, l))
    }

    /// The right track of a two-track road, m, or None.
    #[getter]
    fn right<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.tracks_m.as_ref().map(|(_, r)| array1(py, r))
    }

    /// True if sweeps can rebuild this road with another seed or class (a synthetic road made by
    /// `iso8608` or `default`, then at most one bump and one band-pass, in that order).
    #[getter]
    fn synthetic(&self) -> bool {
        self.spec.is_some()
    }

    /// True for a two-track road.
    #[getter]
    fn two_track(&self) -> bool {
        self.inner.tracks_m.is_some()
    }

    /// Where the profile came from.
    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    /// A one-line description (names the synthetic default road as such).
    #[getter]
    fn description(&self) -> String {
        self.inner.describe()
    }

    /// Length covered, m.
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// Mean point spacing, m.
    #[getter]
    fn spacing(&self) -> f64 {
        self.inner.mean_spacing()
    }

    /// First and last distance, m.
    #[getter]
    fn span(&self) -> (f64, f64) {
        self.inner.span()
    }

    /// Elevation at distance `x` (m) by linear interpolation; outside the profile is an error.
    fn elevation_at(&self, x: f64) -> PyResult<f64> {
        self.inner.elevation_at(x).ok_or_else(|| {
            let (a, b) = self.inner.span();
            invalid(
                "distance (m)",
                x,
                &format!("within the profile, {a}..{b} m"),
            )
        })
    }

    /// The profile as CSV text (`distance_m,elevation_m[,elevation_right_m]`, elevations to
    /// 1e-12 m), each line of `comment` written as a `#` line first.
    #[pyo3(signature = (comment = ""))]
    fn to_csv_string(&self, comment: &str) -> String {
        road::profile_to_csv_string(&self.inner, comment)
    }

    /// Write the profile as CSV (see `to_csv_string`).
    #[pyo3(signature = (path, comment = ""))]
    fn to_csv(&self, path: PathBuf, comment: &str) -> PyResult<()> {
        let text = road::profile_to_csv_string(&self.inner, comment);
        std::fs::write(&path, text).map_err(|e| {
            core_err(busdyn_core::BusdynError::Io {
                action: "write".into(),
                file: path.display().to_string(),
                message: e.to_string(),
            })
        })
    }

    fn __len__(&self) -> usize {
        self.inner.distance_m.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyRoad>()
            .is_ok_and(|o| *o.get().inner == *self.inner)
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.inner.span();
        format!(
            "busdyn.Road({:?}, {} points, {a}..{b} m{})",
            self.inner.source,
            self.inner.distance_m.len(),
            if self.inner.tracks_m.is_some() {
                ", two tracks"
            } else {
                ""
            }
        )
    }
}
