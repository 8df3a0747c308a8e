//! Progress bars (indicatif) for the commands that run longer than a second or two.

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;

use crate::gait::Side;
use crate::sim::{Frame, Observer};

/// A progress bar with gaitlab's style: `label [bar] pos/len unit (eta)`.
pub fn bar(len: u64, label: &str, unit: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    let template = format!("{{prefix:>12}} [{{bar:30}}] {{pos}}/{{len}} {unit} ({{eta}})");
    pb.set_style(
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()).progress_chars("=> "),
    );
    pb.set_prefix(label.to_owned());
    pb
}

/// Moves a progress bar (in simulated milliseconds) as an episode runs.
pub struct EpisodeProgress(pub ProgressBar);

impl Observer for EpisodeProgress {
    fn wants_frame(&self, step: u64) -> bool {
        step.is_multiple_of(200)
    }

    fn frame(&mut self, frame: &Frame) {
        self.0.set_position(frame.step);
    }

    fn touchdown(&mut self, _t: f64, _side: Side, _position: Vector3<f64>) {}
}
