//! The library's error type.
//!
//! Every error names the file it came from (where there is one) and says what is wrong in words a
//! user can act on. Problems with a mesh's content that do not depend on where it was read from are
//! [`MeshError`]s; the loaders wrap them with the path into [`Error::InvalidMesh`].

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

use serde::Serialize;

/// A third-party message on one line: runs of whitespace (newlines, tabs) become one space.
pub(crate) fn one_line(message: impl std::fmt::Display) -> String {
    message.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The result type of every fallible warpgrasp function.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in warpgrasp's library API.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be opened or read.
    #[error("cannot read {}", path.display())]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },

    /// A mesh file's extension is not one warpgrasp reads.
    #[error(
        "{}: unknown mesh format {extension:?}; warpgrasp reads .obj, .stl and .ply",
        path.display()
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// Its extension, without the dot (empty when it has none).
        extension: String,
    },

    /// A mesh file could not be parsed: truncated, malformed or inconsistent data.
    #[error("{}: malformed {format} file: {detail}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: MeshFormat,
        /// What the parser found wrong.
        detail: String,
    },

    /// A mesh file parsed, but its content is not a usable triangle mesh.
    #[error("{}: {problem}", path.display())]
    InvalidMesh {
        /// The file.
        path: PathBuf,
        /// What is wrong with the mesh.
        problem: MeshError,
    },

    /// A non-mesh input file (contacts, grasps, manifests) could not be parsed.
    #[error("{}: invalid {kind} file: {detail}", path.display())]
    InvalidFile {
        /// The file.
        path: PathBuf,
        /// What the file should hold, e.g. "contacts".
        kind: &'static str,
        /// What is wrong, with the line and column where the parser knows them.
        detail: String,
    },

    /// A grasp contact is unusable.
    #[error("contact {index} is unusable: {detail}")]
    InvalidContact {
        /// Zero-based index of the contact in its input.
        index: usize,
        /// What is wrong with it.
        detail: String,
    },

    /// Two objects could not be aligned.
    #[error("cannot align: {detail}")]
    CannotAlign {
        /// Why.
        detail: String,
    },

    /// An output file or folder could not be written: the disk is full, the folder is not
    /// writable or is a file. What was finished before stays (checkpoints are atomic).
    #[error(
        "cannot write {}: {detail}; work finished before this is kept: fix the cause (free \
         space, permissions, the path) and rerun with --resume",
        path.display()
    )]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's or the writer's reason.
        detail: String,
    },

    /// The wrench hull of a force-closure grasp could not be built (qhull's or our reason).
    #[error("cannot build the wrench hull: {detail}")]
    Hull {
        /// Why (fewer than 7 wrenches, all in a hyperplane, qhull's message).
        detail: String,
    },

    /// An output could not be encoded (a glTF scene's JSON).
    #[error("cannot encode {what}: {detail}")]
    Encoding {
        /// What was being encoded.
        what: &'static str,
        /// The encoder's message.
        detail: String,
    },

    /// A file read fine but its content cannot serve: an object too large or too small for a
    /// hand, a grasp whose closed hand touches nothing, a label its category lacks.
    #[error("{}: {error}", path.display())]
    Input {
        /// The file.
        path: PathBuf,
        /// What is wrong with it (in the message, so not also a source to print again).
        error: Box<Error>,
    },

    /// A problem with an input's content, in words (the file is named by the error around it).
    #[error("{0}")]
    Content(String),

    /// A stage of one transfer failed; the transfer becomes a `failed` row with this message.
    #[error("{stage} failed: {error}")]
    Stage {
        /// The stage, as the message names it ("alignment", "warping").
        stage: &'static str,
        /// Why (in the message, so not also a source to print again).
        error: Arc<Error>,
    },

    /// Warping gave no contact variant to replan.
    #[error("warping gave no contact variant")]
    NoVariant,

    /// An error of an object shared by several transfers (a mesh that does not load, a grasp
    /// that touches nothing), kept once and reported by each of them.
    #[error(transparent)]
    Shared(Arc<Error>),

    /// A parameter is out of its valid range.
    #[error("invalid {name}: {detail}")]
    InvalidParameter {
        /// The parameter's name, as the user spells it.
        name: &'static str,
        /// Why it is invalid and what is allowed.
        detail: String,
    },
}

impl Error {
    /// An [`Error::Input`]: `path`'s content has the problem `detail`.
    pub(crate) fn input(path: impl Into<PathBuf>, detail: impl Into<String>) -> Self {
        Error::Input { path: path.into(), error: Box::new(Error::Content(detail.into())) }
    }

    /// An [`Error::Input`] of `path` wrapping `error`.
    pub(crate) fn in_file(path: impl Into<PathBuf>, error: Error) -> Self {
        Error::Input { path: path.into(), error: Box::new(error) }
    }

    /// An [`Error::Hull`], qhull's or our reason on one line.
    pub(crate) fn hull(reason: impl std::fmt::Display) -> Self {
        Error::Hull { detail: one_line(reason) }
    }

    /// An [`Error::Write`] of `path`, the reason on one line.
    pub(crate) fn write(path: impl Into<PathBuf>, reason: impl std::fmt::Display) -> Self {
        Error::Write { path: path.into(), detail: one_line(reason) }
    }
}

/// A triangle mesh whose content is unusable, independent of where it came from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A vertex has a NaN or infinite coordinate.
    #[error("vertex {index} has a non-finite coordinate {coordinates:?}; fix or remove it")]
    NonFiniteVertex {
        /// Zero-based vertex index, in file order.
        index: usize,
        /// The offending coordinates, as read.
        coordinates: [f64; 3],
    },

    /// A face refers to a vertex that does not exist.
    #[error(
        "face {face} refers to vertex {vertex}, but there are only {vertex_count} vertices \
         (indices are zero-based); the face list does not match the vertex list"
    )]
    FaceIndexOutOfRange {
        /// Zero-based face index, in file order (after polygon triangulation).
        face: usize,
        /// The out-of-range vertex index.
        vertex: i64,
        /// The number of vertices in the mesh.
        vertex_count: usize,
    },

    /// There is no face with a non-zero area.
    #[error(
        "the mesh has no triangles with non-zero area ({degenerate} degenerate faces were \
         dropped); a point cloud or line set is not a surface"
    )]
    NoTriangles {
        /// How many degenerate faces were dropped.
        degenerate: usize,
    },

    /// More vertices than a `u32` index can address.
    #[error("the mesh has {0} vertices; at most 4294967295 are supported")]
    TooManyVertices(usize),

    /// A per-vertex attribute does not have one value per vertex.
    #[error("vertex attribute {name:?} has {len} values for {vertex_count} vertices")]
    AttributeLength {
        /// The attribute's name.
        name: String,
        /// How many values it has.
        len: usize,
        /// How many vertices the mesh has.
        vertex_count: usize,
    },
}

/// A mesh file format warpgrasp reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    /// Wavefront OBJ (polygons are triangulated as fans).
    Obj,
    /// STL, binary or ASCII (told apart by content).
    Stl,
    /// Stanford PLY, ASCII or binary of either endianness.
    Ply,
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Obj => "OBJ",
            Self::Stl => "STL",
            Self::Ply => "PLY",
        })
    }
}
