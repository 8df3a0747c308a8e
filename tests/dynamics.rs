//! Whole-model checks of the dynamics part on the biped: algorithms against each other,
//! conservation laws in free flight, loading and error cases.

use gaitlab::algorithm::{
    aba, aba_after_kinematics, center_of_mass, center_of_mass_at, crba, difference, forward_kinematics,
    forward_kinematics_velocity, integrate, kinetic_energy, momentum, nonlinear_effects, potential_energy, rnea,
    rnea_with_forces,
};
use gaitlab::model::{Data, Model, ModelError, ModelOptions, Shape};
use gaitlab::spatial::Force;
use nalgebra::{DVector, UnitQuaternion, Vector3, Vector4};

const SPEC_JOINTS: [&str; 18] = [
    "l_hip_yaw",
    "l_hip_roll",
    "l_hip_pitch",
    "l_knee",
    "l_ankle_pitch",
    "l_ankle_roll",
    "r_hip_yaw",
    "r_hip_roll",
    "r_hip_pitch",
    "r_knee",
    "r_ankle_pitch",
    "r_ankle_roll",
    "l_shoulder_pitch",
    "l_shoulder_roll",
    "l_elbow",
    "r_shoulder_pitch",
    "r_shoulder_roll",
    "r_elbow",
];

fn biped_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/biped.urdf")
}

/// The biped with default options (floating base, armature 0.011).
fn biped() -> Model {
    Model::from_urdf_file(biped_path(), &ModelOptions::default()).expect("biped.urdf loads")
}

/// SplitMix64: a tiny deterministic generator so the tests need no extra dependency.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    fn vector(&mut self, n: usize, scale: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.uniform(-scale, scale))
    }
    /// A configuration with a random base pose and joint angles within the limits.
    fn configuration(&mut self, model: &Model) -> DVector<f64> {
        let mut q = model.neutral_configuration();
        let quat = UnitQuaternion::from_quaternion(nalgebra::Quaternion::from(Vector4::new(
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
        )));
        for k in 0..3 {
            q[k] = self.uniform(-1.0, 1.0);
        }
        q.fixed_rows_mut::<4>(3).copy_from(&quat.coords);
        for (j, joint) in model.joints.iter().enumerate() {
            q[7 + j] = self.uniform(joint.limits.lower, joint.limits.upper);
        }
        q
    }
    /// One world-frame force per link, applied at a point near the robot.
    fn forces(&mut self, model: &Model) -> Vec<Force> {
        (0..model.nlinks())
            .map(|_| {
                let point = Vector3::from_fn(|_, _| self.uniform(-0.5, 0.5));
                let force = Vector3::from_fn(|_, _| self.uniform(-5.0, 5.0));
                Force::at_point(&point, &force)
            })
            .collect()
    }
}

fn relative_error(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1e-12)
}

#[test]
fn biped_has_spec_structure() {
    let model = biped();
    assert_eq!(model.joint_names(), SPEC_JOINTS);
    assert_eq!((model.nq(), model.nv(), model.njoints(), model.nlinks()), (25, 24, 18, 19));
    assert_eq!(model.links[0].name, "torso");
    assert!((model.total_mass() - 3.12).abs() < 1e-12, "{}", model.total_mass());
    for (j, joint) in model.joints.iter().enumerate() {
        assert!(model.links[j + 1].parent.is_some_and(|p| p <= j), "parents come first");
        assert_eq!((joint.limits.effort, joint.limits.velocity), (4.1, 4.8));
        assert_eq!((joint.damping, joint.armature), (0.05, 0.011));
    }
    let knee = &model.joints[model.joint_index("r_knee").unwrap()];
    assert_eq!((knee.limits.lower, knee.limits.upper), (0.0, 2.3));
    let roll = &model.joints[model.joint_index("r_shoulder_roll").unwrap()];
    assert_eq!((roll.limits.lower, roll.limits.upper), (-1.6, 0.3));
    assert!(model.links.iter().all(|l| !l.shapes.is_empty()));
    // Torso inertia: solid box 0.10 × 0.16 × 0.22, 1.2 kg, at (0, 0, 0.10).
    let torso = &model.links[0].inertia;
    assert!((torso.rotational[(0, 0)] - 1.2 * (0.16f64.powi(2) + 0.22f64.powi(2)) / 12.0).abs() < 1e-12);
    assert_eq!(torso.com, Vector3::new(0.0, 0.0, 0.10));
}

#[test]
fn sole_is_a_quarter_metre_below_the_hips_at_zero_pose() {
    let model = biped();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &model.neutral_configuration());
    for (name, y) in [("l_foot", 0.05), ("r_foot", -0.05)] {
        let i = model.link_index(name).unwrap();
        let sole = &model.links[i].shapes[0];
        let Shape::Cuboid { half_extents } = sole.shape else { panic!("sole is a box") };
        assert!((half_extents - Vector3::new(0.0635, 0.04, 0.005)).norm() < 1e-15);
        let bottom = data.omi[i] * sole.placement * nalgebra::Point3::new(0.0, 0.0, -0.005);
        assert!((bottom.coords - Vector3::new(0.0, y, -0.25)).norm() < 1e-12, "{bottom}");
    }
    // Cylinders follow parry's convention (axis = local y of the placement): the thigh's axis
    // must come out vertical in the world at zero pose.
    let thigh = model.link_index("l_thigh").unwrap();
    let shape = &model.links[thigh].shapes[0];
    assert!(matches!(shape.shape, Shape::Cylinder { half_height, .. } if (half_height - 0.055).abs() < 1e-15));
    let axis = (data.omi[thigh] * shape.placement) * Vector3::y();
    assert!((axis.abs() - Vector3::z()).norm() < 1e-12, "{axis}");
}

#[test]
fn knee_flexion_moves_the_ankle_backward_and_up() {
    // SPEC: R_y(θ)(0, 0, −1) = (−sin θ, 0, −cos θ), so positive knee pitch moves the ankle
    // to −x (backward) and up.
    let model = biped();
    let mut data = Data::new(&model);
    let mut q = model.neutral_configuration();
    q[7 + model.joint_index("l_knee").unwrap()] = 0.5;
    forward_kinematics(&model, &mut data, &q);
    let ankle = data.omi[model.link_index("l_ankle_link").unwrap()].translation.vector;
    let expected = Vector3::new(-0.11 * 0.5f64.sin(), 0.05, -0.11 - 0.11 * 0.5f64.cos());
    assert!((ankle - expected).norm() < 1e-12, "{ankle}");
}

#[test]
fn aba_matches_crba_solve_with_external_forces() {
    let model = biped();
    let mut data = Data::new(&model);
    let mut rng = Rng(1);
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let q = rng.configuration(&model);
        let v = rng.vector(model.nv(), 2.0);
        let mut tau = rng.vector(model.nv(), 4.1);
        tau.fixed_rows_mut::<6>(0).fill(0.0);
        let f = rng.forces(&model);
        let zero = DVector::zeros(model.nv());
        let bias = rnea_with_forces(&model, &mut data, &q, &v, &zero, &f).clone();
        let m = crba(&model, &mut data, &q).clone();
        let expected = m.cholesky().expect("M is SPD").solve(&(&tau - bias));
        let qdd = aba(&model, &mut data, &q, &v, &tau, &f).clone();
        worst = worst.max(relative_error(&qdd, &expected));
        // The simulator's path: kinematics first (for the contacts), then ABA without them.
        let mut fresh = Data::new(&model);
        forward_kinematics_velocity(&model, &mut fresh, &q, &v);
        assert_eq!(aba_after_kinematics(&model, &mut fresh, &v, &tau, &f), &qdd, "not bit-identical to aba");
    }
    println!("ABA vs CRBA+Cholesky worst relative error {worst:e}");
    assert!(worst < 1e-9, "{worst:e}");
}

/// The biped with tilted joint axes and rotated joint origins: every joint on the algorithms'
/// general (dense) path rather than their coordinate-axis one.
fn tilted_biped() -> Model {
    let urdf = std::fs::read_to_string(biped_path()).unwrap();
    let mut k = 0;
    let mut tilt = |text: &str, pattern: &str, make: &dyn Fn(usize) -> String| -> String {
        let mut out = String::new();
        for (n, piece) in text.split(pattern).enumerate() {
            if n > 0 {
                k += 1;
                out.push_str(&make(k));
            }
            out.push_str(piece);
        }
        out
    };
    let urdf = tilt(&urdf, r#"rpy="0 0 0""#, &|k| format!(r#"rpy="{} -0.2 {}""#, 0.05 * k as f64, 0.3));
    let urdf = tilt(&urdf, r#"<axis xyz="0 1 0"/>"#, &|k| format!(r#"<axis xyz="0.{k} 1 0.2"/>"#));
    let model = Model::from_urdf_str(&urdf, &ModelOptions::default()).unwrap();
    assert!(model.joints.iter().any(|j| j.axis.x != 0.0));
    model
}

#[test]
fn crba_equals_the_mass_matrix_rnea_builds_column_by_column() {
    // M e_i = RNEA(q, 0, e_i) − RNEA(q, 0, 0): an independent reference, to 1e-12 relative.
    for model in [biped(), tilted_biped()] {
        let mut data = Data::new(&model);
        let mut rng = Rng(4);
        let zero = DVector::zeros(model.nv());
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let m = crba(&model, &mut data, &q).clone();
            let bias = rnea(&model, &mut data, &q, &zero, &zero).clone();
            for i in 0..model.nv() {
                let mut e = zero.clone();
                e[i] = 1.0;
                let column = rnea(&model, &mut data, &q, &zero, &e) - &bias;
                worst = worst.max((m.column(i) - &column).amax() / m.amax());
            }
            assert_eq!(m, m.transpose());
        }
        println!("CRBA vs RNEA columns worst relative error {worst:e}");
        assert!(worst < 1e-12, "{worst:e}");
    }
}

#[test]
fn the_general_joint_path_agrees_with_aba_and_rnea() {
    let model = tilted_biped();
    let mut data = Data::new(&model);
    let mut rng = Rng(5);
    for _ in 0..20 {
        let q = rng.configuration(&model);
        let v = rng.vector(model.nv(), 2.0);
        let tau = rng.vector(model.nv(), 4.1);
        let qdd = aba(&model, &mut data, &q, &v, &tau, &[]).clone();
        let back = rnea(&model, &mut data, &q, &v, &qdd).clone();
        assert!(relative_error(&back, &tau) < 1e-10);
    }
}

#[test]
fn rnea_inverts_aba() {
    let model = biped();
    let mut data = Data::new(&model);
    let mut rng = Rng(2);
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let q = rng.configuration(&model);
        let v = rng.vector(model.nv(), 2.0);
        let tau = rng.vector(model.nv(), 4.1);
        let qdd = aba(&model, &mut data, &q, &v, &tau, &[]).clone();
        let back = rnea(&model, &mut data, &q, &v, &qdd).clone();
        worst = worst.max(relative_error(&back, &tau));
    }
    println!("RNEA(ABA(τ)) worst relative error {worst:e}");
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_gives_kinetic_energy() {
    let model = biped();
    let mut data = Data::new(&model);
    let mut rng = Rng(3);
    for _ in 0..20 {
        let q = rng.configuration(&model);
        let v = rng.vector(model.nv(), 2.0);
        let m = crba(&model, &mut data, &q).clone();
        assert_eq!(m, m.transpose());
        let eigen = m.clone().symmetric_eigen().eigenvalues;
        assert!(eigen.min() > 0.0, "{}", eigen.min());
        let ke = kinetic_energy(&model, &mut data, &q, &v);
        assert!((ke - 0.5 * v.dot(&(&m * &v))).abs() < 1e-12 * ke.max(1.0));
    }
}

/// State derivative of the free-flying robot with zero torque, and the damping power.
fn derivative(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> (DVector<f64>, f64) {
    let tau = DVector::zeros(model.nv());
    let power: f64 = model.joints.iter().enumerate().map(|(j, jt)| jt.damping * v[6 + j].powi(2)).sum();
    (aba(model, data, q, v, &tau, &[]).clone(), power)
}

/// One RK4 step on (q, v, dissipated energy), with the manifold update `integrate`.
fn rk4_step(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    w: f64,
    dt: f64,
) -> (DVector<f64>, DVector<f64>, f64) {
    let (a1, p1) = derivative(model, data, q, v);
    let v2 = v + &a1 * (dt / 2.0);
    let q2 = integrate(model, q, v, dt / 2.0);
    let (a2, p2) = derivative(model, data, &q2, &v2);
    let v3 = v + &a2 * (dt / 2.0);
    let q3 = integrate(model, q, &v2, dt / 2.0);
    let (a3, p3) = derivative(model, data, &q3, &v3);
    let v4 = v + &a3 * dt;
    let q4 = integrate(model, q, &v3, dt);
    let (a4, p4) = derivative(model, data, &q4, &v4);
    let v_mean = (v + &v2 * 2.0 + &v3 * 2.0 + &v4) / 6.0;
    let a_mean = (a1 + a2 * 2.0 + a3 * 2.0 + a4) / 6.0;
    (integrate(model, q, &v_mean, dt), v + a_mean * dt, w + (p1 + 2.0 * p2 + 2.0 * p3 + p4) / 6.0 * dt)
}

/// Initial tumbling state used by the free-flight tests.
fn tumbling_state(model: &Model) -> (DVector<f64>, DVector<f64>) {
    let mut rng = Rng(4);
    (rng.configuration(model), rng.vector(model.nv(), 2.0))
}

/// Free-flight tolerance (relative). The RK4 stages are composed with `integrate` from the step's
/// start, which makes the scheme only second order in the base rotation: the measured drift is
/// ~2e-9 (momentum) and ~8e-9 (energy) at 1e-4 s and grows 4× at 2e-4 s. A wrong dynamics term
/// shows up at the 1e-3 level, so 2e-8 still separates the two.
const FLIGHT_TOLERANCE: f64 = 2e-8;
const FLIGHT_DT: f64 = 1e-4;
const FLIGHT_STEPS: usize = 10_000; // 1 s

#[test]
fn free_flight_without_gravity_conserves_momentum() {
    let model = biped().with_gravity(Vector3::zeros());
    let mut data = Data::new(&model);
    let (mut q, mut v) = tumbling_state(&model);
    let h0 = momentum(&model, &mut data, &q, &v).to_vector();
    let mut w = 0.0;
    for _ in 0..FLIGHT_STEPS {
        (q, v, w) = rk4_step(&model, &mut data, &q, &v, w, FLIGHT_DT);
    }
    let h1 = momentum(&model, &mut data, &q, &v).to_vector();
    let drift = (h1 - h0).norm() / h0.norm();
    println!("momentum drift over 1 s (RK4, 1e-4 s): {drift:e}; damping dissipated {w:.4} J");
    assert!(w > 1e-3, "the joints must have moved and dissipated energy");
    assert!(drift < FLIGHT_TOLERANCE, "{drift:e}");
}

#[test]
fn free_flight_with_gravity_conserves_energy_up_to_damping() {
    let model = biped();
    let mut data = Data::new(&model);
    let (mut q, mut v) = tumbling_state(&model);
    let energy = |data: &mut Data, q: &DVector<f64>, v: &DVector<f64>| {
        kinetic_energy(&model, data, q, v) + potential_energy(&model, data, q)
    };
    let e0 = energy(&mut data, &q, &v);
    let p0 = momentum(&model, &mut data, &q, &v).linear;
    let mut w = 0.0;
    for _ in 0..FLIGHT_STEPS {
        (q, v, w) = rk4_step(&model, &mut data, &q, &v, w, FLIGHT_DT);
    }
    let e1 = energy(&mut data, &q, &v);
    let drift = (e1 + w - e0).abs() / e0.abs();
    println!("energy balance error over 1 s (RK4, 1e-4 s): {drift:e} (E0 = {e0:.4} J, dissipated {w:.4} J)");
    assert!(drift < FLIGHT_TOLERANCE, "{drift:e}");
    // Linear momentum grows by m g t.
    let p1 = momentum(&model, &mut data, &q, &v).linear;
    let dp = p1 - p0 - model.gravity * model.total_mass();
    assert!(dp.norm() < FLIGHT_TOLERANCE * p1.norm(), "{dp}");
}

#[test]
fn nonlinear_effects_at_rest_balance_weight_on_the_base() {
    // Standing still in any pose, RNEA(q, 0, 0)'s base force is −m g in the base frame.
    let model = biped();
    let mut data = Data::new(&model);
    let q = Rng(5).configuration(&model);
    let zero = DVector::zeros(model.nv());
    let tau = nonlinear_effects(&model, &mut data, &q, &zero).clone();
    forward_kinematics(&model, &mut data, &q);
    let weight_in_base = data.omi[0].rotation.inverse() * (-model.gravity * 3.12);
    assert!((tau.fixed_rows::<3>(0) - weight_in_base).norm() < 1e-12);
    // The base torque is the moment of the weight about the base origin.
    let com = center_of_mass(&model, &mut data, &q);
    let arm = data.omi[0].rotation.inverse() * (com - data.omi[0].translation.vector);
    assert!((tau.fixed_rows::<3>(3) - arm.cross(&weight_in_base)).norm() < 1e-12);
    // From the placements forward kinematics left, without another pass.
    assert!((center_of_mass_at(&model, &data.omi) - com).norm() < 1e-14);
}

#[test]
fn integrate_and_difference_are_inverse() {
    let model = biped();
    let mut rng = Rng(6);
    let q0 = rng.configuration(&model);
    let v = rng.vector(model.nv(), 1.5);
    let q1 = integrate(&model, &q0, &v, 0.3);
    let quat = q1.fixed_rows::<4>(3);
    assert!((quat.norm() - 1.0).abs() < 1e-15);
    let back = difference(&model, &q0, &q1) / 0.3;
    assert!((back - &v).norm() < 1e-12);
    // A pure base-frame linear velocity moves the base along R v.
    let mut v_lin = DVector::zeros(model.nv());
    v_lin[0] = 1.0;
    let q2 = integrate(&model, &q0, &v_lin, 0.5);
    let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q0[6], q0[3], q0[4], q0[5]));
    let moved = q2.fixed_rows::<3>(0) - q0.fixed_rows::<3>(0);
    assert!((moved - r * Vector3::x() * 0.5).norm() < 1e-15);
}

#[test]
fn single_link_urdf_is_a_free_body() {
    let urdf = r#"<robot name="brick"><link name="brick"><inertial><mass value="2"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link></robot>"#;
    let model = Model::from_urdf_str(urdf, &ModelOptions::default()).unwrap();
    assert_eq!((model.nq(), model.nv(), model.njoints()), (7, 6, 0));
    let mut data = Data::new(&model);
    let q = model.neutral_configuration();
    let zero = DVector::zeros(6);
    let a = aba(&model, &mut data, &q, &zero, &zero, &[]);
    assert!((a - DVector::from_row_slice(&[0.0, 0.0, -9.81, 0.0, 0.0, 0.0])).norm() < 1e-15);
}

#[test]
fn fixed_joints_merge_into_the_parent() {
    let urdf = r#"<robot name="merged">
        <link name="a"><inertial><mass value="1"/>
          <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
        <link name="b"><inertial><origin xyz="0 0 0.5"/><mass value="1"/>
          <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
          <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
        <joint name="weld" type="fixed"><parent link="a"/><child link="b"/>
          <origin xyz="1 0 0"/></joint></robot>"#;
    let model = Model::from_urdf_str(urdf, &ModelOptions::default()).unwrap();
    assert_eq!(model.nlinks(), 1);
    let link = &model.links[0];
    assert_eq!(link.inertia.mass, 2.0);
    assert!((link.inertia.com - Vector3::new(0.5, 0.0, 0.25)).norm() < 1e-15);
    // Parallel axis: each unit mass is (0.5, 0, 0.25) from the COM → Iyy += 2·(0.25 + 0.0625).
    assert!((link.inertia.rotational[(1, 1)] - (0.02 + 2.0 * 0.3125)).abs() < 1e-14);
    assert!((link.shapes[0].placement.translation.vector - Vector3::x()).norm() < 1e-15);
}

fn load_err(urdf: &str) -> ModelError {
    Model::from_urdf_str(urdf, &ModelOptions::default()).expect_err("must be rejected")
}

#[test]
fn urdf_errors_have_the_right_variant_and_message() {
    let missing = Model::from_urdf_file("/nonexistent/robot.urdf", &ModelOptions::default());
    let err = missing.expect_err("missing file");
    assert!(matches!(err, ModelError::Read { .. }));
    assert!(err.to_string().contains("/nonexistent/robot.urdf"), "{err}");

    let err = load_err("<robot name='x'><link name='a'>");
    assert!(matches!(err, ModelError::Malformed { .. }), "{err}");
    assert!(err.to_string().contains("<string>"), "{err}");

    let no_inertia = r#"<robot name="x"><link name="a"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <link name="hollow"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="hollow"/>
          <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    // An empty link moved by a joint (how URDFs spell a multi-axis joint) loads, its joint's
    // inertia being the armature, as Pinocchio loads it; ABA equals the CRBA solve. Without
    // armature the joint would have no inertia at all, and it is refused naming the link.
    let model = Model::from_urdf_str(no_inertia, &ModelOptions::default()).unwrap();
    let mut data = Data::new(&model);
    let (q, v) = (model.neutral_configuration(), DVector::from_element(model.nv(), 0.3));
    let tau = DVector::from_element(model.nv(), 0.5);
    let a = aba(&model, &mut data, &q, &v, &tau, &[]).clone();
    let m = crba(&model, &mut data, &q).clone();
    let nle = nonlinear_effects(&model, &mut data, &q, &v).clone();
    let by_crba = m.lu().solve(&(tau - nle)).unwrap();
    assert!((&a - &by_crba).amax() < 1e-9 && a.iter().all(|x| x.is_finite()), "{a} vs {by_crba}");
    let no_armature = ModelOptions { armature: 0.0, ..ModelOptions::default() };
    let err = Model::from_urdf_str(no_inertia, &no_armature).unwrap_err();
    assert!(matches!(err, ModelError::InvalidInertia { ref link, .. } if link == "hollow"), "{err}");
    assert!(err.to_string().contains("`hollow`"), "{err}");
    // A negative mass is refused whatever the armature.
    let negative = no_inertia.replace(
        r#"<link name="hollow"/>"#,
        r#"<link name="hollow"><inertial><mass value="-1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
    );
    assert!(matches!(load_err(&negative), ModelError::InvalidInertia { ref link, .. } if link == "hollow"));
    // A massless floating base is refused: the root must carry the robot's mass.
    let massless_root = r#"<robot name="x"><link name="a"/></robot>"#;
    assert!(matches!(load_err(massless_root), ModelError::InvalidInertia { ref link, .. } if link == "a"));

    // Positive definite, but no rigid body has moments (1, 1, 5): I_x + I_y < I_z. Loaded as
    // written (as Pinocchio does), named by `impossible_inertias`, and its dynamics are finite.
    let impossible = r#"<robot name="x"><link name="a"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="5"/></inertial></link>
        <link name="b"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
          <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let model = Model::from_urdf_str(impossible, &ModelOptions::default()).unwrap();
    assert_eq!(model.impossible_inertias(), vec![("a", [1.0, 1.0, 5.0])]);
    let mut data = Data::new(&model);
    let (q, v) = (model.neutral_configuration(), DVector::from_element(model.nv(), 0.3));
    let tau = DVector::from_element(model.nv(), 0.5);
    let a = aba(&model, &mut data, &q, &v, &tau, &[]).clone();
    let m = crba(&model, &mut data, &q).clone();
    let nle = nonlinear_effects(&model, &mut data, &q, &v).clone();
    let by_crba = m.lu().solve(&(tau - nle)).unwrap();
    assert!((&a - &by_crba).amax() < 1e-9 && a.iter().all(|x| x.is_finite()), "{a} vs {by_crba}");

    let prismatic = no_inertia.replace("revolute", "prismatic");
    let err = load_err(&prismatic);
    assert!(matches!(err, ModelError::UnsupportedJoint { ref kind, .. } if kind == "prismatic"), "{err}");

    let two_roots = r#"<robot name="x"><link name="a"/><link name="b"/></robot>"#;
    let err = load_err(two_roots);
    assert!(matches!(err, ModelError::NotATree { .. }), "{err}");
    assert!(err.to_string().contains("\"a\", \"b\""), "{err}");
}

type State = (DVector<f64>, DVector<f64>, DVector<f64>);

#[test]
#[ignore = "timing; run with cargo test --release -- --ignored --nocapture"]
fn timing_of_aba_rnea_crba() {
    let model = biped();
    let mut data = Data::new(&model);
    let mut rng = Rng(7);
    let states: Vec<_> = (0..64)
        .map(|_| (rng.configuration(&model), rng.vector(model.nv(), 2.0), rng.vector(model.nv(), 4.0)))
        .collect();
    let iterations = 200_000;
    let time = |name: &str, data: &mut Data, f: &dyn Fn(&mut Data, &State) -> f64| {
        let mut sink = 0.0;
        for s in &states {
            sink += f(data, s); // warm-up
        }
        let start = std::time::Instant::now();
        for k in 0..iterations {
            sink += f(data, &states[k % states.len()]);
        }
        let us = start.elapsed().as_secs_f64() * 1e6 / iterations as f64;
        println!("{name}: {us:.2} µs per call (sink {sink:.3e})");
    };
    time("aba ", &mut data, &|d, (q, v, t)| aba(&model, d, q, v, t, &[])[7]);
    time("rnea", &mut data, &|d, (q, v, a)| rnea(&model, d, q, v, a)[7]);
    time("crba", &mut data, &|d, (q, _, _)| crba(&model, d, q)[(7, 7)]);
}
