//! The `busdyn` command inside the wheel: the very same `busdyn_cli::run` as the cargo-built
//! binary, in-process, so options, output bytes, exit codes, the stdout/stderr split and the
//! closed-pipe behaviour are identical. Ctrl-C is watched from the calling thread and handed
//! to the command as its interrupt, which stops it cleanly (exit code 130), as the binary's
//! own handler does.

use pyo3::prelude::*;

use crate::convert::interruptible;

/// Run the command line `argv` (without the program name) and return the exit code.
#[pyfunction]
pub fn cli_main(py: Python<'_>, argv: Vec<String>) -> PyResult<i32> {
    let args: Vec<String> = std::iter::once("busdyn".to_string()).chain(argv).collect();
    let (code, _signal) = interruptible(py, busdyn_cli::interrupt, move || busdyn_cli::run(args))?;
    Ok(code)
}
