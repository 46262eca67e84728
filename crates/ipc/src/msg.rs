//! The messages of Figure 8: one fixed-size `#[repr(C)]` type per arrow, each starting with a
//! [`Header`] (sequence number and the robot's time stamp). Layouts are documented field by field
//! for other languages in `docs/ipc.md` (a test checks every offset there with
//! `core::mem::offset_of!`); sizes are asserted at compile time below.
//!
//! Rules of the layouts: little-endian (the machine's), `f64` and `u64` 8-byte aligned, explicit
//! padding fields (`_pad*`, always zero), enumerations as `u8` codes (a foreign writer's bad code
//! is a [`crate::WireError`], never undefined behaviour), fixed capacities ([`MAX_JOINTS`],
//! [`MAX_LINKS`], [`MAX_POLYGON`]) with a count beside each array. The `type_name` carries a
//! version: a changed layout gets a new name, and iceoryx2 refuses to connect the two.
//!
//! Every message here is plain data; turning it into the control types (and refusing it) is
//! [`crate::wire`]'s job.

use iceoryx2::prelude::*;

/// Joint capacity of the joint-vector messages (the core's model capacity).
pub const MAX_JOINTS: usize = gaitmix_core::DEFAULT_CAPACITY;
/// Link capacity of [`FrameMsg`].
pub const MAX_LINKS: usize = gaitmix_core::DEFAULT_CAPACITY;
/// Vertex capacity of a support polygon in [`FrameMsg`].
pub const MAX_POLYGON: usize = gaitmix_core::support::MAX_VERTICES;
/// Load cells per foot in [`FootMsg`].
pub const MAX_CELLS: usize = gaitmix_core::MAX_SENSORS;

/// The first field of every message.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct Header {
    /// Sequence number: the tick for the per-tick messages, a counter for the others.
    pub seq: u64,
    /// The robot's time, ns since its first tick (`tick × period`).
    pub stamp_ns: u64,
}

/// A pose on the ground (`gaitmix_core::pose::GroundPose`): m, m, rad.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct GroundPoseMsg {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

/// A level pose (`gaitmix_core::pose::LevelPose`): m, m, m, rad.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct LevelPoseMsg {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

/// The body reference (`gaitmix_core::pose::BodyReference`), world frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct BodyReferenceMsg {
    /// Torso.
    pub torso: LevelPoseMsg,
    /// Left sole.
    pub left: LevelPoseMsg,
    /// Right sole.
    pub right: LevelPoseMsg,
    /// Reference ZMP, world x, y, m.
    pub zmp: [f64; 2],
    /// 1 while a swing sole is in the air, else 0.
    pub single_support: u8,
    /// Zero.
    pub _pad: [u8; 7],
}

/// A footprint (`gaitmix_mixer::Footprint`): the swing sole against the stance sole.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct FootprintValue {
    /// Forward, m.
    pub forward: f64,
    /// Sideward, outward from the neutral stance, m.
    pub sideward: f64,
    /// Turn, rad (+ left).
    pub turn: f64,
}

/// A mixture of at most [`MIX_TERMS`] patterns (`gaitmix_mixer::mix::Mix`).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct MixMsg {
    /// Pattern indices (the library's order); entries past `n` are ignored.
    pub idx: [u16; MIX_TERMS],
    /// Terms used, 1..=[`MIX_TERMS`].
    pub n: u32,
    /// Zero.
    pub _pad: u32,
    /// Weights (sum 1).
    pub w: [f64; MIX_TERMS],
}

/// Terms of a [`MixMsg`] (`gaitmix_mixer::mix::MIX_TERMS`).
pub const MIX_TERMS: usize = gaitmix_mixer::mix::MIX_TERMS;

/// The connection correction of a step (`gaitmix_mixer::step::Correction`), meaningful when
/// [`StepMsg::has_correction`] is 1.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct CorrectionMsg {
    /// Torso position offset at the start, m.
    pub torso: [f64; 2],
    /// Torso velocity offset at the start times the step's duration, m.
    pub torso_vt: [f64; 2],
    /// Swing sole offset at the start, m.
    pub swing: [f64; 2],
    /// `z_c / (g T²)`.
    pub zmp_k: f64,
    /// Last sample on the ground before lift-off.
    pub lift: u32,
    /// First sample on the ground after touchdown.
    pub land: u32,
}

/// The mixture of two pace families of a step at another step time than the nominal library's
/// (`gaitmix_mixer::pace::PaceMix`), meaningful when `has` is 1.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct PaceMsg {
    /// 1 when the step is mixed between pace families; 0: the nominal library's timing.
    pub has: u8,
    /// The shorter family's index in the pace set.
    pub lo: u8,
    /// The longer family's index.
    pub hi: u8,
    /// Zero.
    pub _pad: [u8; 5],
    /// Weight of `hi`, in [0, 1].
    pub a: f64,
    /// `z_c / (g Δt²)`.
    pub zmp_k: f64,
}

/// Step kind codes of [`StepMsg::kind`] (`gaitmix_mixer::StepKind`; 0 is "none" where a field
/// may be empty).
pub mod step_kind {
    /// No step.
    pub const NONE: u8 = 0;
    /// Start.
    pub const START: u8 = 1;
    /// Normal.
    pub const NORMAL: u8 = 2;
    /// Stop.
    pub const STOP: u8 = 3;
    /// Start of turning.
    pub const START_TURN: u8 = 4;
    /// Regular turning.
    pub const REGULAR_TURN: u8 = 5;
    /// End of turning.
    pub const END_TURN: u8 = 6;
}

/// Side codes: 0 left, 1 right.
pub mod side {
    /// The left foot.
    pub const LEFT: u8 = 0;
    /// The right foot.
    pub const RIGHT: u8 = 1;
}

/// A mixed step (`gaitmix_mixer::Step`), the paper's representation: mixtures and boundary
/// state, no samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct StepMsg {
    /// [`step_kind`] code (never `NONE` in a valid step).
    pub kind: u8,
    /// Swing foot, [`side`] code.
    pub swing: u8,
    /// 1 when `base` holds the in-place pattern.
    pub has_base: u8,
    /// 1 when `correction` holds the step's connection correction.
    pub has_correction: u8,
    /// The in-place pattern (see `Step::base`).
    pub base: u16,
    /// Zero.
    pub _pad2: u16,
    /// Samples, both boundaries included.
    pub samples: u64,
    /// World pose of the stance sole.
    pub stance: GroundPoseMsg,
    /// Sine and cosine of the stance yaw.
    pub stance_sc: [f64; 2],
    /// Mixture of the x channels.
    pub x_mix: MixMsg,
    /// Mixture of the y-z patterns.
    pub y_mix: MixMsg,
    /// Swing sole at the start, relative to the stance sole (left-step frame).
    pub start: GroundPoseMsg,
    /// Swing sole at the end, relative to the stance sole (left-step frame).
    pub end: GroundPoseMsg,
    /// The footprint the step realises.
    pub footprint: FootprintValue,
    /// The connection correction (see `has_correction`).
    pub correction: CorrectionMsg,
    /// The pace families' mixture (see [`PaceMsg::has`]).
    pub pace: PaceMsg,
}

/// Generator mode codes of [`GenStateMsg::mode`].
pub mod mode {
    /// At rest.
    pub const REST: u8 = 0;
    /// Walking straight.
    pub const WALKING: u8 = 1;
    /// Inside a turning walk.
    pub const TURNING: u8 = 2;
}

/// The walking pattern generator's state between steps (`gaitmix_mixer::GenState`).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct GenStateMsg {
    /// [`mode`] code.
    pub mode: u8,
    /// Zero (the angle's index in version 1 of the messages).
    pub _pad0: u8,
    /// Turning: 1 for a backward turning walk.
    pub backward: u8,
    /// Turning: 1 when turning left.
    pub left: u8,
    /// The foot that swings next, [`side`] code.
    pub swing: u8,
    /// Zero.
    pub _pad: [u8; 3],
    /// World pose of the next stance sole.
    pub stance: GroundPoseMsg,
    /// Start of the next swing relative to the stance sole.
    pub start: GroundPoseMsg,
    /// Turning: the last step's turning angle, rad, in (0, the library's largest].
    pub angle: f64,
    /// The torso where the last step ended, in the next step's frame (x, y m; rates m/s).
    pub torso: [f64; 4],
}

/// The stopping steps that follow a step (`gaitmix_mixer::Stopping`).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct StoppingMsg {
    /// How many of `steps` are present (0..=2, in order).
    pub n: u8,
    /// Zero.
    pub _pad: [u8; 7],
    /// The steps.
    pub steps: [StepMsg; 2],
    /// The state once the first step is played.
    pub after_first: GenStateMsg,
    /// The state once all are played.
    pub after: GenStateMsg,
}

/// Main planner → step planner (in the generator node): the joystick-like input vector in
/// force at the queried time (the answer to [`CommandQueryMsg`] for a timeline script).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Input/v1")]
pub struct InputMsg {
    /// `seq`: the query answered; `stamp_ns`: its time.
    pub header: Header,
    /// Forward (+) / backward (−), [−1, 1].
    pub forward: f64,
    /// Left (+) / right (−), [−1, 1].
    pub sideward: f64,
    /// Turn left (+) / right (−), [−1, 1].
    pub turn: f64,
    /// 1 when the script has been played (the timeline's last entry has passed).
    pub done: u8,
    /// Zero.
    pub _pad: [u8; 7],
}

/// Main planner → walking pattern generator: the footprint at the queried script position
/// (the answer to [`CommandQueryMsg`] for a footprint script).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Footprint/v2")]
pub struct FootprintMsg {
    /// `seq`: the query answered; `stamp_ns`: its time.
    pub header: Header,
    /// Index of the footprint in the script.
    pub at: u64,
    /// The footprint.
    pub footprint: FootprintValue,
    /// 1: clamp into the limits instead of refusing (scenario `clamp = true`).
    pub clamp: u8,
    /// 1: the script has no footprint at `at` (it has been played).
    pub end: u8,
    /// 1: the step takes `step_time`; 0: the nominal library's step time.
    pub has_step_time: u8,
    /// Zero.
    pub _pad: [u8; 5],
    /// The step's normal step time, s (meaningful when `has_step_time` is 1).
    pub step_time: f64,
}

/// Generator → main planner: which command the step planner needs (the script position and
/// the time of the sequence manager's request).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.CommandQuery/v1")]
pub struct CommandQueryMsg {
    /// `seq`: a counter of queries; `stamp_ns`: the request's tick time.
    pub header: Header,
    /// The script position (footprints given or refused so far).
    pub cursor: u64,
    /// The request's time, s since the sequence manager started (`Tick::t`).
    pub t: f64,
}

/// Sequence manager → generator: the request for the next step, from 100 ms before the current
/// step ends (Section 6.3), with everything the generator plans from: it holds no state of its
/// own between requests, so a restarted generator answers the next request as the old one would.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.StepRequest/v3")]
pub struct StepRequestMsg {
    /// `seq`: the request counter (1, 2, …); `stamp_ns`: the tick's time.
    pub header: Header,
    /// The sequence manager's tick.
    pub tick: u64,
    /// `Tick::t`, s.
    pub t: f64,
    /// Changes whenever the state to plan from changes (a step queued, a stopping step started):
    /// an answer planned from an older basis is refused.
    pub basis: u64,
    /// The script position after the last queued step.
    pub cursor: u64,
    /// The generator state after the last queued step (or after the stopping step being played).
    pub state: GenStateMsg,
    /// 1: move the footprint by `shift` to catch a push (`gaitmix_mixer::capture::Capturing`).
    pub has_shift: u8,
    /// Zero.
    pub _pad: [u8; 7],
    /// The move, (forward, outward), m.
    pub shift: [f64; 2],
}

/// Outcome codes of [`MixedStepMsg::outcome`].
pub mod outcome {
    /// A step was made: `step`, `stopping`, `after` are valid.
    pub const STEP: u8 = 0;
    /// No step: the command was "stop" (no footprint, end of script, or all refused).
    pub const NONE: u8 = 1;
    /// No step: the main planner is gone (no command source).
    pub const NO_COMMAND: u8 = 2;
}

/// Generator → sequence manager: the mixed step for a request (its mixture, a few hundred
/// bytes), with the stopping steps that follow it, so the sequence manager always holds one.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.MixedStep/v4")]
pub struct MixedStepMsg {
    /// `seq`: the request answered; `stamp_ns`: its time.
    pub header: Header,
    /// The request's basis.
    pub basis: u64,
    /// The script position after this answer.
    pub cursor: u64,
    /// [`outcome`] code.
    pub outcome: u8,
    /// 1 when the main planner has played its script (at the request's time).
    pub done: u8,
    /// 1 when `step_time` holds the step time the step was planned with.
    pub has_step_time: u8,
    /// 1 when the footprint was moved to catch a push: `moved_from` holds it as asked.
    pub moved: u8,
    /// Zero.
    pub _pad: [u8; 4],
    /// The step.
    pub step: StepMsg,
    /// The stopping steps after it.
    pub stopping: StoppingMsg,
    /// The generator state after the step.
    pub after: GenStateMsg,
    /// The normal step time the step was planned with, s (see `has_step_time`; none: the
    /// nominal library's).
    pub step_time: f64,
    /// The footprint as asked, before the move (see `moved`).
    pub moved_from: FootprintValue,
}

/// Flags of [`ReferenceMsg::flags`].
pub mod ref_flags {
    /// First sample of a step.
    pub const STEP_STARTED: u8 = 1;
    /// The sequence manager wants the next footprint.
    pub const REQUEST_NEXT: u8 = 2;
    /// The step played is an automatic stopping step.
    pub const STOPPING: u8 = 4;
    /// The script has been played and the robot is at rest: the run is over.
    pub const FINISHED: u8 = 8;
    /// At rest with no command source (generator or main planner gone).
    pub const STRANDED: u8 = 16;
    /// The step being played took another footprint on this tick (stepping to catch a push):
    /// `step` is the moved step.
    pub const MOVED: u8 = 32;
}

/// Sequence manager → balancer (and robot): the body reference of one 1 ms tick and the tick's
/// flags (`gaitmix_mixer::Tick`), with the step being played.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Reference/v4")]
pub struct ReferenceMsg {
    /// `seq`: the tick; `stamp_ns`: its time.
    pub header: Header,
    /// `Tick::t`, s.
    pub t: f64,
    /// Torso, soles, reference ZMP.
    pub body: BodyReferenceMsg,
    /// Sample index inside the current step.
    pub index: u64,
    /// Steps started so far.
    pub steps_started: u64,
    /// [`ref_flags`] bits.
    pub flags: u8,
    /// Zero.
    pub _pad: [u8; 7],
    /// The step being played (`kind` = `NONE` at rest).
    pub step: StepMsg,
}

/// Foot sensing codes of [`FootMsg::kind`] (`gaitmix_core::sole::FootSensing`).
pub mod foot_kind {
    /// No reading.
    pub const NONE: u8 = 0;
    /// Load cells: `values[..MAX_CELLS]`, N.
    pub const LOAD_CELLS: u8 = 1;
    /// Wrench at the sole frame: `values[0..3]` force N, `values[3..6]` moment N·m.
    pub const WRENCH: u8 = 2;
}

/// One foot's force sensing.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct FootMsg {
    /// [`foot_kind`] code.
    pub kind: u8,
    /// Zero.
    pub _pad: [u8; 7],
    /// Load-cell forces, or force and moment (see [`foot_kind`]).
    pub values: [f64; MAX_CELLS],
}

/// Robot → balancer (and the sequence manager's clock): what the sensors read after the
/// robot's last step (`gaitmix_core::controller::SensorReadings`).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Sensors/v1")]
pub struct SensorsMsg {
    /// `seq`: the tick these readings are for (read after the step of tick `seq − 1`);
    /// `stamp_ns`: the tick's time.
    pub header: Header,
    /// CLOCK_MONOTONIC when sent, ns (latency measurement; the balancer echoes it).
    pub sent_mono_ns: u64,
    /// The run: the robot node's start (CLOCK_MONOTONIC ns), the same in every message of a run.
    pub run: u64,
    /// 1: readings valid; 0: none yet (the first tick).
    pub valid: u8,
    /// 1: the run has ended (the last message of a run).
    pub end: u8,
    /// Zero.
    pub _pad: [u8; 2],
    /// Joint angles in `q`.
    pub n_q: u32,
    /// Left and right foot.
    pub feet: [FootMsg; 2],
    /// Torso orientation, world frame, unit quaternion `[x, y, z, w]`.
    pub torso_rotation: [f64; 4],
    /// Torso angular velocity, world frame, rad/s.
    pub torso_rate: [f64; 3],
    /// Joint angles, rad, joint-vector order (`n_q` used).
    pub q: [f64; MAX_JOINTS],
}

/// Robot → sequence manager: the robot's clock. Written once the targets of a tick are in (or
/// its deadline has passed), before the physics step: the sequence manager then computes the next
/// tick's reference while the robot steps, off the sensors → balancer → targets path.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Tick/v2")]
pub struct TickMsg {
    /// `seq`: the tick being stepped; `stamp_ns`: its time.
    pub header: Header,
    /// The run (as [`SensorsMsg::run`]).
    pub run: u64,
    /// 1: the run has ended (the last message of a run).
    pub end: u8,
    /// 1: `lean` holds a reading (none before the robot's first step).
    pub has_lean: u8,
    /// Zero.
    pub _pad: [u8; 6],
    /// The torso's lean the controller read on this tick
    /// (`gaitmix_core::controller::SensorReadings::lean`): what push stepping in the sequence
    /// manager decides the next tick on.
    pub lean: [f64; 4],
}

/// Balancer → robot (servo): the joint targets of one tick and their rates.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.JointTargets/v1")]
pub struct JointTargetsMsg {
    /// `seq`: the tick; `stamp_ns`: its time.
    pub header: Header,
    /// The `sent_mono_ns` of the sensor message these answer.
    pub sensors_mono_ns: u64,
    /// CLOCK_MONOTONIC when sent, ns.
    pub sent_mono_ns: u64,
    /// Joints in `q` and `rates`.
    pub n_q: u32,
    /// 1 when both legs were solved; 0: a leg kept its last angles.
    pub legs_ok: u8,
    /// Zero.
    pub _pad: [u8; 3],
    /// The balancer's torso offset, world x, y, m.
    pub offset: [f64; 2],
    /// Joint targets, rad.
    pub q: [f64; MAX_JOINTS],
    /// Their rates, rad/s.
    pub rates: [f64; MAX_JOINTS],
}

/// Step event codes of [`StepEventMsg::event`].
pub mod event {
    /// A step started (`commanded` valid).
    pub const STARTED: u8 = 1;
    /// A step ended (`commanded` and `achieved` valid, `stance_*` too).
    pub const LANDED: u8 = 2;
    /// The generator queued a step for a footprint.
    pub const QUEUED: u8 = 3;
    /// The generator refused a footprint (`footprint`, `error`).
    pub const REJECTED: u8 = 4;
    /// The generator clamped a footprint (`from`, `footprint`).
    pub const CLAMPED: u8 = 5;
    /// The step being played took another footprint mid-step, stepping to catch a push
    /// (`commanded` and `footprint` the moved ones).
    pub const MOVED: u8 = 6;
    /// The generator moved the next footprint to catch a push (`from` as asked, `footprint` as
    /// made).
    pub const CAPTURED: u8 = 7;
}

/// Step events, for the log and the operator: the robot's (a step started, a step landed, with
/// the achieved footprint) and the generator's (queued, refused, clamped).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.StepEvent/v1")]
pub struct StepEventMsg {
    /// `seq`: the event counter of its writer (1, 2, …); `stamp_ns`: the robot's time.
    pub header: Header,
    /// The time of the event, s (the tick's `t`).
    pub t: f64,
    /// Step index (1-based, in play order) or the footprint's script index / tick.
    pub index: u64,
    /// [`event`] code.
    pub event: u8,
    /// [`step_kind`] code.
    pub kind: u8,
    /// Swing foot, [`side`] code.
    pub foot: u8,
    /// 1: an automatic stopping step.
    pub stopping: u8,
    /// `StepError` code (`REJECTED`), see `crate::wire::step_error_code`.
    pub error: u8,
    /// Zero.
    pub _pad: [u8; 3],
    /// Commanded landing, world x, y, yaw.
    pub commanded: [f64; 3],
    /// Achieved landing, world x, y, yaw.
    pub achieved: [f64; 3],
    /// Planned stance sole, world x, y, yaw.
    pub stance_commanded: [f64; 3],
    /// Simulated stance sole, world x, y, yaw.
    pub stance_achieved: [f64; 3],
    /// The footprint (as given to the generator).
    pub footprint: FootprintValue,
    /// Before clamping.
    pub from: FootprintValue,
    /// The error's numbers (requested, limit), as `StepError` carries them.
    pub error_values: [f64; 3],
}

/// Robot → logger, every `log_every` ticks: what the log's frame holds (link poses, joints,
/// torso, ZMP, support polygon). A real robot sends its estimate, or nothing.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.Frame/v1")]
pub struct FrameMsg {
    /// `seq`: the tick; `stamp_ns`: its time.
    pub header: Header,
    /// The tick's time, s.
    pub t: f64,
    /// Links in `links`.
    pub n_links: u32,
    /// Joints in `q` and `targets`.
    pub n_q: u32,
    /// Vertices in `polygon`.
    pub n_polygon: u32,
    /// 1 when `zmp_measured` is valid.
    pub has_zmp_measured: u8,
    /// Zero.
    pub _pad: [u8; 3],
    /// World pose of every link: position x, y, z, quaternion x, y, z, w.
    pub links: [[f64; 7]; MAX_LINKS],
    /// Measured joint angles, rad.
    pub q: [f64; MAX_JOINTS],
    /// Joint targets, rad.
    pub targets: [f64; MAX_JOINTS],
    /// Torso pose (as `links`).
    pub torso: [f64; 7],
    /// Reference ZMP, world x, y.
    pub zmp_reference: [f64; 2],
    /// Measured ZMP, world x, y.
    pub zmp_measured: [f64; 2],
    /// Support polygon, world x, y, counter-clockwise.
    pub polygon: [[f64; 2]; MAX_POLYGON],
}

/// Logger → robot and operator: how far the logger has written (for lockstep back-pressure).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("gaitmix.LoggerStatus/v1")]
pub struct LoggerStatusMsg {
    /// `seq`: a counter; `stamp_ns`: the robot time of the last frame written.
    pub header: Header,
    /// Sequence number of the last frame written.
    pub frames: u64,
    /// Sequence number of the last step event written.
    pub events: u64,
    /// Messages lost (overwritten before the logger read them).
    pub lost: u64,
    /// Messages written to the file.
    pub messages: u64,
    /// 1 once the file has been finished (summary and footer written).
    pub finished: u8,
    /// Zero.
    pub _pad: [u8; 7],
}

macro_rules! zeroed {
    ($($t:ty),*) => {$(
        impl $t {
            /// The all-zero message (every count 0, every flag off).
            pub fn zeroed() -> Self {
                // SAFETY: the type is `#[repr(C)]` plain data of integers, floats and arrays of
                // them: all-zero bytes are a valid value.
                unsafe { core::mem::zeroed() }
            }
        }
    )*};
}
zeroed!(SensorsMsg, JointTargetsMsg, FrameMsg);

impl Default for SensorsMsg {
    fn default() -> Self {
        Self::zeroed()
    }
}
impl Default for JointTargetsMsg {
    fn default() -> Self {
        Self::zeroed()
    }
}
impl Default for FrameMsg {
    fn default() -> Self {
        Self::zeroed()
    }
}

// Sizes (docs/ipc.md gives the same numbers; a test checks the offsets).
const _: () = assert!(size_of::<Header>() == 16);
const _: () = assert!(size_of::<GroundPoseMsg>() == 24);
const _: () = assert!(size_of::<LevelPoseMsg>() == 32);
const _: () = assert!(size_of::<BodyReferenceMsg>() == 120);
const _: () = assert!(size_of::<FootprintValue>() == 24);
const _: () = assert!(size_of::<CorrectionMsg>() == 64);
const _: () = assert!(size_of::<MixMsg>() == 328);
const _: () = assert!(size_of::<PaceMsg>() == 24);
const _: () = assert!(size_of::<StepMsg>() == 872);
const _: () = assert!(size_of::<GenStateMsg>() == 96);
const _: () = assert!(size_of::<StoppingMsg>() == 1944);
const _: () = assert!(size_of::<InputMsg>() == 48);
const _: () = assert!(size_of::<FootprintMsg>() == 64);
const _: () = assert!(size_of::<CommandQueryMsg>() == 32);
const _: () = assert!(size_of::<StepRequestMsg>() == 168);
const _: () = assert!(size_of::<MixedStepMsg>() == 2984);
const _: () = assert!(size_of::<ReferenceMsg>() == 1040);
const _: () = assert!(size_of::<FootMsg>() == 136);
const _: () = assert!(size_of::<SensorsMsg>() == 1136);
const _: () = assert!(size_of::<JointTargetsMsg>() == 1592);
const _: () = assert!(size_of::<TickMsg>() == 64);
const _: () = assert!(size_of::<StepEventMsg>() == 208);
const _: () = assert!(size_of::<FrameMsg>() == 7168);
const _: () = assert!(size_of::<LoggerStatusMsg>() == 56);
