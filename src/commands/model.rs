//! `gaitmix model`: the summary of a robot model (the built-in H6 by default).

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix::core::model::{JointKind, Side};
use gaitmix::posture::{nominal_q, nominal_torso};
use nalgebra::Isometry3;

/// Arguments of `gaitmix model`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot's robot.toml; the built-in H6 when omitted.
    #[arg(long)]
    robot: Option<PathBuf>,
}

/// Prints the summary.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = gaitmix::robots::load(args.robot.as_deref()).with_context(|| {
        format!(
            "loading {}",
            args.robot
                .as_ref()
                .map_or("the built-in H6".into(), |p| p.display().to_string())
        )
    })?;
    let m = &robot.model;
    let mut poses = Box::new(LinkPoses::default());
    let zero = vec![0.0; m.n_q()];
    forward_kinematics(m, &Isometry3::identity(), &zero, &mut poses)?;
    let (lo, hi) = robot.z_extent(&poses.poses);
    let revolute = m
        .links()
        .filter(|l| matches!(l.joint, JointKind::Revolute { .. }))
        .count();
    let q = nominal_q(m).context("solving the nominal posture")?;
    forward_kinematics(m, &nominal_torso(m), &q, &mut poses)?;
    let com = m.com(&poses.poses);
    let p = &m.params;
    println!("robot            {}", m.name);
    println!("URDF             {}", robot.urdf_path.display());
    println!(
        "links            {} ({} with mass)",
        m.n_links(),
        m.links().filter(|l| l.mass > 0.0).count()
    );
    println!(
        "DOF              {} revolute in the URDF{}",
        revolute,
        robot
            .dof_documented
            .map_or(String::new(), |d| format!(", {d} as documented"))
    );
    println!("total mass       {:.3} kg", m.total_mass());
    println!(
        "height           {:.1} mm (zero pose, lowest to highest geometry)",
        (hi - lo) * 1e3
    );
    for side in Side::BOTH {
        let leg = m.leg(side);
        let hip = poses.poses[leg.links[0]].translation.vector;
        let ankle = poses.poses[leg.links[4]].translation.vector;
        let ik = if leg.analytic.is_some() {
            "analytic"
        } else {
            "numerical"
        };
        println!(
            "{:<5} leg        {} .. {}, IK {ik}, hip-to-ankle {:.1} mm (nominal posture)",
            format!("{side:?}"),
            m.link(leg.links[0]).joint_name,
            m.link(leg.links[5]).joint_name,
            (hip - ankle).norm() * 1e3
        );
    }
    println!(
        "nominal posture  torso at {:.0} mm, stance width {:.0} mm",
        p.torso_height * 1e3,
        p.stance_width * 1e3
    );
    println!(
        "CoM (nominal)    x {:+.1} mm, y {:+.1} mm, z {:.1} mm above the ground",
        com.x * 1e3,
        com.y * 1e3,
        com.z * 1e3
    );
    println!(
        "sole             {:.0} x {:.0} mm; limits {:.0} mm forward, {:.0} mm sideward, turns {:.0}/{:.0} deg",
        (p.sole.front + p.sole.back) * 1e3,
        (p.sole.inner + p.sole.outer) * 1e3,
        p.forward_limit * 1e3,
        p.sideward_limit * 1e3,
        p.turn_angles[0].to_degrees(),
        p.turn_angles[1].to_degrees()
    );
    let g = &robot.patterns;
    println!(
        "pattern grid     forward {:.0} mm, sideward {:.0} mm, turning stride {:.0} mm ([patterns]); steps up to {:.0} mm forward, {:.0} mm backward, {:.0} mm sideward",
        g.forward * 1e3,
        g.sideward * 1e3,
        g.turn_stride * 1e3,
        p.forward_limit.min(g.forward) * 1e3,
        p.backward_limit.min(g.forward) * 1e3,
        p.sideward_limit.min(g.sideward) * 1e3
    );
    match m.asymmetry() {
        None => println!(
            "mirror image     the robot is its own: right-foot steps mirror the left-foot patterns"
        ),
        Some(a) => println!(
            "mirror image     not its own ({a}): the library holds right-foot patterns too"
        ),
    }
    println!("model hash       {:016x}", m.hash());
    Ok(())
}
