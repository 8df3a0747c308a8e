//! Small hand-checkable models shared by the unit tests of the algorithms.

use crate::model::{Model, ModelOptions};

/// Link lengths and masses of [`two_link_arm`]; inertias about the COM, `y` component.
pub(crate) const M1: f64 = 1.5;
pub(crate) const M2: f64 = 0.8;
pub(crate) const L1: f64 = 0.4;
pub(crate) const LC1: f64 = 0.2;
pub(crate) const LC2: f64 = 0.15;
pub(crate) const I1: f64 = 0.02;
pub(crate) const I2: f64 = 0.006;
pub(crate) const ARMATURE: f64 = 0.01;
pub(crate) const DAMPING: f64 = 0.1;

/// A planar two-link arm in the x–z plane, both joints about +y, links along +x at zero
/// angle (so positive angles turn the links downward), on a massless welded base.
pub(crate) fn two_link_arm() -> Model {
    let urdf = format!(
        r#"<robot name="arm">
          <link name="base"/>
          <link name="upper">
            <inertial><origin xyz="{LC1} 0 0"/><mass value="{M1}"/>
              <inertia ixx="0.001" ixy="0" ixz="0" iyy="{I1}" iyz="0" izz="0.02"/></inertial>
          </link>
          <link name="lower">
            <inertial><origin xyz="{LC2} 0 0"/><mass value="{M2}"/>
              <inertia ixx="0.0005" ixy="0" ixz="0" iyy="{I2}" iyz="0" izz="0.006"/></inertial>
          </link>
          <joint name="shoulder" type="continuous">
            <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
            <dynamics damping="{DAMPING}"/>
          </joint>
          <joint name="elbow" type="continuous">
            <parent link="upper"/><child link="lower"/><origin xyz="{L1} 0 0"/>
            <axis xyz="0 1 0"/><dynamics damping="{DAMPING}"/>
          </joint>
        </robot>"#
    );
    let options = ModelOptions { armature: ARMATURE, floating_base: false, ..Default::default() };
    Model::from_urdf_str(&urdf, &options).expect("two-link test URDF is valid")
}

/// A free-floating 2 × 1 × 0.5 m, 3 kg box whose frame origin is its centre.
pub(crate) fn free_box() -> Model {
    let (m, x, y, z) = (3.0, 2.0, 1.0, 0.5);
    let urdf = format!(
        r#"<robot name="box"><link name="box">
          <inertial><mass value="{m}"/><inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>
          <collision><geometry><box size="{x} {y} {z}"/></geometry></collision>
        </link></robot>"#,
        m * (y * y + z * z) / 12.0,
        m * (x * x + z * z) / 12.0,
        m * (x * x + y * y) / 12.0,
    );
    Model::from_urdf_str(&urdf, &ModelOptions::default()).expect("box test URDF is valid")
}
