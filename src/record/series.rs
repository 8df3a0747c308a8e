//! Scalar series: declared once with a line style, sent in bulk with `send_columns`.
//!
//! Logging a scalar row by row costs a few microseconds (one batcher row each); a simulation
//! step has ~10 µs to spare for recording. Buffering and sending one column chunk every few
//! seconds amortises the cost to a vector push.

use rerun::{Scalars, SeriesLines, TimeColumn};

use super::error::{RecordError, Result};
use super::outbox::Emitter;
use super::style::Rgba;

/// Name of the episode timeline (duration, seconds of simulated time).
pub const SIM_TIME: &str = "sim_time";
/// Name of the optimiser timeline (sequence, one step per iteration).
pub const ITERATION: &str = "iteration";

/// Samples of one multi-instance scalar entity (one line per instance) at irregular times.
#[derive(Debug, Default)]
pub(crate) struct TimedSeries {
    pub(crate) times: Vec<f64>,
    /// `width` values per time, time-major.
    pub(crate) values: Vec<f64>,
    pub(crate) width: usize,
}

impl TimedSeries {
    /// An empty series of `width` instances.
    pub(crate) fn new(width: usize) -> Self {
        Self { times: Vec::new(), values: Vec::new(), width }
    }

    /// Appends one row at time `t` (`values.len()` must be the width).
    pub(crate) fn push(&mut self, t: f64, values: &[f64]) {
        self.times.push(t);
        self.values.extend_from_slice(values);
    }

    /// Sends the rows as one chunk (nothing if empty).
    pub(crate) fn send(&self, e: &mut Emitter, path: &str) -> Result<()> {
        send_rows(e, path, sim_time(&self.times), &self.values, self.width)
    }

    /// Removes the rows, keeping the width and the capacity.
    pub(crate) fn clear(&mut self) {
        self.times.clear();
        self.values.clear();
    }
}

/// Line style of a plotted series.
pub(crate) fn series_style(name: &str, color: Rgba, width: f32) -> SeriesLines {
    SeriesLines::new().with_names([name]).with_colors([color]).with_widths([width])
}

/// Sends `values` (`width` lines per row, row-major; one row per entry of `time`) as one chunk
/// of scalars (nothing if empty).
pub(crate) fn send_rows(e: &mut Emitter, path: &str, time: TimeColumn, values: &[f64], width: usize) -> Result<()> {
    if values.is_empty() {
        return Ok(());
    }
    let columns = Scalars::new(values.iter().copied())
        .columns(std::iter::repeat_n(width, values.len() / width))
        .map_err(RecordError::rerun)?;
    e.send_columns(path, [time], columns)
}

/// The `sim_time` column of `times` (seconds).
pub(crate) fn sim_time(times: &[f64]) -> TimeColumn {
    TimeColumn::new_duration_secs(SIM_TIME, times.iter().copied())
}
