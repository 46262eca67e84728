//! The 1 ms loop of every control node allocates nothing after start-up: the main planner, the
//! generator, the sequence manager and the balancer run as threads of this test (each with its
//! own iceoryx2 node, as in its own process) against the real robot node in lockstep, and a
//! counting allocator counts each thread's allocations from tick 500 to the end of the walk.
//!
//! The robot node itself is the simulation (rapier and the sim's sensor readers allocate; a real
//! robot replaces it); its transport calls are counted in `gaitmix-ipc`'s own no-allocation test.
//! The logger serialises JSON and is not a 1 ms loop.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use gaitmix_ipc::Namespace;
use gaitmix_ipc::alloc_count::{CountingAlloc, thread_allocs};
use gaitmix_mixer::scenario::Scenario;
use gaitmix_nodes::robot::{End, RobotNode, RobotOptions};
use gaitmix_nodes::{NodeOptions, Timing};
use gaitmix_sim::closed_loop::LoopConfig;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

const WARM_UP_TICKS: u64 = 500;
const FORWARD: &str = include_str!("../../../../examples/forward.toml");
const DEMO: &str = include_str!("../../../../examples/demo.toml");

/// The robot's tick counter once its walk has ended.
const ENDED: u64 = u64::MAX;

/// Runs `step` until it returns false; the allocations from the robot's tick `WARM_UP_TICKS` to
/// the end of its walk (what the nodes do after the run, dropping their ports, is not counted),
/// and the steps counted.
fn counted(tick: &AtomicU64, mut step: impl FnMut() -> bool) -> (u64, u64) {
    let mut steps = 0;
    while tick.load(Ordering::Relaxed) < WARM_UP_TICKS {
        if !step() {
            return (u64::MAX, 0);
        }
    }
    let before = thread_allocs();
    let mut allocs = 0;
    loop {
        let go = step();
        if tick.load(Ordering::Relaxed) != ENDED {
            steps += 1;
            allocs = thread_allocs() - before;
        }
        if !go {
            return (allocs, steps);
        }
    }
}

fn walk(scenario_text: &'static str, tag: &str) {
    let ns = Namespace::for_test(tag).expect("namespace");
    let mut opts = NodeOptions::new(ns.clone());
    opts.timing = Timing::Lockstep;
    // A wait that times out cleans up dead nodes (which allocates): only a fault does that.
    opts.liveness = Duration::from_secs(2);
    opts.status_every = None;
    let robot: &'static _ = Box::leak(Box::new(gaitmix_robots::load(None).expect("H6")));
    let lib: &'static [u8] = Box::leak(
        gaitmix_robots::library(None)
            .expect("library")
            .into_owned()
            .into_boxed_slice(),
    );
    let sc: &'static Scenario =
        Box::leak(Box::new(Scenario::parse(scenario_text).expect("scenario")));
    let tick = Arc::new(AtomicU64::new(0));
    let mut threads = Vec::new();
    let timeout = Duration::from_millis(50);
    {
        let (opts, tick) = (opts.clone(), tick.clone());
        threads.push((
            "main planner",
            std::thread::spawn(move || {
                let mut n = gaitmix_nodes::main_planner::MainPlannerNode::new(&opts, sc.script())
                    .expect("main planner");
                counted(&tick, || n.step(timeout).expect("main planner step"))
            }),
        ));
    }
    {
        let (opts, tick) = (opts.clone(), tick.clone());
        threads.push((
            "generator",
            std::thread::spawn(move || {
                let mut n = gaitmix_nodes::generator::GeneratorNode::new(
                    &opts,
                    robot,
                    lib,
                    &[],
                    gaitmix_mixer::Cadence::Fixed,
                    capture(robot),
                )
                .expect("generator");
                counted(&tick, || n.step(timeout).expect("generator step"))
            }),
        ));
    }
    {
        let (opts, tick) = (opts.clone(), tick.clone());
        threads.push((
            "sequence manager",
            std::thread::spawn(move || {
                let mut n = gaitmix_nodes::sequence::SequenceNode::new(
                    &opts,
                    robot,
                    lib,
                    &[],
                    sc.first,
                    capture(robot),
                )
                .expect("sequence manager");
                assert!(n.start().expect("start"));
                counted(&tick, || n.step(timeout).expect("sequence manager step"))
            }),
        ));
    }
    {
        let (opts, tick) = (opts.clone(), tick.clone());
        threads.push((
            "balancer",
            std::thread::spawn(move || {
                let cfg = LoopConfig::for_robot(robot);
                let mut n =
                    gaitmix_nodes::balancer::BalancerNode::new(&opts, robot, cfg.balancer, 1e-3)
                        .expect("balancer")
                        .expect("a first reference");
                counted(&tick, || n.step(timeout).expect("balancer step"))
            }),
        ));
    }
    let cfg = LoopConfig {
        first: sc.first,
        ..LoopConfig::for_robot(robot)
    };
    let mut node = RobotNode::new(&opts, robot, lib, &[], RobotOptions::new(cfg)).expect("robot");
    let t = tick.clone();
    let summary = node
        .run_with(&mut |k| t.store(k, Ordering::Relaxed))
        .expect("the walk");
    assert_eq!(summary.end, End::Finished, "the walk ends normally");
    assert!(summary.ticks > 2 * WARM_UP_TICKS, "{} ticks", summary.ticks);
    for (name, th) in threads {
        let (allocs, steps) = th.join().expect("node thread");
        assert!(steps > 100, "{name}: {steps} steps counted");
        assert_eq!(
            allocs, 0,
            "{name}: {allocs} allocations in {steps} steps after start-up"
        );
    }
    ns.purge_files();
}

#[test]
fn control_nodes_allocate_nothing_after_start_up_forward() {
    walk(FORWARD, "alloc-fwd");
}

#[test]
fn control_nodes_allocate_nothing_after_start_up_demo_timeline() {
    walk(DEMO, "alloc-demo");
}

/// Push stepping on (it watches the lean every tick; nothing pushes the robot here).
fn capture(robot: &gaitmix_core::load::LoadedRobot) -> gaitmix_mixer::capture::CaptureParams {
    let mut c = LoopConfig::for_robot(robot).capture;
    c.enabled = true;
    c
}
