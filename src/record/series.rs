//! Buffered scalar series, sent in bulk with `send_columns`.
//!
//! Logging a scalar row by row costs a few microseconds (one batcher row each); a simulation
//! step has ~10 µs to spare for recording. Buffering and sending one column chunk every
//! fraction of a second amortises the cost to a vector push.

use rerun::{RecordingStream, Scalars, SeriesLines, TimeColumn};

use super::chunks::send_static;
use super::error::{RecordError, Result};
use super::style::Rgba;

/// Name of the episode timeline (duration, seconds of simulated time).
pub const SIM_TIME: &str = "sim_time";
/// Name of the optimiser timeline (sequence, one step per iteration).
pub const ITERATION: &str = "iteration";

/// Values of one scalar entity, time stamps kept by the caller (shared between series).
#[derive(Debug)]
pub(crate) struct Series {
    path: String,
    values: Vec<f64>,
}

impl Series {
    /// Declares the series and logs its line style once, statically.
    pub(crate) fn new(rec: &RecordingStream, path: String, name: &str, color: Rgba) -> Result<Self> {
        send_static(rec, &path, &series_style(name, color, 1.5))?;
        Ok(Self { path, values: Vec::new() })
    }

    /// Appends one sample.
    pub(crate) fn push(&mut self, value: f64) {
        self.values.push(value);
    }

    /// Sends the buffered values at `times` (same length) and clears the buffer.
    pub(crate) fn send(&mut self, rec: &RecordingStream, times: &[f64]) -> Result<()> {
        if self.values.is_empty() {
            return Ok(());
        }
        send_scalars(rec, &self.path, TimeColumn::new_duration_secs(SIM_TIME, times.iter().copied()), &self.values)?;
        self.values.clear();
        Ok(())
    }
}

/// A series with its own time stamps (for scalars logged at irregular times).
#[derive(Debug)]
pub(crate) struct TimedSeries {
    times: Vec<f64>,
    series: Series,
}

impl TimedSeries {
    /// See [`Series::new`].
    pub(crate) fn new(rec: &RecordingStream, path: String, name: &str, color: Rgba) -> Result<Self> {
        Ok(Self { times: Vec::new(), series: Series::new(rec, path, name, color)? })
    }

    /// Appends one sample at time `t`.
    pub(crate) fn push(&mut self, t: f64, value: f64) {
        self.times.push(t);
        self.series.push(value);
    }

    /// Sends and clears the buffer.
    pub(crate) fn send(&mut self, rec: &RecordingStream) -> Result<()> {
        self.series.send(rec, &self.times)?;
        self.times.clear();
        Ok(())
    }
}

/// Line style of a plotted series.
pub(crate) fn series_style(name: &str, color: Rgba, width: f32) -> SeriesLines {
    SeriesLines::new().with_names([name]).with_colors([color]).with_widths([width])
}

/// Sends `values` as one scalar column chunk on `time`.
pub(crate) fn send_scalars(rec: &RecordingStream, path: &str, time: TimeColumn, values: &[f64]) -> Result<()> {
    let columns = Scalars::new(values.iter().copied()).columns_of_unit_batches().map_err(RecordError::rerun)?;
    rec.send_columns(path, [time], columns).map_err(RecordError::rerun)
}
