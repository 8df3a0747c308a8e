//! The robot's control loop, as it runs on the robot: once a control period it reads the
//! sensors, lets the stabiliser correct the plan's references, asks the joint controller for
//! torques, and sends them over the bus, where they arrive after the latency.

use nalgebra::{DVector, Isometry3};

use super::latency::TorqueDelay;
use super::plant::SimState;
use crate::balance::{Correction, Stabilizer};
use crate::contact::ContactPoint;
use crate::control::{ControlInput, Controller, NUM_JOINTS};
use crate::gait::{GaitPlan, GaitSample, PlannedIk};
use crate::sensing::{Readings, Sensors};

/// Sensors, stabiliser, joint controller and bus of one episode.
pub struct ControlLoop<'c> {
    controller: &'c mut dyn Controller,
    sensors: Sensors,
    readings: Readings,
    stabilizer: Option<Stabilizer>,
    planned: Option<&'c PlannedIk>,
    delay: TorqueDelay,
    period_steps: u64,
    period: f64,
    q_ref: [f64; NUM_JOINTS],
    computed: Vec<f64>,
    command: Vec<f64>,
    torque_scale: Option<[f64; NUM_JOINTS]>,
    d_scale: Option<[f64; NUM_JOINTS]>,
}

impl<'c> ControlLoop<'c> {
    /// A loop running `controller` every `period_steps` simulation steps of `dt`, with torques
    /// arriving `latency` periods late. The controller and the stabiliser are reset. `plan` is
    /// the plan the samples come from: the stabiliser reads its [`GaitPlan::planned_ik`] table.
    pub fn new(
        controller: &'c mut dyn Controller,
        sensors: Sensors,
        stabilizer: Option<Stabilizer>,
        plan: &'c GaitPlan,
        period_steps: u64,
        dt: f64,
        latency: usize,
    ) -> Self {
        controller.reset();
        let mut stabilizer = stabilizer;
        if let Some(s) = &mut stabilizer {
            s.reset();
        }
        let planned = stabilizer.as_ref().and_then(|_| plan.planned_ik(dt));
        Self {
            controller,
            sensors,
            readings: Readings::new(NUM_JOINTS),
            stabilizer,
            planned,
            delay: TorqueDelay::new(latency, NUM_JOINTS),
            period_steps: period_steps.max(1),
            period: period_steps.max(1) as f64 * dt,
            q_ref: [0.0; NUM_JOINTS],
            computed: vec![0.0; NUM_JOINTS],
            command: vec![0.0; NUM_JOINTS],
            torque_scale: None,
            d_scale: None,
        }
    }

    /// The same loop with the controller's torques multiplied joint by joint by `scale` before
    /// they go on the bus ([`crate::robot::Walker::torque_scale`]), their derivative terms by
    /// `d_scale` on top ([`crate::robot::Walker::damping_scale`]).
    pub fn with_torque_scale(mut self, scale: [f64; NUM_JOINTS], d_scale: [f64; NUM_JOINTS]) -> Self {
        self.torque_scale = Some(scale);
        self.d_scale = Some(d_scale);
        self
    }

    /// Runs the loop for simulation step `state.step`: at the start of a control period it reads
    /// the sensors and computes a new command; the servos' torques ([`Self::command`]) are held
    /// between periods. `sample` is the plan's sample at `state.t`, `contacts` are the last
    /// step's, `soles` the feet's sole poses; `q`, `v` are the state's configuration and
    /// velocity with the paper's 18 joints last ([`crate::robot::JointLayout`]).
    pub fn update(
        &mut self,
        sample: &GaitSample,
        state: &SimState,
        (q, v): (&DVector<f64>, &DVector<f64>),
        contacts: &[ContactPoint],
        soles: &[Isometry3<f64>; 2],
    ) {
        if state.step.is_multiple_of(self.period_steps) {
            self.sensors.read(q, v, contacts, soles, &mut self.readings);
            self.q_ref = sample.q_des;
            if let Some(s) = &mut self.stabilizer {
                let planned = self.planned.and_then(|p| p.at(state.step, state.t));
                s.correct(sample, &self.readings, self.period, planned, &mut self.q_ref);
            }
            let input = ControlInput {
                t: state.t,
                dt: self.period,
                q: &self.readings.q,
                v: &self.readings.v,
                q_des: &self.q_ref,
                v_des: &sample.v_des,
                d_scale: self.d_scale.as_ref().map_or(&[], |d| &d[..]),
            };
            self.controller.torques(&input, &mut self.computed);
            if let Some(scale) = &self.torque_scale {
                self.computed.iter_mut().zip(scale).for_each(|(tau, s)| *tau *= s);
            }
            self.delay.send(&self.computed, &mut self.command);
        }
    }

    /// The torques commanded to the servos now (after the latency).
    pub fn command(&self) -> &[f64] {
        &self.command
    }

    /// The references the controller tracks now.
    pub fn reference(&self) -> &[f64; NUM_JOINTS] {
        &self.q_ref
    }

    /// The stabiliser's last correction, when it is on.
    pub fn correction(&self) -> Option<&Correction> {
        self.stabilizer.as_ref().map(Stabilizer::correction)
    }

    /// The controller.
    pub fn controller(&self) -> &dyn Controller {
        &*self.controller
    }
}
