//! busdyn's figures and its study report, shared by the CLI (`busdyn simulate --plot`,
//! `busdyn sweep --plot`, `busdyn report`) and Python (`busdyn.report`).
//!
//! - [`figures`]: what a figure file is ([`NamedFigure`]: a file stem, a caption naming the
//!   paper's figure it reproduces, the data range it shows) and how it is written;
//! - [`run_figures`]: the time histories and PSDs of one run;
//! - [`overlays`]: the paper's one-at-a-time overlays (Figs. 6, 7, 8, 10, 11), re-simulating
//!   only the few cases on the stiffness and damping lines through nominal;
//! - [`heat_maps`]: the response surfaces over stiffness × damping (Figs. 9, 12, 13);
//! - [`study`] and [`html`]: the whole study as one self-contained HTML file.
//!
//! Every number comes from busdyn-core; this crate arranges and draws (busdyn-plot). See
//! docs/plots.md for which file reproduces which figure of Sekulić et al. (2021).

pub mod figures;
pub mod heat_maps;
pub mod html;
pub mod overlays;
pub mod run_figures;
pub mod study;

pub use figures::{
    FigureFormat, NamedFigure, PanelRange, figure_format, plot_error, write_figure,
    write_figure_file,
};
pub use heat_maps::{HeatMaps, heat_maps, heat_maps_of, replicate_heat_maps, spectral_heat_maps};
pub use overlays::sweep_overlays;
pub use run_figures::{road_figure, run_figures};
pub use study::{Provenance, Study, StudyReport, build_report};
