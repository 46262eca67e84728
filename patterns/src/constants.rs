//! The boundary constants of Eqs. (3)–(6) for a robot (`x_T`, `K_x`, `K_y`, `V_y` and the
//! cart-table height `z_c`), and the torso's boundary state they give at a footprint.

use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::RobotModel;
use gaitmix_core::pose::GroundPose as Foot;
use gaitmix_core::posture::{nominal_q, nominal_torso};

use gaitmix_core::kinematics::FkError;
use gaitmix_core::posture::LegsError;

use crate::cart;
use crate::catalogue::Grid;
use crate::catalogue::group_timing;
use crate::design::{self, Family, Group, Spec};

/// Why the boundary constants of a robot could not be derived.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConstantsError {
    /// The nominal posture has no IK solution.
    #[error("the nominal posture is unreachable: {0}")]
    Posture(#[source] LegsError),
    /// Forward kinematics of the nominal posture failed.
    #[error("the nominal posture: forward kinematics: {0}")]
    PostureFk(#[source] FkError),
}

/// The boundary constants of Eqs. (3)–(6) and the cart-table height, derived per robot: the same
/// record the library file stores.
pub use gaitmix_core::library::BoundaryConstants as Constants;

/// Torso boundary conditions of Eqs. (3)–(6) at a boundary where the swing sole is at `f`, as
/// (position, velocity) in the pattern frame, for the torso itself (`x_T` included).
/// `at_end` selects the sign convention of the end boundary.
pub fn boundary_state(k: &Constants, f: Foot, at_end: bool, rest: bool) -> ([f64; 2], [f64; 2]) {
    let h = f.yaw / 2.0;
    let (c, s) = (h.cos(), h.sin());
    // Eq. (3), (4): midpoint of the soles, (x_T, y_T) from it in the mean heading's frame.
    let pos = [
        f.x / 2.0 + (c * k.x_t - s * k.y_t),
        f.y / 2.0 + (s * k.x_t + c * k.y_t),
    ];
    if rest {
        return (pos, [0.0, 0.0]);
    }
    // Separation of the soles in the boundary frame.
    let dx = c * f.x + s * f.y;
    let dy = -s * f.x + c * f.y;
    // Eq. (5): forward speed grows with the forward separation; the torso moves from the rear
    // foot towards the front foot. Eq. (6): lateral speed towards the stance foot at the start
    // (the right foot, −y), towards the landed swing foot at the end (+y).
    let (vf, vl) = if at_end {
        (k.k_x * dx, k.k_y * dy.abs() + k.v_y)
    } else {
        (-k.k_x * dx, -(k.k_y * dy.abs() + k.v_y))
    };
    (pos, [c * vf - s * vl, s * vf + c * vl])
}

/// The cart-table constants that need only the model: `z_c`, `x_T` and `y_T`. The torso is
/// moved over the feet until the CoM of the nominal posture is over the soles' midpoint (the map
/// contracts by the legs' share of the mass); laterally only when the CoM is off the mid-plane
/// by more than a nanometre (a mirror-symmetric robot keeps `y_T = 0` exactly).
pub fn posture_constants(model: &RobotModel) -> Result<(f64, f64, f64), ConstantsError> {
    use gaitmix_core::model::Side;
    use gaitmix_core::posture::{Seed, neutral_sole, solve_legs};
    let mut q = vec![0.0; model.n_q()];
    nominal_q(model, &mut q).map_err(ConstantsError::Posture)?;
    let mut torso = nominal_torso(model);
    let mut lp: Box<LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>> = Box::default();
    let soles = [
        neutral_sole(model, Side::Left),
        neutral_sole(model, Side::Right),
    ];
    let mut com = nalgebra::Point3::origin();
    let mut lateral = false;
    for k in 0..50 {
        solve_legs(
            model,
            &torso,
            [&soles[0], &soles[1]],
            Seed::KneeBent,
            &mut q,
        )
        .map_err(ConstantsError::Posture)?;
        forward_kinematics(model, &torso, &q, &mut lp).map_err(ConstantsError::PostureFk)?;
        com = model.com(&lp.poses);
        if k == 0 {
            lateral = com.y.abs() > 1e-9;
        }
        let done_y = !lateral || com.y.abs() < 1e-13;
        if com.x.abs() < 1e-13 && done_y {
            break;
        }
        torso.translation.vector.x -= com.x;
        if lateral {
            torso.translation.vector.y -= com.y;
        }
    }
    let v = torso.translation.vector;
    Ok((com.z, v.x, v.y))
}

/// Derives the constants of Eqs. (3)–(6) for a robot: `x_T` puts the nominal posture's CoM over
/// the feet's midpoint; `K_x` is the boundary speed, per metre of separation, that the plain
/// cart-table solution (positions fixed at both ends, ref. \[7\]) of the normal step `(−X, X)`
/// takes by itself; `K_y` and `V_y` fit the same natural boundary speeds of the normal sideward
/// steps `(0, 0)` and `(Y, Y)`. With these, the symmetric patterns need no ZMP bumps at all and
/// the others only small ones.
pub fn derive_constants(model: &RobotModel, grid: &Grid) -> Result<Constants, ConstantsError> {
    let (z_c, x_t, y_t) = posture_constants(model)?;
    let dt = model.params.sample_period;
    let c = cart::cart_constant(z_c, dt);
    let w0 = model.params.stance_width;
    let tm = group_timing(model, Group::Normal);
    let natural = |start: Foot, end: Foot, axis: usize| -> f64 {
        let spec = Spec {
            name: String::new(),
            group: Group::Normal,
            foot: gaitmix_core::model::Side::Left,
            family: Family::Sagittal,
            turn_phase: 0,
            start,
            end,
            timing: tm,
            yaw_rate: [0.0, 0.0],
            corner: [0.0, 0.0],
        };
        let d = design::design(
            &spec,
            dt,
            model.params.torso_height,
            model.params.swing_height,
        );
        let p = &d.zmp[axis];
        let n = p.len() - 1;
        let x = cart::solve_positions(p, p[0], p[n], c);
        cart::boundary_velocities(&x, p[0], p[n], dt, c).0
    };
    let x = grid.x;
    let kx = natural(
        Foot {
            x: -x,
            y: w0,
            yaw: 0.0,
        },
        Foot { x, y: w0, yaw: 0.0 },
        0,
    ) / x;
    let a = -natural(
        Foot {
            x: 0.0,
            y: w0,
            yaw: 0.0,
        },
        Foot {
            x: 0.0,
            y: w0,
            yaw: 0.0,
        },
        1,
    );
    let y = grid.y;
    let b = -natural(
        Foot {
            x: 0.0,
            y: w0 + y,
            yaw: 0.0,
        },
        Foot {
            x: 0.0,
            y: w0 + y,
            yaw: 0.0,
        },
        1,
    );
    let k_y = (b - a) / y;
    Ok(Constants {
        x_t,
        y_t,
        k_x: kx,
        k_y,
        v_y: a - k_y * w0,
        z_c,
    })
}
