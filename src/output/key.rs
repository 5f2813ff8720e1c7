//! The key of one transfer: a [`TransferPair`] (category, source object, source grasp, target
//! object) and a method, the type that rows, units, checkpoint names, progress reports, `show`
//! and the evaluation name a transfer by. The evaluation judges a pair by both methods; a row
//! adds the contact variant ([`RowIds`](super::RowIds)), and a candidate its stage and sample.

use serde::Serialize;

use crate::replan::Method;

/// A source grasp of a category's source object onto one target object: what a transfer is
/// without its method (the evaluation's unit, which compares the two methods). Ordered field
/// by field, as the rows of a database are.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct TransferPair {
    /// The object category.
    pub category: String,
    /// The source object's name.
    pub source_object: String,
    /// The source grasp's name.
    pub source_grasp: String,
    /// The target object's name.
    pub target_object: String,
}

/// What one transfer is: a source grasp of a category's source object onto one target object by
/// one method. Ordered field by field (the pair's, then the method), as the rows of a database
/// are; serialised flat, the pair's fields beside the method.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct TransferKey {
    /// The grasp and target.
    #[serde(flatten)]
    pub pair: TransferPair,
    /// How the grasp is transferred.
    pub method: Method,
}

impl TransferKey {
    /// The key's parts as strings, in field order (the method by its name): what its hash,
    /// seeds and checkpoint name are made of.
    pub fn parts(&self) -> [&str; 5] {
        let pair = &self.pair;
        [
            &pair.category,
            &pair.source_object,
            &pair.source_grasp,
            &pair.target_object,
            self.method.name(),
        ]
    }

    /// The key as `warpgrasp show --select` spells it: `category=C,source_grasp=O/G,target=T,
    /// method=M`, the filter that picks this transfer's rows and no other's.
    pub fn select(&self) -> String {
        let pair = &self.pair;
        format!(
            "category={},source_grasp={}/{},target={},method={}",
            pair.category,
            pair.source_object,
            pair.source_grasp,
            pair.target_object,
            self.method.name()
        )
    }
}

impl std::fmt::Display for TransferPair {
    /// `category/source_object/source_grasp -> target_object`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}/{}/{} -> {}",
            self.category, self.source_object, self.source_grasp, self.target_object
        )
    }
}

impl std::fmt::Display for TransferKey {
    /// `category/source_object/source_grasp -> target_object (method)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({})", self.pair, self.method.name())
    }
}
