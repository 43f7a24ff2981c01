//! Translation between Python objects and core values: core errors raised as the exception
//! classes of `busdyn._errors`, integers checked against the core's ranges, long calls that
//! stay interruptible by Ctrl-C, numpy arrays in (any numeric dtype, any strides, checked for
//! shape and finiteness) and out.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

use busdyn_core::BusdynError as CoreError;
use nalgebra::{Dim, Matrix, RawStorage};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyString};

/// The module that defines busdyn's exception classes.
fn errors(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    MODULE
        .get_or_try_init(py, || Ok(py.import("busdyn._errors")?.unbind()))
        .map(|m| m.bind(py))
}

/// errno for the kinds of I/O failure a user meets (the rest stay `None`).
fn errno_of(kind: std::io::ErrorKind) -> Option<i32> {
    use std::io::ErrorKind as K;
    Some(match kind {
        K::NotFound => 2,
        K::PermissionDenied => 13,
        K::AlreadyExists => 17,
        K::IsADirectory => 21,
        K::InvalidInput => 22,
        K::StorageFull => 28,
        K::BrokenPipe => 32,
        _ => return None,
    })
}

/// The Python exception for a core error, built under the GIL.
fn exception(py: Python<'_>, e: &CoreError) -> PyResult<PyErr> {
    let m = errors(py)?;
    let msg = e.to_string();
    let make = |class: &str, attrs: &[(&str, Py<PyAny>)]| -> PyResult<PyErr> {
        let obj = m.getattr(class)?.call1((msg.clone(),))?;
        for (k, v) in attrs {
            obj.setattr(*k, v.bind(py))?;
        }
        Ok(PyErr::from_value(obj))
    };
    let s = |v: &str| -> Py<PyAny> { PyString::new(py, v).into_any().unbind() };
    let f = |v: f64| -> PyResult<Py<PyAny>> { Ok(v.into_pyobject(py)?.into_any().unbind()) };
    match e {
        CoreError::InvalidValue {
            name,
            value,
            allowed,
        } => make(
            "ParameterError",
            &[
                ("key", s(name)),
                ("value", s(value)),
                ("allowed", s(allowed)),
            ],
        ),
        CoreError::File {
            file,
            line,
            message,
        } => {
            let line: Py<PyAny> = if *line == 0 {
                py.None()
            } else {
                line.into_pyobject(py)?.into_any().unbind()
            };
            make(
                "FileError",
                &[
                    ("path", s(file)),
                    ("line", line),
                    ("filename", s(file)),
                    ("strerror", s(message)),
                ],
            )
        }
        CoreError::Io {
            file,
            message,
            kind,
            ..
        } => {
            let class = match kind {
                std::io::ErrorKind::NotFound => "MissingFileError",
                std::io::ErrorKind::PermissionDenied => "FilePermissionError",
                _ => "FileError",
            };
            let errno: Py<PyAny> = match errno_of(*kind) {
                Some(n) => n.into_pyobject(py)?.into_any().unbind(),
                None => py.None(),
            };
            make(
                class,
                &[
                    ("path", s(file)),
                    ("line", py.None()),
                    ("filename", s(file)),
                    ("strerror", s(message)),
                    ("errno", errno),
                ],
            )
        }
        CoreError::RoadTooShort {
            needed_length_m,
            profile_from_m,
            profile_to_m,
            ..
        } => make(
            "RoadTooShortError",
            &[
                ("needed_length_m", f(*needed_length_m)?),
                ("profile_from_m", f(*profile_from_m)?),
                ("profile_to_m", f(*profile_to_m)?),
            ],
        ),
        CoreError::Signal { what, .. } => make("SignalError", &[("what", s(what))]),
        CoreError::Numerical { what, .. } => make("NumericalError", &[("what", s(what))]),
        CoreError::InCase { case, error } => {
            let cause = exception(py, error)?.into_value(py).into_any();
            make("SweepCaseError", &[("case", s(case)), ("cause", cause)])
        }
        CoreError::Interrupted { what } => {
            Ok(PyKeyboardInterrupt::new_err(format!("interrupted: {what}")))
        }
        // A kind of error added to the core later: busdyn's base class, with its message.
        _ => make("BusdynError", &[]),
    }
}

/// Raise a core error as its `busdyn` exception class, with the core's message.
pub fn core_err(e: CoreError) -> PyErr {
    Python::attach(|py| {
        exception(py, &e).unwrap_or_else(|import_failed| {
            // Only if busdyn._errors cannot be imported: still a ValueError with the message.
            PyValueError::new_err(format!("{e} (and busdyn._errors failed: {import_failed})"))
        })
    })
}

/// A Python integer as an `i64` in `min..=max`, or a `ParameterError` naming `name` and the
/// range (also for integers too large for the engine, `True`/`False`, floats and strings).
pub fn int_in(obj: &Bound<'_, PyAny>, name: &str, min: i64, max: i64) -> PyResult<i64> {
    let allowed = format!("a whole number from {min} to {max}");
    if obj.is_instance_of::<PyBool>() {
        return Err(invalid(name, repr_of(obj), &allowed));
    }
    match obj.extract::<i64>() {
        Ok(v) if (min..=max).contains(&v) => Ok(v),
        _ => Err(invalid(name, repr_of(obj), &allowed)),
    }
}

/// A Python number as an `f64` for the value called `name`, or a `ParameterError` naming it:
/// strings and `True`/`False` are refused (a bool is an int to Python, so `c_fa=True` would
/// otherwise be read as 1 N/m).
pub fn float_of(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyString>() {
        return Err(invalid(name, repr_of(obj), "a number, not a string"));
    }
    if obj.is_instance_of::<PyBool>() || is_numpy_bool(obj)? {
        return Err(invalid(
            name,
            repr_of(obj),
            "a number, not a bool (True/False would be read as 1/0)",
        ));
    }
    obj.extract::<f64>()
        .map_err(|_| invalid(name, repr_of(obj), "a number"))
}

/// Whether `obj` is a numpy bool scalar (`numpy.bool_`); numpy is only looked up if imported.
fn is_numpy_bool(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    let modules = obj.py().import("sys")?.getattr("modules")?;
    match modules.get_item("numpy") {
        Ok(np) => obj.is_instance(&np.getattr("bool_")?),
        Err(_) => Ok(false),
    }
}

/// Run `work` on a worker thread with the GIL released while the calling thread watches for
/// Ctrl-C. On a signal, `on_interrupt` is called (it tells the core to stop at its next check)
/// and the worker is waited for. Returns the worker's value and the signal's exception
/// (`KeyboardInterrupt`), if one came.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    on_interrupt: impl Fn(),
    work: impl FnOnce() -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    std::thread::scope(|scope| {
        let handle = scope.spawn(work);
        let wait = |until_done: bool| {
            py.detach(|| {
                let deadline = std::time::Instant::now() + Duration::from_millis(50);
                while !handle.is_finished() && (until_done || std::time::Instant::now() < deadline)
                {
                    std::thread::sleep(Duration::from_millis(2));
                }
            })
        };
        let mut signal = None;
        loop {
            wait(false);
            if handle.is_finished() {
                break;
            }
            if let Err(e) = py.check_signals() {
                on_interrupt();
                wait(true);
                signal = Some(e);
                break;
            }
        }
        let value = handle
            .join()
            .map_err(|_| PyValueError::new_err("busdyn: the worker thread panicked"))?;
        Ok((value, signal))
    })
}

/// Write `bytes` to `path` (the core's safe write), refusing to replace any of `inputs`, the
/// files the call's arguments were read from: the one home of the protection the command
/// line gives its own inputs (`busdyn.report('r.csv', road=Road.from_file('r.csv'))` is
/// refused, not a road CSV overwritten with HTML).
pub fn write_output(
    path: &std::path::Path,
    inputs: &[std::path::PathBuf],
    bytes: &[u8],
) -> PyResult<()> {
    let _scope = busdyn_core::io::InputScope::with_inputs(inputs.iter().map(|p| p.as_path()));
    busdyn_core::io::write_bytes(path, bytes).map_err(core_err)
}

/// Run `work` with the GIL released (as `py.detach`), stoppable by Ctrl-C: the core's long
/// loops check for a stop ([`busdyn_core::cancel`]) and, on this thread, ask Python for pending
/// signals at most every [`busdyn_core::cancel::POLL_INTERVAL`]. A signal stops `work` at its
/// next check and its exception (`KeyboardInterrupt`) is returned instead of the value
/// (`.py()` turns a detached core result into the call's result).
pub fn detach<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> Detached<T> {
    let (value, signal) = py.detach(|| {
        let signal: Rc<RefCell<Option<PyErr>>> = Rc::default();
        let seen = Rc::clone(&signal);
        let poll = move || match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *seen.borrow_mut() = Some(e);
                true
            }
        };
        let value = busdyn_core::cancel::watched(poll, work);
        let signal = signal.borrow_mut().take();
        (value, signal)
    });
    Detached(match signal {
        Some(e) => Err(e),
        None => Ok(value),
    })
}

/// The value of a [`detach`]ed call, or the exception of the signal that stopped it.
pub struct Detached<T>(pub PyResult<T>);

/// A `busdyn.BusdynError` with `name = value: allowed`, the core's wording for a bad value.
pub fn invalid(name: &str, value: impl ToString, allowed: &str) -> PyErr {
    core_err(CoreError::invalid(name, value, allowed))
}

/// `?`-friendly conversion of core results.
pub trait CoreResult<T> {
    /// Turn a core error into `busdyn.BusdynError`.
    fn py(self) -> PyResult<T>;
}

impl<T> CoreResult<T> for busdyn_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(core_err)
    }
}

/// The value of a [`detach`]ed core call: its signal's exception, or its own result.
impl<T> CoreResult<T> for Detached<busdyn_core::Result<T>> {
    fn py(self) -> PyResult<T> {
        self.0?.map_err(core_err)
    }
}

/// A Python object's `repr()`, for messages (never fails).
pub fn repr_of(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|_| "<unprintable object>".to_string())
}

/// Turn anything array-like into an owned 1-D `f64` vector.
///
/// Accepts numpy arrays of any real numeric dtype (bool, integer, float), any byte order,
/// strides or alignment, and sequences of numbers; rejects complex, object, string and datetime
/// data, any shape other than 1-D, and NaN or infinite values — each with a `BusdynError` that
/// names the argument. The data are copied, so the caller may release the GIL while using them
/// without racing Python code that mutates the array.
pub fn vec_f64(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    refuse_masked(obj, what)?;
    let fast = obj.cast::<PyArray1<f64>>().ok().filter(|a| a.is_aligned());
    let v = if let Some(a) = fast {
        // Fast path: already aligned float64 in native byte order (any strides).
        a.try_readonly()
            .map_err(|e| invalid(what, "a numpy array", &format!("a readable array ({e})")))?
            .as_array()
            .iter()
            .copied()
            .collect_fallibly(what)?
    } else {
        let arr = as_float64_array(obj, what)?;
        if arr.ndim() != 1 {
            return Err(invalid(
                what,
                format!("an array of shape {}", shape_str(arr.shape())),
                "a 1-D array (use .ravel() or select one column)",
            ));
        }
        arr.cast::<PyArray1<f64>>()
            .map_err(|e| invalid(what, repr_of(obj), &format!("a 1-D float64 array ({e})")))?
            .try_readonly()
            .map_err(|e| invalid(what, "a numpy array", &format!("a readable array ({e})")))?
            .as_array()
            .iter()
            .copied()
            .collect_fallibly(what)?
    };
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(invalid(
            &format!("{what}[{i}]"),
            x,
            "finite numbers (no NaN or infinity)",
        ));
    }
    Ok(v)
}

/// Refuse a numpy masked array: its data would be read as if nothing were masked (the masked
/// entries hold arbitrary values). numpy.ma is only looked up if it has been imported at all.
fn refuse_masked(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<()> {
    let py = obj.py();
    let modules = py.import("sys")?.getattr("modules")?;
    let Ok(ma) = modules.get_item("numpy.ma") else {
        return Ok(());
    };
    if obj.is_instance(&ma.getattr("MaskedArray")?)? {
        return Err(invalid(
            what,
            "a masked array",
            "a plain array: fill or compress it first (a.filled(value) or a.compressed())",
        ));
    }
    Ok(())
}

/// Copying an array into the engine's memory without aborting when the process cannot hold
/// it: the copy is allocated fallibly ([`busdyn_core::limits::try_with_capacity`]).
trait CollectFallibly: ExactSizeIterator<Item = f64> + Sized {
    fn collect_fallibly(self, what: &str) -> PyResult<Vec<f64>> {
        let mut v = busdyn_core::limits::try_with_capacity(
            self.len(),
            &format!("copy of {what}"),
            "a shorter array (or process it in parts)",
        )
        .map_err(core_err)?;
        v.extend(self);
        Ok(v)
    }
}

impl<I: ExactSizeIterator<Item = f64>> CollectFallibly for I {}

/// A fresh aligned, native-order float64 copy of `obj` (`numpy.array(obj, dtype=float64)`),
/// after checking that the data are real numbers.
fn as_float64_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = obj.py();
    if obj.is_instance_of::<PyString>() {
        return Err(invalid(
            what,
            repr_of(obj),
            "an array of numbers, not a string",
        ));
    }
    let np = py.import("numpy")?;
    let raw = np.call_method1("asarray", (obj,)).map_err(|e| {
        invalid(
            what,
            short(&repr_of(obj)),
            &format!("an array of real numbers ({})", e.value(py)),
        )
    })?;
    let raw = raw
        .cast_into::<PyUntypedArray>()
        .map_err(|_| invalid(what, short(&repr_of(obj)), "an array of real numbers"))?;
    let kind = raw.dtype().kind();
    if !matches!(kind, b'b' | b'i' | b'u' | b'f') {
        let dtype = raw
            .dtype()
            .str()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let why = match kind {
            b'c' => "real numbers; it is complex (take .real or abs() first)",
            b'O' => "numbers; it holds Python objects (None or mixed types?)",
            b'U' | b'S' => "numbers; it holds strings",
            b'M' | b'm' => "plain numbers; it holds dates or time deltas",
            _ => "an array of real numbers",
        };
        return Err(invalid(what, format!("an array of dtype {dtype}"), why));
    }
    let conv = np.call_method1("asarray", (raw, "float64")).map_err(|e| {
        invalid(
            what,
            "an array",
            &format!("convertible to float64 ({})", e.value(py)),
        )
    })?;
    conv.cast_into::<PyUntypedArray>()
        .map_err(|_| invalid(what, "an array", "convertible to float64"))
}

/// Shorten long reprs in messages.
fn short(s: &str) -> String {
    if s.chars().count() > 60 {
        let head: String = s.chars().take(57).collect();
        format!("{head}...")
    } else {
        s.to_string()
    }
}

/// A shape as Python prints it: `(3,)`, `(3, 2)`, `()`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A fresh 1-D numpy array holding a copy of `v`.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A fresh C-ordered 2-D numpy array from any nalgebra matrix.
pub fn matrix<'py, R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A fresh `(n, k)` numpy array whose column j is `cols[j]` (all of length n).
pub fn stack_columns<'py>(py: Python<'py>, cols: &[&[f64]]) -> Bound<'py, PyArray2<f64>> {
    let n = cols.first().map_or(0, |c| c.len());
    Array2::from_shape_fn((n, cols.len()), |(i, j)| cols[j][i]).into_pyarray(py)
}
