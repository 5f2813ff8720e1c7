//! Grasp quality: contacts with Coulomb friction to primitive wrenches, the force-closure test,
//! and the Ferrari-Canny epsilon and volume of the grasp wrench space.
//!
//! Conventions, fixed here for every later stage:
//!
//! - A [`Contact`] is a point on the object surface with the object's **outward** unit normal, in
//!   the object frame (m). The finger pushes along the inward normal `-n`.
//! - Friction is Coulomb with coefficient mu; the cone is replaced by the **inscribed** pyramid of
//!   `m` edges (the edges lie on the cone, so the pyramid is inside it and the quality is
//!   conservative). Each edge is a unit force: `f_j = (-n + mu (cos phi_j t1 + sin phi_j t2)) /
//!   sqrt(1 + mu^2)`, `phi_j = 2 pi j / m`, with `(t1, t2)` a fixed orthonormal basis of the
//!   tangent plane.
//! - The primitive wrench of an edge is `w = (f, lambda (p - c) x f)`, with `c` the object's
//!   centre of mass and `lambda = 1 / max |x - c|` over the surface, so torques are dimensionless
//!   and the quality is invariant to the object's size and units.
//! - The grasp wrench space is the convex hull of all primitive wrenches (Ferrari-Canny's L1
//!   space: each contact's normal forces sum to at most one). Force closure: the origin is
//!   strictly inside it. Epsilon: the radius of the largest origin-centred ball inside it.
//!   Volume: its 6-D volume.

mod config;
mod contact;
mod epsilon;
mod evaluate;
mod force_closure;
mod hull;
mod simplex;
mod wrench;

pub use config::{QualityConfig, QualityMeasures};
pub use contact::Contact;
pub use epsilon::epsilon;
pub use evaluate::{GraspQuality, QualityEvaluator, QualityStatus};
pub use force_closure::{
    FC_MARGIN_TOLERANCE, FC_RANK_TOLERANCE, ForceClosure, ForceClosureSolver, force_closure,
};
pub use hull::{HullQuality, hull_quality};
pub(crate) use simplex::{LpOutcome, Simplex};
pub(crate) use wrench::any_tangent_basis;
pub use wrench::{Wrench, WrenchFrame, primitive_wrenches};
