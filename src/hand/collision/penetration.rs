//! Where the hand penetrates the object or itself, for one configuration: the deepest point of
//! each colliding link shape, the way it must move to get out, and how far.

use std::ops::ControlFlow;

use nalgebra::{Isometry3, Point3, UnitVector3, Vector3};
use parry3d_f64::query::{contact, distance as shape_distance};

use super::capsule::{CapsulePair, capsule_contact, capsule_distance};
use super::convert::{to_nalgebra, to_point, to_pose, to_vector};
use super::mesh_contact::shape_mesh_contact;
use super::object::ObjectCollider;
use super::shapes::{HandShapes, LinkShape};
use crate::hand::Kinematics;
use crate::profile::{Operation, measure};

/// One penetration of a link shape into the object or into another link (object frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    /// The penetrating link.
    pub link: usize,
    /// The deepest point of `link` (object frame).
    pub point: Point3<f64>,
    /// For self-collision: the other link and the deepest point of it; `None` for the object.
    pub other: Option<(usize, Point3<f64>)>,
    /// The unit direction `link` must move in (relative to `other`) to separate.
    pub direction: UnitVector3<f64>,
    /// How far it must move along `direction` (m, positive).
    pub depth: f64,
}

/// A link shape's frame (shape frame to object frame) and its centre in the object frame.
fn placed(kinematics: &Kinematics, shape: &LinkShape) -> (Isometry3<f64>, Point3<f64>) {
    let link = kinematics.link_pose(shape.link);
    (link * shape.origin, link * shape.centre)
}

/// How exactly [`object_penetrations`] measures boxes and meshes, and (`Interpolated`)
/// capsules and spheres.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exactness {
    /// From the object's surface samples (vertices and triangle centroids) inside a box: fast,
    /// but a box edge pressed between samples can go unseen by up to about a millimetre.
    Sampled,
    /// parry's GJK/EPA contact with every triangle the shape overlaps: exact, slow for big
    /// shapes on dense meshes.
    Exact,
    /// Boxes as `Sampled`; capsules and spheres too at their probes, but each probe from the
    /// object's signed distance interpolated on its fine grid instead of a point query, where
    /// the grid knows it: off by hundredths of a millimetre on smooth surfaces and up to about one
    /// near edges, and much faster (eight node reads against a BVH search). For iterations
    /// whose end is confirmed by an exact measure.
    Interpolated,
}

/// Appends the penetrations deeper than `tolerance` (m) of every link shape into the object, as
/// of the last `kinematics.update`. A shape whose centre is inside gets the push along the
/// outward normal of the surface point nearest its centre that clears the shape's far side;
/// capsules and spheres are measured at their probes (interpolated with
/// `Exactness::Interpolated`); boxes as `exactness` says; meshes by parry's contact query. At
/// most one per shape.
pub fn object_penetrations(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    tolerance: f64,
    exactness: Exactness,
    out: &mut Vec<Penetration>,
) {
    measure(Operation::ObjectPenetrations, || {
        for shape in &shapes.shapes {
            if let Some(p) = shape_penetration(shape, kinematics, object, exactness, f64::INFINITY)
                && p.depth > tolerance
            {
                out.push(p);
            }
        }
    })
}

/// Whether the hand penetrates the object deeper than `tolerance` (m), or, with
/// `self_collision`, itself, as of the last `kinematics.update`: whether
/// [`object_penetrations`] or [`self_penetrations`] would find anything, found by stopping at
/// the first penetration. The object's shapes are tried from `*hint` on (cyclically), and
/// `*hint` is left at the one that collided: a sequence of nearby configurations, as collision
/// removal marches through, usually collides where the last one did.
pub fn collides(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    tolerance: f64,
    exactness: Exactness,
    self_collision: bool,
    hint: &mut usize,
) -> bool {
    measure(Operation::Collides, || {
        let n = shapes.shapes.len();
        let found = (0..n).map(|i| (*hint + i) % n).find(|&i| {
            shape_penetration(&shapes.shapes[i], kinematics, object, exactness, tolerance)
                .is_some_and(|p| p.depth > tolerance)
        });
        if let Some(i) = found {
            *hint = i;
            return true;
        }
        self_collision
            && shapes.self_pairs.iter().any(|&(a, b)| {
                pair_penetrations(shapes, kinematics, a, b, |p| {
                    if p.depth > tolerance {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_break()
            })
    })
}

/// The penetration of one shape into the object, if any (see [`object_penetrations`]); a
/// capsule's or sphere's is its deepest probe's, or the first probe's deeper than `enough` (m).
pub(crate) fn shape_penetration(
    shape: &LinkShape,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    exactness: Exactness,
    enough: f64,
) -> Option<Penetration> {
    let (frame, centre) = placed(kinematics, shape);
    if object.box_distance(&centre) > shape.radius {
        return None;
    }
    // Clear of the surface by more than the shape's size, on the outside: nothing to find.
    let (clearance, inside) = object.clearance(&centre);
    if clearance > shape.radius && !inside {
        return None;
    }
    if shape.probes_exact {
        let found = if exactness == Exactness::Interpolated {
            interpolated_probe_penetration(shape, kinematics, object, enough)
        } else {
            probe_penetration(shape, kinematics, object, enough)
        };
        if found.is_some() {
            return found;
        }
    }
    // The inside test first: often the grid knows the side, and the nearest point is then
    // needed only for a centre inside.
    if object.contains(&centre) {
        // Push along the outward normal until the shape's far side passes the surface point.
        let surface = object.nearest(&centre);
        let normal = surface.normal;
        let away = to_vector(&Point3::from(-normal.into_inner()));
        let deepest = to_point(shape.shape.as_support_map()?.support_point(&to_pose(&frame), away));
        let depth = normal.dot(&(surface.point - deepest)).max(0.0);
        return Some(Penetration {
            link: shape.link,
            point: deepest,
            other: None,
            direction: normal,
            depth,
        });
    }
    if shape.probes_exact {
        return None;
    }
    if let (Some(half_extents), Exactness::Sampled | Exactness::Interpolated) =
        (shape.half_extents, exactness)
    {
        return box_penetration(
            shape,
            &frame,
            kinematics.link_pose(shape.link),
            &half_extents,
            object,
        );
    }
    let found = shape_mesh_contact(shape, &frame, object, 0.0)?;
    let direction = UnitVector3::try_new(-to_nalgebra(found.normal1), 1e-12)?;
    Some(Penetration {
        link: shape.link,
        point: to_point(found.point1),
        other: None,
        direction,
        depth: -found.dist,
    })
}

/// The deepest penetration of a box whose centre is outside, from the object's surface samples
/// inside it: each is pushed out through the nearest face. parry's contact query would run
/// GJK and EPA on every triangle the box overlaps, thousands for a palm on a dense mesh.
/// `frame` is the box's frame (shape frame to object frame), `link_pose` its link's. The
/// samples are gathered from the balls of the box's probes (cells about as thick as the box,
/// which together hold it) rather than from the one ball about the whole box, which holds five
/// times its volume for the DLR/HIT hand's palm; a sample in two cells' balls is seen twice,
/// which changes nothing, since of equally deep samples the lowest-numbered one wins.
fn box_penetration(
    shape: &LinkShape,
    frame: &Isometry3<f64>,
    link_pose: &Isometry3<f64>,
    half_extents: &Vector3<f64>,
    object: &ObjectCollider,
) -> Option<Penetration> {
    let inverse = frame.inverse();
    let mut deepest: Option<(f64, u32, Vector3<f64>, Point3<f64>)> = None;
    for probe in &shape.probes {
        object.visit_surface_within(&(link_pose * probe.centre), probe.outer, |p, sample| {
            let local = inverse * p;
            let slack = half_extents - local.coords.abs();
            let (k, depth) = slack.argmin();
            let deeper = |d: &(f64, u32, _, _)| depth > d.0 || (depth == d.0 && sample < d.1);
            if depth > 0.0 && deepest.as_ref().is_none_or(deeper) {
                let mut face = local;
                face[k] = half_extents[k].copysign(local[k]);
                let mut out = Vector3::zeros();
                out[k] = -local[k].signum();
                deepest = Some((depth, sample, out, face));
            }
        });
    }
    let (depth, _, out, face) = deepest?;
    Some(Penetration {
        link: shape.link,
        point: frame * face,
        other: None,
        direction: UnitVector3::new_normalize(frame.rotation * out),
        depth,
    })
}

/// The deepest penetration of a capsule or sphere by its probes: a probe ball of radius r whose
/// centre lies at distance d outside the surface penetrates by r - d, one inside by r + d; the
/// way out is along the line to the nearest surface point. `None` when no probe is within its
/// radius of the surface (the shape is clear of it, or its axis is wholly inside). It stops at
/// the first probe deeper than `enough` (m).
///
/// On a closed mesh the whole search (`enough` infinite) measures every [`PROBE_STRIDE`]th
/// probe first and then only the probes that could be deeper than the deepest of those: the
/// signed distance to a closed surface is 1-Lipschitz, so a probe's depth exceeds a measured
/// neighbour's by at most their distance. The answer is the one probe-by-probe search gives:
/// the first deepest probe in probe order.
fn probe_penetration(
    shape: &LinkShape,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    enough: f64,
) -> Option<Penetration> {
    let measure = probe_measure(shape, kinematics.link_pose(shape.link), object);
    let probes = &shape.probes;
    if enough.is_finite() || !object.is_closed() || probes.len() <= PROBE_STRIDE {
        deepest_in_order(probes, enough, measure)
    } else {
        deepest_pruned(probes, measure)
    }
}

/// [`probe_penetration`] with each probe measured by the object's interpolated signed
/// distance where it is known (by the exact query elsewhere, and where the gradient vanishes),
/// every probe in order. Unlike the exact measure, whose bounded query finds no surface for a
/// probe more than its radius inside, it also counts such probes (within the grid's 2 cm of
/// the surface), deeper than the radius.
fn interpolated_probe_penetration(
    shape: &LinkShape,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    enough: f64,
) -> Option<Penetration> {
    let link_pose = kinematics.link_pose(shape.link);
    let exact = probe_measure(shape, link_pose, object);
    let measure = |probe: &super::Probe| {
        let c = link_pose * probe.centre;
        let Some((signed, gradient)) = object.interpolated_signed_distance(&c) else {
            return exact(probe);
        };
        if signed >= probe.inner {
            return None;
        }
        let Some(direction) = UnitVector3::try_new(gradient, 1e-9) else {
            return exact(probe);
        };
        let point = c - direction.into_inner() * probe.inner;
        Some(Penetration {
            link: shape.link,
            point,
            other: None,
            direction,
            depth: probe.inner - signed,
        })
    };
    deepest_in_order(&shape.probes, enough, measure)
}

/// The penetration of one probe of `shape` (its link at `link_pose`, link frame to object
/// frame) into the object, if the surface is within the probe's inner radius.
fn probe_measure<'a>(
    shape: &'a LinkShape,
    link_pose: &'a Isometry3<f64>,
    object: &'a ObjectCollider,
) -> impl Fn(&super::Probe) -> Option<Penetration> + 'a {
    move |probe| {
        let c = link_pose * probe.centre;
        let surface = object.nearest_within(&c, probe.inner)?;
        let offset = c - surface.point;
        let d = offset.norm();
        let (depth, direction) = if surface.query_inside {
            (probe.inner + d, UnitVector3::try_new(-offset, 1e-12).unwrap_or(surface.normal))
        } else {
            (probe.inner - d, UnitVector3::try_new(offset, 1e-12).unwrap_or(surface.normal))
        };
        let point = c - direction.into_inner() * probe.inner;
        Some(Penetration { link: shape.link, point, other: None, direction, depth })
    }
}

/// The first deepest of `probes` by `measure`, probe by probe, stopping at the first deeper
/// than `enough` (m).
fn deepest_in_order(
    probes: &[super::Probe],
    enough: f64,
    measure: impl Fn(&super::Probe) -> Option<Penetration>,
) -> Option<Penetration> {
    first_deepest(probes.iter().map(measure), enough)
}

/// The first deepest of `penetrations` in their order, taking them (lazily) only until one is
/// deeper than `enough` (m).
fn first_deepest(
    penetrations: impl IntoIterator<Item = Option<Penetration>>,
    enough: f64,
) -> Option<Penetration> {
    let mut deepest: Option<Penetration> = None;
    for p in penetrations.into_iter().flatten() {
        if deepest.is_none_or(|d| p.depth > d.depth) {
            deepest = Some(p);
            if p.depth > enough {
                break;
            }
        }
    }
    deepest
}

/// [`deepest_in_order`] without a bound, measuring every [`PROBE_STRIDE`]th probe and the last,
/// then only those that the 1-Lipschitz bound from their measured neighbours cannot rule out.
/// `measure` must give depths of a 1-Lipschitz signed distance (a closed mesh's).
fn deepest_pruned(
    probes: &[super::Probe],
    measure: impl Fn(&super::Probe) -> Option<Penetration>,
) -> Option<Penetration> {
    let n = probes.len();
    let mut measured: Vec<Option<Option<Penetration>>> = vec![None; n];
    let mut best = f64::NEG_INFINITY;
    for k in (0..n).step_by(PROBE_STRIDE).chain(std::iter::once(n - 1)) {
        if measured[k].is_none() {
            let p = measure(&probes[k]);
            if let Some(p) = &p {
                best = best.max(p.depth);
            }
            measured[k] = Some(p);
        }
    }
    if best > f64::NEG_INFINITY {
        let anchors: Vec<(usize, f64)> =
            (0..n).filter_map(|k| measured[k].flatten().map(|p| (k, p.depth))).collect();
        for j in 0..n {
            if measured[j].is_some() {
                continue;
            }
            // The nearest measured probes on either side that found the surface bound it.
            let left = anchors.iter().rev().find(|a| a.0 < j);
            let right = anchors.iter().find(|a| a.0 > j);
            let bound = [left, right]
                .into_iter()
                .flatten()
                .map(|&(k, depth)| depth + (probes[j].centre - probes[k].centre).norm())
                .fold(f64::INFINITY, f64::min);
            // A margin far above rounding: a probe within it of the best is measured.
            if bound + 1e-9 < best {
                continue;
            }
            measured[j] = Some(measure(&probes[j]));
        }
    } else {
        for j in 0..n {
            if measured[j].is_none() {
                measured[j] = Some(measure(&probes[j]));
            }
        }
    }
    first_deepest(measured.into_iter().flatten(), f64::INFINITY)
}

/// How many probes apart [`probe_penetration`] measures first.
const PROBE_STRIDE: usize = 4;

/// Appends the self-penetrations deeper than `tolerance` (m) between the link pairs of
/// `shapes.self_pairs`, as of the last `kinematics.update`.
pub fn self_penetrations(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    tolerance: f64,
    out: &mut Vec<Penetration>,
) {
    measure(Operation::SelfPenetrations, || {
        for &(a, b) in &shapes.self_pairs {
            let _ = pair_penetrations(shapes, kinematics, a, b, |p| {
                if p.depth > tolerance {
                    out.push(p);
                }
                ControlFlow::<()>::Continue(())
            });
        }
    })
}

/// The deepest penetration (m) between the link pairs of `shapes.self_pairs`, as of the last
/// `kinematics.update`, with the pair: the largest depth [`self_penetrations`] reports, by the
/// same exact queries (closed form for capsules and balls, parry's contact query otherwise);
/// `None` when no pair touches.
pub fn deepest_self_penetration(
    shapes: &HandShapes,
    kinematics: &Kinematics,
) -> Option<Penetration> {
    measure(Operation::SelfPenetrations, || {
        let mut deepest: Option<Penetration> = None;
        for &(a, b) in &shapes.self_pairs {
            let _ = pair_penetrations(shapes, kinematics, a, b, |p| {
                if deepest.is_none_or(|d| p.depth > d.depth) {
                    deepest = Some(p);
                }
                ControlFlow::<()>::Continue(())
            });
        }
        deepest
    })
}

/// The distance (m) between the shapes of links `a` and `b` of the hand, as of the last
/// `kinematics.update`: 0 when they touch or overlap, infinite when either has no shapes.
/// Exact: capsules and balls in closed form (their axes' distance minus the radii), other
/// shapes by parry's GJK distance; a pair of shapes whose bounding balls are farther apart than
/// the nearest pair found so far is skipped, which changes no answer. Finger closing and
/// preshaping use it to stop a link at another link of the hand.
pub fn link_pair_distance(shapes: &HandShapes, kinematics: &Kinematics, a: usize, b: usize) -> f64 {
    measure(Operation::LinkPairDistance, || {
        let mut best = f64::INFINITY;
        for sa in shapes.of_link(a) {
            let (frame_a, centre_a) = placed(kinematics, sa);
            for sb in shapes.of_link(b) {
                let (frame_b, centre_b) = placed(kinematics, sb);
                let balls = (centre_a - centre_b).norm() - sa.radius - sb.radius;
                if balls >= best {
                    continue;
                }
                let d = capsule_distance(sa, &frame_a, sb, &frame_b).unwrap_or_else(|| {
                    let (pose_a, pose_b) = (to_pose(&frame_a), to_pose(&frame_b));
                    // Every pair of convex shapes is supported; were one not, the balls'
                    // distance is a lower bound, which is what stopping needs.
                    shape_distance(&pose_a, sa.shape.as_ref(), &pose_b, sb.shape.as_ref())
                        .map_or(balls, |found| found.distance)
                });
                best = best.min(d.max(0.0));
                if best == 0.0 {
                    return 0.0;
                }
            }
        }
        best
    })
}

/// Calls `visit` with the penetration of each pair of shapes of links `a` and `b` that touch
/// or overlap, until it breaks: in closed form for capsules and balls, by parry's contact query
/// for other shapes.
fn pair_penetrations<B>(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    a: usize,
    b: usize,
    mut visit: impl FnMut(Penetration) -> ControlFlow<B>,
) -> ControlFlow<B> {
    for sa in shapes.of_link(a) {
        let (frame_a, centre_a) = placed(kinematics, sa);
        for sb in shapes.of_link(b) {
            let (frame_b, centre_b) = placed(kinematics, sb);
            if (centre_a - centre_b).norm() > sa.radius + sb.radius {
                continue;
            }
            let (point1, point2, normal1, dist) = match capsule_contact(sa, &frame_a, sb, &frame_b)
            {
                CapsulePair::Apart => continue,
                CapsulePair::Contact(c) => (c.point1, c.point2, c.normal1.into_inner(), c.dist),
                CapsulePair::Unknown => {
                    let (pose_a, pose_b) = (to_pose(&frame_a), to_pose(&frame_b));
                    let Ok(Some(found)) =
                        contact(&pose_a, sa.shape.as_ref(), &pose_b, sb.shape.as_ref(), 0.0)
                    else {
                        continue;
                    };
                    let (p1, p2) = (to_point(found.point1), to_point(found.point2));
                    (p1, p2, to_nalgebra(found.normal1), found.dist)
                }
            };
            let Some(direction) = UnitVector3::try_new(-normal1, 1e-12) else {
                continue;
            };
            let penetration = Penetration {
                link: a,
                point: point1,
                other: Some((b, point2)),
                direction,
                depth: -dist,
            };
            visit(penetration)?;
        }
    }
    ControlFlow::Continue(())
}

/// The smallest distance (m) between link `link`'s shapes and the object, as of the last
/// `kinematics.update`: 0 when one touches or penetrates it, infinite for a link without
/// shapes. Below `exact_below` (m) it is exact (within [`PROBE_ACCURACY`](super::PROBE_ACCURACY) of a capsule's
/// radius); above, it may be a lower bound, which is what conservative advancement needs.
///
/// Capsules and spheres are measured by point queries at their probes. Other shapes near the
/// surface get parry's contact query with `exact_below` as its prediction distance; parry's
/// plain shape-mesh distance visits every triangle near the shape's bounding box (0.7 ms on a
/// 16k-face mesh), so it is not used.
pub fn link_distance(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    link: usize,
    exact_below: f64,
) -> f64 {
    distance(shapes, kinematics, object, link, exact_below, Side::Unknown)
}

/// [`link_distance`] for a link known to be outside the object (as conservative advancement
/// keeps it): far from the surface it bounds the distance from the object's surface samples
/// alone, with no inside test.
pub fn link_clearance(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    link: usize,
    exact_below: f64,
) -> f64 {
    distance(shapes, kinematics, object, link, exact_below, Side::Outside)
}

/// What is known of which side of the surface a link is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Unknown,
    Outside,
}

fn distance(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    link: usize,
    exact_below: f64,
    side: Side,
) -> f64 {
    let link_pose = kinematics.link_pose(link);
    let mut best = f64::INFINITY;
    for shape in shapes.of_link(link) {
        let coarse = match side {
            Side::Unknown => coarse_bound(shape, link_pose, object),
            Side::Outside => {
                let bound = |centre: &Point3<f64>, radius: f64| {
                    (object.distance_lower_bound(&(link_pose * centre)) - radius).max(0.0)
                };
                // The bounding ball first: one query settles a link far from the surface.
                let ball = bound(&shape.centre, shape.radius);
                if ball >= exact_below {
                    ball
                } else {
                    shape
                        .coarse
                        .iter()
                        .map(|p| bound(&p.centre, p.outer))
                        .fold(f64::INFINITY, f64::min)
                }
            }
        };
        if coarse >= exact_below.min(best) {
            best = best.min(coarse);
            continue;
        }
        let (lower, upper) = probe_bounds(shape, link_pose, object, exact_below, side);
        let lower = lower.max(coarse);
        if lower >= exact_below.min(best) {
            best = best.min(lower);
        } else if shape.probes_exact {
            best = best.min(upper.max(0.0));
        } else {
            let centre = link_pose * shape.centre;
            let exact =
                match shape_mesh_contact(shape, &(link_pose * shape.origin), object, exact_below) {
                    Some(found) => found.dist.max(0.0),
                    // Farther than `exact_below` from every triangle: outside, or wholly inside.
                    _ if side == Side::Unknown && object.contains(&centre) => 0.0,
                    _ => lower.max(exact_below),
                };
            best = best.min(exact);
        }
    }
    best
}

/// How far the coarse bound looks for the surface (m): it never reports more than this.
const COARSE_REACH: f64 = 0.02;

/// A lower bound of a shape's distance from its coarse probes, at most [`COARSE_REACH`] (0 when
/// a probe centre is inside the object).
fn coarse_bound(
    shape: &LinkShape,
    link_pose: &nalgebra::Isometry3<f64>,
    object: &ObjectCollider,
) -> f64 {
    let mut lower = f64::INFINITY;
    let mut unseen = None;
    for probe in &shape.coarse {
        let c = link_pose * probe.centre;
        let far = object.box_distance(&c);
        if far > probe.outer + COARSE_REACH {
            lower = lower.min(far - probe.outer);
            continue;
        }
        match object.distance_within(&c, probe.outer + COARSE_REACH) {
            Some((_, true)) => return 0.0,
            Some((d, false)) => lower = lower.min((d - probe.outer).max(0.0)),
            None => {
                lower = lower.min(COARSE_REACH);
                unseen = Some(c);
            }
        }
    }
    // A probe with no surface nearby may be deep inside.
    match unseen {
        Some(c) if object.contains(&c) => 0.0,
        _ => lower,
    }
}

/// Lower and upper bounds of a shape's distance from its probes; exact where they meet. Probes
/// whose surface is farther than `exact_below` plus their radius count as that far. A shape
/// known to be outside skips the test for lying wholly inside.
fn probe_bounds(
    shape: &LinkShape,
    link_pose: &nalgebra::Isometry3<f64>,
    object: &ObjectCollider,
    exact_below: f64,
    side: Side,
) -> (f64, f64) {
    let (mut lower, mut upper) = (f64::INFINITY, f64::INFINITY);
    let mut any_near = false;
    for probe in &shape.probes {
        let c = link_pose * probe.centre;
        let far = object.box_distance(&c);
        if far > probe.outer + exact_below {
            lower = lower.min(far - probe.outer);
            continue;
        }
        match object.distance_within(&c, probe.outer + exact_below) {
            Some((_, true)) => return (0.0, 0.0),
            Some((d, false)) => {
                any_near = true;
                lower = lower.min(d - probe.outer);
                upper = upper.min(d - probe.inner);
            }
            None => lower = lower.min(exact_below),
        }
    }
    // Every probe far from the surface but inside the box: the shape may be wholly inside.
    if side == Side::Unknown
        && !any_near
        && lower <= exact_below
        && object.contains(&(link_pose * shape.centre))
    {
        return (0.0, 0.0);
    }
    (lower, upper)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::geometry::primitives::{cuboid, icosphere};

    /// The pruned search for the deepest probe gives exactly the probe-by-probe answer on closed
    /// meshes, over capsules placed at random across the surface (most of them penetrating),
    /// and measures fewer probes.
    #[test]
    fn the_pruned_deepest_probe_is_the_in_order_one() {
        let (_, shapes) = crate::hand::collision::dlr_hand();
        let capsules: Vec<&LinkShape> =
            shapes.shapes.iter().filter(|s| s.probes_exact && s.probes.len() > 8).collect();
        assert!(!capsules.is_empty());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut penetrating, mut saved) = (0, 0usize);
        for mesh in [icosphere(0.05, 4), cuboid([0.06, 0.04, 0.1])] {
            let object = ObjectCollider::new(&mesh).unwrap();
            assert!(object.is_closed());
            for case in 0..400 {
                let shape = capsules[case % capsules.len()];
                let offset = Vector3::new(
                    rng.random_range(-0.06..0.06),
                    rng.random_range(-0.06..0.06),
                    rng.random_range(-0.07..0.07),
                );
                let turn = UnitQuaternion::from_scaled_axis(Vector3::new(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                ));
                // The link pose that puts the shape's centre at `offset`.
                let centre = shape.centre.coords;
                let link_pose =
                    Isometry3::from_parts(Translation3::from(offset - turn * centre), turn);
                let calls = std::cell::Cell::new(0usize);
                let measure = probe_measure(shape, &link_pose, &object);
                let counted = |p: &super::super::Probe| {
                    calls.set(calls.get() + 1);
                    measure(p)
                };
                let in_order = deepest_in_order(&shape.probes, f64::INFINITY, &measure);
                let pruned = deepest_pruned(&shape.probes, counted);
                assert_eq!(pruned, in_order, "case {case}");
                penetrating += usize::from(in_order.is_some_and(|p| p.depth > 0.0));
                saved += shape.probes.len() - calls.get();
            }
        }
        assert!(penetrating > 100, "only {penetrating} penetrating cases");
        assert!(saved > 1000, "only {saved} probes saved");
    }

    /// A closed cuboid is closed; with a face missing or one triangle turned over it is not.
    #[test]
    fn only_closed_consistently_oriented_meshes_are_closed() {
        let mesh = cuboid([0.1, 0.1, 0.1]);
        assert!(ObjectCollider::new(&mesh).unwrap().is_closed());
        let vertices = mesh.vertices().to_vec();
        let mut open = mesh.triangles().to_vec();
        open.pop();
        let open = crate::geometry::Mesh::new(vertices.clone(), open).unwrap();
        assert!(!ObjectCollider::new(&open).unwrap().is_closed());
        let mut flipped = mesh.triangles().to_vec();
        flipped[0].swap(1, 2);
        let flipped = crate::geometry::Mesh::new(vertices, flipped).unwrap();
        assert!(!ObjectCollider::new(&flipped).unwrap().is_closed());
    }
}
