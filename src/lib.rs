//! # gaitlab
//!
//! An experiment runner for legged-robot control research. It reproduces, and goes beyond,
//! *An adaptive neuro-fuzzy based on a fractional-order PID design for a two-legged robot with
//! an improved swarm algorithm*: an 18-DOF biped walks a flat floor and climbs and descends
//! stairs under an ANFFOPID controller (trained by ISMA) and an MCIWO-NN baseline, with every
//! episode streamed to Rerun recordings and plain metric files.
//!
//! The modules follow the data flow:
//! `terrain` + `model` → `gait` (footsteps, ZMP preview, IK) → `control` (PID, ANFFOPID,
//! MCIWO-NN) → `algorithm` (floating-base dynamics) + `contact` (parry3d) → `sim` (episode loop)
//! → `balance` (ZMP, support polygon) → `record` (Rerun); `optim` trains controllers.
//!
//! # Generalised coordinates
//! A floating-base model (the biped) has `nq = 7 + n` configuration and `nv = 6 + n` velocity
//! coordinates (Pinocchio free-flyer convention): `q = [p (3, world), quaternion (x, y, z, w),
//! θ (n joint angles)]` and `v = [v_lin (3), ω (3), θ̇ (n)]`, where the base linear velocity of
//! the base frame origin and the angular velocity are both expressed in the **base frame**,
//! linear first. The base acceleration entries of `v̇` are the time derivatives of those
//! body-frame components (the spatial acceleration in the base frame), and
//! [`algorithm::integrate`] advances the base by the SE(3) exponential of the body twist.
//! Joints are numbered depth-first in URDF order, which for `assets/biped.urdf` is
//! legs 0–11 (left then right: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll),
//! arms 12–17 (left then right: shoulder pitch, shoulder roll, elbow); joint `j` moves link
//! `j + 1`, link 0 is the base `torso`. World frame: z up, x forward, gravity `(0, 0, −9.81)`.
//! Axes: yaw +z, roll +x, pitch +y, so hip flexion is negative hip pitch and knee flexion is
//! positive.
//!
//! Dynamics: `M(q) v̇ + b(q, v) + D v = τ + Σ Jᵢᵀ fᵢ` — armature is in `M`, viscous joint
//! damping `D v` is part of the dynamics (never of `τ`), and external forces are world-frame
//! spatial forces about the world origin, one per link (see [`algorithm`]).

pub mod algorithm;
pub mod app;
pub mod balance;
pub mod batch;
pub mod contact;
pub mod control;
pub mod eval;
pub mod gait;
pub mod model;
pub mod optim;
pub mod plot;
pub mod record;
pub mod robot;
pub mod scenario;
pub mod sensing;
pub mod servo;
pub mod shown;
pub mod sim;
pub mod spatial;
pub mod stats;
pub mod terrain;
pub mod toml_error;
pub mod train;
pub mod writable;
