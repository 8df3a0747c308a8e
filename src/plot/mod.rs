//! PNG figures of the paper's experiments (section 6, Figs. 7–16), drawn with `plotters`.
//!
//! [`Trace`] collects an episode's time series at a reduced rate while it runs;
//! [`chart`] draws generic panels (lines, markers, box plots) and [`figures`] turns traces and
//! the optimiser comparison into the paper's figures. Text uses the DejaVu Sans font compiled
//! into the binary, so plotting never depends on the fonts of the machine.

pub mod boxplot;
pub mod chart;
pub mod figures;
pub mod trace;

pub use trace::{SupportBounds, Trace};

/// Why a figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// plotters failed to draw or to encode the PNG.
    #[error("cannot draw figure `{path}`: {message}")]
    Draw {
        /// The figure's file.
        path: String,
        /// plotters' message.
        message: String,
    },
    /// The embedded font could not be parsed (a corrupt build).
    #[error("the embedded DejaVu Sans font is invalid")]
    Font,
    /// The robot's feet, which the trace follows, cannot be found.
    #[error("the trajectory figures follow the feet: {0}")]
    NoFeet(String),
}
