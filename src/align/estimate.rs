//! The alignment entry point: pair sampling, pose samples, mean shift, overlap ranking.

use std::collections::HashMap;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::config::AlignConfig;
use super::feature::{PairFeature, bins};
use super::mean_shift::{PoseSample, mean_shift};
use super::overlap::overlap_above;
use super::pose::pair_transform;
use super::refine::refine;
use crate::error::{Error, Result};
use crate::geometry::{Surflet, SurfletCloud};

/// Source surflets of the coarse overlap pass.
const COARSE_POINTS: usize = 150;

/// Modes given the full overlap after the coarse pass.
const FINE_MODES: usize = 8;

/// The refinement's reach, as a fraction of the diameter.
const REFINE_REACH: f64 = 0.05;

/// Target pairs examined per source pair, at most (the first ones in the feature cell).
const MATCHES_PER_PAIR: usize = 24;

/// One density mode of the pose samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// The rigid transform, source object frame to target object frame.
    pub transform: Isometry3<f64>,
    /// Kernel density at the mode (a weighted count of pose samples).
    pub density: f64,
    /// The normalised overlap (eq. 1) on the whole overlap subset, for the modes that reached
    /// the fine pass; `None` for the others and for those cut short because they could not beat
    /// the second best.
    pub overlap: Option<f64>,
}

/// Counts and timings of one alignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct AlignStats {
    /// Source pairs drawn.
    pub source_pairs: usize,
    /// Target pairs drawn and indexed.
    pub target_pairs: usize,
    /// Pose samples from matching pairs.
    pub pose_samples: usize,
    /// Modes found by mean shift.
    pub modes: usize,
    /// Modes whose overlap was computed.
    pub scored_modes: usize,
    /// Time for pairs and pose samples (us).
    pub pose_time_us: u64,
    /// Time for mean shift (us).
    pub mean_shift_time_us: u64,
    /// Time for the overlap scores and the refinement (us).
    pub overlap_time_us: u64,
}

/// The result of [`align`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Alignment {
    /// The best transform (highest overlap), source object frame to target object frame.
    pub transform: Isometry3<f64>,
    /// Its normalised overlap (eq. 1 divided by the number of scored source surflets).
    pub overlap: f64,
    /// All modes, scored ones first by overlap, then the rest by density. Later stages may try
    /// the second best when the first fails.
    pub modes: Vec<Mode>,
    /// Counts and timings.
    pub stats: AlignStats,
}

/// Aligns `source` to `target` (Sec. II-A). Deterministic for `config.seed`.
///
/// Errors when either cloud has too few surflets or is degenerate (for example all points on a
/// line), so that no pose can be estimated.
pub fn align(
    source: &SurfletCloud,
    target: &SurfletCloud,
    config: &AlignConfig,
) -> Result<Alignment> {
    config.validate()?;
    let cannot = |detail: String| Err(Error::CannotAlign { detail });
    if source.len() < 3 || target.len() < 3 {
        return cannot(format!(
            "{} source and {} target surflets; at least 3 each",
            source.len(),
            target.len()
        ));
    }
    let (centre, radius) = centre_and_radius(source.surflets());
    let target_centre = centre_and_radius(target.surflets()).0;
    for (name, cloud, cloud_centre) in
        [("source", source, centre), ("target", target, target_centre)]
    {
        if is_collinear(cloud.surflets(), &cloud_centre) {
            return cannot(format!(
                "the {name} surflets lie on a line, which fixes no rotation about it"
            ));
        }
    }
    let diameter = 2.0 * radius;
    let (distance_bin, angle_bin) = bins(config, diameter);
    let range = (config.min_pair_distance * diameter, config.max_pair_distance * diameter);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);

    let start = Instant::now();
    let target_pairs = sample_pairs(target.surflets(), config.target_pairs, range, &mut rng);
    let mut index: HashMap<u64, Vec<u32>> = HashMap::new();
    for (k, (_, _, feature)) in target_pairs.iter().enumerate() {
        index.entry(feature.key(distance_bin, angle_bin)).or_default().push(k as u32);
    }
    let source_pairs = sample_pairs(source.surflets(), config.source_pairs, range, &mut rng);
    let mut samples = Vec::new();
    for &(i, j, feature) in &source_pairs {
        let Some(matches) = index.get(&feature.key(distance_bin, angle_bin)) else { continue };
        let a = (&source.surflets()[i], &source.surflets()[j]);
        for &m in matches.iter().take(MATCHES_PER_PAIR) {
            let (ti, tj, _) = target_pairs[m as usize];
            let b = (&target.surflets()[ti], &target.surflets()[tj]);
            if let Some(t) = pair_transform(a, b) {
                samples.push(PoseSample { rotation: t.rotation, centre: (t * centre).coords });
            }
        }
    }
    let pose_time_us = start.elapsed().as_micros() as u64;
    if samples.is_empty() {
        return cannot("no surflet pair of the source matches one of the target; the clouds may be degenerate (flat or on a line) or too different".into());
    }

    let start = Instant::now();
    let step = (samples.len() / config.seeds).max(1);
    let seeds = (0..samples.len()).step_by(step).take(config.seeds);
    let pose_modes = mean_shift(
        &samples,
        seeds,
        config.translation_bandwidth * diameter,
        config.rotation_bandwidth,
    );
    let mean_shift_time_us = start.elapsed().as_micros() as u64;

    let start = Instant::now();
    let scored = ((pose_modes.len() as f64 * config.keep_fraction).ceil() as usize)
        .clamp(1, config.max_modes);
    let subset = overlap_subset(source.surflets(), config.overlap_points, &mut rng);
    // Coarse pass: every scored mode on the first surflets of the subset; then the exact
    // overlap on the whole subset for the best few. In both passes a mode that cannot beat the
    // second best so far is cut short, so the two best overlaps of each pass are exact.
    let mut modes: Vec<Mode> = pose_modes
        .iter()
        .map(|m| Mode {
            transform: Isometry3::from_parts(
                Translation3::from(m.pose.centre - m.pose.rotation * centre.coords),
                m.pose.rotation,
            ),
            density: m.density,
            overlap: None,
        })
        .collect();
    let coarse = &subset[..subset.len().min(COARSE_POINTS)];
    let mut ranked: Vec<(f64, usize)> = Vec::new();
    let mut best_two = [f64::NEG_INFINITY; 2];
    for (k, mode) in modes.iter().enumerate().take(scored) {
        if let Some(o) = overlap_above(coarse, target, &mode.transform, best_two[1]) {
            push_best(&mut best_two, o);
            ranked.push((o, k));
        }
    }
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best_two = [f64::NEG_INFINITY; 2];
    for &(_, k) in ranked.iter().take(FINE_MODES) {
        let o = overlap_above(&subset, target, &modes[k].transform, best_two[1]);
        if let Some(o) = o {
            push_best(&mut best_two, o);
        }
        modes[k].overlap = o;
    }
    sort_modes(&mut modes);
    if config.refine_iterations > 0 {
        for mode in modes.iter_mut().take(config.refine_modes).filter(|m| m.overlap.is_some()) {
            let refined = refine(
                &subset,
                target,
                mode.transform,
                config.refine_iterations,
                REFINE_REACH * diameter,
            );
            let o = overlap_above(&subset, target, &refined, f64::NEG_INFINITY).unwrap_or(0.0);
            if o >= mode.overlap.unwrap_or(0.0) {
                *mode = Mode { transform: refined, overlap: Some(o), ..*mode };
            }
        }
        sort_modes(&mut modes);
    }
    let overlap_time_us = start.elapsed().as_micros() as u64;
    let best = modes[0];
    Ok(Alignment {
        transform: best.transform,
        overlap: best.overlap.unwrap_or(0.0),
        stats: AlignStats {
            source_pairs: source_pairs.len(),
            target_pairs: target_pairs.len(),
            pose_samples: samples.len(),
            modes: modes.len(),
            scored_modes: scored,
            pose_time_us,
            mean_shift_time_us,
            overlap_time_us,
        },
        modes,
    })
}

/// Keeps the two largest values seen.
fn push_best(best_two: &mut [f64; 2], o: f64) {
    if o > best_two[0] {
        *best_two = [o, best_two[0]];
    } else if o > best_two[1] {
        best_two[1] = o;
    }
}

/// Scored modes by overlap, then the rest by density (the order they already have).
fn sort_modes(modes: &mut [Mode]) {
    modes.sort_by(|a, b| match (a.overlap, b.overlap) {
        (Some(x), Some(y)) => y.total_cmp(&x),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => b.density.total_cmp(&a.density),
    });
}

/// Whether the points lie on a line (or a point) about their centroid `centre`: the second
/// principal variance is negligible.
fn is_collinear(surflets: &[Surflet], centre: &Point3<f64>) -> bool {
    let covariance: nalgebra::Matrix3<f64> =
        surflets.iter().map(|s| (s.point - *centre) * (s.point - *centre).transpose()).sum();
    let mut eigen: Vec<f64> = covariance.symmetric_eigenvalues().iter().copied().collect();
    eigen.sort_by(|a, b| b.total_cmp(a));
    eigen[1] <= 1e-9 * eigen[0].max(f64::MIN_POSITIVE)
}

/// The centroid of the surflets and the largest distance from it (m).
fn centre_and_radius(surflets: &[Surflet]) -> (Point3<f64>, f64) {
    let centre =
        surflets.iter().fold(Vector3::zeros(), |s, x| s + x.point.coords) / surflets.len() as f64;
    let centre = Point3::from(centre);
    let radius = surflets.iter().map(|s| (s.point - centre).norm()).fold(0.0, f64::max);
    (centre, radius)
}

/// Up to `count` random ordered pairs whose distance lies in `range`, with their features.
fn sample_pairs(
    surflets: &[Surflet],
    count: usize,
    (min, max): (f64, f64),
    rng: &mut ChaCha8Rng,
) -> Vec<(usize, usize, PairFeature)> {
    let n = surflets.len();
    let mut pairs = Vec::with_capacity(count);
    for _ in 0..count * 20 {
        if pairs.len() == count {
            break;
        }
        let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
        if let Some(feature) = PairFeature::new(&surflets[i], &surflets[j])
            && (min..=max).contains(&feature.distance)
        {
            pairs.push((i, j, feature));
        }
    }
    pairs
}

/// `count` surflets drawn at random with replacement, deterministically (all of them if there
/// are no more than `count`).
fn overlap_subset(surflets: &[Surflet], count: usize, rng: &mut ChaCha8Rng) -> Vec<Surflet> {
    if surflets.len() <= count {
        return surflets.to_vec();
    }
    (0..count).map(|_| surflets[rng.random_range(0..surflets.len())]).collect()
}
