//! The search for each contact's minimisers of eq. 4, exact, with pruning by lower bounds.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use std::time::Instant;

use nalgebra::{Isometry3, UnitQuaternion, UnitVector3, Vector3};
use serde::Serialize;

use super::candidate::{Shapes, WarpCandidate};
use super::config::{WarpConfig, WarpSearch};
use super::contact::SourceContact;
use super::shape::Patch;
use super::variants::{Variant, best_variants};
use super::warped::{Alternative, WarpedContact};
use crate::error::{Error, Result};
use crate::geometry::{Surflet, SurfletCloud};

/// Work done by a warp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WarpStats {
    /// Candidate (target surflet, turn) pairs over all contacts.
    pub candidates: usize,
    /// Assignments begun (a cost matrix built).
    pub assignments: usize,
    /// Of those, the ones solved to the end; the rest stopped once they could not win.
    pub completed: usize,
    /// Fraction of candidates for which no assignment was begun.
    pub skipped_fraction: f64,
    /// Time (us).
    pub time_us: u64,
}

/// The result of [`warp_contacts`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarpResult {
    /// Every contact with its alternatives.
    pub contacts: Vec<WarpedContact>,
    /// Combinations of alternatives, lowest total D first, at most `max_variants`.
    pub variants: Vec<Variant>,
    /// Work done.
    pub stats: WarpStats,
}

/// Warps `contacts` (source object frame) onto the target through the alignment `alignment`
/// (source frame to target frame). Errors if a contact is farther than
/// `config.max_contact_distance` from every source surflet, naming its index.
pub fn warp_contacts(
    source: &SurfletCloud,
    target: &SurfletCloud,
    alignment: &Isometry3<f64>,
    contacts: &[SourceContact],
    config: &WarpConfig,
) -> Result<WarpResult> {
    let start = Instant::now();
    let mut stats = WarpStats {
        candidates: 0,
        assignments: 0,
        completed: 0,
        skipped_fraction: 0.0,
        time_us: 0,
    };
    let mut warped = Vec::with_capacity(contacts.len());
    for (index, contact) in contacts.iter().enumerate() {
        let normal = UnitVector3::try_new(contact.normal, 1e-12).ok_or(Error::InvalidContact {
            index,
            detail: "its normal is zero or not finite".into(),
        })?;
        let gap = source.k_nearest(&contact.point, 1).first().map_or(f64::INFINITY, |n| n.distance);
        if gap.is_nan() || gap > config.max_contact_distance {
            return Err(Error::InvalidContact {
                index,
                detail: format!(
                    "it is {:.1} mm from the source surface (at most {:.1} mm allowed)",
                    gap * 1e3,
                    config.max_contact_distance * 1e3
                ),
            });
        }
        let c = Surflet::new(contact.point, normal);
        warped.push(warp_one(source, target, alignment, index, contact, &c, config, &mut stats));
    }
    let variants = best_variants(&warped, config.max_variants);
    stats.skipped_fraction = 1.0 - stats.assignments as f64 / stats.candidates.max(1) as f64;
    stats.time_us = start.elapsed().as_micros() as u64;
    Ok(WarpResult { contacts: warped, variants, stats })
}

#[allow(clippy::too_many_arguments)]
fn warp_one(
    source: &SurfletCloud,
    target: &SurfletCloud,
    alignment: &Isometry3<f64>,
    index: usize,
    contact: &SourceContact,
    c: &Surflet,
    config: &WarpConfig,
    stats: &mut WarpStats,
) -> WarpedContact {
    let aligned = Surflet::new(alignment * c.point, alignment.rotation * c.normal);
    // The source patch, moved by the alignment and centred on A(c).
    let mut patch = Patch::new();
    patch.extend(
        source
            .within_radius(&c.point, config.patch_radius)
            .iter()
            .map(|n| alignment * source.surflets()[n.index].point - aligned.point),
    );
    let nearest = target.k_nearest_surflets(&aligned, config.candidates);
    let targets: Vec<&Surflet> = nearest.iter().map(|n| &target.surflets()[n.index]).collect();

    let candidates = candidates_of(&aligned, &targets, config);
    stats.candidates += candidates.len();

    let mut shapes = Shapes::new(target, config.patch_radius, &patch, &targets, candidates.len());
    let mut alternatives: Vec<Alternative> = Vec::new();
    let mut previous: Option<usize> = None;
    for &alpha in &config.alphas {
        let best = minimise(&candidates, &mut shapes, alpha, previous, config);
        let Some((distance, i)) = best else { continue };
        previous = Some(i);
        let c = &candidates[i];
        let t = targets[c.k];
        if let Some(same) =
            alternatives.iter_mut().find(|a| (a.point - t.point).norm() <= config.distinct_distance)
        {
            same.alphas.push(alpha);
            continue;
        }
        alternatives.push(Alternative {
            target_index: nearest[c.k].index,
            point: t.point,
            normal: t.normal,
            turn: config.turns[c.turn],
            position_distance: c.position,
            angle: c.angle,
            shape_distance: shapes.exact[i].expect("the winner's assignment was solved"),
            alphas: vec![alpha],
            distance,
        });
    }
    stats.assignments += shapes.assignments;
    stats.completed += shapes.exact.iter().filter(|e| e.is_some()).count();
    WarpedContact {
        source_index: index,
        link: contact.link.clone(),
        weight: contact.weight,
        aligned_point: aligned.point,
        alternatives,
    }
}

/// The candidates of eq. 4 for the aligned contact `aligned`: each of the nearest target
/// surflets under each turn, with the rotation that takes the contact's normal to the
/// target's.
fn candidates_of(
    aligned: &Surflet,
    targets: &[&Surflet],
    config: &WarpConfig,
) -> Vec<WarpCandidate> {
    let mut candidates = Vec::with_capacity(targets.len() * config.turns.len());
    for (k, t) in targets.iter().enumerate() {
        let align =
            UnitQuaternion::rotation_between(&aligned.normal, &t.normal).unwrap_or_else(|| {
                // Opposite normals: half a turn about any perpendicular axis.
                let axis = aligned.normal.cross(&Vector3::x());
                let axis =
                    if axis.norm() > 1e-6 { axis } else { aligned.normal.cross(&Vector3::y()) };
                UnitQuaternion::from_axis_angle(
                    &UnitVector3::new_normalize(axis),
                    std::f64::consts::PI,
                )
            });
        let position = (t.point - aligned.point).norm();
        for (turn, &phi) in config.turns.iter().enumerate() {
            let rotation = UnitQuaternion::from_axis_angle(&t.normal, phi) * align;
            candidates.push(WarpCandidate { k, turn, position, angle: rotation.angle(), rotation });
        }
    }
    candidates
}

/// The minimiser of D (eq. 4) under `alpha` among `candidates`, ties to the lower candidate
/// index: by brute force, or best first by lower bounds, seeded by `previous` (the last alpha's
/// minimiser), as `config.search` says.
fn minimise(
    candidates: &[WarpCandidate],
    shapes: &mut Shapes<'_>,
    alpha: f64,
    previous: Option<usize>,
    config: &WarpConfig,
) -> Option<(f64, usize)> {
    let cheap = |c: &WarpCandidate| alpha * c.position + config.beta * c.angle;
    let mut best: Option<(f64, usize)> = None;
    let better = |d: f64, i: usize, best: &Option<(f64, usize)>| {
        best.is_none_or(|(bd, bi)| d < bd || (d == bd && i < bi))
    };
    match config.search {
        WarpSearch::BruteForce => {
            for (i, c) in candidates.iter().enumerate() {
                let d = cheap(c) + config.gamma * shapes.exact(i, c);
                if better(d, i, &best) {
                    best = Some((d, i));
                }
            }
        }
        WarpSearch::Pruned => {
            // A first upper bound, so the bounds below can stop early: the last alpha's
            // minimiser, or else the candidate with the smallest cheap terms (its entry
            // then starts exact).
            let seed = previous.or_else(|| {
                (0..candidates.len()).min_by(|&a, &b| {
                    cheap(&candidates[a]).total_cmp(&cheap(&candidates[b])).then(a.cmp(&b))
                })
            });
            if let Some(i) = seed {
                let c = &candidates[i];
                best = Some((cheap(c) + config.gamma * shapes.exact(i, c), i));
            }
            // Best first by the best lower bound known: the cheap terms, then with the
            // nearest-neighbour bound, then exact. Only candidates whose bound is below the
            // best D found are ever refined, and an assignment stops once it cannot win.
            let mut queue: BinaryHeap<Reverse<Entry>> = (0..candidates.len())
                .map(|i| {
                    let base = cheap(&candidates[i]);
                    let (shape, level) = match (shapes.exact[i], shapes.lower[i], shapes.partial[i])
                    {
                        (Some(exact), _, _) => (exact, Level::Exact),
                        (None, Some(lower), _) => (lower, Level::Lower),
                        (None, None, partial) => (partial.unwrap_or(0.0), Level::Cheap),
                    };
                    Reverse(Entry { key: base + config.gamma * shape, index: i, level })
                })
                .collect();
            while let Some(Reverse(entry)) = queue.pop() {
                let i = entry.index;
                // Keys are lower bounds in order: nothing from here on can win.
                if !better(entry.key, i, &best) {
                    break;
                }
                let c = &candidates[i];
                let base = cheap(c);
                // Delta above this cannot beat the best: a picometre of slack keeps
                // rounding from cutting a tie.
                let cutoff = best.map(|(bd, _)| (bd - base) / config.gamma + 1e-12);
                match entry.level {
                    Level::Cheap => {
                        if let Some(lower) = shapes.lower_within(i, c, cutoff) {
                            let key = base + config.gamma * lower;
                            queue.push(Reverse(Entry { key, index: i, level: Level::Lower }));
                        }
                    }
                    Level::Lower => {
                        if let Some(shape) = shapes.exact_within(i, c, cutoff) {
                            let d = base + config.gamma * shape;
                            if better(d, i, &best) {
                                best = Some((d, i));
                            }
                        }
                    }
                    Level::Exact => best = Some((entry.key, i)),
                }
            }
        }
    }
    best
}

/// How far a candidate's lower bound has been refined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Level {
    /// The position and angle terms only, plus gamma times a nearest-neighbour bound stopped
    /// part way where there is one.
    Cheap,
    /// Plus gamma times the nearest-neighbour bound of Delta.
    Lower,
    /// Plus gamma times Delta itself: the candidate's D.
    Exact,
}

/// A candidate in the best-first queue, ordered by key, ties by the lower index (the
/// brute-force tie rule).
#[derive(Debug, Clone, Copy)]
struct Entry {
    key: f64,
    index: usize,
    level: Level,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.key.total_cmp(&other.key).then(self.index.cmp(&other.index))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}
