//! Where the time goes: counted and timed operations of a run (`generate --profile`), from the
//! stages of a transfer down to single point queries against the object.
//!
//! Off by default, and then each instrumented call costs one relaxed atomic load. Once
//! [`enable`]d, every [`measure`]d call adds one call and its wall time to a per-thread tally
//! (no shared cache line is touched on the hot path); the pipeline [`flush`]es a thread's
//! tally into the global one after each contact variant and unit, and [`report`] reads the sum.
//! Times are inclusive: a removal's time contains its point queries'. Timing adds about 40 ns
//! per measured call, so profiled runs are slower than plain ones (compare rates from plain
//! runs).
//!
//! ```
//! use warpgrasp::profile::{self, Operation};
//! profile::enable();
//! let sum: u64 = profile::measure(Operation::Epsilon, || (1..=10).sum());
//! profile::flush();
//! let report = profile::report();
//! assert_eq!(sum, 55);
//! assert!(report.iter().any(|r| r.operation == Operation::Epsilon && r.calls >= 1));
//! ```

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use serde::Serialize;

/// A measured operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Operation {
    /// Aligning source and target (once per source-target pair).
    Alignment,
    /// Warping the source contacts and ranking the variants (once per unit).
    Warp,
    /// The SLSQP reach optimisation (once per contact variant).
    Reach,
    /// One candidate: removal (shared by a pose's two candidates), approach, preshaping,
    /// closing, quality and scoring.
    Candidate,
    /// Collision removal of one candidate.
    Removal,
    /// The approach to contact of one candidate.
    Approach,
    /// Preshaping the fingers of one candidate.
    Preshape,
    /// Closing the fingers of one candidate.
    Closing,
    /// The force-closure test and, for force-closure grasps, epsilon and volume.
    Quality,
    /// The force-closure LP.
    ForceClosureLp,
    /// Epsilon (and volume) from the convex hull of the primitive wrenches.
    Epsilon,
    /// The penetrations of every hand shape into the object (one configuration).
    ObjectPenetrations,
    /// The hand's self-penetrations (one configuration).
    SelfPenetrations,
    /// The distance between two links of the hand (closing and preshaping stop a link at
    /// another).
    LinkPairDistance,
    /// Whether the hand collides with the object or itself (one configuration, stopping at
    /// the first penetration).
    Collides,
    /// A nearest-point query against the object's triangles (parry's BVH).
    PointProjection,
    /// A nearest-point query proved empty by the exact grid (no BVH walk).
    PointProjectionSkipped,
    /// A signed distance interpolated on the object's fine grid instead of a nearest-point
    /// query (collision removal's iterations; counted, not timed).
    Interpolation,
    /// A shape-against-mesh contact query (parry's GJK/EPA on the triangles near it).
    ContactQuery,
    /// A forward-kinematics update of the whole hand.
    Kinematics,
    /// The physics validation of one grasp.
    Validation,
    /// The selected grasp's second validation, under DexGraspBench's fixed load.
    FixedLoadValidation,
}

impl Operation {
    /// Every operation, in report order.
    pub const ALL: [Self; 22] = [
        Self::Alignment,
        Self::Warp,
        Self::Reach,
        Self::Candidate,
        Self::Removal,
        Self::Approach,
        Self::Preshape,
        Self::Closing,
        Self::Quality,
        Self::ForceClosureLp,
        Self::Epsilon,
        Self::ObjectPenetrations,
        Self::SelfPenetrations,
        Self::LinkPairDistance,
        Self::Collides,
        Self::PointProjection,
        Self::PointProjectionSkipped,
        Self::Interpolation,
        Self::ContactQuery,
        Self::Kinematics,
        Self::Validation,
        Self::FixedLoadValidation,
    ];

    /// The name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Alignment => "alignment",
            Self::Warp => "warp",
            Self::Reach => "reach",
            Self::Candidate => "candidate",
            Self::Removal => "removal",
            Self::Approach => "approach",
            Self::Preshape => "preshape",
            Self::Closing => "closing",
            Self::Quality => "quality",
            Self::ForceClosureLp => "force_closure_lp",
            Self::Epsilon => "epsilon",
            Self::ObjectPenetrations => "object_penetrations",
            Self::SelfPenetrations => "self_penetrations",
            Self::LinkPairDistance => "link_pair_distance",
            Self::Collides => "collides",
            Self::PointProjection => "point_projection",
            Self::PointProjectionSkipped => "point_projection_skipped",
            Self::Interpolation => "interpolation",
            Self::ContactQuery => "contact_query",
            Self::Kinematics => "kinematics",
            Self::Validation => "validation",
            Self::FixedLoadValidation => "fixed_load_validation",
        }
    }
}

const N: usize = Operation::ALL.len();

static ENABLED: AtomicBool = AtomicBool::new(false);
static CALLS: [AtomicU64; N] = [const { AtomicU64::new(0) }; N];
static NANOS: [AtomicU64; N] = [const { AtomicU64::new(0) }; N];

thread_local! {
    static LOCAL: RefCell<[(u64, u64); N]> = const { RefCell::new([(0, 0); N]) };
}

/// Turns measuring on for the rest of the process (all threads).
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

/// Whether measuring is on.
pub fn enabled() -> bool {
    ENABLED.load(Ordering::Relaxed)
}

/// Runs `f`, counting the call and its wall time under `operation` when measuring is on.
#[inline]
pub fn measure<T>(operation: Operation, f: impl FnOnce() -> T) -> T {
    if !enabled() {
        return f();
    }
    let clock = Instant::now();
    let value = f();
    let nanos = clock.elapsed().as_nanos() as u64;
    LOCAL.with(|local| {
        let entry = &mut local.borrow_mut()[operation as usize];
        entry.0 += 1;
        entry.1 += nanos;
    });
    value
}

/// Counts one call of `operation` without timing it, when measuring is on.
#[inline]
pub fn count(operation: Operation) {
    if enabled() {
        LOCAL.with(|local| local.borrow_mut()[operation as usize].0 += 1);
    }
}

/// Adds this thread's tally to the global one and clears it.
pub fn flush() {
    if !enabled() {
        return;
    }
    LOCAL.with(|local| {
        for (i, entry) in local.borrow_mut().iter_mut().enumerate() {
            CALLS[i].fetch_add(entry.0, Ordering::Relaxed);
            NANOS[i].fetch_add(entry.1, Ordering::Relaxed);
            *entry = (0, 0);
        }
    });
}

/// One line of a [`report`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Measured {
    /// The operation.
    pub operation: Operation,
    /// How often it ran.
    pub calls: u64,
    /// Its total wall time over all threads (s); 0 for operations only counted.
    pub seconds: f64,
}

/// The flushed tallies of every operation that ran, in [`Operation::ALL`]'s order.
pub fn report() -> Vec<Measured> {
    Operation::ALL
        .iter()
        .map(|&operation| Measured {
            operation,
            calls: CALLS[operation as usize].load(Ordering::Relaxed),
            seconds: NANOS[operation as usize].load(Ordering::Relaxed) as f64 * 1e-9,
        })
        .filter(|m| m.calls > 0)
        .collect()
}
