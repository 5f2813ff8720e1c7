//! The key of one transfer: (category, source object, source grasp, target object, method), the
//! type that rows, units, checkpoint names and progress reports name a transfer by. A row adds
//! the contact variant ([`RowIds`](super::RowIds)), and a candidate its stage and sample.

use serde::Serialize;

use crate::replan::Method;

/// What one transfer is: a source grasp of a category's source object onto one target object by
/// one method. Ordered field by field, as the rows of a database are.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct TransferKey {
    /// The object category.
    pub category: String,
    /// The source object's name.
    pub source_object: String,
    /// The source grasp's name.
    pub source_grasp: String,
    /// The target object's name.
    pub target_object: String,
    /// How the grasp is transferred.
    pub method: Method,
}

impl TransferKey {
    /// The key's parts as strings, in field order (the method by its name): what its hash,
    /// seeds and checkpoint name are made of.
    pub fn parts(&self) -> [&str; 5] {
        [
            &self.category,
            &self.source_object,
            &self.source_grasp,
            &self.target_object,
            self.method.name(),
        ]
    }
}

impl std::fmt::Display for TransferKey {
    /// `category/source_object/source_grasp -> target_object (method)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}/{}/{} -> {} ({})",
            self.category,
            self.source_object,
            self.source_grasp,
            self.target_object,
            self.method.name()
        )
    }
}
