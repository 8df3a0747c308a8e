//! The plant's state as the paper's 18 joints see it, for a robot whose joints are not the
//! paper's in name, order or sign, or that has more ([`JointLayout`]): the sensors, the
//! stabiliser, the controllers and the metrics work on this view; the torques go back to the
//! plant's joints, and the held joints get their hold PD ([`Hold`]).

use nalgebra::{DVector, Quaternion, UnitQuaternion, Vector3};

use super::plant::SimState;
use super::stand::Hold;
use crate::control::NUM_JOINTS;
use crate::model::Model;
use crate::robot::JointLayout;

/// Buffers of the view, reused every step.
pub(super) struct PaperView {
    /// The configuration: the base's coordinates, then the 18 paper joints.
    pub q: DVector<f64>,
    /// The velocity: the base's, then the 18 paper joints'.
    pub v: DVector<f64>,
    /// The plant's applied torques in the paper's order.
    pub applied: [f64; NUM_JOINTS],
    /// The torques for the plant's joints.
    command: Vec<f64>,
    hold: Hold,
    base: (usize, usize),
    /// The base's rotation in the torso frame, when it is not the identity (a robot facing −x
    /// of its base frame): the view's base is the torso, facing the walk.
    turn: Option<UnitQuaternion<f64>>,
}

impl PaperView {
    /// The view of `model`'s state, with the hold PD sized for time step `dt`, its base turned
    /// by `turn` ([`crate::gait::Legs::turn`]) into the torso frame.
    pub fn new(model: &Model, dt: f64, turn: UnitQuaternion<f64>) -> PaperView {
        let base = (model.base_nq(), model.base_nv());
        PaperView {
            q: DVector::zeros(base.0 + NUM_JOINTS),
            v: DVector::zeros(base.1 + NUM_JOINTS),
            applied: [0.0; NUM_JOINTS],
            command: vec![0.0; model.njoints()],
            hold: Hold::new(model, dt),
            base,
            turn: (turn != UnitQuaternion::identity()).then_some(turn),
        }
    }

    /// Reads `state` into the view.
    pub fn read(&mut self, layout: &JointLayout, state: &SimState) {
        let (nq, nv) = self.base;
        self.q.as_mut_slice()[..nq].copy_from_slice(&state.q.as_slice()[..nq]);
        self.v.as_mut_slice()[..nv].copy_from_slice(&state.v.as_slice()[..nv]);
        layout.to_paper(&state.q.as_slice()[nq..], &mut self.q.as_mut_slice()[nq..]);
        layout.to_paper(&state.v.as_slice()[nv..], &mut self.v.as_mut_slice()[nv..]);
        if let (Some(turn), 7, 6) = (self.turn, nq, nv) {
            // Torso = base · turn⁻¹; body-frame vectors turn with it (x_torso = turn · x_base).
            let q = &mut self.q;
            let base = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
            let torso = base * turn.inverse();
            (q[3], q[4], q[5], q[6]) = (torso.i, torso.j, torso.k, torso.w);
            let v = &mut self.v;
            let (lin, ang) = (turn * Vector3::new(v[0], v[1], v[2]), turn * Vector3::new(v[3], v[4], v[5]));
            (v[0], v[1], v[2], v[3], v[4], v[5]) = (lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        }
    }

    /// The plant's joint torques for the paper joints' `paper` torques, the held joints' from
    /// their hold PD at `state`.
    pub fn command(&mut self, layout: &JointLayout, paper: &[f64], state: &SimState) -> &[f64] {
        let (nq, nv) = self.base;
        let (q, v) = (&state.q.as_slice()[nq..], &state.v.as_slice()[nv..]);
        for &j in &layout.held {
            self.command[j] = self.hold.kp[j] * (self.hold.target[j] - q[j]) - self.hold.kd[j] * v[j];
        }
        layout.to_model(paper, &mut self.command);
        &self.command
    }

    /// The plant's `applied` joint torques in the paper's order.
    pub fn applied(&mut self, layout: &JointLayout, applied: &[f64]) -> &[f64; NUM_JOINTS] {
        layout.to_paper(applied, &mut self.applied);
        &self.applied
    }
}
