//! The candidate table's columns, defined once: each column's name, Arrow type, nullability,
//! meaning, how the writer reads its value from a [`CandidateRow`] and how the reader stores it
//! in a [`StoredRow`] (where it does). The writer builds its schema and its record batches from
//! [`COLUMNS`], the reader reads the columns [`COLUMNS`] gives a store to, by their names here,
//! and the README's schema table is [`schema_markdown`] (a test keeps the two equal).

use nalgebra::{Point3, UnitVector3};

use super::row::CandidateRow;
use super::stored::StoredRow;
use crate::named::UnknownName;

/// How the reader stores a value of type `T` in a [`StoredRow`].
pub type Store<T> = Option<fn(&mut StoredRow, T)>;

/// How the reader stores a name in a [`StoredRow`], parsing it where its field is an enum.
pub type StoreName = Option<fn(&mut StoredRow, &str) -> Result<(), UnknownName>>;

/// The values of one column: how the writer reads them from a [`CandidateRow`], then how the
/// reader stores them in a [`StoredRow`] (`None`: the reader does not keep the column). The
/// column's Arrow type follows from the variant, so writer and reader agree on it.
#[derive(Clone, Copy)]
pub enum Values {
    /// A dictionary-encoded string (ids and enum names); read back as a name (null as empty),
    /// which the store parses where its field is an enum.
    Dictionary(fn(&CandidateRow) -> &str, StoreName),
    /// A nullable string.
    Text(fn(&CandidateRow) -> Option<&str>, Option<fn(&mut StoredRow, Option<&str>)>),
    /// A boolean; `nullable` columns write `None` as null.
    Bool(fn(&CandidateRow) -> Option<bool>, Store<Option<bool>>),
    /// An unsigned 16-bit integer (null read as 0).
    UInt16(fn(&CandidateRow) -> u16, Store<u16>),
    /// An unsigned 32-bit integer (null read as 0).
    UInt32(fn(&CandidateRow) -> u32, Store<u32>),
    /// A 64-bit float; `None` and non-finite values are written as null.
    Float(fn(&CandidateRow) -> Option<f64>, Store<Option<f64>>),
    /// A pose: 7 floats (x, y, z, quaternion w, x, y, z).
    Pose(fn(&CandidateRow) -> [f64; 7], Store<[f64; 7]>),
    /// A list of floats (non-finite items as null).
    Floats(fn(&CandidateRow) -> Vec<Option<f64>>, Store<Vec<Option<f64>>>),
    /// A list of strings (null items read as empty).
    Texts(fn(&CandidateRow) -> Vec<&str>, Store<Vec<String>>),
    /// A list of 3-vectors.
    Triples(fn(&CandidateRow) -> Vec<[f64; 3]>, Store<Vec<[f64; 3]>>),
}

impl Values {
    /// Whether the reader keeps the column.
    pub fn is_stored(&self) -> bool {
        match self {
            Dictionary(_, store) => store.is_some(),
            Text(_, store) => store.is_some(),
            Bool(_, store) => store.is_some(),
            UInt16(_, store) => store.is_some(),
            UInt32(_, store) => store.is_some(),
            Float(_, store) => store.is_some(),
            Pose(_, store) => store.is_some(),
            Floats(_, store) => store.is_some(),
            Texts(_, store) => store.is_some(),
            Triples(_, store) => store.is_some(),
        }
    }
}

/// One column of the candidate table.
#[derive(Clone, Copy)]
pub struct Column {
    /// Its name.
    pub name: &'static str,
    /// Whether it may hold nulls.
    pub nullable: bool,
    /// What it means, with units (Markdown).
    pub doc: &'static str,
    /// Its values.
    pub values: Values,
    /// Whether databases of earlier versions lack it: the reader then leaves its field at the
    /// [`StoredRow`](super::StoredRow) placeholder instead of refusing the file.
    pub added_later: bool,
}

impl Column {
    /// The column marked as one that databases of earlier versions lack.
    const fn added_later(self) -> Self {
        Self { added_later: true, ..self }
    }

    /// Its type as the README spells it.
    pub fn type_name(&self) -> &'static str {
        match self.values {
            Dictionary(..) => "dictionary string",
            Text(..) => "string",
            Bool(..) => "bool",
            UInt16(..) => "uint16",
            UInt32(..) => "uint32",
            Float(..) => "float64",
            Pose(..) => "7 x float64",
            Floats(..) => "list of float64",
            Texts(..) => "list of string",
            Triples(..) => "list of 3 x float64",
        }
    }
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Column").field("name", &self.name).field("type", &self.type_name()).finish()
    }
}

const fn column(name: &'static str, nullable: bool, doc: &'static str, values: Values) -> Column {
    Column { name, nullable, doc, values, added_later: false }
}

fn triples<'a>(points: impl Iterator<Item = &'a Point3<f64>>) -> Vec<[f64; 3]> {
    points.map(|p| [p.x, p.y, p.z]).collect()
}

fn normals<'a>(normals: impl Iterator<Item = &'a UnitVector3<f64>>) -> Vec<[f64; 3]> {
    normals.map(|n| [n.x, n.y, n.z]).collect()
}

use Values::*;

/// Every column of the candidate table, in file order.
pub const COLUMNS: [Column; 46] = [
    column(
        "category",
        false,
        "the object category (for `transfer`: `--category`, default empty)",
        Dictionary(
            |r| &r.ids.key.pair.category,
            Some(|s, v| {
                s.key.pair.category = v.into();
                Ok(())
            }),
        ),
    ),
    column(
        "source_object",
        false,
        "the source object's name (for `transfer`: the mesh's file stem)",
        Dictionary(
            |r| &r.ids.key.pair.source_object,
            Some(|s, v| {
                s.key.pair.source_object = v.into();
                Ok(())
            }),
        ),
    ),
    column(
        "source_grasp",
        false,
        "the source grasp's name (for `transfer`: the grasp file's stem)",
        Dictionary(
            |r| &r.ids.key.pair.source_grasp,
            Some(|s, v| {
                s.key.pair.source_grasp = v.into();
                Ok(())
            }),
        ),
    ),
    column(
        "target_object",
        false,
        "the target object's name, unique in the manifest (for `transfer`: the mesh's file stem)",
        Dictionary(
            |r| &r.ids.key.pair.target_object,
            Some(|s, v| {
                s.key.pair.target_object = v.into();
                Ok(())
            }),
        ),
    ),
    column(
        "method",
        false,
        "`warped` or `naive`",
        Dictionary(
            |r| r.ids.key.method.name(),
            Some(|s, v| {
                s.key.method = v.parse()?;
                Ok(())
            }),
        ),
    ),
    column(
        "variant",
        false,
        "contact variant (best total D first); 0 for naive",
        UInt32(|r| r.ids.variant, Some(|s, v| s.variant = v)),
    ),
    column(
        "stage",
        false,
        "`feasibility`, `sampling` or `realignment`",
        Dictionary(
            |r| r.candidate.stage.name(),
            Some(|s, v| {
                s.stage = v.parse()?;
                Ok(())
            }),
        ),
    ),
    column(
        "sample",
        false,
        "index within the stage",
        UInt32(|r| r.candidate.sample as u32, Some(|s, v| s.sample = v)),
    ),
    column(
        "approached",
        false,
        "whether the open hand approached to contact along its palm normal before closing (with `approach = \"both\"`, every pose gives one row without and one with; stage, sample and this identify a row of a variant)",
        Bool(|r| Some(r.candidate.approached), Some(|s, v| s.approached = v.unwrap_or(false))),
    )
    .added_later(),
    column(
        "approach_m",
        true,
        "how far the approach moved the hand before a link touched (m; null: no approach, or not closed)",
        Float(|r| r.candidate.approach_distance, None),
    ),
    column(
        "status",
        false,
        "`ok` (collision-free: no link deeper than 0.5 mm in the object or in another link of the hand; FC), `not_fc`, `self_collision` (closed with two links of the hand overlapping deeper than 0.5 mm; see `self_penetration`), `collision_unresolved`, `optimiser_failed`, `no_approach` (the approach candidate of a pose where the hand could not approach: a link touched at the start, or none within the approach distance; not closed, as the row without the approach is the same grasp), `skipped` (early stop, or a pose sample `sample_share` left out: its f_c and sampled pose are kept) or `failed` (the unit could not run; see `message`)",
        Dictionary(
            |r| r.candidate.status.name(),
            Some(|s, v| {
                s.status = v.parse()?;
                Ok(())
            }),
        ),
    ),
    column(
        "message",
        true,
        "why, where known",
        Text(|r| r.message.as_deref(), Some(|s, v| s.message = v.map(str::to_string))),
    ),
    column(
        "selected",
        false,
        "the valid candidate of its (grasp, target, method) with the lowest selection score",
        Bool(|r| Some(r.selected), Some(|s, v| s.selected = v.unwrap_or(false))),
    ),
    column(
        "hand_pose",
        false,
        "hand frame in the target frame: x, y, z (m), quaternion w, x, y, z",
        Pose(
            |r| {
                let (t, q) =
                    (r.candidate.pose.translation.vector, r.candidate.pose.rotation.quaternion());
                [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
            },
            Some(|s, v| s.hand_pose = v),
        ),
    ),
    column(
        "joints",
        false,
        "actuated joints (rad), URDF order, after closing",
        Floats(
            |r| r.candidate.q.iter().map(|&q| Some(q)).collect(),
            Some(|s, v| s.joints = v.into_iter().map(|q| q.unwrap_or(f64::NAN)).collect()),
        ),
    ),
    column(
        "n_contacts",
        false,
        "contacts after closing",
        UInt16(|r| r.candidate.contacts.len().min(u16::MAX as usize) as u16, None),
    ),
    column(
        "contact_links",
        false,
        "per contact: the hand link",
        Texts(
            |r| r.contact_links.iter().map(String::as_str).collect(),
            Some(|s, v| s.contact_links = v),
        ),
    ),
    column(
        "contact_points",
        false,
        "per contact: the object point (m)",
        Triples(
            |r| triples(r.candidate.contacts.iter().map(|c| &c.point)),
            Some(|s, v| s.contact_points = v),
        ),
    ),
    column(
        "contact_normals",
        false,
        "per contact: the object's outward normal",
        Triples(
            |r| normals(r.candidate.contacts.iter().map(|c| &c.normal)),
            Some(|s, v| s.contact_normals = v),
        ),
    ),
    column(
        "fc",
        false,
        "force closure",
        Bool(|r| Some(r.candidate.fc), Some(|s, v| s.fc = v.unwrap_or(false))),
    ),
    column(
        "epsilon",
        true,
        "Ferrari-Canny epsilon (null where not computed)",
        Float(|r| r.candidate.epsilon, Some(|s, v| s.epsilon = v)),
    ),
    column(
        "volume",
        true,
        "wrench hull volume (null where not computed)",
        Float(|r| r.candidate.volume, None),
    ),
    column("f_c", true, "eq. 7 of the start configuration", Float(|r| Some(r.candidate.f_c), None)),
    column(
        "f_g",
        true,
        "the selection score: by default the capped contact distances (`selection = \"contacts\"`, m), or eq. 9 with `selection = \"reference\"` (naive: joint distance to the source grasp)",
        Float(|r| Some(r.candidate.f_g), Some(|s, v| s.f_g = v)),
    ),
    column(
        "overlap",
        true,
        "Omega of the alignment (null where the unit failed before aligning)",
        Float(|r| Some(r.overlap), None),
    ),
    column(
        "warp_distance",
        true,
        "total D of the variant (warped only)",
        Float(|r| r.warp_distance, None),
    ),
    column(
        "removal_translation",
        false,
        "how far collision removal moved the palm (m)",
        Float(|r| Some(r.candidate.removal_translation), None),
    ),
    column(
        "removal_rotation",
        false,
        "how far collision removal turned the hand (rad)",
        Float(|r| Some(r.candidate.removal_rotation), None),
    ),
    column(
        "self_penetration",
        true,
        "the deepest penetration of one link of the hand into another after closing (m; 0: none; null: not closed); over 0.5 mm the row is `self_collision`",
        Float(|r| r.candidate.self_penetration, None),
    ),
    column(
        "time_us",
        false,
        "time spent on the candidate (microseconds)",
        UInt32(|r| r.candidate.time_us.min(u32::MAX as u64) as u32, Some(|s, v| s.time_us = v)),
    ),
    column(
        "source_epsilon",
        true,
        "epsilon of the source grasp on its source object",
        Float(|r| r.source_epsilon, Some(|s, v| s.source_epsilon = v)),
    ),
    column(
        "functional",
        true,
        "the functional judge's verdict (null unless both objects are dataset instances)",
        Bool(|r| r.truth.functional, Some(|s, v| s.functional = v)),
    ),
    column(
        "judge_share",
        true,
        "share of the source contact weight matched within 15 mm (canonical frame)",
        Float(|r| r.truth.judge_share, None),
    ),
    column(
        "keys_ok",
        true,
        "every key contact of the source grasp on its part",
        Bool(|r| r.truth.keys_ok, Some(|s, v| s.keys_ok = v)),
    ),
    column(
        "judge_errors",
        false,
        "per source contact: canonical distance (m) to the nearest contact on the same link (null: none); re-judge at any radius from these",
        Floats(|r| r.truth.judge_errors.clone(), Some(|s, v| s.judge_errors = v)),
    ),
    column(
        "judge_weights",
        false,
        "per source contact: its weight",
        Floats(
            |r| r.truth.judge_weights.iter().map(|&w| Some(w)).collect(),
            Some(|s, v| s.judge_weights = v.into_iter().map(|w| w.unwrap_or(0.0)).collect()),
        ),
    ),
    column(
        "align_error",
        true,
        "mean distance (m) of aligned source points to their true correspondents",
        Float(|r| r.truth.align_error, Some(|s, v| s.align_error = v)),
    ),
    column(
        "warp_error",
        true,
        "mean distance (m) of the variant's warped contacts to their true correspondents",
        Float(|r| r.truth.warp_error, Some(|s, v| s.warp_error = v)),
    ),
    column(
        "sim_pass",
        true,
        "the grasp held the object in the six-direction physics test (null: not simulated)",
        Bool(|r| r.validation.as_ref().map(|v| v.pass), Some(|s, v| s.sim_pass = v)),
    ),
    column(
        "sim_pass_fixed",
        true,
        "the selected grasp also held under DexGraspBench's fixed load (the weight of 0.1 kg, \
         0.98 N, whatever the object weighs; null on other rows and where not simulated)",
        Bool(|r| r.fixed_load_pass, Some(|s, v| s.sim_pass_fixed = v)),
    )
    .added_later(),
    column(
        "sim_max_disp",
        true,
        "the object's largest displacement (m) relative to the hand over the six directions",
        Float(|r| r.validation.as_ref().map(|v| v.max_displacement), None),
    ),
    column(
        "sim_max_rot",
        true,
        "the object's largest rotation (rad) relative to the hand over the six directions",
        Float(|r| r.validation.as_ref().map(|v| v.max_rotation), None),
    ),
    column(
        "sim_penetration",
        true,
        "the deepest hand-object penetration at the grasp, before the squeeze (m)",
        Float(|r| r.validation.as_ref().map(|v| v.penetration), None),
    ),
    column(
        "warped_links",
        false,
        "per warped contact the replanner reached for: the link (empty for naive)",
        Texts(|r| r.warped.iter().map(|w| w.0.as_str()).collect(), Some(|s, v| s.warped_links = v)),
    ),
    column(
        "warped_points",
        false,
        "per warped contact: the target point (m)",
        Triples(|r| triples(r.warped.iter().map(|w| &w.1)), Some(|s, v| s.warped_points = v)),
    ),
    column(
        "warped_normals",
        false,
        "per warped contact: the target's outward normal",
        Triples(|r| normals(r.warped.iter().map(|w| &w.2)), Some(|s, v| s.warped_normals = v)),
    ),
];

/// The README's schema table: one line per column (name, type, meaning).
pub fn schema_markdown() -> String {
    let mut table = String::from("| column | type | meaning |\n|---|---|---|\n");
    for c in &COLUMNS {
        let null = if c.nullable { ", null" } else { "" };
        table += &format!("| {} | {}{null} | {} |\n", c.name, c.type_name(), c.doc);
    }
    table
}
