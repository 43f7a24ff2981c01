//! The `busdyn` binary end to end, one module per area; `common` holds the helpers they share.

mod common;

mod assess;
mod cli;
mod freq;
mod hardening;
mod nonlinear;
mod report;
mod roads;
mod stops_and_outputs;
