//! `gaitlab model`: what the robot model is.

use std::path::Path;

use anyhow::Result;
use serde::Serialize;

use super::inputs::load_model;
use crate::algorithm::center_of_mass;
use crate::model::{Data, Model};

/// A summary of a model, as printed by `gaitlab model`.
#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// URDF robot name.
    pub name: String,
    /// Base degrees of freedom (6 for a floating base).
    pub base_dof: usize,
    /// Actuated joints.
    pub actuated_dof: usize,
    /// Configuration size nq.
    pub nq: usize,
    /// Velocity size nv.
    pub nv: usize,
    /// Total mass (kg).
    pub total_mass_kg: f64,
    /// Centre of mass at the zero pose, base frame at the origin (m).
    pub com_at_zero_pose_m: [f64; 3],
    /// Joints in coordinate order, with limits.
    pub joints: Vec<JointSummary>,
}

/// One actuated joint.
#[derive(Debug, Serialize)]
pub struct JointSummary {
    /// Index in the joint part of q.
    pub index: usize,
    /// URDF name.
    pub name: String,
    /// Lower, upper position limit (rad).
    pub limits_rad: [f64; 2],
    /// Effort limit (N·m).
    pub effort_nm: f64,
}

/// Summarises `model`.
pub fn summary(model: &Model) -> ModelSummary {
    let q0 = model.neutral_configuration();
    let com = center_of_mass(model, &mut Data::new(model), &q0);
    ModelSummary {
        name: model.name.clone(),
        base_dof: model.base_nv(),
        actuated_dof: model.njoints(),
        nq: model.nq(),
        nv: model.nv(),
        total_mass_kg: model.total_mass(),
        com_at_zero_pose_m: [com.x, com.y, com.z],
        joints: model
            .joints
            .iter()
            .enumerate()
            .map(|(index, j)| JointSummary {
                index,
                name: j.name.clone(),
                limits_rad: [j.limits.lower, j.limits.upper],
                effort_nm: j.limits.effort,
            })
            .collect(),
    }
}

/// `gaitlab model [--urdf PATH] [--json]`.
pub fn model(urdf: Option<&Path>, json: bool) -> Result<()> {
    let s = summary(&load_model(urdf)?);
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    println!("{}: {} actuated joints + {} base DOF (nq = {}, nv = {})", s.name, s.actuated_dof, s.base_dof, s.nq, s.nv);
    println!(
        "total mass {:.3} kg, centre of mass at the zero pose ({:.4}, {:.4}, {:.4}) m",
        s.total_mass_kg, s.com_at_zero_pose_m[0], s.com_at_zero_pose_m[1], s.com_at_zero_pose_m[2]
    );
    println!("{:>3}  {:<18} {:>16}  {:>7}", "q", "joint", "limits (rad)", "effort");
    for j in &s.joints {
        println!(
            "{:>3}  {:<18} [{:>6.2}, {:>5.2}]  {:>5.1} N·m",
            j.index, j.name, j.limits_rad[0], j.limits_rad[1], j.effort_nm
        );
    }
    Ok(())
}
