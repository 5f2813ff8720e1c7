//! One warp asked for by its files (`warpgrasp warp`): the meshes aligned as an
//! [`AlignRequest`] with refinement, as `generate` aligns them, then the source contacts
//! warped onto the target, and reported as a [`WarpReport`] that prints the human summary
//! (`Display`) or the JSON one (`Serialize`).

use std::path::PathBuf;

use serde::Serialize;
use serde_json::json;

use super::config::WarpConfig;
use super::contact::load_source_contacts;
use super::search::{WarpResult, warp_contacts};
use crate::align::{AlignRequest, align};
use crate::error::Result;

/// A warp of a source object's contacts onto a target object, by their files.
#[derive(Debug, Clone, PartialEq)]
pub struct WarpRequest {
    /// The meshes, the run seed and the length unit (of the contact points too).
    pub align: AlignRequest,
    /// The source contacts' JSON file.
    pub contacts: PathBuf,
}

impl WarpRequest {
    /// Samples and aligns the meshes, reads the contacts and warps them.
    pub fn run(&self) -> Result<WarpReport> {
        let (source, target) = self.align.clouds()?;
        let mut contacts = load_source_contacts(&self.contacts)?;
        for c in &mut contacts {
            c.point.coords *= self.align.units.metres_per_unit();
        }
        let alignment = align(&source, &target, &self.align.config())?;
        let warp = warp_contacts(
            &source,
            &target,
            &alignment.transform,
            &contacts,
            &WarpConfig::default(),
        )?;
        Ok(WarpReport {
            source: self.align.source.clone(),
            target: self.align.target.clone(),
            overlap: alignment.overlap,
            warp,
        })
    }
}

/// What a warp found, and the summaries `warpgrasp warp` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct WarpReport {
    /// The source mesh, as given.
    pub source: PathBuf,
    /// The target mesh, as given.
    pub target: PathBuf,
    /// Omega of the alignment.
    pub overlap: f64,
    /// The warped contacts, their variants and the search's statistics.
    pub warp: WarpResult,
}

impl Serialize for WarpReport {
    /// The overlap and the warp.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        json!({ "overlap": self.overlap, "warp": self.warp }).serialize(serializer)
    }
}

impl std::fmt::Display for WarpReport {
    /// The meshes and the overlap, every contact's alternatives, the variants and the search's
    /// work.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let result = &self.warp;
        writeln!(
            f,
            "{} -> {} (overlap {:.3})",
            self.source.display(),
            self.target.display(),
            self.overlap
        )?;
        for c in &result.contacts {
            let link = c.link.as_deref().unwrap_or("-");
            writeln!(f, "  contact {} ({link}, weight {}):", c.source_index, c.weight)?;
            for (k, a) in c.alternatives.iter().enumerate() {
                writeln!(
                    f,
                    "    {k}: ({:.4}, {:.4}, {:.4}) m  D {:.3} = position {:.1} mm, angle {:.1} deg, shape {:.2} mm; alphas {:?}",
                    a.point.x,
                    a.point.y,
                    a.point.z,
                    a.distance,
                    a.position_distance * 1e3,
                    a.angle.to_degrees(),
                    a.shape_distance * 1e3,
                    a.alphas.iter().map(|x| (x * 1000.0).round() / 1000.0).collect::<Vec<_>>()
                )?;
            }
        }
        writeln!(
            f,
            "  variants: {} (best total D {:.3})",
            result.variants.len(),
            result.variants.first().map_or(0.0, |v| v.total_distance)
        )?;
        write!(
            f,
            "  {} candidates, {} assignments begun ({:.0} % skipped), {} solved to the end, {:.1} ms",
            result.stats.candidates,
            result.stats.assignments,
            100.0 * result.stats.skipped_fraction,
            result.stats.completed,
            result.stats.time_us as f64 / 1e3
        )
    }
}
