//! rapier3d's poses and vectors (f32, glam) to and from nalgebra's (f64), the types of the rest
//! of gaitmix.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

pub(crate) fn v3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

pub(crate) fn quat(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.coords;
    Rotation::from_xyzw(c.x as f32, c.y as f32, c.z as f32, c.w as f32).normalize()
}

pub(crate) fn pose(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(v3(&iso.translation.vector), quat(&iso.rotation))
}

pub(crate) fn iso(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::new_normalize(Quaternion::new(
            r.w as f64, r.x as f64, r.y as f64, r.z as f64,
        )),
    )
}
