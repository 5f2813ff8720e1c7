//! Bottles, about 0.25 m tall: a body, a neck and a cap.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{local_scale, radial};
use super::super::sdf::{round_cone, rounded_cylinder};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::Point3;

const PARAMETERS: [ParameterRange; 9] = [
    ParameterRange { name: "body_height", min: 0.8, max: 1.25, doc: "body height factor" },
    ParameterRange { name: "body_radius", min: 0.85, max: 1.2, doc: "body radius factor" },
    ParameterRange {
        name: "body_squareness",
        min: 0.0,
        max: 0.9,
        doc: "0 round to 1 rounded-square body",
    },
    ParameterRange { name: "neck_length", min: 0.8, max: 1.4, doc: "neck length factor" },
    ParameterRange { name: "neck_radius", min: 0.85, max: 1.15, doc: "neck radius factor" },
    ParameterRange { name: "cap_size", min: 0.85, max: 1.2, doc: "cap scale" },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const CAP: Point3<f64> = p3(0.0, 0.0, 0.232);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = rounded_cylinder(p, &p3(0.0, 0.0, 0.085), 0.035, 0.085, 0.01);
    d[1] = round_cone(p, &p3(0.0, 0.0, 0.17), &p3(0.0, 0.0, 0.218), 0.03, 0.013);
    d[2] = rounded_cylinder(p, &CAP, 0.015, 0.012, 0.002);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [height, radius, square, neck, neck_radius, cap, ..] = *v else { unreachable!() };
    let p = local_scale(p, CAP, 0.018, cap);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (0.19, 0.216),
        (neck_radius, neck_radius, 0.0),
        0.03,
        0.008,
    );
    let p = stretch_segment(p, 2, (0.185, 0.21), neck, true);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (0.0, 0.16),
        (radius, radius, square),
        0.05,
        0.015,
    );
    let p = stretch_segment(p, 2, (0.03, 0.15), height, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "bottle",
    parts: &["body", "neck", "cap"],
    parameters: &PARAMETERS,
    template,
    blend: 0.005,
    bounds: Aabb { min: p3(-0.04, -0.04, -0.005), max: p3(0.04, 0.04, 0.25) },
    cell: 0.0025,
    deform,
    size: (0.16, 0.3),
    symmetry: Symmetry::Revolution,
};
