//! A summary of one mesh file: what `warpgrasp inspect` prints.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::datasets::InstanceInfo;
use crate::error::Result;
use crate::geometry::{
    MassModel, MassProperties, MeshRepairs, SampleSize, SamplingConfig, Topology,
};
use crate::io::{LoadOptions, MeshFormat, Units, load_mesh};

/// Everything `warpgrasp inspect` reports about a mesh, in metres.
#[derive(Debug, Clone, Serialize)]
pub struct MeshReport {
    /// The file.
    pub path: PathBuf,
    /// Its format.
    pub format: MeshFormat,
    /// The unit the file was read in.
    pub units: Units,
    /// Vertices after removing unused ones.
    pub vertices: usize,
    /// Triangles after dropping degenerate ones.
    pub triangles: usize,
    /// What loading changed.
    pub repairs: MeshRepairs,
    /// Edge topology.
    pub topology: Topology,
    /// Closed and consistently wound.
    pub watertight: bool,
    /// Area, volume, centre of mass, radius and bounds.
    pub mass: MassProperties,
    /// Names of the per-vertex attributes.
    pub attributes: Vec<String>,
    /// The part labels present (from the `part` vertex attribute), with names from the
    /// instance's JSON sidecar where there is one.
    pub parts: Vec<PartSummary>,
    /// Whether the mesh carries ground truth: `part` and canonical positions `cx`, `cy`, `cz`.
    pub ground_truth: bool,
    /// The sampling density asked for (surflets per m^2).
    pub surflet_density: f64,
    /// How many surflets that density gives on this mesh.
    pub surflets: usize,
}

/// One part label of a mesh.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PartSummary {
    /// The label, as stored in the `part` attribute.
    pub label: u32,
    /// The part's name, from the sidecar.
    pub name: Option<String>,
    /// Vertices with this label.
    pub vertices: usize,
}

/// The part labels of a mesh's `part` attribute, named from the sidecar `path.json` if present.
fn parts(mesh: &crate::geometry::Mesh, path: &Path) -> Vec<PartSummary> {
    let Some(labels) = mesh.attribute("part") else { return Vec::new() };
    let names =
        InstanceInfo::load(path.with_extension("json")).map(|info| info.parts).unwrap_or_default();
    let mut counts = std::collections::BTreeMap::new();
    for &label in labels {
        *counts.entry(label as u32).or_insert(0) += 1;
    }
    counts
        .into_iter()
        .map(|(label, vertices)| PartSummary {
            label,
            name: names.get(label as usize).cloned(),
            vertices,
        })
        .collect()
}

impl MeshReport {
    /// Loads `path` and summarises it, counting surflets at `surflet_density` (per m^2; the
    /// paper's is [`crate::geometry::PAPER_DENSITY`]).
    pub fn new(path: &Path, options: &LoadOptions, surflet_density: f64) -> Result<Self> {
        let sampling = SamplingConfig { size: SampleSize::Density(surflet_density), seed: 0 };
        let mesh = load_mesh(path, options)?;
        let mass = mesh.mass_properties();
        let topology = *mesh.topology();
        let surflets = sampling.count_for_area(mass.area)?;
        Ok(Self {
            path: path.to_path_buf(),
            format: MeshFormat::from_path(path)?,
            units: options.units,
            vertices: mesh.vertices().len(),
            triangles: mesh.triangles().len(),
            repairs: mesh.repairs(),
            watertight: topology.is_watertight(),
            topology,
            mass,
            attributes: mesh.attributes().keys().cloned().collect(),
            parts: parts(&mesh, path),
            ground_truth: ["part", "cx", "cy", "cz"].iter().all(|a| mesh.attribute(a).is_some()),
            surflet_density,
            surflets,
        })
    }
}

impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.mass;
        let t = &self.topology;
        // Values below the printed precision show as 0, not -0.000000.
        let xyz = |v: [f64; 3]| {
            let v = v.map(|c| if c.abs() < 5e-7 { 0.0 } else { c });
            format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
        };
        writeln!(f, "{} ({}, read in {})", self.path.display(), self.format, self.units)?;
        writeln!(f, "  vertices          {}", self.vertices)?;
        writeln!(f, "  triangles         {}", self.triangles)?;
        let r = &self.repairs;
        if r.degenerate_faces + r.unused_vertices + r.flipped_faces > 0 {
            writeln!(
                f,
                "  repairs           {} degenerate faces dropped, {} unused vertices removed, \
                 {} faces flipped outward",
                r.degenerate_faces, r.unused_vertices, r.flipped_faces
            )?;
        }
        writeln!(f, "  area              {:.6} m^2", m.area)?;
        writeln!(f, "  volume            {:.9} m^3", m.volume)?;
        writeln!(
            f,
            "  watertight        {} ({} components, {} boundary, {} non-manifold, {} misoriented edges)",
            if self.watertight { "yes" } else { "no" },
            t.components,
            t.boundary_edges,
            t.non_manifold_edges,
            t.misoriented_edges
        )?;
        writeln!(
            f,
            "  centre of mass    {} m ({})",
            xyz(m.centre_of_mass.into()),
            match m.model {
                MassModel::Solid => "solid",
                MassModel::Shell => "shell: the mesh is not closed",
            }
        )?;
        writeln!(
            f,
            "  bounding box      {} .. {} m",
            xyz(m.bounds.min.into()),
            xyz(m.bounds.max.into())
        )?;
        writeln!(f, "  size              {} m", xyz(m.bounds.size().into()))?;
        writeln!(f, "  max radius        {:.6} m from the centre of mass", m.max_radius)?;
        if !self.attributes.is_empty() {
            writeln!(f, "  vertex attributes {}", self.attributes.join(", "))?;
        }
        if !self.parts.is_empty() {
            let parts: Vec<String> = self
                .parts
                .iter()
                .map(|p| match &p.name {
                    Some(name) => format!("{} {name} ({} vertices)", p.label, p.vertices),
                    None => format!("{} ({} vertices)", p.label, p.vertices),
                })
                .collect();
            writeln!(f, "  parts             {}", parts.join(", "))?;
        }
        if self.ground_truth {
            writeln!(f, "  ground truth      part labels and canonical positions (cx, cy, cz)")?;
        }
        write!(f, "  surflets          {} at {:.0} per m^2", self.surflets, self.surflet_density)
    }
}
