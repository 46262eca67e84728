//! The side view of a walk: the robot as a stick figure at a few instants, posed by forward
//! kinematics (`gaitmix_core::kinematics`) from the logged joint angles and torso pose, each
//! seen from its own right side (its torso's heading to the right), so a stride, a stoop or a
//! fall reads the same whichever way the robot walks.

use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::{RobotModel, Side};
use gaitmix_core::posture::fill_nominal;
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::palette::foot_color;
use super::trace::WalkTrace;
use super::{LABEL_PX, PlotError, TICK_PX, draw_err};

/// Instants of the side view, evenly spread from the start to the last logged frame.
pub(crate) const INSTANTS: usize = 8;
/// Height of the side view, px.
pub(crate) const HEIGHT: u32 = 380;

/// A segment in the side plane (forward of the torso, m; height, m), and whose leg it belongs
/// to (`None`: torso, arms, head).
type Segment = (Option<Side>, [(f64, f64); 2]);

/// One posed figure.
pub(crate) struct Figure {
    /// Time, s.
    t: f64,
    /// The step under way (its index), if any.
    step: Option<usize>,
    /// Parent-to-child link segments and the soles (thicker).
    links: Vec<Segment>,
    soles: Vec<Segment>,
}

/// The figures at `n` instants, or `None` when the log's joints do not match `model` (another
/// robot's log, or no joint states).
pub(crate) fn figures(trace: &WalkTrace, model: &RobotModel, n: usize) -> Option<Vec<Figure>> {
    if trace.joints.is_empty() || trace.torso.is_empty() || n < 2 {
        return None;
    }
    // The joint vector index of every logged name.
    let slots: Vec<usize> = trace
        .joint_names
        .iter()
        .map(|name| model.find_joint(name).and_then(|i| model.link(i).q_index))
        .collect::<Option<_>>()?;
    let end = trace.end_s();
    let mut poses: Box<LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>> = Box::default();
    let mut out = Vec::with_capacity(n);
    // A link belongs to a leg when the leg's chain is among its ancestors (the foot's sensor
    // frames and toe too).
    let leg_of = |i: usize| {
        let mut at = Some(i);
        while let Some(k) = at {
            if let Some(s) = Side::BOTH
                .into_iter()
                .find(|s| model.leg(*s).links.contains(&k))
            {
                return Some(s);
            }
            at = model.link(k).parent;
        }
        None
    };
    for k in 0..n {
        let t = end * k as f64 / (n - 1) as f64;
        let (_, angles) = nearest(&trace.joints, t, |f| f.0)?;
        let torso = nearest(&trace.torso, t, |p| p.t)?;
        let mut q = vec![0.0; model.n_q()];
        fill_nominal(model, &mut q);
        for (slot, v) in slots.iter().zip(angles) {
            if v.is_finite() {
                q[*slot] = *v;
            }
        }
        forward_kinematics(model, &Isometry3::identity(), &q, &mut poses).ok()?;
        let [qx, qy, qz, qw] = torso.orientation;
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz));
        let [px, py, pz] = torso.position;
        let world_torso = Isometry3::from_parts(Translation3::new(px, py, pz), rot);
        let base = world_torso * poses.poses[model.torso()].inverse();
        let yaw = rot.euler_angles().2;
        let (s, c) = yaw.sin_cos();
        let side = |p: Point3<f64>| ((p.x - px) * c + (p.y - py) * s, p.z);
        let at = |i: usize| side(base * poses.poses[i] * Point3::origin());
        let links = model
            .links()
            .enumerate()
            // Massless fixed frames (sensor points, the sole frame) are no part of the body.
            .filter(|(_, l)| l.joint.is_movable() || l.mass > 0.0)
            .filter_map(|(i, l)| l.parent.map(|p| (leg_of(i), [at(p), at(i)])))
            .collect();
        let soles = Side::BOTH
            .into_iter()
            .map(|foot| {
                let leg = model.leg(foot);
                let sole = base * poses.poses[leg.links[5]] * leg.sole;
                let r = &model.params.sole;
                let front = side(sole * Point3::new(r.front, 0.0, 0.0));
                let back = side(sole * Point3::new(-r.back, 0.0, 0.0));
                (Some(foot), [back, front])
            })
            .collect();
        let step = trace
            .steps
            .iter()
            .rev()
            .find(|s| s.start_s <= t)
            .map(|s| s.index);
        out.push(Figure {
            t,
            step,
            links,
            soles,
        });
    }
    Some(out)
}

/// The element of `v` (sorted by `key`) nearest to `t`.
fn nearest<T>(v: &[T], t: f64, key: impl Fn(&T) -> f64) -> Option<&T> {
    let i = v.partition_point(|e| key(e) < t);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| v.get(j))
        .min_by(|a, b| (key(a) - t).abs().total_cmp(&(key(b) - t).abs()))
}

/// Draws the figures side by side, one scale for all, on the ground line.
pub(crate) fn draw(
    area: &DrawingArea<SVGBackend, Shift>,
    figures: &[Figure],
) -> Result<(), PlotError> {
    let area = area
        .titled(
            "side view at a few instants (each figure faces right, along its torso's heading; \
             blue: left leg, orange: right leg)",
            ("sans-serif", LABEL_PX),
        )
        .map_err(draw_err)?;
    let top = figures
        .iter()
        .flat_map(|f| f.links.iter().flat_map(|s| s.1))
        .map(|p| p.1)
        .filter(|z| z.is_finite())
        .fold(0.5f64, f64::max)
        + 0.08;
    let (lo, hi) = (-0.05, top.min(super::MAX_SPAN));
    let parts = area.split_evenly((1, figures.len()));
    let (margin, x_area, y_first, cap) = (6u32, 28u32, 56u32, 24u32);
    let (_, h) = parts[0].dim_in_pixel();
    let plot_h = f64::from(h.saturating_sub(2 * margin + x_area + cap)).max(1.0);
    let scale = (hi - lo) / plot_h;
    for (k, (f, part)) in figures.iter().zip(&parts).enumerate() {
        let y_area = if k == 0 { y_first } else { 8 };
        let (w, _) = part.dim_in_pixel();
        let half = scale * f64::from(w.saturating_sub(2 * margin + y_area)) / 2.0;
        let caption = match f.step {
            Some(s) => format!("t = {:.1} s, step {s}", f.t),
            None => format!("t = {:.1} s", f.t),
        };
        let mut chart = ChartBuilder::on(part)
            .caption(caption, ("sans-serif", TICK_PX))
            .margin(margin)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(-half..half, lo..hi)
            .map_err(draw_err)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .x_labels(3)
            .x_label_formatter(&|v| format!("{v:.1}"))
            .y_label_formatter(&|v| format!("{v:.1}"))
            .label_style(("sans-serif", TICK_PX));
        if k == 0 {
            mesh.y_desc("height, m");
        } else {
            mesh.disable_y_axis();
        }
        mesh.draw().map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(-half, 0.0), (half, 0.0)],
                BLACK.mix(0.5),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(f.links.iter().map(|(leg, seg)| {
                let color = match leg {
                    Some(_) => foot_color(*leg),
                    None => RGBColor(60, 60, 60),
                };
                PathElement::new(seg.to_vec(), color.stroke_width(3))
            }))
            .map_err(draw_err)?;
        chart
            .draw_series(
                f.soles.iter().map(|(leg, seg)| {
                    PathElement::new(seg.to_vec(), foot_color(*leg).stroke_width(5))
                }),
            )
            .map_err(draw_err)?;
    }
    Ok(())
}
