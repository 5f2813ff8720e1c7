//! The grasp database on disk: candidate rows ([`CandidateRow`]) written to Parquet files that
//! pandas and pyarrow read as they are (dictionary strings, lists, nullable floats; see the
//! README's schema).

mod key;
mod parquet;
mod read;
mod row;
mod schema;
mod table;

pub use self::parquet::{
    CandidateWriter, candidate_schema, merge_candidate_files, write_candidates,
};
pub use key::TransferKey;
pub use read::{StoredRow, part_files, read_metadata, read_rows};
pub use row::{CandidateRow, RowIds, Truth, VariantContext};
pub use schema::{COLUMNS, Column, Values, schema_markdown};
pub use table::{Cell, ROW_ID_COLUMNS, Table, read_table};
