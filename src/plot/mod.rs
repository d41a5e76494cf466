//! PNG charts (plotters, bitmap backend) with titled axes, units and a legend: line charts,
//! grouped bar charts and heat maps. The font is embedded (DejaVu Sans, `assets/fonts`), so plots render the same on every machine.
use std::path::PathBuf;
use std::sync::OnceLock;

use plotters::prelude::*;

pub use bar::{bar_chart, stacked_bar_chart};
pub use heat::{heat_map, HeatMap};
pub use line::line_chart;

mod bar;
mod heat;
mod line;

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (empty: no entry, e.g. repeated reference lines).
    pub name: String,
    /// `(x, y)` points in plot units.
    pub points: Vec<(f64, f64)>,
    /// Dashed (references: road input, limits, static loads) instead of solid.
    pub dashed: bool,
    /// Thin grey reference line (class limits) instead of a palette colour.
    pub grey: bool,
}

impl Series {
    /// A solid line.
    pub fn solid(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            dashed: false,
            grey: false,
        }
    }

    /// A dashed reference line.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            dashed: true,
            grey: false,
        }
    }

    /// A thin grey dashed reference line.
    pub fn grey(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            dashed: true,
            grey: true,
        }
    }
}

/// A chart: title, axis labels with units, its lines, and the x axis scale.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit, e.g. `time [s]`.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic x axis (frequency responses, spectra).
    pub log_x: bool,
    /// Logarithmic y axis (spectra).
    pub log_y: bool,
}

impl Chart {
    /// Where the legend goes: upper right, or lower left for falling spectra.
    fn legend_position(&self) -> SeriesLabelPosition {
        if self.log_y {
            SeriesLabelPosition::LowerLeft
        } else {
            SeriesLabelPosition::UpperRight
        }
    }
}

/// A plot that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The chart has no finite point to draw.
    #[error("chart {title:?} has no finite data")]
    Empty {
        /// Chart title.
        title: String,
    },
    /// The embedded font could not be loaded.
    #[error("the embedded DejaVu Sans font cannot be loaded")]
    Font,
    /// The backend failed (e.g. the file cannot be written).
    #[error("cannot draw {path:?}: {message}")]
    Draw {
        /// Target file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

/// Width of a chart [px].
const WIDTH: u32 = 1200;
/// Height of a chart [px].
const HEIGHT: u32 = 700;
pub(crate) const FONT: &str = "sans-serif";
/// Okabe–Ito colour-blind-safe colours, then darker variants for charts with many lines.
pub(crate) const PALETTE: [RGBColor; 12] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(140, 60, 20),
    RGBColor(90, 40, 140),
    RGBColor(20, 90, 60),
    RGBColor(200, 30, 60),
];

pub(crate) fn register_font() -> Result<(), PlotError> {
    static ONCE: OnceLock<bool> = OnceLock::new();
    let ok = *ONCE.get_or_init(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_ok()
    });
    ok.then_some(()).ok_or(PlotError::Font)
}
