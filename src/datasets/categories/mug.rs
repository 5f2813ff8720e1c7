//! Mugs, about 0.1 m tall: an open cylindrical body with a cavity and a ring handle on one side.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{local_offset, local_scale, radial};
use super::super::sdf::{rounded_cylinder, subtract, torus};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 8] = [
    ParameterRange { name: "height", min: 0.8, max: 1.25, doc: "body height factor" },
    ParameterRange { name: "radius", min: 0.85, max: 1.15, doc: "body radius factor" },
    ParameterRange {
        name: "squareness",
        min: 0.0,
        max: 0.4,
        doc: "0 round to 1 rounded-square body",
    },
    ParameterRange { name: "handle_size", min: 0.85, max: 1.2, doc: "handle scale" },
    ParameterRange {
        name: "handle_height",
        min: -0.008,
        max: 0.008,
        doc: "handle offset along z (m)",
    },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const HANDLE: Point3<f64> = p3(0.062, 0.0, 0.05);

fn template(p: &Point3<f64>, d: &mut [f64]) {
    let outer = rounded_cylinder(p, &p3(0.0, 0.0, 0.05), 0.04, 0.05, 0.004);
    let cavity = rounded_cylinder(p, &p3(0.0, 0.0, 0.062), 0.034, 0.055, 0.004);
    d[0] = subtract(outer, cavity);
    // The ring, with the part inside the body's outer surface cut away.
    d[1] = subtract(
        torus(p, &p3(0.045, 0.0, 0.05), &Vector3::x(), &Vector3::z(), 0.028, 0.0075),
        outer,
    );
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [height, radius, square, handle, handle_z, ..] = *v else { unreachable!() };
    let p = local_offset(p, HANDLE, 0.02, Vector3::new(0.0, 0.0, handle_z));
    let p = local_scale(p, HANDLE, 0.02, handle);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (-0.01, 0.11),
        (radius, radius, square),
        0.042,
        0.01,
    );
    let p = stretch_segment(p, 2, (0.015, 0.085), height, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "mug",
    parts: &["body", "handle"],
    parameters: &PARAMETERS,
    template,
    blend: 0.004,
    bounds: Aabb { min: p3(-0.045, -0.045, -0.005), max: p3(0.085, 0.045, 0.105) },
    cell: 0.0019,
    deform,
    size: (0.1, 0.16),
    symmetry: Symmetry::None,
};
