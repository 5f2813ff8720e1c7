//! What a category is: named parts, a template shape as one signed distance per part, parameter
//! ranges, and the deformation that turns the template into an instance.

use nalgebra::{Point3, Rotation3, Vector3};
use serde::Serialize;

use crate::geometry::Aabb;

/// One shape parameter of a category and its sampled range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParameterRange {
    /// The parameter's name, as written in the sidecar.
    pub name: &'static str,
    /// Smallest sampled value.
    pub min: f64,
    /// Largest sampled value.
    pub max: f64,
    /// What it changes, with its unit.
    pub doc: &'static str,
}

/// A procedural object category.
///
/// The template is the category at its canonical parameters in its canonical pose (z up, metres):
/// `template` writes the signed distance of every part at a point, and the shape is their smooth
/// union. An instance is `deform(parameters, template point)` followed by a rigid pose, so every
/// instance vertex knows its canonical position (its template position) and its part.
#[derive(Debug, Clone, Copy)]
pub struct Category {
    /// The category's name, e.g. `drill`.
    pub name: &'static str,
    /// Part names; a vertex's part is an index into this list.
    pub parts: &'static [&'static str],
    /// The shape parameters, in the order `deform` takes them.
    pub parameters: &'static [ParameterRange],
    /// Writes each part's signed distance (m) at a template point into the slice.
    pub template: fn(&Point3<f64>, &mut [f64]),
    /// Radius of the smooth union between parts (m).
    pub blend: f64,
    /// A box around the template (m).
    pub bounds: Aabb,
    /// Grid cell of the template mesh (m).
    pub cell: f64,
    /// Maps a template point to the instance's (pre-pose) point for the given parameter values.
    pub deform: fn(&[f64], Point3<f64>) -> Point3<f64>,
    /// The documented range of an instance's largest extent (m).
    pub size: (f64, f64),
    /// The template's rotational symmetry about its canonical z axis: grasps that differ by
    /// such a turn are the same grasp, and an alignment cannot tell them apart.
    pub symmetry: Symmetry,
}

/// Rotations about the canonical z axis (through the origin) that map a template onto itself,
/// as far as its shape goes (parts included).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Symmetry {
    /// None.
    None,
    /// A half turn (e.g. a shovel handle's D-grip, a hammer's head).
    HalfTurn,
    /// Any turn: a body of revolution (e.g. a bottle).
    Revolution,
}

impl Symmetry {
    /// Steps of the turns tried for a body of revolution (5 degrees).
    const REVOLUTION_STEPS: usize = 72;

    /// The rotations of the group, the identity first (a body of revolution in 5 degree steps).
    pub fn rotations(self) -> Vec<Rotation3<f64>> {
        let turns = match self {
            Symmetry::None => 1,
            Symmetry::HalfTurn => 2,
            Symmetry::Revolution => Self::REVOLUTION_STEPS,
        };
        (0..turns)
            .map(|k| {
                Rotation3::from_axis_angle(
                    &Vector3::z_axis(),
                    std::f64::consts::TAU * k as f64 / turns as f64,
                )
            })
            .collect()
    }
}

impl Category {
    /// The index of a part by name.
    pub fn part(&self, name: &str) -> Option<usize> {
        self.parts.iter().position(|&p| p == name)
    }
}

/// The global bend, taper and twist parameters every category shares, appended to its own.
pub const GLOBAL_PARAMETERS: [ParameterRange; 3] = [
    ParameterRange { name: "bend", min: -1.0, max: 1.0, doc: "curvature of the main axis (1/m)" },
    ParameterRange {
        name: "taper",
        min: -0.8,
        max: 0.8,
        doc: "cross-section change per metre along the main axis",
    },
    ParameterRange { name: "twist", min: -1.5, max: 1.5, doc: "twist about the main axis (rad/m)" },
];
