//! MJCF's frames: `pos` and one orientation among `quat` (w x y z), `axisangle`, `euler`
//! (with `<compiler eulerseq>`), `xyaxes`, `zaxis`, with `<compiler angle>` in degrees (the
//! default) or radians, as MuJoCo's compiler reads them.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

/// What `<compiler>` says about angles.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Angles {
    /// Angles in degrees (MuJoCo's default) or radians.
    pub degrees: bool,
    /// The Euler sequence: three of `xyzXYZ`, lower case about the moving axes.
    pub eulerseq: String,
}

impl Default for Angles {
    fn default() -> Self {
        Angles {
            degrees: true,
            eulerseq: "xyz".to_owned(),
        }
    }
}

impl Angles {
    /// An angle of the file in radians.
    pub(crate) fn rad(&self, a: f64) -> f64 {
        if self.degrees { a.to_radians() } else { a }
    }
}

/// Reads `n` numbers from `text`.
pub(crate) fn numbers(text: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let v: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
    match v {
        Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite() && x.abs() < 1e9) => Ok(v),
        Ok(v) if v.len() == n => Err(format!("{what}={text:?}: a number is not finite or huge")),
        Ok(v) => Err(format!(
            "{what}={text:?}: {} numbers, expected {n}",
            v.len()
        )),
        Err(_) => Err(format!("{what}={text:?}: not numbers")),
    }
}

fn v3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// The orientation the attributes give (`get` reads an attribute), identity when none.
pub(crate) fn orientation(
    get: &dyn Fn(&str) -> Option<String>,
    angles: &Angles,
) -> Result<UnitQuaternion<f64>, String> {
    let given: Vec<&str> = ["quat", "axisangle", "euler", "xyaxes", "zaxis"]
        .into_iter()
        .filter(|k| get(k).is_some())
        .collect();
    if given.len() > 1 {
        return Err(format!(
            "more than one orientation given: {}",
            given.join(", ")
        ));
    }
    let Some(&kind) = given.first() else {
        return Ok(UnitQuaternion::identity());
    };
    let text = get(kind).unwrap_or_default();
    match kind {
        "quat" => {
            let q = numbers(&text, 4, "quat")?;
            let quat = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
            if quat.norm() < 1e-12 {
                return Err("quat is zero".to_owned());
            }
            Ok(UnitQuaternion::from_quaternion(quat))
        }
        "axisangle" => {
            let a = numbers(&text, 4, "axisangle")?;
            let axis = Unit::try_new(v3(&a), 1e-12).ok_or("axisangle: zero axis")?;
            Ok(UnitQuaternion::from_axis_angle(&axis, angles.rad(a[3])))
        }
        "euler" => euler(&numbers(&text, 3, "euler")?, angles),
        "xyaxes" => {
            let a = numbers(&text, 6, "xyaxes")?;
            let x = Unit::try_new(v3(&a[..3]), 1e-12).ok_or("xyaxes: zero x axis")?;
            let y0 = v3(&a[3..]);
            let y = Unit::try_new(y0 - x.into_inner() * x.dot(&y0), 1e-12)
                .ok_or("xyaxes: y parallel to x")?;
            let z = x.cross(&y);
            let m = Matrix3::from_columns(&[x.into_inner(), y.into_inner(), z]);
            Ok(UnitQuaternion::from_rotation_matrix(
                &Rotation3::from_matrix_unchecked(m),
            ))
        }
        _ => {
            let z = numbers(&text, 3, "zaxis")?;
            let z = Unit::try_new(v3(&z), 1e-12).ok_or("zaxis: zero axis")?;
            Ok(
                UnitQuaternion::rotation_between_axis(&Vector3::z_axis(), &z).unwrap_or_else(
                    || UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
                ),
            )
        }
    }
}

/// Euler angles in the compiler's sequence: lower case about the moving frame's axes
/// (intrinsic), upper case about the fixed ones.
fn euler(a: &[f64], angles: &Angles) -> Result<UnitQuaternion<f64>, String> {
    let seq: Vec<char> = angles.eulerseq.chars().collect();
    if seq.len() != 3 {
        return Err(format!("eulerseq {:?} is not three axes", angles.eulerseq));
    }
    let mut q = UnitQuaternion::identity();
    for (c, &angle) in seq.iter().zip(a) {
        let axis = match c.to_ascii_lowercase() {
            'x' => Vector3::x_axis(),
            'y' => Vector3::y_axis(),
            'z' => Vector3::z_axis(),
            _ => return Err(format!("eulerseq {:?}: {c:?} is no axis", angles.eulerseq)),
        };
        let r = UnitQuaternion::from_axis_angle(&axis, angles.rad(angle));
        q = if c.is_ascii_lowercase() { q * r } else { r * q };
    }
    Ok(q)
}

/// The frame of `pos` and the orientation.
pub(crate) fn frame(
    get: &dyn Fn(&str) -> Option<String>,
    angles: &Angles,
) -> Result<Isometry3<f64>, String> {
    let pos = match get("pos") {
        Some(p) => v3(&numbers(&p, 3, "pos")?),
        None => Vector3::zeros(),
    };
    Ok(Isometry3::from_parts(
        Translation3::from(pos),
        orientation(get, angles)?,
    ))
}

#[cfg(test)]
mod tests {
    use super::{Angles, frame};
    use std::collections::HashMap;

    fn get<'a>(m: &'a HashMap<&str, &str>) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| m.get(k).map(|v| (*v).to_owned())
    }

    #[test]
    fn orientations_agree() {
        let deg = Angles::default();
        let a = frame(&get(&HashMap::from([("euler", "0 0 90")])), &deg).unwrap();
        let b = frame(&get(&HashMap::from([("axisangle", "0 0 1 90")])), &deg).unwrap();
        let c = frame(&get(&HashMap::from([("xyaxes", "0 1 0 -1 0 0")])), &deg).unwrap();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let q = format!("{h} 0 0 {h}");
        let d = frame(&get(&HashMap::from([("quat", q.as_str())])), &deg).unwrap();
        for f in [&b, &c, &d] {
            assert!(a.rotation.angle_to(&f.rotation) < 1e-12);
        }
        let z = frame(&get(&HashMap::from([("zaxis", "1 0 0")])), &deg).unwrap();
        assert!((z.rotation * nalgebra::Vector3::z() - nalgebra::Vector3::x()).norm() < 1e-12);
        assert!(
            frame(
                &get(&HashMap::from([("quat", "1 0 0 0"), ("euler", "0 0 0")])),
                &deg
            )
            .is_err()
        );
    }
}
