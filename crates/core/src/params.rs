//! The walking parameters of a robot (its `robot.toml`) in SI units, validated: the sole
//! rectangle, the nominal posture, the step limits and the step timing.

/// The sole rectangle about the sole frame, m. `inner` is towards the other foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoleRect {
    /// Extent ahead of the sole centre, m.
    pub front: f64,
    /// Extent behind the sole centre, m.
    pub back: f64,
    /// Extent towards the other foot, m.
    pub inner: f64,
    /// Extent away from the other foot, m.
    pub outer: f64,
}

/// Walking parameters of a robot (its `robot.toml`), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotParams {
    /// Sole rectangle.
    pub sole: SoleRect,
    /// Nominal torso (root frame) height above the ground while walking, m.
    pub torso_height: f64,
    /// Lowest torso height the posture allows, m.
    pub torso_height_min: f64,
    /// Highest torso height the posture allows, m.
    pub torso_height_max: f64,
    /// Lateral distance between the sole centres in the neutral stance, m.
    pub stance_width: f64,
    /// Step limit forward, between the feet (the paper: 160 mm for H6), m.
    pub forward_limit: f64,
    /// Step limit backward, between the feet, m.
    pub backward_limit: f64,
    /// Step limit sideward from neutral (the paper: 140 mm for H6), m.
    pub sideward_limit: f64,
    /// How far a turning step may land forward or backward, between the feet, m: the turning
    /// walk of Section 6.2 displaced onto a commanded footprint reaches less far than a
    /// straight step on some robots (robot.toml `limits.turn_forward_mm`; default: the larger
    /// of the straight limits, no further cut).
    pub turn_forward_limit: f64,
    /// How far a turning step may land sideward from neutral, m (`limits.turn_sideward_mm`;
    /// default: `sideward_limit`).
    pub turn_sideward_limit: f64,
    /// Turning angles per step the pattern library supports, rad.
    pub turn_angles: [f64; 2],
    /// Start-step duration, s.
    pub start_step: f64,
    /// Normal-step duration, s.
    pub normal_step: f64,
    /// Stop-step duration, s.
    pub stop_step: f64,
    /// Double-support share of each step, s.
    pub double_support: f64,
    /// Swing-foot lift, m.
    pub swing_height: f64,
    /// Pattern sample period, s.
    pub sample_period: f64,
}

/// Shortest pattern sample period, s (`walk.sample_ms`).
pub const MIN_SAMPLE_PERIOD: f64 = 1e-4;
/// Longest pattern sample period, s: a controller cycle, not a step.
pub const MAX_SAMPLE_PERIOD: f64 = 0.01;
/// Longest step (start, normal or stop), s.
pub const MAX_STEP: f64 = 10.0;
/// Most samples in one step: the pattern builder's tridiagonal systems and the library's size
/// (93 patterns × 20 000 samples × 80 bytes = 149 MB) stay within a workstation.
pub const MAX_STEP_SAMPLES: f64 = 20_000.0;
/// Fewest samples in each phase of a step (a double support half, single support): the ZMP
/// bumps and the swing-foot blends need a few.
pub const MIN_PHASE_SAMPLES: f64 = 4.0;
/// Largest length of a robot.toml parameter (sole, posture, limits, swing height), m.
pub const MAX_LENGTH: f64 = 10.0;
/// Largest turning angle per step, rad (90°).
pub const MAX_TURN: f64 = core::f64::consts::FRAC_PI_2;

/// A parameter out of its range: the model's `ModelError::BadParam`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ParamError {
    /// The key, e.g. `walk.sample_ms`.
    pub key: &'static str,
    /// The value, in the key's unit.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

fn bad(key: &'static str, value: f64, expected: &'static str) -> ParamError {
    ParamError {
        key,
        value,
        expected,
    }
}

/// Checks every parameter's range; the key that is wrong is named in the error, with the value
/// in the key's own unit.
pub(crate) fn validate_params(p: &RobotParams) -> Result<(), ParamError> {
    let lengths = [
        (p.sole.front, "sole.front_mm"),
        (p.sole.back, "sole.back_mm"),
        (p.sole.inner, "sole.inner_mm"),
        (p.sole.outer, "sole.outer_mm"),
        (p.torso_height, "posture.torso_height_mm"),
        (p.stance_width, "posture.stance_width_mm"),
        (p.forward_limit, "limits.forward_mm"),
        (p.backward_limit, "limits.backward_mm"),
        (p.sideward_limit, "limits.sideward_mm"),
        (p.turn_forward_limit, "limits.turn_forward_mm"),
        (p.turn_sideward_limit, "limits.turn_sideward_mm"),
        (p.swing_height, "walk.swing_height_mm"),
    ];
    for (v, key) in lengths {
        if !(v.is_finite() && v > 0.0 && v <= MAX_LENGTH) {
            return Err(bad(key, v * 1e3, "must be in (0, 10000] mm"));
        }
    }
    let dt = p.sample_period;
    if !(dt.is_finite() && (MIN_SAMPLE_PERIOD..=MAX_SAMPLE_PERIOD).contains(&dt)) {
        return Err(bad("walk.sample_ms", dt * 1e3, "must be in [0.1, 10] ms"));
    }
    let steps = [
        (p.start_step, "walk.start_step_ms"),
        (p.normal_step, "walk.normal_step_ms"),
        (p.stop_step, "walk.stop_step_ms"),
    ];
    for (v, key) in steps {
        if !(v.is_finite() && v > 0.0 && v <= MAX_STEP) {
            return Err(bad(key, v * 1e3, "must be in (0, 10000] ms"));
        }
        if v / dt > MAX_STEP_SAMPLES {
            return Err(bad(
                "walk.sample_ms",
                dt * 1e3,
                "is too small for the step times: at most 20000 samples a step",
            ));
        }
    }
    let ds = p.double_support;
    if !(ds.is_finite() && ds > 0.0 && 2.0 * ds < p.normal_step) {
        return Err(bad(
            "walk.double_support_ms",
            ds * 1e3,
            "must be > 0 and less than half of walk.normal_step_ms",
        ));
    }
    // The phases of every group (patterns' `catalogue::timings`): half a double support at each
    // connecting boundary, the single support of a normal step, and the longer first (start)
    // or last (stop) double support.
    let single = p.normal_step - ds;
    if ds / 2.0 < MIN_PHASE_SAMPLES * dt || single < MIN_PHASE_SAMPLES * dt {
        return Err(bad(
            "walk.sample_ms",
            dt * 1e3,
            "is too long for the step phases: at least 4 samples in half a double support",
        ));
    }
    if p.start_step - single - ds / 2.0 < MIN_PHASE_SAMPLES * dt {
        return Err(bad(
            "walk.start_step_ms",
            p.start_step * 1e3,
            "must exceed walk.normal_step_ms - walk.double_support_ms / 2",
        ));
    }
    if p.stop_step - single - ds / 2.0 < MIN_PHASE_SAMPLES * dt {
        return Err(bad(
            "walk.stop_step_ms",
            p.stop_step * 1e3,
            "must exceed walk.normal_step_ms - walk.double_support_ms / 2",
        ));
    }
    let [lo, hi] = [p.torso_height_min, p.torso_height_max];
    if !(lo.is_finite()
        && hi.is_finite()
        && lo > 0.0
        && lo <= p.torso_height
        && p.torso_height <= hi
        && hi <= MAX_LENGTH)
    {
        return Err(bad(
            "posture.torso_height_range_mm",
            lo * 1e3,
            "must be [low, high] mm around posture.torso_height_mm, low > 0",
        ));
    }
    for a in p.turn_angles {
        if !(a.is_finite() && a > 0.0 && a <= MAX_TURN) {
            return Err(bad(
                "limits.turn_deg",
                a.to_degrees(),
                "must be in (0, 90] degrees",
            ));
        }
    }
    // The two library angles of the turning mixture (Section 6.2), the smaller first: equal
    // angles give no mixture between them.
    if p.turn_angles[1] <= p.turn_angles[0] {
        return Err(bad(
            "limits.turn_deg",
            p.turn_angles[1].to_degrees(),
            "must be two angles, the second larger than the first",
        ));
    }
    Ok(())
}
