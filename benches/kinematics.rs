//! Benchmarks of the control-path kernels on H6: forward kinematics of every link, the analytic
//! IK of both legs and the numerical one from a warm start, and one whole-body ZMP sample, from three samples' link poses
//! (`whole_body_zmp_sample`) and from the sliding window along a motion, one sample's poses
//! pushed (`whole_body_zmp_track_sample`: the same ZMP bit for bit), and the same two on the model
//! with the upper body lumped into the torso (`fk_lumped`, `whole_body_zmp_track_lumped`: the
//! evaluator's way, which holds the joints outside the legs at their nominal angles).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitmix::posture::{nominal_q, nominal_torso};
use gaitmix::robots::h6::robot as default_robot;
use gaitmix_core::ik::leg_ik;
use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::Side;
use gaitmix_core::zmp::{ZmpTrack, whole_body_zmp};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn benches(c: &mut Criterion) {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q = nominal_q(m).expect("nominal posture");
    let torso = nominal_torso(m);
    let mut poses = Box::new(LinkPoses::default());

    c.bench_function("fk_all_links", |b| {
        b.iter(|| {
            forward_kinematics(black_box(m), black_box(&torso), black_box(&q), &mut poses)
                .expect("FK");
            black_box(&poses.poses[m.n_links() - 1]);
        })
    });
    // The same joint vector, only the links the whole-body ZMP needs (the evaluator's FK).
    // A fresh joint cache each time: every joint transform computed, as at a motion's first
    // sample.
    let needed = gaitmix_core::kinematics::mass_carriers(m);
    c.bench_function("fk_mass_carriers", |b| {
        b.iter(|| {
            let mut joints = gaitmix_core::kinematics::JointCache::default();
            gaitmix_core::kinematics::forward_kinematics_of(
                black_box(m),
                black_box(&torso),
                black_box(&q),
                &needed,
                &mut joints,
                &mut poses,
            )
            .expect("FK");
            black_box(&poses.poses[0]);
        })
    });

    // A typical walking target: torso swayed over the right foot, left foot mid-swing, forward
    // and turned 10°.
    let walk_torso = Isometry3::from_parts(
        Translation3::new(0.04, -0.03, m.params.torso_height),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.05),
    );
    let half = m.params.stance_width / 2.0;
    let soles = [
        Isometry3::from_parts(
            Translation3::new(0.10, half, 0.03),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 10f64.to_radians()),
        ),
        Isometry3::translation(-0.02, -half, 0.0),
    ];
    let seed = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
    for side in Side::BOTH {
        leg_ik(m, side, &walk_torso, &soles[side.index()], &seed).expect("the target is reachable");
    }
    c.bench_function("ik_both_legs", |b| {
        b.iter(|| {
            for side in Side::BOTH {
                let r = leg_ik(
                    black_box(m),
                    side,
                    black_box(&walk_torso),
                    black_box(&soles[side.index()]),
                    &seed,
                );
                black_box(r.ok());
            }
        })
    });

    // The numerical solver (the one of every leg the analytic solver cannot take: Tern, JVRC-1)
    // on H6's legs, started as a motion starts it: from the solution 1 ms earlier, the torso
    // having moved 0.3 mm and turned 0.1 mrad since.
    let earlier = Isometry3::from_parts(
        Translation3::new(0.0397, -0.0301, m.params.torso_height),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.0499),
    );
    let warm = Side::BOTH.map(|side| {
        gaitmix_core::ik::numerical(m, side, &earlier, &soles[side.index()], &seed)
            .expect("the target is reachable")
    });
    c.bench_function("ik_numerical_both_legs_warm", |b| {
        b.iter(|| {
            for side in Side::BOTH {
                let r = gaitmix_core::ik::numerical(
                    black_box(m),
                    side,
                    black_box(&walk_torso),
                    black_box(&soles[side.index()]),
                    &warm[side.index()],
                );
                black_box(r.ok());
            }
        })
    });

    // Three samples of a torso moving forward and sideways.
    let dt = m.params.sample_period;
    let samples = [-1.0, 0.0, 1.0].map(|k: f64| {
        let t = k * dt;
        let base = Isometry3::translation(0.2 * t + 0.5 * t * t, 0.05 * t, 0.0) * torso;
        let mut p = Box::new(LinkPoses::default());
        forward_kinematics(m, &base, &q, &mut p).expect("FK");
        p
    });
    whole_body_zmp(m, &samples[0], &samples[1], &samples[2], dt).expect("ZMP");
    c.bench_function("whole_body_zmp_sample", |b| {
        b.iter(|| {
            black_box(whole_body_zmp(
                black_box(m),
                black_box(&samples[0]),
                black_box(&samples[1]),
                black_box(&samples[2]),
                black_box(dt),
            ))
        })
    });

    // The same three samples pushed in turn into the sliding window, which keeps each body's
    // CoM and half-step rate: one iteration is one sample's push and its ZMP (cycling through
    // the three: the work of a push, not a motion).
    let mut track = ZmpTrack::new(dt).expect("period");
    for s in &samples[..2] {
        let _ = track.push(m, &s.poses[..]);
    }
    let mut k = 2;
    c.bench_function("whole_body_zmp_track_sample", |b| {
        b.iter(|| {
            k = (k + 1) % 3;
            black_box(track.push(black_box(m), black_box(&samples[k].poses[..])))
        })
    });

    // The evaluator's model: the links outside the legs one body with the torso. Its forward
    // kinematics (a fresh cache: every leg joint's transform computed) and its window's push.
    let lumped = gaitmix_core::kinematics::lumped_outside_legs(m);
    let lumped_needed = gaitmix_core::kinematics::mass_carriers(&lumped);
    c.bench_function("fk_lumped", |b| {
        b.iter(|| {
            let mut joints = gaitmix_core::kinematics::JointCache::default();
            gaitmix_core::kinematics::forward_kinematics_of(
                black_box(&lumped),
                black_box(&torso),
                black_box(&q),
                &lumped_needed,
                &mut joints,
                &mut poses,
            )
            .expect("FK");
            black_box(&poses.poses[0]);
        })
    });
    let mut track = ZmpTrack::new(dt).expect("period");
    for s in &samples[..2] {
        let _ = track.push(&lumped, &s.poses[..]);
    }
    let mut k = 2;
    c.bench_function("whole_body_zmp_track_lumped", |b| {
        b.iter(|| {
            k = (k + 1) % 3;
            black_box(track.push(black_box(&lumped), black_box(&samples[k].poses[..])))
        })
    });
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
