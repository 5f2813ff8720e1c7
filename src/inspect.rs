//! A summary of one mesh file: what `warpgrasp inspect` prints.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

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
    /// The sampling density asked for (surflets per m^2).
    pub surflet_density: f64,
    /// How many surflets that density gives on this mesh.
    pub surflets: usize,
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
        write!(f, "  surflets          {} at {:.0} per m^2", self.surflets, self.surflet_density)
    }
}
