//! Rotations as a browser interpolates them (VRML97 §6.32): unit quaternions, slerp along the
//! shorter arc, and the angle between two rotations. All in f64.

/// A unit quaternion (w, x, y, z).
pub type Quat = [f64; 4];

/// The unit axis of (x, y, z); an axis of zero length becomes (0, 0, 1) (spec §7.3).
pub(crate) fn unit_axis(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n > 0.0 && n.is_finite() {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// The quaternion of the VRML rotation (x, y, z, angle); the axis is normalized first and a
/// zero axis is taken as (0, 0, 1).
pub fn rotation_to_quaternion(r: [f64; 4]) -> Quat {
    let a = unit_axis([r[0], r[1], r[2]]);
    let (s, c) = (r[3] / 2.0).sin_cos();
    [c, s * a[0], s * a[1], s * a[2]]
}

fn dot(a: Quat, b: Quat) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

fn norm(a: Quat) -> f64 {
    dot(a, a).sqrt()
}

/// The quaternion dot product (its sign says which way the shorter arc goes).
pub(crate) fn quat_dot(a: Quat, b: Quat) -> f64 {
    dot(a, b)
}

/// Angle on the unit sphere between u and v, stable for small and large angles.
fn sphere_angle(u: Quat, v: Quat) -> f64 {
    let d = [u[0] - v[0], u[1] - v[1], u[2] - v[2], u[3] - v[3]];
    let s = [u[0] + v[0], u[1] + v[1], u[2] + v[2], u[3] + v[3]];
    2.0 * norm(d).atan2(norm(s))
}

/// The angle in radians (0..π) of the rotation that takes one rotation to the other.
pub fn quaternion_rotation_angle(a: Quat, b: Quat) -> f64 {
    let b = if dot(a, b) < 0.0 {
        [-b[0], -b[1], -b[2], -b[3]]
    } else {
        b
    };
    2.0 * sphere_angle(a, b)
}

/// Slerp from a to b at fraction t along the shorter arc (b is negated when a·b < 0).
pub fn slerp_shorter_arc(a: Quat, b: Quat, t: f64) -> Quat {
    let b = if dot(a, b) < 0.0 {
        [-b[0], -b[1], -b[2], -b[3]]
    } else {
        b
    };
    let theta = sphere_angle(a, b);
    let (wa, wb) = if theta < 1e-9 {
        (1.0 - t, t)
    } else {
        let s = theta.sin();
        (((1.0 - t) * theta).sin() / s, (t * theta).sin() / s)
    };
    let q = [
        wa * a[0] + wb * b[0],
        wa * a[1] + wb * b[1],
        wa * a[2] + wb * b[2],
        wa * a[3] + wb * b[3],
    ];
    let n = norm(q);
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// The angle in radians between two VRML rotations (x, y, z, angle), compared as rotations.
pub fn rotation_angle_between(a: [f64; 4], b: [f64; 4]) -> f64 {
    quaternion_rotation_angle(rotation_to_quaternion(a), rotation_to_quaternion(b))
}

/// The rotation a browser shows at fraction t between keys a and b, as a quaternion.
pub fn slerp_rotation(a: [f64; 4], b: [f64; 4], t: f64) -> Quat {
    slerp_shorter_arc(rotation_to_quaternion(a), rotation_to_quaternion(b), t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn equivalent_forms_are_the_same_rotation() {
        let a = [0.0, 0.0, 1.0, 0.5];
        assert!(rotation_angle_between(a, [0.0, 0.0, -1.0, -0.5]) < 1e-12);
        assert!(rotation_angle_between(a, [0.0, 0.0, 2.0, 0.5 + 2.0 * PI]) < 1e-12);
        assert!((rotation_angle_between(a, [0.0, 0.0, 1.0, 0.7]) - 0.2).abs() < 1e-12);
        assert!(rotation_angle_between([0.0, 0.0, 0.0, 0.3], [0.0, 0.0, 1.0, 0.3]) < 1e-12);
    }

    #[test]
    fn slerp_takes_the_shorter_arc() {
        // From 0 to 270° about z, the shorter way is −90°: the midpoint is −45°.
        let m = slerp_rotation([0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.5 * PI], 0.5);
        let expect = rotation_to_quaternion([0.0, 0.0, 1.0, -0.25 * PI]);
        assert!(quaternion_rotation_angle(m, expect) < 1e-12);
    }
}
