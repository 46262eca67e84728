//! A library with right-foot patterns of its own (Tern, not its own mirror image): right-foot
//! steps mix the right-foot patterns, left-foot steps the left-foot ones, and the steps of one
//! foot connect to the other's in torso position and velocity (Eqs. (3)-(6) hold across the two
//! pattern sets, built on the robot and on its mirror image with the same constants).

use gaitmix_core::model::Side;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::Script;
use gaitmix_mixer::play::play;
use gaitmix_mixer::walker::Walker;

#[test]
fn each_foot_mixes_its_own_patterns_and_the_feet_connect() {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let mut w = Walker::from_library(gaitmix_robots::tern::LIBRARY, &robot.model, Side::Left)
        .expect("walker");
    assert!(
        w.patterns().right.is_some(),
        "Tern's library has right-foot patterns"
    );
    let fps: Vec<Footprint> = [
        (100.0, 0.0, 0.0),
        (160.0, 0.0, 0.0),
        (160.0, 40.0, 0.0),
        (120.0, 0.0, 0.0),
        (0.0, 0.0, 10.0),
        (0.0, 0.0, 10.0),
        (0.0, 0.0, 0.0),
        (-100.0, 0.0, 0.0),
    ]
    .iter()
    .map(|&(a, b, c)| Footprint::from_mm_deg(a, b, c))
    .collect();
    let walk = play(
        &mut w,
        Script::Footprints {
            list: &fps,
            clamp: false,
            step_times: &[],
        },
        60_000,
    );
    assert!(walk.rejected.is_empty(), "{:?}", walk.rejected);
    assert!(!walk.cut);
    assert!(walk.played.len() >= fps.len());
    let p = w.patterns();
    let foot_of = |i: u16| p.info(i).map(|x| x.foot);
    for pl in &walk.played {
        let s = &pl.step;
        for m in [&s.x_mix, &s.y_mix] {
            for k in 0..m.n {
                assert_eq!(
                    foot_of(m.idx[k]),
                    Some(s.swing),
                    "{:?} step of the {:?} foot",
                    s.kind,
                    s.swing
                );
            }
        }
        if let Some(b) = s.base {
            assert_eq!(foot_of(b), Some(s.swing));
        }
    }
    // Connection: the torso's second difference stays that of a smooth motion across every step
    // boundary (a velocity jump of 1 mm/s would show as 1e-6 m).
    let t: Vec<[f64; 2]> = walk
        .ticks
        .iter()
        .map(|k| [k.sample.torso.x, k.sample.torso.y])
        .collect();
    let mut worst = 0.0f64;
    for pl in walk.played.iter().skip(1) {
        let i = pl.first_tick;
        for k in [i - 1, i, i + 1] {
            let (a, b, c) = (t[k - 1], t[k], t[k + 1]);
            for (x0, (x1, x2)) in a.iter().zip(b.iter().zip(c.iter())) {
                worst = worst.max((x2 - 2.0 * x1 + x0).abs());
            }
        }
    }
    // 1e-6 m per (1 ms)^2 is 1 m/s^2: what a pattern's torso does anyway inside a step.
    println!("largest second difference of the torso at a boundary: {worst:.3e} m");
    assert!(worst < 1e-6, "{worst}");
}
