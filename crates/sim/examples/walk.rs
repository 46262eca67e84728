//! A quick closed-loop walk of H6: `cargo run --release -p gaitmix-sim --example walk -- FORWARD_MM BALANCER(0|1) SOLVER_ITERATIONS`.

use gaitmix_mixer::footprint::Footprint;
use gaitmix_sim::closed_loop::*;
fn main() {
    let robot = gaitmix_core::load::load_robot(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/h6/robot.toml"),
    )
    .unwrap();
    let lib = std::fs::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../patterns/h6/library.gmp"),
    )
    .unwrap();
    let args: Vec<String> = std::env::args().collect();
    let fwd: f64 = args.get(1).map_or(90.0, |s| s.parse().unwrap());
    let bal: bool = args.get(2).is_none_or(|s| s == "1");
    let it: usize = args.get(3).map_or(1, |s| s.parse().unwrap());
    let fps: Vec<Footprint> = (0..8)
        .map(|_| Footprint::from_mm_deg(fwd, 0.0, 0.0))
        .collect();
    let mut cfg = LoopConfig::for_robot(&robot);
    cfg.balancer.enabled = bal;
    cfg.sim.solver_iterations = it;
    cfg.sim.pgs_iterations = args.get(4).map_or(1, |s| s.parse().unwrap());
    if let Some(hz) = args.get(5) {
        cfg.sim.contact_hz = hz.parse().unwrap();
    }
    let r = run(
        &robot,
        &lib,
        &Commands::Footprints(fps),
        &cfg,
        None,
        &mut |_| {},
    )
    .unwrap();
    println!(
        "steps {} fell {} at {:?} minh {:.3} tilt {:.2} deg zmp inside {:.3} err {:.1} mm fp err {:.1} mm {:.2} deg rtf {:.2}",
        r.steps,
        r.fell,
        r.fell_at,
        r.min_torso_height,
        r.max_tilt.to_degrees(),
        r.zmp_inside,
        r.zmp_error_avg * 1e3,
        r.max_footprint_error() * 1e3,
        r.max_footprint_yaw_error().to_degrees(),
        r.real_time_factor()
    );
    for f in &r.footprints {
        println!(
            "  {} {:?} cmd ({:.3},{:.3},{:.1}) got ({:.3},{:.3},{:.1})",
            f.index,
            f.foot,
            f.commanded.x,
            f.commanded.y,
            f.commanded.yaw.to_degrees(),
            f.achieved.x,
            f.achieved.y,
            f.achieved.yaw.to_degrees()
        );
    }
}
