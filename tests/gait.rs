//! Plans the three terrains from their TOML files and checks the plan end to end.
use gaitlab::gait::polygon::signed_distance;
use gaitlab::gait::preview::GRAVITY;
use gaitlab::gait::{ik::leg_ik, plan, GaitError, GaitParams, GaitPlan, LegGeometry, Legs, Side};
use gaitlab::terrain::Terrain;
use std::path::Path;

/// SPEC position limits of the 18 joints (legs from `LegGeometry`, arms here).
fn joint_limits(geom: &LegGeometry) -> [(f64, f64); 18] {
    let mut lim = [(0.0, 0.0); 18];
    lim[..6].copy_from_slice(&geom.leg_limits);
    lim[6..12].copy_from_slice(&geom.leg_limits);
    lim[12..15].copy_from_slice(&[(-2.5, 2.5), (-0.3, 1.6), (-2.2, 0.0)]);
    lim[15..].copy_from_slice(&[(-2.5, 2.5), (-1.6, 0.3), (-2.2, 0.0)]);
    lim
}

/// SPEC velocity limit (rad/s) of every joint (Dynamixel XM430-W350).
const VELOCITY_LIMIT: f64 = 4.8;

fn terrain(name: &str) -> Terrain {
    Terrain::from_toml_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("terrains").join(format!("{name}.toml")))
        .unwrap()
}

fn planned(name: &str) -> (Terrain, GaitPlan) {
    let t = terrain(name);
    let start = std::time::Instant::now();
    let p = plan(&t, &GaitParams::default(), &Legs::biped()).unwrap_or_else(|e| panic!("{name}: {e}"));
    eprintln!(
        "{name}: plan() took {:.1} ms, duration {:.2} s, {} steps",
        start.elapsed().as_secs_f64() * 1e3,
        p.duration(),
        p.footsteps().len()
    );
    (t, p)
}

/// Number of changes of the tread index along the footsteps.
fn tread_changes(t: &Terrain, p: &GaitPlan) -> usize {
    let idx: Vec<usize> =
        p.footsteps().iter().map(|f| t.tread_at(f.pose.translation.x, f.pose.translation.y).unwrap().index).collect();
    idx.windows(2).filter(|w| w[0] != w[1]).count()
}

#[test]
fn step_counts_and_footholds() {
    let geom = LegGeometry::default();
    let (_, flat) = planned("flat");
    assert!(flat.footsteps().len() >= 8);
    for name in ["stairs-up", "stairs-down"] {
        let (t, p) = planned(name);
        let risers: Vec<usize> =
            p.footsteps().iter().map(|f| t.tread_at(f.pose.translation.x, 0.0).unwrap().index).collect();
        let first_visit: std::collections::BTreeSet<usize> = risers.iter().copied().collect();
        assert!(first_visit.len() >= 5, "{name}: visits treads {risers:?}");
        assert!(tread_changes(&t, &p) >= 4);
        for f in p.footsteps() {
            let tr = t.tread_at(f.pose.translation.x, f.pose.translation.y).unwrap();
            let (x0, x1) =
                (f.pose.translation.x - 0.5 * geom.foot_length, f.pose.translation.x + 0.5 * geom.foot_length);
            if name == "stairs-up" {
                assert!(tr.x_min < x0 && x1 < tr.x_max, "{name}: foot [{x0}, {x1}] not on tread {tr:?}");
            } else {
                // Going down: the heel keeps `descent_heel_gap` from the riser behind, the toe
                // overhangs the lower nose by at most a quarter of the foot.
                let gap = GaitParams::default().descent_heel_gap;
                let overhang = 0.25 * geom.foot_length;
                assert!(
                    x0 - tr.x_min >= gap - 1e-12 && x1 - tr.x_max <= overhang,
                    "{name}: foot [{x0}, {x1}] on {tr:?}"
                );
            }
            assert!((f.pose.translation.z - tr.z).abs() < 1e-12);
        }
    }
}

#[test]
fn zmp_inside_support_polygon_ik_and_continuity() {
    let geom = LegGeometry::default();
    let limits = joint_limits(&geom);
    let z_c = GaitParams::default().com_height;
    let unseen = gaitlab::app::inputs::UNSEEN_TERRAINS.map(|(n, _)| n);
    for name in ["flat", "stairs-up", "stairs-down"].into_iter().chain(unseen) {
        let (_, p) = planned(name);
        let n = (p.duration() * 1000.0).floor() as usize;
        let (mut worst_zmp, mut worst_back, mut max_jump, mut max_rate) =
            (f64::INFINITY, f64::INFINITY, 0.0f64, 0.0f64);
        let mut prev = p.sample(0.0);
        let h = 0.005;
        for i in 0..=n {
            let t = i as f64 * 1e-3;
            let s = p.sample(t);
            let poly = s.support_polygon();
            worst_zmp = worst_zmp.min(signed_distance(&poly, s.zmp));
            // ZMP computed back from the sampled CoM: p = c − (z_c/g)·c̈.
            if t >= h && t + h <= p.duration() {
                let acc = (p.sample(t + h).com - 2.0 * s.com + p.sample(t - h).com) / (h * h);
                let back = s.com.xy() - acc.xy() * (z_c / GRAVITY);
                worst_back = worst_back.min(signed_distance(&poly, back));
            }
            for side in [Side::Left, Side::Right] {
                let foot = if side == Side::Left { s.left_foot } else { s.right_foot };
                leg_ik(&geom, side, &s.torso, &foot).unwrap_or_else(|e| panic!("{name} t={t}: {e}"));
            }
            for (j, &(lo, hi)) in limits.iter().enumerate().take(18) {
                assert!(lo <= s.q_des[j] && s.q_des[j] <= hi, "{name} t={t} joint {j} = {}", s.q_des[j]);
                max_jump = max_jump.max((s.q_des[j] - prev.q_des[j]).abs());
                max_rate = max_rate.max(s.v_des[j].abs());
            }
            prev = s;
        }
        eprintln!("{name}: min ZMP margin {:.2} mm (table), {:.2} mm (from CoM); max |Δq| per ms {:.4} rad; max |v_des| {:.2} rad/s",
            worst_zmp * 1e3, worst_back * 1e3, max_jump, max_rate);
        assert!(worst_zmp > -0.005 && worst_back > -0.005, "{name}: ZMP outside by {worst_zmp} / {worst_back}");
        assert!(max_jump < 0.01, "{name}: q_des jump {max_jump}");
        assert!(max_rate <= VELOCITY_LIMIT, "{name}: |v_des| {max_rate} rad/s above the actuator limit");
    }
}

#[test]
fn initial_configuration_stands_on_the_start_surface() {
    let geom = LegGeometry::default();
    for name in ["flat", "stairs-down"] {
        let (t, p) = planned(name);
        let q = p.initial_q();
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let torso = nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(q[0], q[1], q[2]), rot);
        for (side, off) in [(Side::Left, 7), (Side::Right, 13)] {
            let leg: [f64; 6] = std::array::from_fn(|j| q[off + j]);
            let sole = gaitlab::gait::ik::leg_fk(&geom, side, &torso, &leg);
            let ground = t.height_at(t.route.start.x, t.route.start.y);
            assert!((sole.translation.z - ground).abs() < 1e-9, "{name}: sole {} vs {ground}", sole.translation.z);
            assert!(sole.rotation.angle() < 1e-9);
        }
    }
}

fn stairs_with(field: &str, value: &str) -> Terrain {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("terrains/stairs-up.toml")).unwrap();
    let line = text.lines().find(|l| l.starts_with(field)).unwrap().to_owned();
    Terrain::from_toml_str(&text.replace(&line, &format!("{field} = {value}"))).unwrap()
}

#[test]
fn bad_stairs_are_rejected_by_the_planner() {
    let (params, geom) = (GaitParams::default(), LegGeometry::default());
    match plan(&stairs_with("rise", "0.2"), &params, &Legs::closed(geom.clone())) {
        Err(e @ GaitError::RiseTooHigh { .. }) => assert!(e.to_string().contains("0.2000")),
        other => panic!("rise 0.2: {:?}", other.map(|p| p.duration())),
    }
    match plan(&stairs_with("tread", "0.10"), &params, &Legs::closed(geom.clone())) {
        Err(e @ GaitError::TreadTooShort { .. }) => assert!(e.to_string().contains("0.1000")),
        other => panic!("tread 0.10: {:?}", other.map(|p| p.duration())),
    }
}

/// The planned motion is dynamically consistent for the whole robot, not only for the LIPM: the
/// multi-body ZMP of (q_des, its rates and accelerations), from RNEA on the floating-base model,
/// stays inside the stance sole in every single-support sample. So a simulated foot that rolls
/// onto its edge does so because tracking departs from the plan, not because the plan asks it.
#[test]
fn planned_motion_has_its_multibody_zmp_on_the_stance_sole() {
    use gaitlab::algorithm::{difference, rnea};
    use gaitlab::gait::preview::PREVIEW_DT;
    use gaitlab::gait::Support;
    use gaitlab::model::{Data, Model, ModelOptions};
    use nalgebra::{DVector, Vector2, Vector3};

    let model = Model::from_urdf_str(include_str!("../assets/biped.urdf"), &ModelOptions::default()).unwrap();
    let mut data = Data::new(&model);
    for name in ["flat", "stairs-up", "stairs-down"] {
        let (_, plan) = planned(name);
        let q_at = |k: i64| {
            let s = plan.sample(k as f64 * PREVIEW_DT);
            let (p, r) = (s.torso.translation.vector, s.torso.rotation.coords);
            let q = DVector::from_iterator(25, p.iter().chain(r.iter()).copied().chain(s.q_des));
            (q, s)
        };
        // Central differences on the plan's own 5 ms knots (it interpolates linearly between).
        let (mut worst, mut samples) = (f64::INFINITY, 0);
        for k in 2..(plan.duration() / PREVIEW_DT) as i64 - 2 {
            let ((q0, _), (q1, s), (q2, _)) = (q_at(k - 1), q_at(k), q_at(k + 1));
            if s.support == Support::Double {
                continue;
            }
            let v0 = difference(&model, &q0, &q1) / PREVIEW_DT;
            let v1 = difference(&model, &q1, &q2) / PREVIEW_DT;
            let a = (&v1 - &v0) / PREVIEW_DT;
            let tau = rnea(&model, &mut data, &q1, &(0.5 * (&v0 + &v1)), &a).clone();
            // The base wrench RNEA asks for is what the ground must supply: to the world, then
            // about the stance sole's plane.
            let rot = s.torso.rotation;
            let f = rot * Vector3::new(tau[0], tau[1], tau[2]);
            let sole = if s.support == Support::Left { s.left_foot } else { s.right_foot };
            let lever = s.torso.translation.vector - Vector3::new(0.0, 0.0, sole.translation.z);
            let n = rot * Vector3::new(tau[3], tau[4], tau[5]) + lever.cross(&f);
            let zmp = Vector2::new(-n.y / f.z, n.x / f.z);
            worst = worst.min(signed_distance(&s.support_polygon(), zmp));
            samples += 1;
        }
        println!("{name}: {samples} single-support samples, smallest ZMP margin {:.1} mm", 1e3 * worst);
        assert!(
            samples > 500 && worst > 0.0,
            "{name}: planned multi-body ZMP leaves the sole by {:.1} mm",
            -1e3 * worst
        );
    }
}
