//! Connection of mixed steps (Section 5 of Nishiwaki et al.): a seeded random walk of at least 40
//! accepted footprints (forward, backward, sideward, turning, a stop and a restart while walking
//! straight and another while turning), played by the sequence manager at 1 ms; and the same
//! with turns of any angle up to 20°, drawn anew every step (beyond Section 6.2). At every step
//! boundary the torso, both soles and the torso velocity must connect; across every tick the
//! reference ZMP, the soles and the torso must move continuously.

use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, LevelPose as Pose};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::Mode;
use gaitmix_mixer::sequence::Tick;
use gaitmix_mixer::step::{Step, StepKind};
use gaitmix_mixer::walker::Walker;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix_robots::h6::robot as default_robot;

use gaitmix_core::rng::SplitMix64 as Rng;

/// A played step: its first tick, the step and whether it was an automatic stopping step.
#[derive(Clone, Copy, Debug)]
struct Played {
    first_tick: usize,
    step: Step,
    automatic: bool,
}

/// What the walk recorded.
struct Record {
    ticks: Vec<Tick>,
    played: Vec<Played>,
    accepted: usize,
    rejected: Vec<StepError>,
    turning_commands: usize,
    stops: usize,
    /// The generator's mode when commanding stopped.
    stop_modes: Vec<Mode>,
}

/// Accepted-footprint counts at which commanding stops until the robot is at rest; the second
/// one is preceded by forced turning so the walker stops from a turning walk.
const STOP_AT: [usize; 2] = [14, 30];
/// Accepted footprints after which the walk ends (with its own automatic stop).
const TOTAL: usize = 44;
/// Ticks at rest before commanding again.
const REST_TICKS: usize = 300;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Walk,
    Stopping { rest: usize },
    Done { rest: usize },
}

/// The turning run in progress: turn per step, direction sign of `forward`, steps left.
#[derive(Clone, Copy, Debug)]
struct TurnRun {
    turn_deg: f64,
    dir: f64,
    left: usize,
}

/// Which turns a walk draws.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Turns {
    /// The library's angles (±10°, ±20°), one per run.
    Library,
    /// Any angle in (0°, 20°], drawn anew for every step of a run (one sign per run).
    Any,
}

fn random_footprint(
    w: &Walker,
    rng: &mut Rng,
    run: &mut Option<TurnRun>,
    accepted: usize,
    turns_of: Turns,
) -> Footprint {
    // Force a turning run right before the second stop so that it stops from turning.
    let force = accepted + 3 >= STOP_AT[1] && accepted < STOP_AT[1];
    if run.is_none() && (force || rng.unit() < 0.12) {
        let turns = [10.0, -10.0, 20.0, -20.0];
        let x1 = w.state().start.x;
        // Mostly follow the walk (forward turning with the swing foot behind); sometimes not
        // (a forward turn after a backward step, or the reverse), which the generator plans
        // as any other step.
        let dir = if force || rng.unit() < 0.8 {
            if x1 > 1e-9 { -1.0 } else { 1.0 }
        } else if rng.unit() < 0.5 {
            -1.0
        } else {
            1.0
        };
        *run = Some(TurnRun {
            turn_deg: turns[rng.below(4) as usize],
            dir,
            left: if force { 3 } else { 1 + rng.below(4) as usize },
        });
    }
    if let (Some(r), Turns::Any) = (run.as_mut(), turns_of) {
        r.turn_deg = rng.range(0.5, 20.0).copysign(r.turn_deg);
    }
    let forward = rng.range(-160.0, 160.0);
    let sideward = rng.range(0.0, 140.0);
    match run {
        Some(r) => Footprint::from_mm_deg(r.dir * forward.abs(), sideward, r.turn_deg),
        None => Footprint::from_mm_deg(forward, sideward, 0.0),
    }
}

fn run_walk(seed: u64, turns: Turns) -> (Walker<'static>, Record) {
    let robot = default_robot().expect("H6 loads");
    let mut w = Walker::from_library(H6_LIBRARY, &robot.model, Side::Left).expect("walker");
    let mut rng = Rng(seed);
    let mut rec = Record {
        ticks: Vec::new(),
        played: Vec::new(),
        accepted: 0,
        rejected: Vec::new(),
        turning_commands: 0,
        stops: 0,
        stop_modes: Vec::new(),
    };
    let mut phase = Phase::Walk;
    let mut run: Option<TurnRun> = None;
    let mut stop_idx = 0;
    for k in 0..400_000usize {
        let tick = w.tick();
        if tick.step_started {
            let step = w.current().expect("a step is playing when one starts");
            assert_eq!(Some(step.kind), tick.kind);
            rec.played.push(Played {
                first_tick: k,
                step,
                automatic: tick.stopping,
            });
        }
        rec.ticks.push(tick);
        match phase {
            Phase::Walk => {
                if !(tick.request_next && w.queued() == 0) {
                    continue;
                }
                if stop_idx < STOP_AT.len() && rec.accepted == STOP_AT[stop_idx] {
                    stop_idx += 1;
                    rec.stops += 1;
                    rec.stop_modes.push(w.state().mode);
                    run = None;
                    phase = Phase::Stopping { rest: 0 };
                    continue;
                }
                if rec.accepted == TOTAL {
                    phase = Phase::Done { rest: 0 };
                    continue;
                }
                // Random footprints until one is accepted (bounded; a zero footprint never fails
                // from a walking or turning state).
                let mut ok = false;
                for _ in 0..50 {
                    let fp = random_footprint(&w, &mut rng, &mut run, rec.accepted, turns);
                    let (fp, _) = w.generator().clamp(&fp);
                    match w.command(&fp) {
                        Ok(_) => {
                            ok = true;
                            if fp.turn != 0.0 {
                                rec.turning_commands += 1;
                            }
                            break;
                        }
                        Err(e) => rec.rejected.push(e),
                    }
                }
                if !ok {
                    w.command(&Footprint::default())
                        .expect("a zero footprint is always accepted while walking");
                }
                rec.accepted += 1;
                if let Some(r) = &mut run {
                    r.left -= 1;
                    if r.left == 0 {
                        run = None;
                    }
                }
            }
            Phase::Stopping { rest } => {
                let rest = if tick.kind.is_none() { rest + 1 } else { 0 };
                phase = if rest >= REST_TICKS {
                    Phase::Walk
                } else {
                    Phase::Stopping { rest }
                };
            }
            Phase::Done { rest } => {
                let rest = if tick.kind.is_none() { rest + 1 } else { 0 };
                if rest >= REST_TICKS {
                    return (w, rec);
                }
                phase = Phase::Done { rest };
            }
        }
    }
    panic!(
        "the walk did not finish: {} accepted, phase {phase:?}",
        rec.accepted
    );
}

fn dist3(a: &Pose, b: &Pose) -> f64 {
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
}

fn max_axis(a: &Pose, b: &Pose) -> f64 {
    (a.x - b.x)
        .abs()
        .max((a.y - b.y).abs())
        .max((a.z - b.z).abs())
}

#[derive(Default, Debug)]
struct Worst {
    pos: (f64, usize),
    yaw: (f64, usize),
    vel: (f64, usize),
    zmp_boundary: (f64, usize),
    zmp_tick: (f64, usize),
    stance: (f64, usize),
    torso_tick: (f64, usize),
    zmp_accel: (f64, usize),
    torso_accel: (f64, usize),
}

fn bump(w: &mut (f64, usize), v: f64, at: usize) {
    // NaN must count as worst.
    if v.is_nan() || v > w.0 {
        w.0 = v;
        w.1 = at;
    }
}

#[test]
fn random_walk_connects_every_step() {
    check_walk(0x5EED_6A17_0001, Turns::Library);
}

#[test]
fn random_walk_of_any_turning_angle_connects_every_step() {
    check_walk(0x5EED_6A17_0014, Turns::Any);
}

fn check_walk(seed: u64, turns: Turns) {
    // Another seed can be tried with MIXER_CONNECTION_SEED=<u64>.
    let seed = std::env::var("MIXER_CONNECTION_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(seed);
    println!("seed {seed}, turns {turns:?}");
    let (w, rec) = run_walk(seed, turns);
    let p = &w.generator().patterns;
    let dt = p.lib.sample_period;
    let kinds = |k: StepKind| rec.played.iter().filter(|s| s.step.kind == k).count();
    println!(
        "{} ticks, {} steps played ({} automatic), {} footprints accepted ({} turning), {} rejected, {} stops",
        rec.ticks.len(),
        rec.played.len(),
        rec.played.iter().filter(|s| s.automatic).count(),
        rec.accepted,
        rec.turning_commands,
        rec.rejected.len(),
        rec.stops,
    );
    let counts = StepKind::ALL.map(|k| format!("{k:?} {}", kinds(k)));
    println!("kinds: {}", counts.join(", "));
    let mut errs = std::collections::BTreeMap::<String, usize>::new();
    for e in &rec.rejected {
        let name = format!("{e:?}");
        let name = name.split([' ', '{']).next().unwrap_or("").to_string();
        *errs.entry(name).or_default() += 1;
    }
    println!("rejections by kind: {errs:?}");
    assert!(
        rec.accepted >= 40,
        "only {} footprints accepted",
        rec.accepted
    );
    assert_eq!(rec.stops, 2);
    println!("modes at the stops: {:?}", rec.stop_modes);
    assert!(
        matches!(rec.stop_modes[1], Mode::Turning { .. }),
        "the second stop must come from a turning walk: {:?}",
        rec.stop_modes
    );
    assert!(kinds(StepKind::Start) >= 3, "a start after each stop");
    assert!(kinds(StepKind::Stop) >= 3, "a stop step for each stop");
    assert!(kinds(StepKind::StartTurn) >= 1 && kinds(StepKind::RegularTurn) >= 1);
    assert!(kinds(StepKind::EndTurn) >= 1);
    assert!(
        rec.turning_commands * 100 >= rec.accepted * 10,
        "too few turning steps: {} of {}",
        rec.turning_commands,
        rec.accepted
    );
    // Every played step's samples agree with the ticks they were played at.
    for (i, pl) in rec.played.iter().enumerate() {
        let s0 = pl.step.sample(p, 0);
        assert_eq!(rec.ticks[pl.first_tick].sample, s0, "step {i}: first tick");
        assert_eq!(rec.ticks[pl.first_tick].index, 0);
    }

    // The rest pose the walker holds before its first step is the first step's sample 0.
    {
        let rest = &rec.ticks[0];
        assert_eq!(rest.kind, None);
        let first = rec.played[0].step.sample(p, 0);
        let d = max_axis(&rest.sample.torso, &first.torso)
            .max(max_axis(&rest.sample.left, &first.left))
            .max(max_axis(&rest.sample.right, &first.right))
            .max((rest.sample.torso.yaw - first.torso.yaw).abs())
            .max(zmp_jump(&rest.sample, &first));
        println!("initial rest pose vs first step sample 0: {d:.3e}");
        assert!(d <= 1e-6, "rest {:?}\nfirst {first:?}", rest.sample);
    }
    let mut worst = Worst::default();
    // Step boundaries.
    for (i, pair) in rec.played.windows(2).enumerate() {
        let (a, b) = (&pair[0].step, &pair[1].step);
        let n = a.samples - 1;
        let last = a.sample(p, n);
        let prev = a.sample(p, n - 1);
        let first = b.sample(p, 0);
        let second = b.sample(p, 1);
        let at = i + 1;
        let pos = max_axis(&last.torso, &first.torso)
            .max(max_axis(&last.left, &first.left))
            .max(max_axis(&last.right, &first.right));
        bump(&mut worst.pos, pos, at);
        let yaw = (last.torso.yaw - first.torso.yaw)
            .abs()
            .max((last.left.yaw - first.left.yaw).abs())
            .max((last.right.yaw - first.right.yaw).abs());
        bump(&mut worst.yaw, yaw, at);
        let va = [
            (last.torso.x - prev.torso.x) / dt,
            (last.torso.y - prev.torso.y) / dt,
        ];
        let vb = [
            (second.torso.x - first.torso.x) / dt,
            (second.torso.y - first.torso.y) / dt,
        ];
        let dv = (va[0] - vb[0]).abs().max((va[1] - vb[1]).abs());
        bump(&mut worst.vel, dv, at);
        assert!(
            pos <= 1e-6,
            "boundary {at} ({:?} -> {:?}): position jump {:.3e} m\n last  {last:?}\n first {first:?}",
            a.kind,
            b.kind,
            pos
        );
        assert!(
            yaw <= 1e-9,
            "boundary {at} ({:?} -> {:?}): yaw jump {yaw:.3e} rad",
            a.kind,
            b.kind
        );
        assert!(
            dv <= 1e-4,
            "boundary {at} ({:?} -> {:?}): torso velocity {va:?} -> {vb:?} m/s",
            a.kind,
            b.kind
        );
        // The reference ZMP across the boundary (sample N of the previous step is not played:
        // the next step's sample 0 stands for it).
        let t = pair[1].first_tick;
        let z = zmp_jump(&rec.ticks[t - 1].sample, &rec.ticks[t].sample);
        bump(&mut worst.zmp_boundary, z, at);
        assert!(
            z <= 1e-3,
            "boundary {at} ({:?} -> {:?}): reference ZMP jumps {:.3} mm",
            a.kind,
            b.kind,
            z * 1e3
        );
    }
    // Every consecutive pair of ticks.
    for (k, pair) in rec.ticks.windows(2).enumerate() {
        let (a, b) = (&pair[0].sample, &pair[1].sample);
        let at = k + 1;
        // The reference ZMP moves fast in double support by design (up to ~5 mm per tick in the
        // last 200 ms of a long diagonal step), so 1 mm per tick holds at the step boundaries
        // (checked above); everywhere a jump shows as a second difference (below).
        let z = zmp_jump(a, b);
        bump(&mut worst.zmp_tick, z, at);
        assert!(
            z <= 10e-3,
            "tick {at}: reference ZMP jumps {:.3} mm",
            z * 1e3
        );
        for (sa, sb, side) in [(&a.left, &b.left, "left"), (&a.right, &b.right, "right")] {
            if sa.z == 0.0 && sb.z == 0.0 {
                let d = (sa.x - sb.x)
                    .abs()
                    .max((sa.y - sb.y).abs())
                    .max((sa.yaw - sb.yaw).abs());
                bump(&mut worst.stance, d, at);
                // Inside a step a grounded sole is bit-identical; across a boundary the landing
                // pose is recomposed from the stance pose (rounding only).
                let tol = if pair[1].step_started { 1e-12 } else { 0.0 };
                assert!(
                    d <= tol,
                    "tick {at}: {side} sole on the ground moves by {d:.3e} ({sa:?} -> {sb:?})"
                );
            }
        }
        let dt_pos = dist3(&a.torso, &b.torso);
        bump(&mut worst.torso_tick, dt_pos, at);
        assert!(
            dt_pos < 1e-3,
            "tick {at}: torso moves {:.3} mm in one tick",
            dt_pos * 1e3
        );
    }
    // No jumps anywhere: second differences of the reference ZMP and the torso position.
    for (k, t3) in rec.ticks.windows(3).enumerate() {
        let (a, b, c) = (&t3[0].sample, &t3[1].sample, &t3[2].sample);
        let at = k + 1;
        let dz = ((c.zmp[0] - 2.0 * b.zmp[0] + a.zmp[0]).powi(2)
            + (c.zmp[1] - 2.0 * b.zmp[1] + a.zmp[1]).powi(2))
        .sqrt();
        bump(&mut worst.zmp_accel, dz, at);
        assert!(
            dz <= 0.5e-3,
            "tick {at}: reference ZMP second difference {:.3} mm (a jump)",
            dz * 1e3
        );
        let dt2 = ((c.torso.x - 2.0 * b.torso.x + a.torso.x).powi(2)
            + (c.torso.y - 2.0 * b.torso.y + a.torso.y).powi(2)
            + (c.torso.z - 2.0 * b.torso.z + a.torso.z).powi(2))
        .sqrt();
        bump(&mut worst.torso_accel, dt2, at);
        assert!(
            dt2 <= 2e-5,
            "tick {at}: torso second difference {:.3e} m (a velocity jump)",
            dt2
        );
    }
    println!(
        "worst boundary position jump {:.3e} m (boundary {}), yaw jump {:.3e} rad (boundary {})",
        worst.pos.0, worst.pos.1, worst.yaw.0, worst.yaw.1
    );
    println!(
        "worst boundary torso velocity jump {:.3e} m/s (boundary {})",
        worst.vel.0, worst.vel.1
    );
    println!(
        "worst reference ZMP step: {:.4} mm at a boundary (boundary {}), {:.4} mm over all ticks (tick {})",
        worst.zmp_boundary.0 * 1e3,
        worst.zmp_boundary.1,
        worst.zmp_tick.0 * 1e3,
        worst.zmp_tick.1
    );
    println!(
        "worst grounded-sole motion {:.3e} (m or rad, tick {}), worst torso motion per tick {:.4} mm (tick {})",
        worst.stance.0,
        worst.stance.1,
        worst.torso_tick.0 * 1e3,
        worst.torso_tick.1
    );
    println!(
        "worst second differences: reference ZMP {:.4} mm (tick {}), torso {:.3e} m (tick {})",
        worst.zmp_accel.0 * 1e3,
        worst.zmp_accel.1,
        worst.torso_accel.0,
        worst.torso_accel.1
    );
}

fn zmp_jump(a: &BodyReference, b: &BodyReference) -> f64 {
    ((a.zmp[0] - b.zmp[0]).powi(2) + (a.zmp[1] - b.zmp[1]).powi(2)).sqrt()
}

/// When nothing comes from a turning walk the walker plays two automatic steps (end of turning,
/// then stop); both are the generator's stopping steps and must be reported as such.
#[test]

fn automatic_stop_from_turning_reports_both_steps() {
    let robot = default_robot().expect("H6 loads");
    let mut w = Walker::from_library(H6_LIBRARY, &robot.model, Side::Left).expect("walker");
    let fps = [
        Footprint::from_mm_deg(100.0, 0.0, 0.0),
        Footprint::from_mm_deg(100.0, 0.0, 10.0),
        Footprint::from_mm_deg(100.0, 0.0, 10.0),
    ];
    let mut next = 0;
    let mut played: Vec<(StepKind, bool)> = Vec::new();
    let mut rest = 0;
    for _ in 0..20_000 {
        let t = w.tick();
        if t.step_started {
            played.push((t.kind.expect("kind"), t.stopping));
        }
        if t.request_next && w.queued() == 0 && next < fps.len() {
            w.command(&fps[next]).expect("accepted");
            next += 1;
        }
        if next == fps.len() && t.kind.is_none() {
            rest += 1;
            if rest > 10 {
                break;
            }
        }
    }
    assert!(matches!(w.state().mode, Mode::Rest));
    let auto = &played[fps.len()..];
    assert_eq!(
        auto.iter().map(|p| p.0).collect::<Vec<_>>(),
        [StepKind::EndTurn, StepKind::Stop],
        "played {played:?}"
    );
    assert!(
        auto.iter().all(|p| p.1),
        "both automatic stopping steps must have Tick::stopping set: {auto:?}"
    );
}
