use gaitmix_patterns::build::*;
fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/h6/robot.toml");
    let robot = gaitmix_core::load::load_robot(&path).unwrap();
    let m = &robot.model;
    let s = Settings::default();
    let k = derive_constants(m, &s.grid).unwrap();
    println!("{k:?}");
    let all = std::env::args().nth(1).is_some();
    let specs = if all {
        catalogue(m, &s.grid)
    } else {
        table1(m, &s.grid)
    };
    if all {
        for s in specs.iter().filter(|s| s.turn_phase == 1) {
            println!("{} start {:?} end {:?}", s.name, s.start, s.end);
        }
    }
    let t0 = std::time::Instant::now();
    for spec in &specs {
        match build_pattern(m, &k, spec, &s) {
            Ok(b) => {
                worst(m, &b);
                println!(
                    "{:<34} it {} init {:.3} avg {:.5} max {:.5} mm  zmpmargin {:.1} mm joint {:.1} deg",
                    spec.name,
                    b.iterations,
                    b.initial_avg_error * 1e3,
                    b.eval.avg_error * 1e3,
                    b.eval.max_error * 1e3,
                    b.eval.min_zmp_margin * 1e3,
                    b.eval.min_joint_margin.to_degrees()
                )
            }
            Err(e) => println!("{:<34} ERROR {e}", spec.name),
        }
    }
    println!("{:?}", t0.elapsed());
}
#[allow(dead_code)]
fn worst(m: &gaitmix_core::model::RobotModel, b: &Built) {
    use gaitmix_core::model::JointKind;
    for l in m.links() {
        if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
            let mut w = f64::INFINITY;
            let mut at = 0.0;
            for qi in &b.eval.q {
                let mm = (qi[k] - lower).min(upper - qi[k]);
                if mm < w {
                    w = mm;
                    at = qi[k];
                }
            }
            if w.to_degrees() < 8.0 {
                println!(
                    "   {} margin {:.2} deg at {:.2} deg",
                    l.joint_name,
                    w.to_degrees(),
                    at.to_degrees()
                );
            }
        }
    }
}
