//! Hammers, about 0.3 m long: a handle and a head across its top.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{local_scale, radial};
use super::super::sdf::{capsule, rounded_box};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 8] = [
    ParameterRange { name: "handle_length", min: 0.8, max: 1.25, doc: "handle length factor" },
    ParameterRange { name: "handle_width", min: 0.8, max: 1.2, doc: "handle size along x" },
    ParameterRange { name: "handle_thickness", min: 0.8, max: 1.1, doc: "handle size along y" },
    ParameterRange {
        name: "handle_squareness",
        min: 0.0,
        max: 1.0,
        doc: "0 round to 1 rounded-rectangle handle",
    },
    ParameterRange { name: "head_size", min: 0.85, max: 1.2, doc: "head scale" },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const HEAD: Point3<f64> = p3(0.01, 0.0, 0.285);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = capsule(p, &p3(0.0, 0.0, 0.0), &p3(0.0, 0.0, 0.27), 0.014);
    d[1] = rounded_box(p, &HEAD, &Vector3::new(0.055, 0.014, 0.016), 0.004);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [length, width, thick, square, head, ..] = *v else { unreachable!() };
    let p = local_scale(p, HEAD, 0.035, head);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (-0.01, 0.255),
        (width, thick, square),
        0.025,
        0.01,
    );
    let p = stretch_segment(p, 2, (0.02, 0.25), length, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "hammer",
    parts: &["handle", "head"],
    parameters: &PARAMETERS,
    template,
    blend: 0.004,
    bounds: Aabb { min: p3(-0.05, -0.02, -0.02), max: p3(0.07, 0.02, 0.305) },
    cell: 0.002,
    deform,
    size: (0.19, 0.41),
    symmetry: Symmetry::HalfTurn,
};
