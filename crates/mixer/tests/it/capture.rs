//! Stepping to catch a push (beyond the paper) on H6: a step moved mid-step
//! (`Walker::retarget`) blends from the old step into the new one without a jump and lands and
//! connects where the new footprint says; refusals change nothing; the move of a footprint for a
//! capture point deviation points where the robot falls, in the stance sole's frame.

use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, LevelPose};
use gaitmix_mixer::Patterns;
use gaitmix_mixer::capture::{CaptureParams, capture_deviation, footprint_shift};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::sequence::{BLENDS, Tick};
use gaitmix_mixer::step::Step;
use gaitmix_mixer::walker::Walker;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;

fn walker() -> Walker<'static> {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    Walker::from_library(H6_LIBRARY, &robot.model, Side::Left).expect("walker")
}

/// Ticks `w` until its `n`-th step has played `into` samples, answering every request with
/// stepping in place; returns the last tick.
fn walk_into(w: &mut Walker, n: usize, into: usize) -> Tick {
    loop {
        let t = w.tick();
        if t.steps_started == n && t.index >= into {
            return t;
        }
        if t.request_next && w.queued() == 0 {
            w.command(&Footprint::default()).expect("stepping in place");
        }
    }
}

fn poses(s: &BodyReference) -> [LevelPose; 3] {
    [s.torso, s.left, s.right]
}

fn dist(a: &LevelPose, b: &LevelPose) -> f64 {
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
}

/// The largest distance between the poses of two references.
fn gap(a: &BodyReference, b: &BodyReference) -> f64 {
    poses(a)
        .iter()
        .zip(poses(b).iter())
        .map(|(x, y)| dist(x, y))
        .fold(0.0, f64::max)
}

/// Plays step `n` of `w` to its end from `prev` (the sample played last), answering requests
/// with stepping in place; every sample from index `exact` on must be `step`'s. Returns the
/// largest move of a tick, the ticks played and the last tick of the step.
fn play_out(
    w: &mut Walker,
    p: &Patterns,
    n: usize,
    mut prev: BodyReference,
    step: &Step,
    exact: usize,
) -> (f64, usize, Option<Tick>) {
    let (mut worst, mut ticks, mut last) = (0.0f64, 0, None);
    loop {
        let t = w.tick();
        if t.steps_started != n {
            return (worst, ticks, last);
        }
        ticks += 1;
        worst = worst.max(gap(&t.sample, &prev));
        if t.index >= exact {
            let off = gap(&t.sample, &step.sample(p, t.index));
            assert!(off < 1e-12, "sample {} is {off} m off the step", t.index);
        }
        prev = t.sample;
        last = Some(t);
        if t.request_next && w.queued() == 0 {
            w.command(&Footprint::default()).expect("next step");
        }
    }
}

#[test]
fn a_step_moved_mid_step_blends_into_the_new_step_lands_on_it_and_connects() {
    let mut w = walker();
    // Step 3 (a normal step), 150 ms in: the swing sole is about to lift or in the air.
    let at = walk_into(&mut w, 3, 150);
    let old = w.current().expect("a step");
    let p = w.patterns().clone();
    let land = old.touchdown(&p, at.index, 10).expect("it lands later");
    assert!(
        land > at.index + 300,
        "touchdown at {land}, now {}",
        at.index
    );
    let over = land - at.index - 20;
    let mut untouched = w.clone();
    let fp = Footprint::from_mm_deg(90.0, 40.0, 0.0);
    let new = w.retarget(&fp, over).expect("retarget");
    assert!(
        (new.footprint.forward - fp.forward).abs() < 1e-12
            && (new.footprint.sideward - fp.sideward).abs() < 1e-12,
        "{:?}",
        new.footprint
    );
    assert_eq!(new.samples, old.samples);
    assert_eq!(w.current(), Some(new), "the walker reports the new step");
    // The largest distance between the two steps' poses over the blend, and the largest
    // per-tick motion of either: the blend moves by at most the larger motion plus the
    // smoothstep's steepest slope (1.5 / over) times that distance, per tick.
    let (mut gap, mut speed) = (0.0f64, 0.0f64);
    for i in at.index..=at.index + over + 1 {
        let (a, b) = (old.sample(&p, i), new.sample(&p, i));
        for (x, y) in poses(&a).iter().zip(poses(&b).iter()) {
            gap = gap.max(dist(x, y));
        }
        if i > at.index {
            let (a0, b0) = (old.sample(&p, i - 1), new.sample(&p, i - 1));
            for (x, y) in poses(&a).iter().zip(poses(&a0).iter()) {
                speed = speed.max(dist(x, y));
            }
            for (x, y) in poses(&b).iter().zip(poses(&b0).iter()) {
                speed = speed.max(dist(x, y));
            }
        }
    }
    assert!(gap > 0.03, "the steps differ by {gap} m only");
    let bound = speed + 1.5 * gap / over as f64 + 1e-12;
    let mut prev = at.sample;
    let mut worst = 0.0f64;
    let mut first_gap = f64::NAN;
    let mut last = at;
    for k in 1..old.samples - 1 - at.index {
        let t = w.tick();
        assert_eq!(t.steps_started, 3, "still the same step");
        let i = t.index;
        for (x, y) in poses(&t.sample).iter().zip(poses(&prev).iter()) {
            worst = worst.max(dist(x, y));
        }
        if k == 1 {
            // The first sample after the retarget: the old step's, within the smoothstep's
            // first increment (3/over² of the gap).
            let o = old.sample(&p, i);
            first_gap = poses(&t.sample)
                .iter()
                .zip(poses(&o).iter())
                .map(|(x, y)| dist(x, y))
                .fold(0.0, f64::max);
        }
        if i >= at.index + over {
            // Past the blend: the new step exactly.
            let n = new.sample(&p, i);
            for (x, y) in poses(&t.sample).iter().zip(poses(&n).iter()) {
                assert!(dist(x, y) < 1e-12, "sample {i} off the new step");
            }
        }
        prev = t.sample;
        last = t;
    }
    assert!(
        first_gap <= 3.0 * gap / (over as f64).powi(2) + 1e-12,
        "jump of {first_gap} m at the retarget"
    );
    assert!(
        worst <= bound,
        "a tick moved {worst} m during the blend, bound {bound} m"
    );
    // The swing sole ends on the new footprint's landing.
    let end = last.sample.sole(new.swing);
    let landing = new.landing();
    assert!(
        (end.x - landing.x).hypot(end.y - landing.y) < 1e-9,
        "landed at ({}, {}), footprint at ({}, {})",
        end.x,
        end.y,
        landing.x,
        landing.y
    );
    // The next step starts from the new landing, where the moved step ended (Eqs. (3)-(6)).
    w.command(&Footprint::default()).expect("next step");
    let t = w.tick();
    assert!(t.step_started && t.steps_started == 4);
    let next = w.current().expect("next");
    assert_eq!(
        next.stance, landing,
        "the next step stands on the moved sole"
    );
    for (x, y) in poses(&t.sample).iter().zip(poses(&last.sample).iter()) {
        assert!(
            dist(x, y) < 2e-3,
            "jump of {} m into the next step",
            dist(x, y)
        );
    }
    // The untouched walker's step lands in place: the retarget did move the foot.
    let mut u_last = untouched.tick();
    while untouched.tick().steps_started == 3 {
        u_last = untouched.tick();
    }
    let u = u_last.sample.sole(old.swing);
    assert!(
        (u.x - landing.x).hypot(u.y - landing.y) > 0.08,
        "the untouched step lands {} m from the moved one",
        (u.x - landing.x).hypot(u.y - landing.y)
    );
}

#[test]
fn a_quicker_step_mid_step_lands_sooner_without_a_jump_and_connects() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let mut w = Walker::from_paces(
        H6_LIBRARY,
        gaitmix_robots::h6::PACES,
        &robot.model,
        Side::Left,
    )
    .expect("walker");
    let _ = walk_into(&mut w, 3, 150);
    let old = w.current().expect("a step");
    let p = w.patterns().clone();
    let (quick, _) = w.generator().step_time_range();
    let played = old.duration(w.dt());
    assert!(
        quick < played - 0.1,
        "families down to {quick} s, step {played} s"
    );
    let fp = Footprint::from_mm_deg(90.0, 0.0, 0.0);
    // Longer than the step being played: refused, nothing changes.
    let (_, longest) = w.generator().step_time_range();
    let mut same = w.clone();
    assert_eq!(
        w.retarget_paced(&fp, Some(longest), 100),
        Err(StepError::NotRetargetable)
    );
    for _ in 0..50 {
        assert_eq!(w.tick(), same.tick());
    }
    let at = w.tick();
    same.tick();
    // The quicker step, on the same clock from the step's start, lands sooner.
    let new = w.replan(&fp, Some(quick)).expect("replan");
    assert_eq!(w.state(), same.state(), "replan changes nothing");
    assert_eq!(w.current(), same.current());
    assert!(new.samples < old.samples);
    let land_old = old.touchdown(&p, at.index, 10).expect("lands");
    let land = new.touchdown(&p, at.index, 10).expect("lands");
    let sooner = (old.samples - new.samples) as f64 * w.dt();
    assert!(
        land + 100 < land_old,
        "touchdown at {land}, not sooner than {land_old}"
    );
    let over = land - at.index - 20;
    let made = w.retarget_paced(&fp, Some(quick), over).expect("retarget");
    assert_eq!(made, new, "the step replanned is the step played");
    // Every tick moves by at most the larger motion of the two steps plus the smoothstep's
    // steepest slope times their largest distance (as for a retarget at the same pace).
    let (mut gap, mut speed) = (0.0f64, 0.0f64);
    for i in at.index..=at.index + over + 1 {
        let (a, b) = (old.sample(&p, i), new.sample(&p, i));
        for (x, y) in poses(&a).iter().zip(poses(&b).iter()) {
            gap = gap.max(dist(x, y));
        }
        let (a0, b0) = (old.sample(&p, i - 1), new.sample(&p, i - 1));
        for (x, y) in poses(&a).iter().zip(poses(&a0).iter()) {
            speed = speed.max(dist(x, y));
        }
        for (x, y) in poses(&b).iter().zip(poses(&b0).iter()) {
            speed = speed.max(dist(x, y));
        }
    }
    let bound = speed + 1.5 * gap / over as f64 + 1e-12;
    let (worst, ticks, last) = play_out(
        &mut w,
        &p,
        3,
        old.sample(&p, at.index),
        &new,
        at.index + over,
    );
    assert!(worst <= bound, "a tick moved {worst} m, bound {bound} m");
    // It ends on the quicker step's clock: its last sample is the new step's last.
    let last = last.expect("ticks");
    assert_eq!(
        last.index + 2,
        new.samples,
        "ended at sample {}",
        last.index
    );
    assert_eq!(ticks, new.samples - 2 - at.index);
    assert!(sooner > 0.1);
    let end = last.sample.sole(new.swing);
    let landing = new.landing();
    assert!((end.x - landing.x).hypot(end.y - landing.y) < 1e-9);
    let next = w.current().expect("next");
    assert_eq!(
        next.stance, landing,
        "the next step stands on the moved sole"
    );
}

#[test]
fn a_retarget_refused_changes_nothing() {
    let mut w = walker();
    // At rest: no step to move.
    assert_eq!(
        w.retarget(&Footprint::default(), 100),
        Err(StepError::NotRetargetable)
    );
    let at = walk_into(&mut w, 2, 100);
    let left = w.current().expect("step").samples - 1 - at.index;
    let cases: [(Footprint, usize, StepError); 3] = [
        // A blend that would not end before the step.
        (Footprint::default(), left, StepError::NotRetargetable),
        // Beyond reach.
        (
            Footprint::from_mm_deg(900.0, 0.0, 0.0),
            100,
            StepError::OutOfReach {
                axis: gaitmix_mixer::footprint::Axis::Forward,
                requested_mm: 900.0,
                limit_mm: w.generator().limits.forward * 1e3,
            },
        ),
        (
            Footprint::from_mm_deg(f64::NAN, 0.0, 0.0),
            100,
            StepError::NotFinite,
        ),
    ];
    for (fp, over, err) in cases {
        let mut same = w.clone();
        assert_eq!(w.retarget(&fp, over), Err(err));
        assert_eq!(w.state(), same.state());
        for _ in 0..300 {
            assert_eq!(w.tick(), same.tick());
        }
    }
    // A step queued after the current one: it was planned from the current step's end.
    let mut w = walker();
    let _ = walk_into(&mut w, 2, 100);
    w.command(&Footprint::default()).expect("queued");
    assert_eq!(
        w.retarget(&Footprint::default(), 100),
        Err(StepError::QueueFull)
    );
    // While as many blends as the sequence manager holds are under way (each accepted).
    let mut w = walker();
    let _ = walk_into(&mut w, 2, 100);
    for i in 0..BLENDS {
        w.retarget(
            &Footprint::from_mm_deg(10.0 * (i + 1) as f64, 0.0, 0.0),
            300,
        )
        .expect("a retarget while the earlier ones blend");
        w.tick();
    }
    let mut same = w.clone();
    assert_eq!(
        w.retarget(&Footprint::default(), 100),
        Err(StepError::QueueFull)
    );
    assert_eq!(w.state(), same.state());
    for _ in 0..300 {
        assert_eq!(w.tick(), same.tick());
    }
}

#[test]
fn a_step_moved_again_during_its_blend_lands_on_the_last_move_without_a_jump() {
    let mut w = walker();
    let at = walk_into(&mut w, 3, 150);
    let old = w.current().expect("a step");
    let p = w.patterns().clone();
    let land = old.touchdown(&p, at.index, 10).expect("it lands later");
    let first = w
        .retarget(
            &Footprint::from_mm_deg(40.0, 0.0, 0.0),
            land - at.index - 20,
        )
        .expect("first move");
    // 150 ms into the first blend, the step is moved again, further.
    for _ in 0..150 {
        w.tick();
    }
    let again = w.tick();
    let fp = Footprint::from_mm_deg(110.0, 30.0, 0.0);
    let over = land - again.index - 20;
    let mut without = w.clone();
    let second = w
        .retarget(&fp, over)
        .expect("second move during the first blend");
    assert_eq!(
        w.current(),
        Some(second),
        "the walker reports the last move"
    );
    // The first sample after it: what the first blend alone plays, within the second
    // smoothstep's first increment (3 / over² of the distance from that to the new step).
    let (t, u) = (w.clone().tick(), without.tick());
    let step_gap = gap(&u.sample, &second.sample(&p, t.index));
    let jump = gap(&t.sample, &u.sample);
    assert!(
        jump <= 3.0 * step_gap / (over as f64).powi(2) + 1e-12,
        "jump of {jump} m at the second move"
    );
    // Per tick, the blended reference moves by at most the fastest of the three steps plus each
    // smoothstep's steepest slope (1.5 / its length) times the largest distance between them.
    let (mut spread, mut speed) = (0.0f64, 0.0f64);
    for i in at.index..=land {
        let now = [old.sample(&p, i), first.sample(&p, i), second.sample(&p, i)];
        let before = [
            old.sample(&p, i - 1),
            first.sample(&p, i - 1),
            second.sample(&p, i - 1),
        ];
        for a in &now {
            for b in &now {
                spread = spread.max(gap(a, b));
            }
        }
        for (a, b) in now.iter().zip(before.iter()) {
            speed = speed.max(gap(a, b));
        }
    }
    assert!(spread > 0.05, "the steps differ by {spread} m only");
    let first_over = (land - at.index - 20) as f64;
    let bound = speed + 1.5 * spread / first_over + 1.5 * spread / over as f64 + 1e-12;
    // Past the last blend: the last move's step exactly.
    let (worst, _, last) = play_out(&mut w, &p, 3, again.sample, &second, again.index + over);
    let last = last.expect("ticks");
    assert!(worst <= bound, "a tick moved {worst} m, bound {bound} m");
    // The swing sole ends on the last move's landing, and the next step stands on it.
    let end = last.sample.sole(second.swing);
    let landing = second.landing();
    assert!(
        (end.x - landing.x).hypot(end.y - landing.y) < 1e-9,
        "landed {} m from the last move's footprint",
        (end.x - landing.x).hypot(end.y - landing.y)
    );
    assert_ne!(landing, first.landing());
    assert_eq!(w.current().expect("next").stance, landing);
}

#[test]
fn an_automatic_stopping_step_is_not_moved() {
    let mut w = walker();
    let _ = walk_into(&mut w, 2, 10);
    // Nothing more commanded: the stopping step plays.
    let t = loop {
        let t = w.tick();
        if t.stopping && t.index > 50 {
            break t;
        }
    };
    assert!(t.stopping);
    assert_eq!(
        w.retarget(&Footprint::from_mm_deg(50.0, 0.0, 0.0), 100),
        Err(StepError::NotRetargetable)
    );
}

#[test]
fn a_footprint_moves_towards_the_fall_in_the_stance_soles_frame() {
    let p = CaptureParams {
        enabled: true,
        height: 0.8,
        threshold: 0.02,
        gain: 1.0,
        max_growth: 1.0,
        lateral: 1.0,
        ..CaptureParams::default()
    };
    // Falling forward: the footprint moves forward, whichever foot swings.
    for side in [Side::Left, Side::Right] {
        let s = footprint_shift(&p, 0.0, side, [0.05, 0.0], 0.0).expect("moved");
        assert!((s[0] - 0.05).abs() < 1e-12 && s[1].abs() < 1e-12, "{s:?}");
    }
    // Falling to the left: a left step steps out; a right step does not move towards the
    // stance foot (that would narrow the support on the side of the fall).
    let l = footprint_shift(&p, 0.0, Side::Left, [0.0, 0.05], 0.0).expect("moved");
    let r = footprint_shift(&p, 0.0, Side::Right, [0.0, 0.05], 0.0).expect("moved");
    assert!((l[1] - 0.05).abs() < 1e-12 && r[1] == 0.0, "{l:?} {r:?}");
    // Falling to the right: the mirror image.
    let l = footprint_shift(&p, 0.0, Side::Left, [0.0, -0.05], 0.0).expect("moved");
    let r = footprint_shift(&p, 0.0, Side::Right, [0.0, -0.05], 0.0).expect("moved");
    assert!(l[1] == 0.0 && (r[1] - 0.05).abs() < 1e-12, "{l:?} {r:?}");
    // A stance sole turned 90° to the left: a fall towards world +y is forward for it.
    let s = footprint_shift(
        &p,
        std::f64::consts::FRAC_PI_2,
        Side::Left,
        [0.0, 0.05],
        0.0,
    )
    .expect("moved");
    assert!((s[0] - 0.05).abs() < 1e-12 && s[1].abs() < 1e-12, "{s:?}");
    // The default keeps only the move along the stance sole.
    let along = CaptureParams {
        lateral: CaptureParams::default().lateral,
        ..p
    };
    let s = footprint_shift(&along, 0.0, Side::Left, [0.04, 0.05], 0.0).expect("moved");
    assert!((s[0] - 0.04).abs() < 1e-12 && s[1] == 0.0, "{s:?}");
    // Within the threshold, or off: no move.
    assert_eq!(
        footprint_shift(&p, 0.0, Side::Left, [0.015, 0.0], 0.0),
        None
    );
    let off = CaptureParams {
        enabled: false,
        ..p
    };
    assert_eq!(
        footprint_shift(&off, 0.0, Side::Left, [0.05, 0.0], 0.0),
        None
    );
    // Carried forward to the touchdown as the pendulum diverges, by at most max_growth.
    let grow = CaptureParams {
        max_growth: 3.0,
        ..p
    };
    let omega = (9.81f64 / 0.8).sqrt();
    let s = footprint_shift(&grow, 0.0, Side::Left, [0.05, 0.0], 0.05).expect("moved");
    assert!((s[0] - 0.05 * (omega * 0.05).exp()).abs() < 1e-12, "{s:?}");
    let s = footprint_shift(&grow, 0.0, Side::Left, [0.05, 0.0], 2.0).expect("moved");
    assert!((s[0] - 0.15).abs() < 1e-12, "{s:?}");
    // The capture point of a lean: h·u + h·u̇/ω.
    let d = capture_deviation([0.02, -0.01], [0.1, 0.0], 0.8);
    assert!((d[0] - (0.8 * 0.02 + 0.8 * 0.1 / omega)).abs() < 1e-12);
    assert!((d[1] + 0.8 * 0.01).abs() < 1e-12);
    assert_eq!(
        capture_deviation([f64::NAN, 0.0], [0.0, 0.0], 0.8),
        [0.0, 0.0]
    );
}
