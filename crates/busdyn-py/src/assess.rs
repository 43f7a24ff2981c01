//! `busdyn.assess`: the core's fuel/CO2 assessment chain for a scenario given as a file, TOML
//! text or a dict, returning the structure `busdyn assess --json` writes.

use std::path::PathBuf;

use busdyn_core::BusdynError;
use busdyn_core::assess::{EXAMPLE_TOML, Scenario, assess as core_assess};
use pyo3::prelude::*;

use crate::convert::{CoreResult, invalid, repr_of};
use crate::metrics::to_py;

/// The scenario `scenario` of kind `kind`: `"file"` (a path: TOML, or JSON for a `.json`
/// name), `"toml"` (TOML text), `"mapping"` (a dict of the scenario's keys) or `"example"`
/// (the example scenario; `scenario` is ignored).
fn scenario_of(kind: &str, scenario: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    match kind {
        "example" => Ok(Scenario::example()),
        "file" => {
            let path: PathBuf = scenario
                .extract()
                .map_err(|_| invalid("scenario file", repr_of(scenario), "a path"))?;
            Scenario::from_path(&path).py()
        }
        "toml" => {
            let text: String = scenario
                .extract()
                .map_err(|_| invalid("scenario text", repr_of(scenario), "a str of TOML"))?;
            Scenario::from_toml_str(&text, "<string>").py()
        }
        // A dict has no lines: the core reports its invalid values by key.
        "mapping" => pythonize::depythonize::<Scenario>(scenario)
            .map_err(|e| BusdynError::invalid("scenario", "dict", e.to_string()))
            .py(),
        other => Err(invalid(
            "scenario kind",
            other,
            "\"file\", \"toml\", \"mapping\" or \"example\"",
        )),
    }
}

/// Run the assessment chain of the scenario `scenario` of kind `kind` (see `scenario_of`) and
/// return what `busdyn assess --json` writes, as plain Python objects. Releases the GIL.
#[pyfunction]
pub fn assess<'py>(
    py: Python<'py>,
    kind: &str,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = scenario_of(kind, scenario)?;
    let a = crate::convert::detach(py, move || core_assess(&s)).py()?;
    to_py(py, &a)
}

/// The commented example scenario (what `busdyn assess --example` writes), TOML text.
#[pyfunction]
pub fn assess_example() -> &'static str {
    EXAMPLE_TOML
}
