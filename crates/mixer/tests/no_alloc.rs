//! The 1 ms path allocates nothing: a 60 s joystick walk (forward, sideward, turning, backward,
//! a stop and a restart) through `Walker::tick`, `plan_step`, `Walker::command`, the online
//! balancer with its leg IK (`Balancer::step`, fed a synthetic measured ZMP) and the whole
//! controller call with every foot compliance on (`Controller::step`, fed synthetic foot
//! wrenches) under a counting global allocator; then the same joystick walk with a step time
//! per step (the pace families of H6, the natural cadence, `Walker::pace` and
//! `Walker::command_paced`), whose ticks mix two families at fractional phases.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use gaitmix_core::balancer::Balancer;
use gaitmix_core::compliance::ComplianceParams;
use gaitmix_core::controller::{Controller, ControllerParams, SensorReadings};
use gaitmix_core::model::Side;
use gaitmix_core::posture::fill_nominal;
use gaitmix_core::sole::FootSensing;
use gaitmix_mixer::planner::{Input, plan_step};
use gaitmix_mixer::walker::Walker;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix_robots::h6::robot as default_robot;

/// Counts `alloc`, `alloc_zeroed` and `realloc` calls while enabled.
struct Counting;

static ENABLED: AtomicBool = AtomicBool::new(false);
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

impl Counting {
    fn count() {
        if ENABLED.load(Ordering::SeqCst) {
            ALLOCS.fetch_add(1, Ordering::SeqCst);
        }
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        Self::count();
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        Self::count();
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is passed on.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        Self::count();
        // SAFETY: the caller's contract is passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The joystick input at time `t` (s): changes every few seconds.
fn input_at(t: f64) -> Input {
    let (forward, sideward, turn) = match t {
        t if t < 6.0 => (1.0, 0.0, 0.0),
        t if t < 10.0 => (0.6, 0.7, 0.0),
        t if t < 15.0 => (0.8, 0.0, 0.5),
        t if t < 19.0 => (0.8, 0.0, 1.0),
        t if t < 23.0 => (0.5, -0.4, -1.0),
        t if t < 26.0 => (0.0, -1.0, 0.0),
        t if t < 31.0 => (-0.8, 0.0, 0.0),
        t if t < 35.0 => (-0.5, 0.3, 0.6),
        // Zero input: the walker stops (automatic stopping steps) and stands.
        t if t < 40.0 => (0.0, 0.0, 0.0),
        t if t < 46.0 => (1.0, 0.2, 0.0),
        t if t < 50.0 => (0.3, 0.0, -0.3),
        t if t < 54.0 => (-1.0, -0.5, 0.0),
        _ => (0.7, 0.0, 1.0),
    };
    Input {
        forward,
        sideward,
        turn,
    }
}

#[test]
fn sixty_second_walk_does_not_allocate() {
    // The counter works: an allocation inside an enabled region is seen.
    ALLOCS.store(0, Ordering::SeqCst);
    ENABLED.store(true, Ordering::SeqCst);
    let v = std::hint::black_box(Vec::<u64>::with_capacity(16));
    ENABLED.store(false, Ordering::SeqCst);
    drop(v);
    assert!(
        ALLOCS.load(Ordering::SeqCst) >= 1,
        "the counting allocator is not in use"
    );

    // Setup: allocation allowed.
    let robot = default_robot().expect("H6 loads");
    let mut w = Walker::from_library(H6_LIBRARY, &robot.model, Side::Left).expect("walker");
    let dt = w.generator().patterns.lib.sample_period;
    assert!((dt - 1e-3).abs() < 1e-12, "1 ms library");
    let model = &robot.model;
    let mut q = vec![0.0; model.n_q()];
    fill_nominal(model, &mut q);
    let mut balancer = Balancer::default();
    let params = robot.balancer.unwrap_or_default();
    let mut ik_failures = 0usize;
    let mut max_offset = 0.0f64;
    // The controller with every foot compliance switched on.
    let mut all_on = params;
    all_on.compliance = ComplianceParams {
        ankle_gain: 3e-4,
        landing_hold: true,
        force_gain: 3e-6,
        ..ComplianceParams::default()
    };
    let cparams = ControllerParams::for_model(model, all_on, dt);
    let mut controller: Controller<{ gaitmix_core::DEFAULT_CAPACITY }> = Controller::new(&q);
    let mut q_ctl = q.clone();
    let mut rates = vec![0.0; model.n_q()];
    let weight = model.total_mass() * gaitmix_core::GRAVITY;
    let mut max_tilt = 0.0f64;

    // Running statistics only: nothing in this region may allocate.
    let mut steps = 0usize;
    let mut commanded = 0usize;
    let mut rejected = 0usize;
    let mut path = 0.0f64;
    let mut rest_ticks = 0usize;
    let mut stopping_ticks = 0usize;
    let mut turning_ticks = 0usize;
    // Steps from a turning angle between the library's (the planner's 0.6 and -0.3: 12 and -6
    // degrees), which carry a connection correction.
    let mut corrected = 0usize;
    let mut max_yaw = 0.0f64;
    let mut min_yaw = 0.0f64;
    let mut last = w.tick();
    let start = last.sample.torso;
    let mut all_finite = true;

    ALLOCS.store(0, Ordering::SeqCst);
    ENABLED.store(true, Ordering::SeqCst);
    for _ in 1..60_000 {
        let tick = w.tick();
        if tick.step_started {
            steps += 1;
            if w.current().is_some_and(|s| s.correction.is_some()) {
                corrected += 1;
            }
        }
        if tick.kind.is_none() {
            rest_ticks += 1;
        }
        if tick.stopping {
            stopping_ticks += 1;
        }
        if matches!(
            tick.kind,
            Some(
                gaitmix_mixer::step::StepKind::StartTurn
                    | gaitmix_mixer::step::StepKind::RegularTurn
            )
        ) {
            turning_ticks += 1;
        }
        let s = &tick.sample;
        all_finite &= s.torso.x.is_finite() && s.torso.y.is_finite() && s.zmp[0].is_finite();
        path += ((s.torso.x - last.sample.torso.x).powi(2)
            + (s.torso.y - last.sample.torso.y).powi(2))
        .sqrt();
        max_yaw = max_yaw.max(s.torso.yaw);
        min_yaw = min_yaw.min(s.torso.yaw);
        // The balancer, as the closed loop runs it: a measured ZMP off the reference by a
        // few mm, the torso corrected, both legs solved into the joint vector.
        let wobble = 0.004 * (tick.t * 7.0).sin();
        let measured = [s.zmp[0] + wobble, s.zmp[1] - wobble];
        balancer.measure(&params, Some(measured), dt);
        let out = balancer.step(model, &params, s, dt, &mut q);
        match out.legs {
            Ok(()) => max_offset = max_offset.max(out.offset[0].abs()).max(out.offset[1].abs()),
            Err(_) => ik_failures += 1,
        }
        // The controller: each foot on the ground carries its share of the weight, its centre of
        // pressure wobbling about its sole centre.
        let on_ground = Side::BOTH.map(|side| s.on_ground(side));
        let n = on_ground.iter().filter(|g| **g).count().max(1) as f64;
        let feet = Side::BOTH.map(|side| {
            if on_ground[side.index()] {
                let f = weight / n;
                FootSensing::Wrench {
                    force: [0.0, 0.0, f],
                    moment: [-wobble * f, -wobble * f, 0.0],
                }
            } else {
                FootSensing::None
            }
        });
        let readings = SensorReadings {
            feet,
            ..SensorReadings::NONE
        };
        let status = controller.step(model, &cparams, s, &readings, &mut q_ctl, &mut rates);
        if status.legs.is_err() {
            ik_failures += 1;
        }
        max_tilt = max_tilt
            .max(status.tilt[0][1].abs())
            .max(status.tilt[1][1].abs());
        if tick.request_next && w.queued() == 0 {
            let state = *w.state();
            if let Some(fp) = plan_step(w.generator(), &state, &input_at(tick.t)) {
                match w.command(&fp) {
                    Ok(_) => commanded += 1,
                    Err(_) => rejected += 1,
                }
            }
        }
        last = tick;
    }
    ENABLED.store(false, Ordering::SeqCst);
    let allocs = ALLOCS.load(Ordering::SeqCst);

    let end = last.sample.torso;
    let disp = ((end.x - start.x).powi(2) + (end.y - start.y).powi(2)).sqrt();
    println!(
        "60 s walk: {steps} steps started, {commanded} commanded, {rejected} rejected, \
         torso path {path:.3} m (displacement {disp:.3} m), yaw range [{:.1}, {:.1}] deg, \
         {rest_ticks} ticks at rest, {stopping_ticks} ticks of automatic stopping, \
         {turning_ticks} ticks turning, balancer offset up to {:.2} mm, ankle tilt up to \
         {:.4} deg; {allocs} allocations",
        min_yaw.to_degrees(),
        max_yaw.to_degrees(),
        max_offset * 1e3,
        max_tilt.to_degrees()
    );
    assert_eq!(allocs, 0, "the 1 ms path allocated {allocs} times");
    assert!(all_finite);
    assert_eq!(ik_failures, 0, "the balancer's leg IK failed");
    assert!(max_tilt > 0.0, "the ankle compliance acted");
    assert!(
        max_offset > 0.0 && max_offset <= params.max_offset + 1e-12,
        "balancer offset {max_offset} m on one axis, limit {} m",
        params.max_offset
    );
    assert!(steps >= 40, "only {steps} steps");
    assert!(path > 1.0, "torso travelled only {path:.3} m");
    assert!(
        disp > 0.5,
        "torso ended only {disp:.3} m from where it started"
    );
    assert!(rest_ticks > 500, "the zero input should stop the walk");
    assert!(stopping_ticks > 0, "automatic stopping steps played");
    assert!(turning_ticks > 0, "turned");
    assert!(
        corrected > 0,
        "no step from a turning angle between the library's"
    );
    assert_eq!(
        rejected, 0,
        "plan_step gave footprints the generator rejected"
    );
    paced_walk_does_not_allocate(&robot);
    capture_walk_does_not_allocate(&robot);
}

/// Stepping in place for 60 s on H6's pace families with capture stepping on, fed a synthetic
/// capture point deviation that jumps every 3 s (a push, alternately forward and to the left, for 1.1 s):
/// `CaptureState::on_tick` (mid-step `Walker::retarget`, the sequence manager's blend) and the moved
/// next footprint through `Capturing` and `MainPlanner::answer` allocate nothing.
fn capture_walk_does_not_allocate(robot: &gaitmix_core::load::LoadedRobot) {
    use gaitmix_mixer::capture::{CaptureParams, CaptureState, Capturing, footprint_shift};
    use gaitmix_mixer::footprint::Footprint;
    use gaitmix_mixer::main_planner::{MainPlanner, Script};
    let mut w = paced_walker(robot);
    let p = CaptureParams {
        enabled: true,
        height: robot.model.params.torso_height,
        ..CaptureParams::default()
    };
    let list = [Footprint::default(); 60];
    let script = Script::Footprints {
        list: &list,
        clamp: false,
        step_times: &[],
    };
    let mut planner = MainPlanner::new(&script);
    let mut mid = CaptureState::default();
    let (mut steps, mut retargets, mut moved_next, mut events) = (0usize, 0usize, 0usize, 0usize);
    let mut all_finite = true;
    ALLOCS.store(0, Ordering::SeqCst);
    ENABLED.store(true, Ordering::SeqCst);
    for k in 0..60_000usize {
        let tick = w.tick();
        steps += usize::from(tick.step_started);
        // A deviation of 60 mm for 1.1 s every 3 s (a request falls in each), forward then to
        // the left.
        let phase = k % 3000;
        let dev = match (phase < 1100, (k / 3000) % 2) {
            (true, 0) => [0.06, 0.0],
            (true, _) => [0.0, 0.06],
            _ => [0.0, 0.0],
        };
        if mid.on_tick(&p, &mut w, &tick, dev).is_some() {
            retargets += 1;
        }
        let s = &tick.sample;
        all_finite &= s.torso.x.is_finite() && s.torso.y.is_finite() && s.zmp[0].is_finite();
        if tick.request_next && w.queued() == 0 {
            let st = *w.state();
            let mut on_event = |_e| events += 1;
            let shift =
                footprint_shift(&p, st.stance.yaw, st.swing, dev, 0.5).filter(|_| mid.active());
            match shift {
                Some(shift) => {
                    let mut sink = Capturing::new(&mut w, &p, shift);
                    planner.answer(&script, &mut sink, &tick, k, &mut on_event);
                    moved_next += usize::from(sink.moved.is_some());
                }
                None => planner.on_tick(&script, &mut w, &tick, k, &mut on_event),
            }
        }
    }
    ENABLED.store(false, Ordering::SeqCst);
    let allocs = ALLOCS.load(Ordering::SeqCst);
    println!(
        "60 s capture walk: {steps} steps, {retargets} moved mid-step, {moved_next} next \
         footprints moved, {events} planner events; {allocs} allocations"
    );
    assert_eq!(allocs, 0, "the capture 1 ms path allocated {allocs} times");
    assert!(all_finite);
    assert!(steps >= 40, "only {steps} steps");
    assert!(retargets >= 5, "only {retargets} steps moved mid-step");
    assert!(moved_next >= 2, "only {moved_next} next footprints moved");
}

/// The 60 s joystick walk with the natural cadence over H6's pace families: `Walker::tick`,
/// `Walker::plan`, `Walker::pace` and `Walker::command_paced` allocate nothing (run after the
/// first walk, in the same test: the counter is global).
fn paced_walk_does_not_allocate(robot: &gaitmix_core::load::LoadedRobot) {
    let mut w = paced_walker(robot);
    w.set_cadence(gaitmix_mixer::Cadence::Natural);
    let (mut steps, mut mixed, mut rejected) = (0usize, 0usize, 0usize);
    let mut durations = [0usize; 8];
    let mut n_durations = 0usize;
    let mut all_finite = true;
    ALLOCS.store(0, Ordering::SeqCst);
    ENABLED.store(true, Ordering::SeqCst);
    for _ in 0..60_000 {
        let tick = w.tick();
        if tick.step_started {
            steps += 1;
            if let Some(s) = w.current() {
                if s.pace.is_some_and(|p| p.a > 0.0) {
                    mixed += 1;
                }
                if n_durations < durations.len() && !durations[..n_durations].contains(&s.samples) {
                    durations[n_durations] = s.samples;
                    n_durations += 1;
                }
            }
        }
        let s = &tick.sample;
        all_finite &= s.torso.x.is_finite() && s.torso.y.is_finite() && s.zmp[0].is_finite();
        if tick.request_next && w.queued() == 0 {
            let input = input_at(tick.t);
            if let Some(fp) = w.plan(&input) {
                let pace = w.pace(&input);
                if w.command_paced(&fp, pace).is_err() {
                    rejected += 1;
                }
            }
        }
    }
    ENABLED.store(false, Ordering::SeqCst);
    let allocs = ALLOCS.load(Ordering::SeqCst);
    println!(
        "60 s paced walk: {steps} steps, {mixed} mixed between two pace families, durations \
         {:?} samples; {allocs} allocations",
        &durations[..n_durations]
    );
    assert_eq!(allocs, 0, "the paced 1 ms path allocated {allocs} times");
    assert!(all_finite);
    assert_eq!(rejected, 0, "the step planner's step times were refused");
    assert!(steps >= 40, "only {steps} steps");
    assert!(mixed >= 10, "only {mixed} steps between the families");
    assert!(
        n_durations >= 4,
        "durations {:?}",
        &durations[..n_durations]
    );
}

/// A walker on H6's library and its pace families, left foot first.
fn paced_walker(robot: &gaitmix_core::load::LoadedRobot) -> Walker<'static> {
    Walker::from_paces(
        H6_LIBRARY,
        gaitmix_robots::h6::PACES,
        &robot.model,
        Side::Left,
    )
    .expect("walker")
}
