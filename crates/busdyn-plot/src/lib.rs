//! busdyn's figures as SVG and PNG: heat maps with contours (response surfaces over stiffness ×
//! damping), line charts (time histories, PSDs with ISO 8608 class bands, FRFs with a phase
//! panel), scatter plots of designs with a Pareto front, and bar charts (IRI per segment).
//!
//! The crate draws; it computes nothing of the engine. It takes plain slices and labels, checks
//! them (a [`PlotError`] names what is wrong) and returns a [`Figure`]: the SVG text, and a PNG
//! rendered from that same SVG by resvg with the embedded DejaVu Sans, so both files show the
//! same picture on any machine. Writing files is the caller's job. See docs/plots.md.
//!
//! ```
//! use busdyn_plot::{Axis, LineChart, Series};
//! let f = [1.0, 2.0, 5.0, 10.0];
//! let h = [1.0, 1.8, 0.6, 0.2];
//! let fig = LineChart::new("FRF", Axis::log10("frequency f [Hz]"), Axis::log10("|H| [-]"))
//!     .series(Series::new("driver", &f, &h))
//!     .draw()
//!     .unwrap();
//! let png = fig.to_png().unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

mod axes;
mod bars;
mod colour;
mod contour;
mod error;
mod field;
mod figure;
mod font;
mod heatmap;
mod legend;
mod lines;
mod render;
mod scatter;
mod svg;
mod ticks;

pub use axes::{Axis, Scale};
pub use bars::BarChart;
pub use colour::{Colour, DASHES, OKABE_ITO, line_colour, line_dash, viridis};
pub use error::{PlotError, Result};
pub use field::Field;
pub use figure::Figure;
pub use heatmap::{HeatMap, HeatPanel};
pub use lines::{Band, LineChart, RefLine, Series};
pub use scatter::Scatter;
