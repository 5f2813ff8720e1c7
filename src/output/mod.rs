//! The grasp database on disk: candidate rows ([`CandidateRow`]) written to Parquet files that
//! pandas and pyarrow read as they are (dictionary strings, lists, nullable floats; see the
//! README's schema), and read back as [`StoredRow`]s.

mod key;
mod parquet;
mod read;
mod row;
mod schema;
mod select;
mod stored;
mod table;

pub use self::parquet::{
    CandidateWriter, candidate_schema, merge_candidate_files, write_candidates,
};
pub use key::{TransferKey, TransferPair};
pub use read::{part_files, read_metadata, read_rows};
pub use row::{CandidateRow, RowIds, Truth, VariantContext};
pub use schema::{COLUMNS, Column, Store, StoreName, Values, schema_markdown};
pub use select::{RowFilter, SelectError, pick_grasp};
pub use stored::StoredRow;
pub use table::{Cell, ROW_ID_COLUMNS, Table, read_table};
