//! robot.toml + URDF loading: the input is a robot.toml, a NUL byte, and a URDF. Any bytes
//! either load into a finished model or are a typed error; never a panic or a hang.
#![no_main]

use gaitmix_core::load::load_robot_from_str;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (config, urdf) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let (Ok(config), Ok(urdf)) = (std::str::from_utf8(config), std::str::from_utf8(urdf)) else {
        return;
    };
    let Ok(robot) = load_robot_from_str(config, urdf) else {
        return;
    };
    let m = &robot.model;
    assert!(m.is_finished());
    assert!(m.total_mass().is_finite() && m.total_mass() > 0.0);
    assert_eq!(robot.joint_names.len(), m.n_q());
    assert!(robot.effort.iter().all(|e| e.is_finite() && *e >= 0.0));
    let _ = m.hash();
});
