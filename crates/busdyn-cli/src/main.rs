//! `busdyn`: the command-line face of busdyn-core (see the `busdyn_cli` library).

use std::process::ExitCode;

// Runs and sweeps allocate and free megabytes of time histories; the system allocator hands
// them back to the OS and page-faults them in again every run (~500 faults per nominal run),
// mimalloc keeps them.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    // Ctrl-C, SIGTERM and SIGHUP (ctrlc's `termination` feature) ask the command to stop
    // cleanly (temporary files removed, exit code 130).
    let _ = ctrlc::set_handler(busdyn_cli::interrupt);
    let code = busdyn_cli::run(std::env::args_os());
    ExitCode::from(u8::try_from(code).unwrap_or(1))
}
