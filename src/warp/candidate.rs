//! A warp candidate (a target surflet and a turn) and the shape terms of all of a contact's
//! candidates, computed on demand and kept: the nearest-neighbour bound and Delta itself.

use nalgebra::UnitQuaternion;

use super::bound::{NearestBound, Patch32};
use super::shape::{Patch, ShapeDistance};
use crate::geometry::{Neighbour, Surflet, SurfletCloud};

/// The cheap terms of one candidate (target surflet `k`, turn `t`).
pub(super) struct WarpCandidate {
    pub(super) k: usize,
    pub(super) turn: usize,
    pub(super) position: f64,
    pub(super) angle: f64,
    pub(super) rotation: UnitQuaternion<f64>,
}

/// Delta of eq. 5 and its lower bound per candidate, computed on demand and kept.
pub(super) struct Shapes<'a> {
    target: &'a SurfletCloud,
    radius: f64,
    /// The aligned source patch, relative to A(c).
    patch: &'a Patch,
    targets: &'a [&'a Surflet],
    /// Each target surflet's patch relative to it, and its single-precision copy for the
    /// bound, gathered when first needed.
    target_patches: Vec<Option<(Patch, Patch32)>>,
    pub(super) exact: Vec<Option<f64>>,
    /// The best proven lower bound of Delta (nearest-neighbour, or a stopped assignment's).
    pub(super) lower: Vec<Option<f64>>,
    /// A nearest-neighbour bound stopped part way at its cut-off: still a lower bound, and
    /// completed (not handed to the assignment) should a later alpha's search reach it.
    pub(super) partial: Vec<Option<f64>>,
    /// The source patch under M_phi of the last candidate whose Delta was computed.
    moved: Patch,
    /// The same in single precision, for the last candidate whose bound was computed.
    moved32: Patch32,
    /// The last target patch's surflets, a buffer kept for the next.
    found: Vec<Neighbour>,
    /// The source patch's largest distance from A(c) (m), rounded up.
    patch_reach: f64,
    bound: NearestBound,
    distance: ShapeDistance,
    pub(super) assignments: usize,
}

impl<'a> Shapes<'a> {
    /// Nothing computed yet for `count` candidates on `targets`, whose patches of radius
    /// `radius` (m) are gathered from `target`; `patch` is the aligned source patch relative
    /// to A(c).
    pub(super) fn new(
        target: &'a SurfletCloud,
        radius: f64,
        patch: &'a Patch,
        targets: &'a [&'a Surflet],
        count: usize,
    ) -> Self {
        Self {
            target,
            radius,
            patch,
            targets,
            target_patches: vec![None; targets.len()],
            exact: vec![None; count],
            lower: vec![None; count],
            partial: vec![None; count],
            moved: Patch::new(),
            moved32: Patch32::new(),
            found: Vec::new(),
            patch_reach: Patch32::from_patch(patch).reach(),
            bound: NearestBound::new(),
            distance: ShapeDistance::new(),
            assignments: 0,
        }
    }

    /// M_phi applied to the source patch, relative to the target surflet: turned onto it.
    /// Gathers the target surflet's patch on first use.
    fn prepare(&mut self, c: &WarpCandidate) {
        let rotation = c.rotation.to_rotation_matrix();
        self.moved.rotate_from(self.patch, rotation.matrix());
        self.gather(c);
    }

    /// The source patch under M_phi in single precision, for the bound; gathers the target
    /// surflet's patch on first use.
    fn prepare_bound(&mut self, c: &WarpCandidate) {
        let rotation = c.rotation.to_rotation_matrix();
        self.moved32.rotate_from(self.patch, rotation.matrix(), self.patch_reach);
        self.gather(c);
    }

    /// Gathers the target surflet's patch, if not yet done.
    fn gather(&mut self, c: &WarpCandidate) {
        if self.target_patches[c.k].is_none() {
            let centre = self.targets[c.k].point;
            let surflets = self.target.surflets();
            self.target.within_radius_into(&centre, self.radius, &mut self.found);
            let mut patch = Patch::new();
            patch.extend(self.found.iter().map(|n| surflets[n.index].point - centre));
            let copy = Patch32::from_patch(&patch);
            self.target_patches[c.k] = Some((patch, copy));
        }
    }

    pub(super) fn exact(&mut self, i: usize, c: &WarpCandidate) -> f64 {
        self.exact_within(i, c, None).expect("no cut-off")
    }

    /// Delta, or `None` when it is proven above `cutoff` (m); the proof is kept as a bound.
    pub(super) fn exact_within(
        &mut self,
        i: usize,
        c: &WarpCandidate,
        cutoff: Option<f64>,
    ) -> Option<f64> {
        if let Some(value) = self.exact[i] {
            return cutoff.is_none_or(|cutoff| value <= cutoff).then_some(value);
        }
        self.prepare(c);
        self.assignments += 1;
        let (target, _) = self.target_patches[c.k].as_ref().expect("prepared");
        let value = self.distance.distance(&self.moved, target, cutoff);
        match value {
            Some(value) => self.exact[i] = Some(value),
            None => self.lower[i] = cutoff,
        }
        value
    }

    /// The nearest-neighbour bound of Delta, or `None` when it is proven above `cutoff` (m);
    /// a bound stopped part way is kept as `partial`.
    pub(super) fn lower_within(
        &mut self,
        i: usize,
        c: &WarpCandidate,
        cutoff: Option<f64>,
    ) -> Option<f64> {
        if let Some(value) = self.exact[i].or(self.lower[i]) {
            return cutoff.is_none_or(|cutoff| value <= cutoff).then_some(value);
        }
        self.prepare_bound(c);
        let (_, target) = self.target_patches[c.k].as_ref().expect("prepared");
        let (value, complete) = self.bound.lower_bound(&self.moved32, target, cutoff);
        if complete {
            self.lower[i] = Some(value);
            Some(value)
        } else {
            self.partial[i] = Some(value);
            None
        }
    }
}
