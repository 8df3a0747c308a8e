//! What an episode shows its observers (the recorder, a progress bar, the figures' trace).

use nalgebra::{DVector, Isometry3, Vector3};

use crate::balance::{Balance, Correction};
use crate::contact::ContactPoint;
use crate::control::Schedule;
use crate::gait::{GaitSample, Side};

/// Everything an observer (the recorder) may look at after a step.
pub struct Frame<'a> {
    /// Simulated time at the start of the step (s).
    pub t: f64,
    /// Step index.
    pub step: u64,
    /// Configuration at the start of the step.
    pub q: &'a DVector<f64>,
    /// Joint torques the servos applied during the step (N·m).
    pub tau: &'a [f64],
    /// The plan at `t`.
    pub sample: &'a GaitSample,
    /// The joint references the controllers tracked (the plan's, corrected by the stabiliser
    /// when it is on).
    pub q_ref: &'a [f64; 18],
    /// The stabiliser's last correction, when it is on.
    pub correction: Option<&'a Correction>,
    /// Link world placements at `t`.
    pub link_poses: &'a [Isometry3<f64>],
    /// Contact points and forces during the step.
    pub contacts: &'a [ContactPoint],
    /// Measured balance at `t`.
    pub balance: &'a Balance,
    /// Measured centre of mass at `t` (only computed when an observer asks, see
    /// [`Observer::wants_frame`]).
    pub com: Vector3<f64>,
    /// The controller's gain schedule at this step, if it has one.
    pub schedule: Option<Schedule>,
    /// The push on the torso during the step (world force, N), while one acts.
    pub push: Option<Vector3<f64>>,
}

/// Receives the episode as it runs (the recorder implements it).
pub trait Observer {
    /// Whether the observer wants a full [`Frame`] at this step (it may subsample).
    fn wants_frame(&self, step: u64) -> bool;
    /// A full frame.
    fn frame(&mut self, frame: &Frame);
    /// A foot touched down at `position` (sole centre, world) at time `t`.
    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>);
}

/// No observer.
impl Observer for () {
    fn wants_frame(&self, _: u64) -> bool {
        false
    }

    fn frame(&mut self, _: &Frame) {}

    fn touchdown(&mut self, _: f64, _: Side, _: Vector3<f64>) {}
}

/// Two observers fed from one episode (e.g. a recorder and a progress bar).
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn wants_frame(&self, step: u64) -> bool {
        self.0.wants_frame(step) || self.1.wants_frame(step)
    }

    fn frame(&mut self, frame: &Frame) {
        if self.0.wants_frame(frame.step) {
            self.0.frame(frame);
        }
        if self.1.wants_frame(frame.step) {
            self.1.frame(frame);
        }
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        self.0.touchdown(t, side, position);
        self.1.touchdown(t, side, position);
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn wants_frame(&self, step: u64) -> bool {
        (**self).wants_frame(step)
    }

    fn frame(&mut self, frame: &Frame) {
        (**self).frame(frame);
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        (**self).touchdown(t, side, position);
    }
}

impl<O: Observer> Observer for Option<O> {
    fn wants_frame(&self, step: u64) -> bool {
        self.as_ref().is_some_and(|o| o.wants_frame(step))
    }

    fn frame(&mut self, frame: &Frame) {
        if let Some(o) = self {
            o.frame(frame);
        }
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        if let Some(o) = self {
            o.touchdown(t, side, position);
        }
    }
}
