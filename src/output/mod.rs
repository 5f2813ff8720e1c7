//! The grasp database on disk: candidate rows ([`CandidateRow`]) written to Parquet files that
//! pandas and pyarrow read as they are (dictionary strings, lists, nullable floats; see the
//! README's schema).

mod parquet;
mod row;

pub use self::parquet::{
    CandidateWriter, candidate_schema, count_status, merge_candidate_files, write_candidates,
};
pub use row::{CandidateRow, RowIds};
