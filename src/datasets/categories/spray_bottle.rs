//! Spray bottles, about 0.25 m tall: a body, a shoulder and neck, a nozzle head and a trigger in
//! front below the head.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{local_scale, radial};
use super::super::sdf::{capsule, round_cone, rounded_box, rounded_cylinder};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 9] = [
    ParameterRange { name: "body_height", min: 0.85, max: 1.2, doc: "body height factor" },
    ParameterRange { name: "body_radius", min: 0.8, max: 1.15, doc: "body width factor" },
    ParameterRange {
        name: "body_depth",
        min: 0.7,
        max: 1.0,
        doc: "body depth factor (ellipticity)",
    },
    ParameterRange {
        name: "body_squareness",
        min: 0.0,
        max: 0.8,
        doc: "0 round to 1 rounded-square body",
    },
    ParameterRange { name: "head_size", min: 0.85, max: 1.2, doc: "nozzle head scale" },
    ParameterRange { name: "trigger_size", min: 0.8, max: 1.25, doc: "trigger scale" },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const TRIGGER: Point3<f64> = p3(0.04, 0.0, 0.172);
const HEAD: Point3<f64> = p3(0.01, 0.0, 0.215);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = rounded_cylinder(p, &p3(0.0, 0.0, 0.08), 0.045, 0.08, 0.012);
    d[1] = round_cone(p, &p3(0.0, 0.0, 0.16), &p3(0.0, 0.0, 0.195), 0.038, 0.016);
    d[2] = rounded_box(p, &HEAD, &Vector3::new(0.036, 0.018, 0.02), 0.006);
    d[3] = capsule(p, &p3(0.036, 0.0, 0.196), &p3(0.046, 0.0, 0.15), 0.007);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [height, radius, depth, square, head, trigger, ..] = *v else { unreachable!() };
    let p = local_scale(p, TRIGGER, 0.025, trigger);
    let p = local_scale(p, HEAD, 0.03, head);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (0.0, 0.15),
        (radius, radius * depth, square),
        0.05,
        0.015,
    );
    let p = stretch_segment(p, 2, (0.03, 0.14), height, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "spray_bottle",
    parts: &["body", "shoulder", "head", "trigger"],
    parameters: &PARAMETERS,
    template,
    blend: 0.006,
    bounds: Aabb { min: p3(-0.05, -0.05, -0.005), max: p3(0.06, 0.05, 0.24) },
    cell: 0.0026,
    deform,
    size: (0.18, 0.29),
    symmetry: Symmetry::None,
};
