//! The commanded footprint of the walking pattern generator and the errors of a rejected one.
//!
//! A [`Footprint`] is a *relative* command in the generator's own convention (forward, outward
//! sideward, turn of the swing sole against the stance sole); a pose on the ground in the world
//! is a [`gaitmix_core::GroundPose`].

use core::fmt;

/// A commanded footprint: where the swing sole should land relative to the stance sole.
///
/// `forward` is along the stance sole's x axis; `sideward` is the outward offset from the
/// neutral stance (positive away from the stance foot: to the left for a left step, to the right
/// for a right step); `turn` is the turn of this step, positive counter-clockwise (to the left).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Footprint {
    /// Forward offset between the soles, m.
    pub forward: f64,
    /// Outward offset from the neutral stance, m.
    pub sideward: f64,
    /// Turn of this step, rad (counter-clockwise positive).
    pub turn: f64,
}

impl Footprint {
    /// A footprint from the units of the paper and of scenario files: mm, mm, degrees.
    pub fn from_mm_deg(forward_mm: f64, sideward_mm: f64, turn_deg: f64) -> Self {
        Footprint {
            forward: forward_mm * 1e-3,
            sideward: sideward_mm * 1e-3,
            turn: turn_deg.to_radians(),
        }
    }
}

/// Which limit a footprint broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Forward (or backward) between the soles.
    Forward,
    /// Sideward from the neutral stance.
    Sideward,
    /// Forward (or backward) of a turning step: its own reach, robot.toml
    /// `limits.turn_forward_mm`.
    TurningForward,
    /// Sideward of a turning step (`limits.turn_sideward_mm`).
    TurningSideward,
}

/// A footprint the generator refused, and where it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rejected {
    /// Index of the footprint in its scenario (footprint mode) or the tick it was planned at
    /// (joystick-input mode).
    pub at: usize,
    /// The footprint.
    pub footprint: Footprint,
    /// Why.
    pub error: StepError,
}

/// Why a footprint was rejected. The generator's state is unchanged by a rejection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// NaN or infinity in the footprint.
    NotFinite,
    /// Beyond the step limits of robot.toml.
    OutOfReach {
        /// Which limit.
        axis: Axis,
        /// Requested, mm.
        requested_mm: f64,
        /// The limit, mm.
        limit_mm: f64,
    },
    /// A sideward offset towards the stance foot: the feet would cross.
    CrossingFeet {
        /// Requested outward offset, mm (negative).
        requested_mm: f64,
    },
    /// A turn beyond the library's largest turning angle (either way).
    UnsupportedTurn {
        /// Requested turn, degrees.
        requested_deg: f64,
        /// The library's largest turning angle, degrees.
        limit_deg: f64,
    },
    /// A step that starts and ends on the same side of the stance foot beyond the triangle the
    /// patterns cover (`|x₁| + |x₂| ≤ X`): first step back beside the stance foot.
    Reversal {
        /// Start offset of the swing sole, mm.
        start_mm: f64,
        /// Requested end offset, mm.
        end_mm: f64,
        /// The library's corner `X`, mm.
        limit_mm: f64,
    },
    /// The step queue is full.
    QueueFull,
    /// The step being played cannot take another footprint mid-step: none is played, it is a
    /// stopping step, its swing sole lands too soon, or the new step's duration differs
    /// ([`crate::sequence::SequenceManager::retarget`]).
    NotRetargetable,
    /// A normal step time outside the range of the library's pace families (robot.toml
    /// `[patterns] step_times_ms`), or NaN.
    UnsupportedPace {
        /// Requested normal step time, ms.
        requested_ms: f64,
        /// The shortest family's, ms.
        min_ms: f64,
        /// The longest family's, ms.
        max_ms: f64,
    },
}

impl fmt::Display for Rejected {
    /// The footprint in mm and degrees, then why it was refused (the caller says where from).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "({:.1} mm, {:.1} mm, {:.1} deg): {}",
            self.footprint.forward * 1e3,
            self.footprint.sideward * 1e3,
            self.footprint.turn.to_degrees(),
            self.error
        )
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::NotFinite => write!(f, "footprint contains NaN or infinity"),
            StepError::OutOfReach {
                axis,
                requested_mm,
                limit_mm,
            } => {
                let axis = match axis {
                    Axis::Forward => "forward",
                    Axis::Sideward => "sideward",
                    Axis::TurningForward => "turning step's forward",
                    Axis::TurningSideward => "turning step's sideward",
                };
                // Enough decimals to tell the two apart (160.0000001 against 160.0).
                let d = distinct_decimals(*requested_mm, *limit_mm);
                write!(
                    f,
                    "{axis} offset {requested_mm:.d$} mm is beyond the limit {limit_mm:.d$} mm"
                )
            }
            StepError::CrossingFeet { requested_mm } => {
                write!(
                    f,
                    "sideward offset {requested_mm:.1} mm would cross the feet (must be >= 0)"
                )
            }
            StepError::UnsupportedTurn {
                requested_deg,
                limit_deg,
            } => {
                write!(
                    f,
                    "turn {requested_deg:.1} deg is beyond the library's turning range (±{limit_deg:.1} deg)"
                )
            }
            StepError::Reversal {
                start_mm,
                end_mm,
                limit_mm,
            } => write!(
                f,
                "step from {start_mm:.1} mm to {end_mm:.1} mm stays on one side by more than {limit_mm:.1} mm in total; step beside the stance foot first"
            ),
            StepError::QueueFull => write!(f, "the step queue is full"),
            StepError::NotRetargetable => write!(
                f,
                "the step being played cannot take another footprint now (none played, a stopping step, or it lands too soon)"
            ),
            StepError::UnsupportedPace {
                requested_ms,
                min_ms,
                max_ms,
            } => write!(
                f,
                "step time {requested_ms:.1} ms is outside the pattern library's pace families ({min_ms:.0} to {max_ms:.0} ms)"
            ),
        }
    }
}

impl core::error::Error for StepError {}

/// The fewest decimals (1 to 12) at which `a` and `b` print differently.
fn distinct_decimals(a: f64, b: f64) -> usize {
    let mut scale = 10.0;
    for d in 1..12 {
        if libm::round(a * scale) != libm::round(b * scale) {
            return d;
        }
        scale *= 10.0;
    }
    12
}
