//! Between the messages and the control types: every conversion from a control type is exact
//! (the same `f64`s, so a process computes what one process computes, bit for bit), and every
//! conversion back checks each field a peer wrote ([`WireError`]): NaN and infinity, enum codes,
//! counts, pattern indices against the library, a unit quaternion.

use gaitmix_core::controller::SensorReadings;
use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, GroundPose, LevelPose};
use gaitmix_core::sole::FootSensing;
use gaitmix_mixer::footprint::{Axis, Footprint, StepError};
use gaitmix_mixer::generator::{GenState, Mode, Stopping};
use gaitmix_mixer::mix::{Mix, Patterns};
use gaitmix_mixer::step::{Correction, Step, StepKind};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::error::WireError;
use crate::msg::*;

fn finite(field: &'static str, v: &[f64]) -> Result<(), WireError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(WireError::NotFinite { field })
    }
}

fn flag(field: &'static str, v: u8) -> Result<bool, WireError> {
    match v {
        0 => Ok(false),
        1 => Ok(true),
        c => Err(WireError::BadCode {
            field,
            code: c as u64,
        }),
    }
}

/// The wire code of a side.
pub fn side_code(s: Side) -> u8 {
    match s {
        Side::Left => side::LEFT,
        Side::Right => side::RIGHT,
    }
}

/// A side from its wire code.
pub fn side_of(field: &'static str, c: u8) -> Result<Side, WireError> {
    match c {
        side::LEFT => Ok(Side::Left),
        side::RIGHT => Ok(Side::Right),
        c => Err(WireError::BadCode {
            field,
            code: c as u64,
        }),
    }
}

/// The wire code of a step kind.
pub fn kind_code(k: StepKind) -> u8 {
    match k {
        StepKind::Start => step_kind::START,
        StepKind::Normal => step_kind::NORMAL,
        StepKind::Stop => step_kind::STOP,
        StepKind::StartTurn => step_kind::START_TURN,
        StepKind::RegularTurn => step_kind::REGULAR_TURN,
        StepKind::EndTurn => step_kind::END_TURN,
    }
}

/// A step kind from its wire code (`None` for [`step_kind::NONE`]).
pub fn kind_of(field: &'static str, c: u8) -> Result<Option<StepKind>, WireError> {
    Ok(Some(match c {
        step_kind::NONE => return Ok(None),
        step_kind::START => StepKind::Start,
        step_kind::NORMAL => StepKind::Normal,
        step_kind::STOP => StepKind::Stop,
        step_kind::START_TURN => StepKind::StartTurn,
        step_kind::REGULAR_TURN => StepKind::RegularTurn,
        step_kind::END_TURN => StepKind::EndTurn,
        c => {
            return Err(WireError::BadCode {
                field,
                code: c as u64,
            });
        }
    }))
}

/// The wire form of a ground pose.
pub fn ground(p: &GroundPose) -> GroundPoseMsg {
    GroundPoseMsg {
        x: p.x,
        y: p.y,
        yaw: p.yaw,
    }
}

fn ground_of(field: &'static str, p: &GroundPoseMsg) -> Result<GroundPose, WireError> {
    finite(field, &[p.x, p.y, p.yaw])?;
    Ok(GroundPose::new(p.x, p.y, p.yaw))
}

fn level(p: &LevelPose) -> LevelPoseMsg {
    LevelPoseMsg {
        x: p.x,
        y: p.y,
        z: p.z,
        yaw: p.yaw,
    }
}

fn level_of(field: &'static str, p: &LevelPoseMsg) -> Result<LevelPose, WireError> {
    finite(field, &[p.x, p.y, p.z, p.yaw])?;
    Ok(LevelPose::new(p.x, p.y, p.z, p.yaw))
}

/// The wire form of a body reference.
pub fn body(b: &BodyReference) -> BodyReferenceMsg {
    BodyReferenceMsg {
        torso: level(&b.torso),
        left: level(&b.left),
        right: level(&b.right),
        zmp: b.zmp,
        single_support: u8::from(b.single_support),
        _pad: [0; 7],
    }
}

/// A body reference from the wire.
pub fn body_of(b: &BodyReferenceMsg) -> Result<BodyReference, WireError> {
    finite("body.zmp", &b.zmp)?;
    Ok(BodyReference {
        torso: level_of("body.torso", &b.torso)?,
        left: level_of("body.left", &b.left)?,
        right: level_of("body.right", &b.right)?,
        zmp: b.zmp,
        single_support: flag("body.single_support", b.single_support)?,
    })
}

/// The wire form of a footprint.
pub fn footprint(f: &Footprint) -> FootprintValue {
    FootprintValue {
        forward: f.forward,
        sideward: f.sideward,
        turn: f.turn,
    }
}

/// A footprint from the wire. NaN is passed on: the generator refuses it with its own
/// `StepError::NotFinite` (or clamps it), as for a footprint from a file.
pub fn footprint_of(f: &FootprintValue) -> Footprint {
    Footprint {
        forward: f.forward,
        sideward: f.sideward,
        turn: f.turn,
    }
}

fn mix(m: &Mix) -> MixMsg {
    MixMsg {
        idx: m.idx,
        n: m.n as u32,
        _pad: 0,
        w: m.w,
    }
}

fn mix_of(m: &MixMsg, p: &Patterns) -> Result<Mix, WireError> {
    let n = m.n as usize;
    if n == 0 || n > MIX_TERMS {
        return Err(WireError::BadCode {
            field: "mix.n",
            code: m.n as u64,
        });
    }
    finite("mix.w", &m.w)?;
    if m.idx[..n].iter().any(|&i| p.info(i).is_none()) {
        return Err(WireError::BadStep("mix.idx"));
    }
    Ok(Mix {
        n,
        idx: m.idx,
        w: m.w,
    })
}

/// The wire form of a step.
pub fn step(s: &Step) -> StepMsg {
    StepMsg {
        kind: kind_code(s.kind),
        swing: side_code(s.swing),
        has_base: u8::from(s.base.is_some()),
        has_correction: u8::from(s.correction.is_some()),
        base: s.base.unwrap_or(0),
        _pad2: 0,
        samples: s.samples as u64,
        stance: ground(&s.stance),
        stance_sc: s.stance_sc,
        x_mix: mix(&s.x_mix),
        y_mix: mix(&s.y_mix),
        start: ground(&s.start),
        end: ground(&s.end),
        footprint: footprint(&s.footprint),
        correction: s
            .correction
            .map_or(CorrectionMsg::default(), |c| CorrectionMsg {
                torso: c.torso,
                torso_vt: c.torso_vt,
                swing: c.swing,
                zmp_k: c.zmp_k,
                lift: c.lift as u32,
                land: c.land as u32,
            }),
        pace: s.pace.map_or(PaceMsg::default(), |m| PaceMsg {
            has: 1,
            lo: m.lo,
            hi: m.hi,
            _pad: [0; 5],
            a: m.a,
            zmp_k: m.zmp_k,
        }),
    }
}

/// A step from the wire, checked against the library `p`: kind and side codes, finite numbers,
/// pattern indices the library has, and the sample count its patterns give.
pub fn step_of(s: &StepMsg, p: &Patterns) -> Result<Step, WireError> {
    let kind = kind_of("step.kind", s.kind)?.ok_or(WireError::BadCode {
        field: "step.kind",
        code: 0,
    })?;
    let x_mix = mix_of(&s.x_mix, p)?;
    let y_mix = mix_of(&s.y_mix, p)?;
    let base = if flag("step.has_base", s.has_base)? {
        if p.info(s.base).is_none() {
            return Err(WireError::BadStep("step.base"));
        }
        Some(s.base)
    } else {
        None
    };
    let pace = pace_of(&s.pace, p, &x_mix)?;
    // A step of the nominal library's timing has its patterns' samples; a paced one lies
    // between its two families' (both boundaries included).
    let samples = match pace {
        None => p.samples(&x_mix),
        Some(m) => {
            let n_lo = p.family_samples(m.lo as usize, &x_mix);
            let n_hi = p.family_samples(m.hi as usize, &x_mix);
            let given = usize::try_from(s.samples).unwrap_or(0);
            if given < n_lo.min(n_hi) || given > n_lo.max(n_hi) {
                return Err(WireError::BadStep("step.samples"));
            }
            given
        }
    };
    if samples < 2 || s.samples != samples as u64 {
        return Err(WireError::BadStep("step.samples"));
    }
    finite("step.stance_sc", &s.stance_sc)?;
    let correction = if flag("step.has_correction", s.has_correction)? {
        let c = &s.correction;
        finite("step.correction", &c.torso)?;
        finite("step.correction", &c.torso_vt)?;
        finite("step.correction", &c.swing)?;
        finite("step.correction", &[c.zmp_k])?;
        if c.land as usize >= samples || c.lift > c.land {
            return Err(WireError::BadStep("step.correction"));
        }
        Some(Correction {
            torso: c.torso,
            torso_vt: c.torso_vt,
            swing: c.swing,
            zmp_k: c.zmp_k,
            lift: c.lift as usize,
            land: c.land as usize,
        })
    } else {
        None
    };
    let f = &s.footprint;
    finite("step.footprint", &[f.forward, f.sideward, f.turn])?;
    Ok(Step {
        kind,
        swing: side_of("step.swing", s.swing)?,
        stance: ground_of("step.stance", &s.stance)?,
        stance_sc: s.stance_sc,
        x_mix,
        y_mix,
        base,
        samples,
        start: ground_of("step.start", &s.start)?,
        end: ground_of("step.end", &s.end)?,
        footprint: footprint_of(f),
        correction,
        pace,
    })
}

/// The pace families' mixture of a step from the wire: families the library has, a weight in
/// [0, 1], a finite ZMP factor.
fn pace_of(
    m: &PaceMsg,
    p: &Patterns,
    x_mix: &Mix,
) -> Result<Option<gaitmix_mixer::pace::PaceMix>, WireError> {
    if !flag("step.pace.has", m.has)? {
        return Ok(None);
    }
    let n = p.paces.count;
    if m.lo as usize >= n || m.hi as usize >= n || !(0.0..=1.0).contains(&m.a) {
        return Err(WireError::BadStep("step.pace"));
    }
    finite("step.pace", &[m.zmp_k])?;
    if p.family_samples(m.lo as usize, x_mix) < 2 || p.family_samples(m.hi as usize, x_mix) < 2 {
        return Err(WireError::BadStep("step.pace"));
    }
    Ok(Some(gaitmix_mixer::pace::PaceMix {
        lo: m.lo,
        hi: m.hi,
        a: m.a,
        zmp_k: m.zmp_k,
    }))
}

/// The wire form of a generator state.
pub fn gen_state(g: &GenState) -> GenStateMsg {
    let (code, angle, backward, left) = match g.mode {
        Mode::Rest => (mode::REST, 0.0, false, false),
        Mode::Walking => (mode::WALKING, 0.0, false, false),
        Mode::Turning {
            angle,
            backward,
            left,
        } => (mode::TURNING, angle, backward, left),
    };
    GenStateMsg {
        mode: code,
        _pad0: 0,
        backward: u8::from(backward),
        left: u8::from(left),
        swing: side_code(g.swing),
        _pad: [0; 3],
        stance: ground(&g.stance),
        start: ground(&g.start),
        angle,
        torso: g.torso,
    }
}

/// A generator state from the wire.
pub fn gen_state_of(g: &GenStateMsg) -> Result<GenState, WireError> {
    let mode = match g.mode {
        mode::REST => Mode::Rest,
        mode::WALKING => Mode::Walking,
        mode::TURNING => {
            // The generator refuses a step from an angle beyond its library's range.
            if !(g.angle.is_finite() && g.angle > 0.0) {
                return Err(WireError::NotFinite {
                    field: "state.angle",
                });
            }
            Mode::Turning {
                angle: g.angle,
                backward: flag("state.backward", g.backward)?,
                left: flag("state.left", g.left)?,
            }
        }
        c => {
            return Err(WireError::BadCode {
                field: "state.mode",
                code: c as u64,
            });
        }
    };
    Ok(GenState {
        mode,
        swing: side_of("state.swing", g.swing)?,
        stance: ground_of("state.stance", &g.stance)?,
        start: ground_of("state.start", &g.start)?,
        torso: {
            finite("state.torso", &g.torso)?;
            g.torso
        },
    })
}

/// The wire form of the stopping steps.
pub fn stopping(s: &Stopping) -> StoppingMsg {
    let mut out = StoppingMsg {
        n: 0,
        _pad: [0; 7],
        steps: [StepMsg::default(); 2],
        after_first: gen_state(&s.after_first),
        after: gen_state(&s.after),
    };
    for (k, st) in s.steps.iter().enumerate() {
        if let Some(st) = st {
            out.steps[k] = step(st);
            out.n = k as u8 + 1;
        }
    }
    out
}

/// The stopping steps from the wire.
pub fn stopping_of(s: &StoppingMsg, p: &Patterns) -> Result<Stopping, WireError> {
    if s.n > 2 {
        return Err(WireError::TooMany {
            field: "stopping.n",
            got: s.n as u64,
            max: 2,
        });
    }
    let mut steps = [None, None];
    for (k, slot) in steps.iter_mut().enumerate().take(s.n as usize) {
        *slot = Some(step_of(&s.steps[k], p)?);
    }
    Ok(Stopping {
        steps,
        after_first: gen_state_of(&s.after_first)?,
        after: gen_state_of(&s.after)?,
    })
}

fn foot(f: &FootSensing) -> FootMsg {
    let mut out = FootMsg::default();
    match f {
        FootSensing::LoadCells(c) => {
            out.kind = foot_kind::LOAD_CELLS;
            out.values = *c;
        }
        FootSensing::Wrench { force, moment } => {
            out.kind = foot_kind::WRENCH;
            out.values[..3].copy_from_slice(force);
            out.values[3..6].copy_from_slice(moment);
        }
        FootSensing::None => {}
    }
    out
}

fn foot_of(f: &FootMsg) -> Result<FootSensing, WireError> {
    Ok(match f.kind {
        foot_kind::NONE => FootSensing::None,
        foot_kind::LOAD_CELLS => {
            finite("feet.values", &f.values)?;
            FootSensing::LoadCells(f.values)
        }
        foot_kind::WRENCH => {
            finite("feet.values", &f.values[..6])?;
            FootSensing::Wrench {
                force: [f.values[0], f.values[1], f.values[2]],
                moment: [f.values[3], f.values[4], f.values[5]],
            }
        }
        c => {
            return Err(WireError::BadCode {
                field: "feet.kind",
                code: c as u64,
            });
        }
    })
}

/// Fills the sensor part of `out` from `r` (the header, `sent_mono_ns` and `end` are the
/// caller's). Joint angles beyond [`MAX_JOINTS`] are an error.
pub fn sensors_into(r: &SensorReadings, out: &mut SensorsMsg) -> Result<(), WireError> {
    if r.q.len() > MAX_JOINTS {
        return Err(WireError::TooMany {
            field: "q",
            got: r.q.len() as u64,
            max: MAX_JOINTS as u64,
        });
    }
    out.valid = 1;
    out.feet = [foot(&r.feet[0]), foot(&r.feet[1])];
    let c = r.torso_rotation.coords;
    out.torso_rotation = [c.x, c.y, c.z, c.w];
    out.torso_rate = [r.torso_rate.x, r.torso_rate.y, r.torso_rate.z];
    out.n_q = r.q.len() as u32;
    out.q[..r.q.len()].copy_from_slice(r.q);
    Ok(())
}

/// The readings of a sensor message ([`SensorReadings::NONE`] when it says none yet), checked:
/// `n_q` must be the model's `n_q`, every number finite, the quaternion of unit length.
pub fn sensors_of(m: &SensorsMsg, n_q: usize) -> Result<SensorReadings<'_>, WireError> {
    if !flag("valid", m.valid)? {
        return Ok(SensorReadings::NONE);
    }
    if m.n_q as usize != n_q {
        return Err(WireError::Mismatch {
            field: "n_q",
            got: m.n_q as u64,
            expected: n_q as u64,
        });
    }
    finite("torso_rotation", &m.torso_rotation)?;
    finite("torso_rate", &m.torso_rate)?;
    let q = &m.q[..n_q];
    finite("q", q)?;
    let [x, y, z, w] = m.torso_rotation;
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(WireError::NotUnit(norm));
    }
    Ok(SensorReadings {
        feet: [foot_of(&m.feet[0])?, foot_of(&m.feet[1])?],
        // Exactly the robot's quaternion (checked unit above; not renormalised, so the numbers
        // stay the ones the robot read).
        torso_rotation: UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)),
        torso_rate: Vector3::new(m.torso_rate[0], m.torso_rate[1], m.torso_rate[2]),
        q,
    })
}

/// The wire code of a generator refusal and its numbers (requested, limit, third).
pub fn step_error_code(e: &StepError) -> (u8, [f64; 3]) {
    match *e {
        StepError::NotFinite => (1, [0.0; 3]),
        StepError::OutOfReach {
            axis,
            requested_mm,
            limit_mm,
        } => (
            2,
            [
                requested_mm,
                limit_mm,
                match axis {
                    Axis::Forward => 0.0,
                    Axis::Sideward => 1.0,
                    Axis::TurningForward => 2.0,
                    Axis::TurningSideward => 3.0,
                },
            ],
        ),
        StepError::CrossingFeet { requested_mm } => (3, [requested_mm, 0.0, 0.0]),
        StepError::UnsupportedTurn {
            requested_deg,
            limit_deg,
        } => (4, [requested_deg, limit_deg, 0.0]),
        StepError::Reversal {
            start_mm,
            end_mm,
            limit_mm,
        } => (5, [start_mm, end_mm, limit_mm]),
        StepError::QueueFull => (7, [0.0; 3]),
        StepError::NotRetargetable => (9, [0.0; 3]),
        StepError::UnsupportedPace {
            requested_ms,
            min_ms,
            max_ms,
        } => (8, [requested_ms, min_ms, max_ms]),
    }
}

/// A generator refusal from its wire code.
pub fn step_error_of(code: u8, v: [f64; 3]) -> Result<StepError, WireError> {
    Ok(match code {
        1 => StepError::NotFinite,
        2 => StepError::OutOfReach {
            axis: match v[2] {
                0.0 => Axis::Forward,
                1.0 => Axis::Sideward,
                2.0 => Axis::TurningForward,
                3.0 => Axis::TurningSideward,
                a => {
                    return Err(WireError::BadCode {
                        field: "error axis",
                        code: if a.is_finite() && a >= 0.0 {
                            a as u64
                        } else {
                            u64::MAX
                        },
                    });
                }
            },
            requested_mm: v[0],
            limit_mm: v[1],
        },
        3 => StepError::CrossingFeet { requested_mm: v[0] },
        4 => StepError::UnsupportedTurn {
            requested_deg: v[0],
            limit_deg: v[1],
        },
        5 => StepError::Reversal {
            start_mm: v[0],
            end_mm: v[1],
            limit_mm: v[2],
        },
        7 => StepError::QueueFull,
        9 => StepError::NotRetargetable,
        8 => StepError::UnsupportedPace {
            requested_ms: v[0],
            min_ms: v[1],
            max_ms: v[2],
        },
        c => {
            return Err(WireError::BadCode {
                field: "error",
                code: c as u64,
            });
        }
    })
}

/// The header check of a per-tick message: sequence `expected`, time stamp `expected × dt_ns`.
pub fn check_tick(h: &Header, expected: u64, dt_ns: u64) -> Result<(), WireError> {
    if h.seq != expected {
        return Err(WireError::Sequence {
            got: h.seq,
            expected,
        });
    }
    let want = expected.saturating_mul(dt_ns);
    if h.stamp_ns != want {
        return Err(WireError::Stamp {
            got_ns: h.stamp_ns,
            expected_ns: want,
        });
    }
    Ok(())
}
