//! Shovel handles, about 0.45 m long: a shaft, a D-grip ring whose inside is tight for a hand,
//! and a crossbar grip across the top of the ring.

use super::super::category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
use super::super::deform::{local_scale, radial};
use super::super::sdf::{capsule, torus};
use super::{global, p3, stretch_segment, unit};
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

const PARAMETERS: [ParameterRange; 8] = [
    ParameterRange { name: "shaft_length", min: 0.8, max: 1.25, doc: "shaft length factor" },
    ParameterRange { name: "shaft_radius", min: 0.85, max: 1.15, doc: "shaft radius factor" },
    ParameterRange { name: "ring_size", min: 0.88, max: 1.12, doc: "D-grip ring scale" },
    ParameterRange { name: "crossbar_radius", min: 0.85, max: 1.15, doc: "crossbar radius factor" },
    ParameterRange {
        name: "crossbar_squareness",
        min: 0.0,
        max: 0.8,
        doc: "0 round to 1 rounded-square crossbar",
    },
    GLOBAL_PARAMETERS[0],
    GLOBAL_PARAMETERS[1],
    GLOBAL_PARAMETERS[2],
];

const RING: Point3<f64> = p3(0.0, 0.0, 0.375);
const CROSSBAR_Z: f64 = 0.423;

fn template(p: &Point3<f64>, d: &mut [f64]) {
    d[0] = capsule(p, &p3(0.0, 0.0, 0.0), &p3(0.0, 0.0, 0.33), 0.017);
    d[1] = torus(p, &RING, &Vector3::x(), &Vector3::z(), 0.048, 0.011);
    d[2] = capsule(p, &p3(-0.04, 0.0, CROSSBAR_Z), &p3(0.04, 0.0, CROSSBAR_Z), 0.015);
}

fn deform(v: &[f64], p: Point3<f64>) -> Point3<f64> {
    let [length, radius, ring, bar, square, ..] = *v else { unreachable!() };
    let p = radial(
        p,
        p3(0.0, 0.0, CROSSBAR_Z),
        unit(1.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        (-0.035, 0.035),
        (bar, bar, square),
        0.03,
        0.01,
    );
    let p = local_scale(p, RING, 0.065, ring);
    let p = radial(
        p,
        p3(0.0, 0.0, 0.0),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        (-0.02, 0.3),
        (radius, radius, 0.0),
        0.03,
        0.01,
    );
    let p = stretch_segment(p, 2, (0.03, 0.29), length, true);
    global(p, p3(0.0, 0.0, 0.0), v)
}

pub(super) const CATEGORY: Category = Category {
    name: "shovel_handle",
    parts: &["shaft", "d_grip", "crossbar"],
    parameters: &PARAMETERS,
    template,
    blend: 0.006,
    bounds: Aabb { min: p3(-0.065, -0.02, -0.02), max: p3(0.065, 0.02, 0.44) },
    cell: 0.0025,
    deform,
    size: (0.27, 0.55),
    symmetry: Symmetry::HalfTurn,
};
