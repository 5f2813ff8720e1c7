//! The procedural categories, one per file, and the helpers they share.

mod bottle;
mod drill;
mod hammer;
mod joystick;
mod mug;
mod shovel_handle;
mod spray_bottle;

use nalgebra::{Point3, Unit, Vector3};

use super::category::Category;
use super::deform;

/// Every category, in a fixed order.
pub const CATEGORIES: [Category; 7] = [
    spray_bottle::CATEGORY,
    joystick::CATEGORY,
    shovel_handle::CATEGORY,
    drill::CATEGORY,
    mug::CATEGORY,
    bottle::CATEGORY,
    hammer::CATEGORY,
];

const fn p3(x: f64, y: f64, z: f64) -> Point3<f64> {
    Point3::new(x, y, z)
}

fn unit(x: f64, y: f64, z: f64) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(x, y, z))
}

/// Stretches coordinate `axis` between `from` and `to` by `factor` (towards `+` when
/// `positive`); points beyond `to` move rigidly with the stretched segment.
fn stretch_segment(
    p: Point3<f64>,
    axis: usize,
    (from, to): (f64, f64),
    factor: f64,
    positive: bool,
) -> Point3<f64> {
    let width = 0.25 * (to - from).abs();
    let p = deform::stretch(p, axis, from, factor, positive, width);
    let sign = if positive { 1.0 } else { -1.0 };
    let moved_to = from + sign * factor * (to - from).abs();
    deform::stretch(p, axis, moved_to, 1.0 / factor, positive, width * factor)
}

/// The shared global bend, taper and twist along z, about `centre` (the last three parameters).
fn global(p: Point3<f64>, centre: Point3<f64>, parameters: &[f64]) -> Point3<f64> {
    let [.., bend, taper, twist] = *parameters else { unreachable!("3 global parameters") };
    deform::bend_taper_twist(p, centre, (2, 0), (bend, taper, twist))
}
