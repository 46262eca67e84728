//! What each typical pattern is: its group, its footprints, its timing, and the designed
//! trajectories of the feet and the ZMP before the torso is solved.
//!
//! **Frame.** Every pattern is a step of the **left** foot (the right foot's steps are mirror
//! images, Section 6.2). The pattern frame is the stance (right) sole: origin at its centre on the
//! ground, x forward, y left. The swing (left) sole starts at `start` and ends at `end`, both
//! given relative to the stance sole, with `y` measured from the stance sole centre (the neutral
//! stance puts it at `y = w₀`, the stance width).
//!
//! **Timing.** A step is `T = t_ds0 + t_ss + t_ds1`: the first double-support phase, the single
//! support phase in which the swing foot moves, the last double-support phase. Connecting
//! boundaries fall in the middle of a double support, so a normal step has half the robot's double
//! support on each side; a start step begins with a longer shift of weight from rest and a stop
//! step ends with one (1.2 s against 1.0 s, Section 6.4).
//!
//! **Designed ZMP.** In the first double support the ZMP moves from the midpoint of the two soles
//! to the stance sole centre (quintic blend), stays there in single support, and moves to the
//! midpoint of the two soles at the end in the last double support. Two bumps `φ` (first double
//! support) and `ψ` (last double support), `sin²`-shaped and zero at both ends of their phase,
//! are the free parameters that let the torso meet position and velocity conditions at both
//! boundaries (see [`crate::cart`]); they move the ZMP only where both soles support the robot,
//! and leave its boundary value, the midpoint, untouched.
//!
//! **Swing foot.** Horizontal position and yaw: quintic blend `σ(s) = 10s³ − 15s⁴ + 6s⁵` over the
//! single support; height `h · 64 s³ (1 − s)³` (zero velocity and acceleration at lift-off and
//! touch-down, peak `h` at mid-swing). All of these are identical inside a group.

use std::f64::consts::PI;

pub use gaitmix_core::library::{Family, Group, TurnType};
use gaitmix_core::pose::GroundPose;

/// Durations of the phases of one step, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// First double support.
    pub ds0: f64,
    /// Single support.
    pub ss: f64,
    /// Last double support.
    pub ds1: f64,
}

impl Timing {
    /// Whole step.
    pub fn total(&self) -> f64 {
        self.ds0 + self.ss + self.ds1
    }
}

/// Everything that defines one typical pattern before it is solved.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Unique name, e.g. `normal.x(-180,+180)`.
    pub name: String,
    /// Start, normal or stop.
    pub group: Group,
    /// The swing foot: `Left`, or `Right` for the right-foot patterns of a robot that is not its
    /// own mirror image (built as the mirrored robot's left steps).
    pub foot: gaitmix_core::model::Side,
    /// Which family.
    pub family: Family,
    /// Turning phase for turning families: 0 start of turning, 1 regular, 2 end of turning.
    pub turn_phase: u8,
    /// Swing sole at the start.
    pub start: GroundPose,
    /// Swing sole at the end.
    pub end: GroundPose,
    /// Phase durations.
    pub timing: Timing,
    /// Torso yaw rate at the start and the end, rad/s.
    pub yaw_rate: [f64; 2],
    /// The corner of the mixing grid this pattern sits on, in mm or degrees (for reports).
    pub corner: [f64; 2],
}

impl Spec {
    /// True when the step starts from rest (start group).
    pub fn starts_at_rest(&self) -> bool {
        self.group == Group::Start
    }

    /// True when the step ends at rest (stop group).
    pub fn ends_at_rest(&self) -> bool {
        self.group == Group::Stop
    }
}

/// Quintic blend `10s³ − 15s⁴ + 6s⁵` on `[0, 1]`, clamped outside.
pub fn sigma(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Swing height profile `64 s³ (1 − s)³` on `[0, 1]` (peak 1 at s = ½), zero outside.
pub fn lift(s: f64) -> f64 {
    if s <= 0.0 || s >= 1.0 {
        return 0.0;
    }
    let r = s * (1.0 - s);
    64.0 * r * r * r
}

/// Quintic Hermite from `a` to `b` over `T` with end rates `ra`, `rb` and zero accelerations.
pub fn hermite5(a: f64, b: f64, ra: f64, rb: f64, t_total: f64, t: f64) -> f64 {
    let s = (t / t_total).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let (s4, s5) = (s3 * s, s3 * s2);
    let h00 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
    let h10 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
    let h01 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
    let h11 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
    h00 * a + h10 * ra * t_total + h01 * b + h11 * rb * t_total
}

/// `sin²` bump on the window `[t0, t1]`, zero outside and at both ends.
pub fn bump(t: f64, t0: f64, t1: f64) -> f64 {
    if t <= t0 || t >= t1 {
        return 0.0;
    }
    let s = (PI * (t - t0) / (t1 - t0)).sin();
    s * s
}

/// The sampled design of one pattern: feet, torso height and yaw, ZMP and the two bumps.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// Sample period, s.
    pub dt: f64,
    /// Swing sole x, y, z, yaw per sample.
    pub swing: [Vec<f64>; 4],
    /// Torso height and yaw per sample.
    pub torso_z: Vec<f64>,
    /// Torso yaw per sample.
    pub torso_yaw: Vec<f64>,
    /// Designed ZMP x, y per sample (before the bumps).
    pub zmp: [Vec<f64>; 2],
    /// Bump in the first double support.
    pub phi: Vec<f64>,
    /// Bump in the last double support.
    pub psi: Vec<f64>,
}

/// Samples the design of `spec` at period `dt` with torso height `z_t` and swing height `h`.
pub fn design(spec: &Spec, dt: f64, z_t: f64, h: f64) -> Design {
    let tm = spec.timing;
    let n = (tm.total() / dt).round() as usize;
    let (s0, s1) = (spec.start, spec.end);
    let mid0 = [s0.x / 2.0, s0.y / 2.0];
    let mid1 = [s1.x / 2.0, s1.y / 2.0];
    let yaw0 = s0.yaw / 2.0;
    let yaw1 = s1.yaw / 2.0;
    let mut d = Design {
        dt,
        swing: [
            vec![0.0; n + 1],
            vec![0.0; n + 1],
            vec![0.0; n + 1],
            vec![0.0; n + 1],
        ],
        torso_z: vec![z_t; n + 1],
        torso_yaw: vec![0.0; n + 1],
        zmp: [vec![0.0; n + 1], vec![0.0; n + 1]],
        phi: vec![0.0; n + 1],
        psi: vec![0.0; n + 1],
    };
    let t_total = n as f64 * dt;
    let t_ss0 = tm.ds0;
    let t_ss1 = tm.ds0 + tm.ss;
    for i in 0..=n {
        let t = i as f64 * dt;
        let s = (t - t_ss0) / tm.ss;
        let b = sigma(s);
        // (1 − b) a + b c is exact at both ends, so the soles land exactly on their footprints.
        d.swing[0][i] = (1.0 - b) * s0.x + b * s1.x;
        d.swing[1][i] = (1.0 - b) * s0.y + b * s1.y;
        d.swing[2][i] = h * lift(s);
        d.swing[3][i] = (1.0 - b) * s0.yaw + b * s1.yaw;
        d.torso_yaw[i] = hermite5(yaw0, yaw1, spec.yaw_rate[0], spec.yaw_rate[1], t_total, t);
        // ZMP: midpoint → stance centre (first DS), stance centre (SS), → end midpoint (last DS).
        let (w_in, w_out) = (1.0 - sigma(t / tm.ds0), sigma((t - t_ss1) / tm.ds1));
        for k in 0..2 {
            d.zmp[k][i] = mid0[k] * w_in + mid1[k] * w_out;
        }
        d.phi[i] = bump(t, 0.0, tm.ds0);
        d.psi[i] = bump(t, t_ss1, t_total);
    }
    d
}

/// The two shapes of a shifted single-support ZMP (see [`crate::build`], *Reshaping*), sampled
/// like [`design`]: `g_a` rises from 0 to 1 over the first double support (with the designed
/// blend from the soles' midpoint) and falls back over the single support; `g_b` rises over the
/// single support and falls over the last double support. `a g_a + b g_b` added to the designed
/// ZMP moves it from the midpoint to the stance centre plus `a`, along the stance sole to its
/// centre plus `b`, and back to the end midpoint: both are zero at both boundaries, so the
/// boundary ZMP (the midpoint of the soles) stays as Eqs. (3)-(6) need it.
pub fn support_shift(spec: &Spec, dt: f64) -> [Vec<f64>; 2] {
    let tm = spec.timing;
    let n = (tm.total() / dt).round() as usize;
    let t_ss1 = tm.ds0 + tm.ss;
    let (mut ga, mut gb) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for (i, (a, b)) in ga.iter_mut().zip(gb.iter_mut()).enumerate() {
        let t = i as f64 * dt;
        let rise = sigma((t - tm.ds0) / tm.ss);
        if t <= tm.ds0 {
            *a = sigma(t / tm.ds0);
        } else if t <= t_ss1 {
            *a = 1.0 - rise;
            *b = rise;
        } else {
            *b = 1.0 - sigma((t - t_ss1) / tm.ds1);
        }
    }
    [ga, gb]
}
