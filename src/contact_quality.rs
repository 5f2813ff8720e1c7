//! The quality of one contact set on one object, read from files: what `warpgrasp quality`
//! prints. It sits above `io` and `quality` (`io` reads contacts as `quality::Contact`s, so a
//! request that loads files cannot live in `quality/` without an import circle), as `inspect`
//! does for a mesh.

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

use crate::error::Result;
use crate::io::{LoadOptions, Units, load_contacts, load_mesh};
use crate::quality::{GraspQuality, QualityConfig, QualityEvaluator, QualityMeasures, WrenchFrame};

/// One quality evaluation as `warpgrasp quality` asks for it.
#[derive(Debug, Clone, PartialEq)]
pub struct QualityRequest {
    /// The object's mesh: gives the centre of mass and the torque scale.
    pub object: PathBuf,
    /// The contacts (JSON: `[{"point": [x, y, z], "normal": [x, y, z]}, ...]`, object frame,
    /// outward normals), in `units`.
    pub contacts: PathBuf,
    /// Coulomb friction mu and the friction cones' edges; the measures computed.
    pub config: QualityConfig,
    /// The length unit of the mesh and the contact points.
    pub units: Units,
}

/// What `warpgrasp quality` reports (its JSON, field for field as the binary printed it).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QualityReport {
    /// The contacts file.
    pub contacts_file: PathBuf,
    /// The friction cones' edges.
    pub cone_edges: usize,
    /// Coulomb friction mu.
    pub friction: f64,
    /// The object's mesh.
    pub object: PathBuf,
    /// Force closure, epsilon, volume and status.
    pub quality: GraspQuality,
}

impl QualityRequest {
    /// Loads the object and the contacts (scaling the points to metres) and evaluates them.
    /// Errors: a bad configuration, a mesh or contacts file that does not load.
    pub fn run(&self) -> Result<QualityReport> {
        self.config.validate()?;
        let mesh =
            load_mesh(&self.object, &LoadOptions { units: self.units, ..Default::default() })?;
        let scale = self.units.metres_per_unit();
        let mut contacts = load_contacts(&self.contacts)?;
        for c in &mut contacts {
            c.point.coords *= scale;
        }
        let frame = WrenchFrame::of(&mesh.mass_properties());
        let quality = QualityEvaluator::new(frame, self.config).evaluate(&contacts);
        Ok(QualityReport {
            contacts_file: self.contacts.clone(),
            cone_edges: self.config.cone_edges,
            friction: self.config.friction,
            object: self.object.clone(),
            quality,
        })
    }

    /// The measures for `epsilon_only`: epsilon alone (the fast subset search), else epsilon
    /// and the hull volume.
    pub fn measures(epsilon_only: bool) -> QualityMeasures {
        if epsilon_only { QualityMeasures::Epsilon } else { QualityMeasures::EpsilonAndVolume }
    }
}

impl fmt::Display for QualityReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let q = &self.quality;
        let value = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        writeln!(f, "{} on {}", self.contacts_file.display(), self.object.display())?;
        writeln!(f, "  contacts       {}", q.contacts)?;
        writeln!(f, "  friction       mu = {}, {} cone edges", self.friction, self.cone_edges)?;
        writeln!(
            f,
            "  force closure  {} (LP margin {:.3e})",
            if q.fc { "yes" } else { "no" },
            q.fc_margin
        )?;
        let status = serde_json::to_value(q.status).ok();
        writeln!(
            f,
            "  status         {}",
            status.as_ref().and_then(|s| s.as_str()).unwrap_or("?")
        )?;
        writeln!(f, "  epsilon        {}", value(q.epsilon))?;
        write!(f, "  volume         {}", value(q.volume))?;
        if let Some(message) = &q.message {
            write!(f, "\n  message        {message}")?;
        }
        Ok(())
    }
}
