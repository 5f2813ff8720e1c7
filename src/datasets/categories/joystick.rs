//! Joysticks, about 0.2 m tall: a rectangular base, a stick set towards its back, a knob and a
//! button on the front of the knob's top.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{hinge, local_offset, local_scale, radial};
use super::super::sdf::{capsule, round_cone, rounded_box, rounded_cylinder};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 10] = [
    ParameterRange { name: "stick_length", min: 0.8, max: 1.3, doc: "stick length factor" },
    ParameterRange { name: "stick_tilt", min: -0.2, max: 0.2, doc: "stick tilt about y (rad)" },
    ParameterRange { name: "knob_size", min: 0.85, max: 1.2, doc: "knob scale" },
    ParameterRange { name: "base_width", min: 0.85, max: 1.2, doc: "base width factor" },
    ParameterRange { name: "base_depth", min: 0.8, max: 1.1, doc: "base depth factor" },
    ParameterRange { name: "button_x", min: -0.004, max: 0.004, doc: "button offset along x (m)" },
    ParameterRange { name: "button_y", min: -0.004, max: 0.004, doc: "button offset along y (m)" },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const KNOB: Point3<f64> = p3(-0.015, 0.0, 0.155);
const BUTTON: Point3<f64> = p3(-0.011, 0.0, 0.182);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = rounded_box(p, &p3(0.0, 0.0, 0.02), &Vector3::new(0.06, 0.048, 0.02), 0.01);
    d[1] = capsule(p, &p3(-0.015, 0.0, 0.04), &p3(-0.015, 0.0, 0.13), 0.011);
    d[2] = round_cone(p, &p3(-0.015, 0.0, 0.135), &p3(-0.015, 0.0, 0.16), 0.018, 0.022);
    d[3] = rounded_cylinder(p, &BUTTON, 0.007, 0.004, 0.002);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [length, tilt, knob, width, depth, bx, by, ..] = *v else { unreachable!() };
    let p = local_offset(p, BUTTON, 0.01, Vector3::new(bx, by, 0.0));
    let p = local_scale(p, KNOB, 0.028, knob);
    let p = stretch_segment(p, 2, (0.06, 0.12), length, true);
    let p = hinge(p, p3(-0.015, 0.0, 0.045), unit(0.0, 1.0, 0.0), unit(0.0, 0.0, 1.0), tilt, 0.025);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (-0.01, 0.05),
        (width, width * depth, 0.0),
        0.1,
        0.02,
    );
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "joystick",
    parts: &["base", "stick", "knob", "button"],
    parameters: &PARAMETERS,
    template,
    blend: 0.005,
    bounds: Aabb { min: p3(-0.065, -0.053, -0.005), max: p3(0.065, 0.053, 0.195) },
    cell: 0.002,
    deform,
    size: (0.15, 0.25),
    symmetry: Symmetry::None,
};
