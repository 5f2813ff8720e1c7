//! Power drills, about 0.25 m tall: a motor housing, a pistol grip, a trigger in front of the
//! grip under the housing, a battery pack under the grip and a chuck at the front.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{hinge, local_offset, local_scale, radial};
use super::super::sdf::{capsule, round_cone, rounded_box};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 13] = [
    ParameterRange { name: "body_length", min: 0.85, max: 1.2, doc: "motor housing length factor" },
    ParameterRange { name: "grip_length", min: 0.85, max: 1.2, doc: "grip length factor" },
    ParameterRange { name: "grip_angle", min: -0.15, max: 0.15, doc: "grip rake about y (rad)" },
    ParameterRange { name: "grip_width", min: 0.85, max: 1.15, doc: "grip size front to back" },
    ParameterRange { name: "grip_thickness", min: 0.8, max: 1.1, doc: "grip size side to side" },
    ParameterRange {
        name: "grip_squareness",
        min: 0.0,
        max: 1.0,
        doc: "0 round to 1 rounded-rectangle grip",
    },
    ParameterRange { name: "trigger_size", min: 0.8, max: 1.3, doc: "trigger scale" },
    ParameterRange {
        name: "trigger_height",
        min: -0.006,
        max: 0.006,
        doc: "trigger offset along z (m)",
    },
    ParameterRange { name: "battery_size", min: 0.9, max: 1.15, doc: "battery pack scale" },
    ParameterRange { name: "chuck_length", min: 0.8, max: 1.3, doc: "chuck length factor" },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const TRIGGER: Point3<f64> = p3(0.001, 0.0, 0.152);
const BATTERY: Point3<f64> = p3(-0.03, 0.0, 0.045);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = capsule(p, &p3(-0.06, 0.0, 0.2), &p3(0.08, 0.0, 0.2), 0.032);
    d[1] = capsule(p, &p3(-0.02, 0.0, 0.18), &p3(-0.035, 0.0, 0.07), 0.018);
    d[2] = capsule(p, &p3(0.0, 0.0, 0.165), &p3(0.002, 0.0, 0.14), 0.007);
    d[3] = rounded_box(p, &BATTERY, &Vector3::new(0.05, 0.035, 0.025), 0.008);
    d[4] = round_cone(p, &p3(0.1, 0.0, 0.2), &p3(0.15, 0.0, 0.2), 0.02, 0.012);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [body, grip, angle, width, thick, square, trigger, trigger_z, battery, chuck, ..] = *v
    else {
        unreachable!()
    };
    let p = local_scale(p, BATTERY, 0.045, battery);
    let p = local_offset(p, TRIGGER, 0.014, Vector3::new(0.0, 0.0, trigger_z));
    let p = local_scale(p, TRIGGER, 0.014, trigger);
    let p = radial(
        p,
        p3(-0.035, 0.0, 0.07),
        unit(0.015, 0.0, 0.11),
        unit(1.0, 0.0, 0.0),
        (0.015, 0.085),
        (width, thick, square),
        0.03,
        0.01,
    );
    let p = stretch_segment(p, 2, (0.15, 0.09), grip, false);
    let p = hinge(p, p3(-0.02, 0.0, 0.17), unit(0.0, 1.0, 0.0), unit(0.0, 0.0, -1.0), angle, 0.03);
    let p = stretch_segment(p, 0, (0.095, 0.13), chuck, true);
    let p = stretch_segment(p, 0, (-0.01, 0.07), body, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "drill",
    parts: &["body", "grip", "trigger", "battery", "chuck"],
    parameters: &PARAMETERS,
    template,
    blend: 0.005,
    bounds: Aabb { min: p3(-0.1, -0.04, 0.01), max: p3(0.17, 0.04, 0.24) },
    cell: 0.0024,
    deform,
    size: (0.2, 0.36),
    symmetry: Symmetry::None,
};
