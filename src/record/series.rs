//! Scalar series: declared once with a line style, sent in bulk with `send_columns`.
//!
//! Logging a scalar row by row costs a few microseconds (one batcher row each); a simulation
//! step has ~10 µs to spare for recording. Buffering and sending one column chunk every few
//! seconds amortises the cost to a vector push.

use rerun::{RecordingStream, Scalars, SeriesLines, TimeColumn};

use super::chunks::send_static;
use super::error::{RecordError, Result};
use super::outbox::Outbox;
use super::style::Rgba;

/// Name of the episode timeline (duration, seconds of simulated time).
pub const SIM_TIME: &str = "sim_time";
/// Name of the optimiser timeline (sequence, one step per iteration).
pub const ITERATION: &str = "iteration";

/// Logs the line style of the series at `path` once, statically.
pub(crate) fn declare(out: &Outbox, path: &str, name: &str, color: Rgba) -> Result<()> {
    send_static(out, path, &series_style(name, color, 1.5))
}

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
    pub(crate) fn send(&self, rec: &RecordingStream, path: &str) -> Result<()> {
        if self.times.is_empty() {
            return Ok(());
        }
        let lengths = vec![self.width; self.times.len()];
        let columns = Scalars::new(self.values.iter().copied()).columns(lengths).map_err(RecordError::rerun)?;
        rec.send_columns(path, [sim_time(&self.times)], columns).map_err(RecordError::rerun)
    }

    /// Moves the rows out, keeping the width.
    pub(crate) fn take(&mut self) -> Self {
        Self { times: std::mem::take(&mut self.times), values: std::mem::take(&mut self.values), width: self.width }
    }
}

/// Line style of a plotted series.
pub(crate) fn series_style(name: &str, color: Rgba, width: f32) -> SeriesLines {
    SeriesLines::new().with_names([name]).with_colors([color]).with_widths([width])
}

/// Sends `values` as one scalar column chunk on `time` (nothing if empty).
pub(crate) fn send_scalars(rec: &RecordingStream, path: &str, time: TimeColumn, values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Ok(());
    }
    let columns = Scalars::new(values.iter().copied()).columns_of_unit_batches().map_err(RecordError::rerun)?;
    rec.send_columns(path, [time], columns).map_err(RecordError::rerun)
}

/// The `sim_time` column of `times` (seconds).
pub(crate) fn sim_time(times: &[f64]) -> TimeColumn {
    TimeColumn::new_duration_secs(SIM_TIME, times.iter().copied())
}
