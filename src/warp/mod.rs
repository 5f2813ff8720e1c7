//! Warping source contacts onto the target (the paper's Sec. II-B): for each contact, the target
//! surflet and the turn about its normal that minimise the distance D of eq. 4, which weighs the
//! position change, the orientation change and the shape difference of the surrounding patches
//! (eq. 5, an optimal assignment). Several position weights alpha give each contact its
//! alternatives, and their combinations are the grasp's contact variants.

mod assignment;
mod bound;
mod candidate;
mod config;
mod contact;
mod request;
mod search;
mod shape;
mod simd;
mod variants;
mod warped;

pub use assignment::Assignment;
pub use bound::{NearestBound, Patch32};
pub use config::{WarpConfig, WarpSearch};
pub use contact::{SourceContact, load_source_contacts};
pub use request::{WarpReport, WarpRequest};
pub use search::{WarpResult, WarpStats, warp_contacts};
pub use shape::{Patch, ShapeDistance};
pub use variants::Variant;
pub use warped::{Alternative, WarpedContact};
