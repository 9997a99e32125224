//! Generic chart panels, one purpose each, on plain data. Each function takes a small spec
//! struct and returns a standalone SVG document as a `String`; every axis is an [`Axis`]
//! (quantity and unit).

mod broken;
mod common;

pub mod bars;
pub mod boxes;
pub mod classes;
pub mod contours;
pub mod lines;
pub mod scatter;

pub use bars::{
    FrequencyBars, FrequencyBin, Histogram, HistogramWithCurve, frequency_bars,
    histogram_with_curve,
};
pub use boxes::{
    BoxGroup, BoxPlot, BoxStats, PairBracket, box_plot, box_plot_with_pairs, p_value_label,
};
pub use broken::BrokenAxis;
pub use classes::{TwoClassScatter, two_class_scatter};
pub use common::{Axis, Series};
pub use contours::{ContourFrame, ContourOverlay, contour_overlay};
pub use lines::{
    AccuracyCurve, Band, BandLines, Curve, ErrorPoint, ErrorVsTime, MultiLine, Trajectories,
    band_lines, error_vs_time, multi_line, trajectories,
};
pub use scatter::{
    FitSeries, LinearFit, LogLogScatter, ScatterFit, Zone, ZoneShade, ZonesScatter,
    log_log_scatter, scatter_with_fit, zones_scatter,
};
