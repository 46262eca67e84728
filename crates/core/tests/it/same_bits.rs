//! Shortcuts of the 1 ms path that must give the very numbers of the longer way: the yaw-only
//! rotation of a level pose against nalgebra's Euler-angle constructor, and the knee's fixed
//! geometry made once with the leg against the formula the IK evaluated on every call.

use gaitmix_core::model::Side;
use gaitmix_core::pose::yaw_rotation;
use gaitmix_core::rng::SplitMix64;
use gaitmix_robots::h6::robot as default_robot;
use nalgebra::UnitQuaternion;

fn bits(q: &UnitQuaternion<f64>) -> [u64; 4] {
    [q.w, q.i, q.j, q.k].map(f64::to_bits)
}

#[test]
fn yaw_rotation_is_from_euler_angles_bit_for_bit() {
    let pi = core::f64::consts::PI;
    // Zeros of both signs, the half turns where the cosine changes sign, tiny and huge angles,
    // and what no walk has (infinities, NaN): the same bits, signs of zeros included.
    let mut yaws = vec![
        0.0,
        -0.0,
        pi,
        -pi,
        2.0 * pi,
        -2.0 * pi,
        3.0 * pi,
        1e-300,
        -1e-300,
        5e-324,
        1e6,
        -1e6,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut rng = SplitMix64::new(0x7961_775f_726f_7421);
    for _ in 0..100_000 {
        yaws.push(rng.range(-4.0 * pi, 4.0 * pi));
    }
    let mut zeros = 0;
    for yaw in yaws {
        let a = yaw_rotation(yaw);
        let b = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
        assert_eq!(bits(&a), bits(&b), "yaw {yaw:e}: {a:?} against {b:?}");
        zeros += (a.i.to_bits() == (-0.0f64).to_bits()) as usize;
    }
    // The case that tells a shortcut from a copy: with the cosine negative and the sine positive
    // nalgebra's x component is -0, not 0.
    assert!(zeros > 0, "no yaw gave nalgebra's -0 component");
    let nan = yaw_rotation(f64::NAN);
    assert!(nan.coords.iter().all(|c| c.is_nan()));
}

#[test]
fn the_knees_fixed_geometry_is_the_formula_of_every_call() {
    let robot = default_robot().expect("H6 loads");
    for side in Side::BOTH {
        let g = robot
            .model
            .leg(side)
            .analytic
            .expect("H6's legs are analytic");
        let (t, s) = (g.thigh, g.shank);
        assert_eq!(g.lengths.thigh.to_bits(), libm::hypot(t[0], t[1]).to_bits());
        assert_eq!(g.lengths.shank.to_bits(), libm::hypot(s[0], s[1]).to_bits());
        let phi = libm::atan2(t[0] * s[1] - t[1] * s[0], t[0] * s[0] + t[1] * s[1]);
        assert_eq!(g.lengths.phi.to_bits(), phi.to_bits());
    }
}
