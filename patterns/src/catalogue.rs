//! The catalogue of typical patterns: the 21 of Table 1 and the 4 × 18 turning segments of
//! Section 6.2, each a [`Spec`] (group, family, footprints, timing) on the robot's grid.

use gaitmix_core::model::RobotModel;
use gaitmix_core::pose::GroundPose as Foot;

use crate::design::{Family, Group, Spec, Timing, TurnType};

/// Grid of the pattern catalogue, m and rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Forward/backward corner offset `X` (Eq. (11)), m.
    pub x: f64,
    /// Sideward corner offset `Y` from neutral (Eq. (9)), m.
    pub y: f64,
    /// Forward stride of regular turning along the path, m.
    pub turn_stride: f64,
}

fn timings(model: &RobotModel) -> [Timing; 3] {
    let p = &model.params;
    let ss = p.normal_step - p.double_support;
    let half = p.double_support / 2.0;
    [
        Timing {
            ds0: p.start_step - ss - half,
            ss,
            ds1: half,
        },
        Timing {
            ds0: half,
            ss,
            ds1: half,
        },
        Timing {
            ds0: half,
            ss,
            ds1: p.stop_step - ss - half,
        },
    ]
}

pub(crate) fn group_timing(model: &RobotModel, g: Group) -> Timing {
    let t = timings(model);
    match g {
        Group::Start => t[0],
        Group::Normal => t[1],
        Group::Stop => t[2],
    }
}

fn mm(v: f64) -> f64 {
    (v * 1e3).round()
}

/// The 21 typical patterns of Table 1 for the left foot:
///
/// | group | x-z (forward/backward) corners `(x₁, x₂)` | y-z (sideward) corners `(y₁, y₂)` |
/// |---|---|---|
/// | start | `(0, −X)`, `(0, 0)`, `(0, X)`: 3 | `(0, 0)`, `(0, Y)`: 2 |
/// | normal | `(0,0)`, `(−X,0)`, `(0,X)`, `(−X,X)` (forward quadrant, Eq. (11)), `(X,0)`, `(0,−X)`, `(X,−X)` (backward quadrant): 7 | `(0,0)`, `(Y,0)`, `(0,Y)`, `(Y,Y)`: 4 |
/// | stop | `(−X, 0)`, `(0, 0)`, `(X, 0)`: 3 | `(0, 0)`, `(Y, 0)`: 2 |
///
/// `x₁, x₂`: the swing sole's forward offset from the stance sole at the start and the end;
/// `y₁, y₂`: its outward offset from the neutral stance. Start steps begin with the feet side by
/// side and stop steps end so, which fixes one coordinate: 3 + 2 patterns span a line each. The
/// normal forward and backward quadrants share the in-place pattern `(0, 0)` and the two axis
/// corners: 4 + 3 = 7. The two same-sign quadrants (a step that starts and ends on the same side,
/// e.g. when reversing) are covered by the triangles of the axis corners. Sideward steps only go
/// outward from the neutral stance (inward would cross the feet), so one quadrant of 4 corners.
pub fn table1(model: &RobotModel, grid: &Grid) -> Vec<Spec> {
    let w0 = model.params.stance_width;
    let (x, y) = (grid.x, grid.y);
    let mut out = Vec::new();
    let mut push = |group: Group, family: Family, a: f64, b: f64| {
        let (start, end, axis) = match family {
            Family::Sagittal => (
                Foot {
                    x: a,
                    y: w0,
                    yaw: 0.0,
                },
                Foot {
                    x: b,
                    y: w0,
                    yaw: 0.0,
                },
                "x",
            ),
            _ => (
                Foot {
                    x: 0.0,
                    y: w0 + a,
                    yaw: 0.0,
                },
                Foot {
                    x: 0.0,
                    y: w0 + b,
                    yaw: 0.0,
                },
                "y",
            ),
        };
        out.push(Spec {
            name: format!("{}.{axis}({:+},{:+})", group.as_str(), mm(a), mm(b)),
            group,
            foot: gaitmix_core::model::Side::Left,
            family,
            turn_phase: 0,
            start,
            end,
            timing: group_timing(model, group),
            yaw_rate: [0.0, 0.0],
            corner: [mm(a), mm(b)],
        });
    };
    for b in [-x, 0.0, x] {
        push(Group::Start, Family::Sagittal, 0.0, b);
    }
    for (a, b) in [
        (0.0, 0.0),
        (-x, 0.0),
        (0.0, x),
        (-x, x),
        (x, 0.0),
        (0.0, -x),
        (x, -x),
    ] {
        push(Group::Normal, Family::Sagittal, a, b);
    }
    for a in [-x, 0.0, x] {
        push(Group::Stop, Family::Sagittal, a, 0.0);
    }
    for b in [0.0, y] {
        push(Group::Start, Family::Lateral, 0.0, b);
    }
    for (a, b) in [(0.0, 0.0), (y, 0.0), (0.0, y), (y, y)] {
        push(Group::Normal, Family::Lateral, a, b);
    }
    for a in [0.0, y] {
        push(Group::Stop, Family::Lateral, a, 0.0);
    }
    out
}

/// Footprint of regular turning: where the foot placed at step `k` lands relative to the one
/// placed at step `k − 1`, for a walk whose path turns `sign·θ` per step with stride `s` along the
/// path; `left_swing` says whether the foot placed at `k` is the left one.
fn turning_footprint(theta: f64, sign: f64, stride: f64, w0: f64, left_swing: bool) -> Foot {
    // Path point and heading at step k: heading a = k·sign·θ, the path is a circle of radius
    // R = s/θ (straight when θ = 0) about the point on the turning side.
    let path = |k: f64| -> (f64, f64, f64) {
        let a = k * sign * theta;
        let r = stride / theta;
        (r * (sign * a).sin(), sign * r * (1.0 - (sign * a).cos()), a)
    };
    let place = |k: f64, left: bool| -> (f64, f64, f64) {
        let (px, py, a) = path(k);
        let off = if left { w0 / 2.0 } else { -w0 / 2.0 };
        (px - off * a.sin(), py + off * a.cos(), a)
    };
    let (sx, sy, sa) = place(0.0, !left_swing);
    let (fx, fy, fa) = place(1.0, left_swing);
    let (c, s) = (sa.cos(), sa.sin());
    let (dx, dy) = (fx - sx, fy - sy);
    Foot {
        x: c * dx + s * dy,
        y: -s * dx + c * dy,
        yaw: fa - sa,
    }
}

/// The inverse of a relative footprint: where the stance foot is seen from the swing foot.
fn inverse(f: Foot) -> Foot {
    // p' = −R(−yaw) p, yaw' = −yaw.
    let (c, s) = (f.yaw.cos(), f.yaw.sin());
    Foot {
        x: -(c * f.x + s * f.y),
        y: -(-s * f.x + c * f.y),
        yaw: -f.yaw,
    }
}

/// The 18 turning segments of one turning type (Section 6.2): start of turning 8 (4 with the
/// left foot as the inner foot, 4 as the outer foot, over the start-position area
/// `x₁ ∈ {0, ∓X}`, `y₁ ∈ {0, Y}`), regular turning 2 (inner, outer), end of turning 8 (over the
/// end-position area `x₂ ∈ {0, ±X}`, `y₂ ∈ {0, Y}`). `∓`: behind for forward turning, ahead for
/// backward.
pub fn turning(model: &RobotModel, grid: &Grid, theta: f64, backward: bool) -> Vec<Spec> {
    let w0 = model.params.stance_width;
    let stride = if backward {
        -grid.turn_stride
    } else {
        grid.turn_stride
    };
    let tm = group_timing(model, Group::Normal);
    let t = tm.total();
    let dir = if backward { -1.0 } else { 1.0 };
    let deg = theta.to_degrees().round();
    let kind = if backward { "bwd" } else { "fwd" };
    let mut out = Vec::new();
    for outer in [false, true] {
        // Inner left foot: the robot turns left (+); outer left foot: it turns right (−).
        let sign = if outer { -1.0 } else { 1.0 };
        let family = Family::Turn(TurnType {
            angle: theta,
            backward,
            outer,
        });
        let side = if outer { "outer" } else { "inner" };
        // Regular turning: the left foot lands at `end`, having started where the previous
        // regular step of the right foot left it.
        let end = turning_footprint(theta, sign, stride, w0, true);
        let start = inverse(turning_footprint(theta, sign, stride, w0, false));
        let rate = sign * theta / t;
        let mk =
            |phase: u8, s: Foot, e: Foot, rates: [f64; 2], corner: [f64; 2], label: String| Spec {
                name: format!("turn{deg:.0}.{kind}.{side}.{label}"),
                group: Group::Normal,
                foot: gaitmix_core::model::Side::Left,
                family,
                turn_phase: phase,
                start: s,
                end: e,
                timing: tm,
                yaw_rate: rates,
                corner,
            };
        for (a, b) in [
            (0.0, 0.0),
            (-dir * grid.x, 0.0),
            (0.0, grid.y),
            (-dir * grid.x, grid.y),
        ] {
            let s = Foot {
                x: a,
                y: w0 + b,
                yaw: 0.0,
            };
            out.push(mk(
                0,
                s,
                end,
                [0.0, rate],
                [mm(a), mm(b)],
                format!("start({:+},{:+})", mm(a), mm(b)),
            ));
        }
        out.push(mk(
            1,
            start,
            end,
            [rate, rate],
            [0.0, 0.0],
            "regular".into(),
        ));
        for (a, b) in [
            (0.0, 0.0),
            (dir * grid.x, 0.0),
            (0.0, grid.y),
            (dir * grid.x, grid.y),
        ] {
            let e = Foot {
                x: a,
                y: w0 + b,
                yaw: 0.0,
            };
            out.push(mk(
                2,
                start,
                e,
                [rate, 0.0],
                [mm(a), mm(b)],
                format!("end({:+},{:+})", mm(a), mm(b)),
            ));
        }
    }
    out
}

/// The catalogue of `specs` at another pace: every phase of every group scaled by `factor`
/// (`T / T_walk`, a pace family of robot.toml `[patterns] step_times_ms`), each name prefixed
/// with the family's normal step time (`800ms.`). The torso's boundary yaw rates stay as they
/// are, like the boundary velocities of Eqs. (5)-(6), which do not depend on the step time: the
/// families meet in position *and* rate at every boundary, so a mixture at equal phase
/// ([`gaitmix_mixer::pace`]) connects to any other.
pub fn paced(specs: &[crate::design::Spec], factor: f64, step_ms: f64) -> Vec<crate::design::Spec> {
    specs
        .iter()
        .map(|s| {
            let mut s = s.clone();
            s.timing = Timing {
                ds0: s.timing.ds0 * factor,
                ss: s.timing.ss * factor,
                ds1: s.timing.ds1 * factor,
            };
            s.name = format!("{step_ms:.0}ms.{}", s.name);
            s
        })
        .collect()
}

/// The whole catalogue: Table 1's 21 patterns, then the 4 × 18 turning segments.
pub fn catalogue(model: &RobotModel, grid: &Grid) -> Vec<Spec> {
    let mut out = table1(model, grid);
    for &backward in &[false, true] {
        for &theta in &model.params.turn_angles {
            out.extend(turning(model, grid, theta, backward));
        }
    }
    out
}
