//! Global alignment of a source object to a target object by surflet-pair pose clustering, as in
//! the paper's Sec. II-A: pose samples from geometrically similar surflet pairs, density modes by
//! mean shift in pose space, and the overlap score of eq. 1 to pick the best mode.
//!
//! Poses map the source object frame to the target object frame.

mod config;
mod estimate;
mod feature;
mod mean_shift;
mod overlap;
mod pose;
mod refine;
mod request;
mod seeds;

pub use config::AlignConfig;
pub use estimate::{AlignStats, Alignment, Mode, align};
pub use feature::PairFeature;
pub use overlap::overlap;
pub use pose::pair_transform;
pub use request::{AlignReport, AlignRequest};
pub use seeds::AlignSeeds;
