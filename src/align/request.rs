//! One alignment asked for by its files (`warpgrasp align`): both meshes loaded and sampled
//! under the run seed's [`AlignSeeds`], as `generate` samples them, aligned, and reported as an
//! [`AlignReport`] that prints the human summary (`Display`) or the JSON one (`Serialize`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use serde_json::json;

use super::config::AlignConfig;
use super::estimate::{Alignment, align};
use super::seeds::AlignSeeds;
use crate::error::Result;
use crate::geometry::{SamplingConfig, SurfletCloud, sample_surface};
use crate::io::{LoadOptions, Units, load_mesh};

/// An alignment of one mesh onto another, by their files.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignRequest {
    /// The source mesh.
    pub source: PathBuf,
    /// The target mesh.
    pub target: PathBuf,
    /// The run seed ([`AlignSeeds`]).
    pub seed: u64,
    /// The meshes' length unit.
    pub units: Units,
    /// Whether the best modes are refined by point-to-plane ICP (off: the paper's method).
    pub refine: bool,
}

impl AlignRequest {
    /// The source's and the target's surflets, sampled with the run seed's seeds.
    pub fn clouds(&self) -> Result<(SurfletCloud, SurfletCloud)> {
        let seeds = AlignSeeds::new(self.seed);
        let options = LoadOptions { units: self.units, ..Default::default() };
        let cloud = |path: &Path, seed: u64| -> Result<SurfletCloud> {
            let mesh = load_mesh(path, &options)?;
            let samples = sample_surface(&mesh, &SamplingConfig { seed, ..Default::default() })?;
            Ok(SurfletCloud::new(samples.surflets))
        };
        Ok((cloud(&self.source, seeds.source)?, cloud(&self.target, seeds.target)?))
    }

    /// The alignment's settings: the run seed's, without refinement where it is off.
    pub fn config(&self) -> AlignConfig {
        let mut config = AlignSeeds::new(self.seed).config();
        if !self.refine {
            config.refine_iterations = 0;
        }
        config
    }

    /// Samples both meshes and aligns them.
    pub fn run(&self) -> Result<AlignReport> {
        let start = Instant::now();
        let (source, target) = self.clouds()?;
        let config = self.config();
        let alignment = align(&source, &target, &config)?;
        Ok(AlignReport {
            source: self.source.clone(),
            target: self.target.clone(),
            source_surflets: source.len(),
            target_surflets: target.len(),
            overlap_points: config.overlap_points.min(source.len()),
            alignment,
            seconds: start.elapsed().as_secs_f64(),
        })
    }
}

/// What an alignment found, and the summaries `warpgrasp align` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignReport {
    /// The source mesh, as given.
    pub source: PathBuf,
    /// The target mesh, as given.
    pub target: PathBuf,
    /// The source's surflets.
    pub source_surflets: usize,
    /// The target's surflets.
    pub target_surflets: usize,
    /// The source surflets the overlap is computed over.
    pub overlap_points: usize,
    /// The alignment.
    pub alignment: Alignment,
    /// Wall time (s), loading and sampling included.
    pub seconds: f64,
}

impl Serialize for AlignReport {
    /// The meshes, the transform (a 4 x 4 matrix, its rotation and translation), the overlap,
    /// the surflet counts, the statistics, the ten best modes and the time.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let t = self.alignment.transform;
        let (q, v) = (t.rotation.into_inner(), t.translation.vector);
        let matrix: Vec<Vec<f64>> =
            (0..4).map(|r| (0..4).map(|c| t.to_homogeneous()[(r, c)]).collect()).collect();
        json!({
            "source": self.source, "target": self.target,
            "matrix": matrix, "rotation_wxyz": [q.w, q.i, q.j, q.k], "translation": [v.x, v.y, v.z],
            "overlap": self.alignment.overlap,
            "source_surflets": self.source_surflets, "target_surflets": self.target_surflets,
            "stats": self.alignment.stats,
            "modes": self.alignment.modes.iter().take(10).collect::<Vec<_>>(),
            "seconds": self.seconds,
        })
        .serialize(serializer)
    }
}

impl std::fmt::Display for AlignReport {
    /// The meshes, the transform as a matrix, rotation and translation, the overlap, the pose
    /// samples, the modes and the times.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let t = self.alignment.transform;
        let (q, v) = (t.rotation.into_inner(), t.translation.vector);
        writeln!(f, "{} -> {}", self.source.display(), self.target.display())?;
        let m = t.to_homogeneous();
        for r in 0..4 {
            let row: Vec<String> = (0..4).map(|c| format!("{:10.6}", m[(r, c)])).collect();
            writeln!(f, "  {}", row.join(" "))?;
        }
        writeln!(f, "  rotation       wxyz ({:.6}, {:.6}, {:.6}, {:.6})", q.w, q.i, q.j, q.k)?;
        writeln!(f, "  translation    ({:.6}, {:.6}, {:.6}) m", v.x, v.y, v.z)?;
        writeln!(
            f,
            "  overlap        {:.4} (eq. 1 over {} source surflets, normalised)",
            self.alignment.overlap, self.overlap_points
        )?;
        let s = &self.alignment.stats;
        writeln!(
            f,
            "  pose samples   {} from {} source and {} target pairs",
            s.pose_samples, s.source_pairs, s.target_pairs
        )?;
        writeln!(f, "  modes          {} ({} scored)", s.modes, s.scored_modes)?;
        write!(
            f,
            "  time           {:.3} s in all ({:.1} ms pose samples, {:.1} ms mean shift, {:.1} ms overlap)",
            self.seconds,
            s.pose_time_us as f64 / 1e3,
            s.mean_shift_time_us as f64 / 1e3,
            s.overlap_time_us as f64 / 1e3
        )
    }
}
