//! The generation manifest (TOML): the hand, source objects with their grasps, target objects per
//! category, stage parameters. Paths are relative to the manifest. Validation reports every
//! problem at once, with the key, before any work starts.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::names::unique_names;
use crate::error::{Error, Result};
use crate::hand::ApproachConfig;
use crate::io::Units;
use crate::replan::{Pregrasp, Selection};
use crate::validate::{Squeeze, ValidateConfig};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestFile {
    hand: String,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    parameters: Parameters,
    #[serde(default)]
    source: Vec<SourceFile>,
    #[serde(default)]
    target: Vec<TargetFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SourceFile {
    name: String,
    category: String,
    mesh: String,
    grasps: Vec<GraspEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GraspEntry {
    name: String,
    file: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetFile {
    category: String,
    #[serde(default)]
    meshes: Vec<MeshEntry>,
    /// `FOLDER/PREFIX*SUFFIX`: every file in FOLDER whose name matches.
    #[serde(default)]
    glob: Option<String>,
}

/// One entry of a target's `meshes`: a path, or a table with the path, the name it gets in the
/// database and a part-label sidecar (each optional but the path).
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum MeshEntry {
    Path(String),
    Table(MeshTable),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshTable {
    mesh: String,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    parts: Option<String>,
}

/// Stage parameters of a run, with defaults. Serialised (JSON) into every database's metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Parameters {
    /// The most contact variants replanned per (grasp, target). Default 8.
    pub variants: usize,
    /// Pose samples per variant (h_p). Default 100.
    pub pose_samples: usize,
    /// The share of the warped method's pose samples closed: those with the lowest f_c
    /// (eq. 7) at the sampled pose; the rest are `skipped` rows (`ReplanConfig::sample_share`).
    /// In (0, 1]. Default 1 (every sample).
    pub sample_share: f64,
    /// Realignments per variant (h_r). Default 9.
    pub realignments: usize,
    /// Coulomb friction coefficient mu. Default 0.5.
    pub friction: f64,
    /// Edges of the linearised friction cone. Default 8.
    pub cone_edges: usize,
    /// Run the naive baseline too. Default true.
    pub naive: bool,
    /// Also compute the wrench-hull volume of every force-closure candidate (the whole qhull
    /// hull: about doubles the run time). Default false (the volume column is null).
    pub volume: bool,
    /// How the warped method scores candidates for the selection (the `f_g` column):
    /// `"reference"` (f_g, eq. 9 as printed, at the links' reference points) or `"contacts"`
    /// (each warped contact's distance to the same link's nearest contact, capped at 20 mm;
    /// `replan::Selection`). Default `"contacts"`.
    pub selection: Selection,
    /// How the warped method's fingers get from the open hand to closing: `"preshaped"` (the
    /// open hand approaches, the fingers move towards the optimised joints until they touch,
    /// then close), `"open"` (they close from the open hand) or `"optimised"` (the hand is
    /// freed of collision with the optimised joints and closes from there);
    /// `replan::Pregrasp`. Default `"preshaped"`.
    pub pregrasp: Pregrasp,
    /// Whether the open hand approaches to contact before closing (`"both"`: every pose freed
    /// of collision gives two candidates, closed where it was freed and closed after the hand
    /// moved along its palm normal until a link touched, at most `approach_distance`; the
    /// `approached` column says which) or not (`"none"`). Default `"none"`.
    pub approach: ApproachMode,
    /// The farthest the approach moves the hand (m). Default 0.03, GraspIt!'s strict
    /// auto-grasp energy's 30 mm.
    pub approach_distance: f64,
    /// How collision removal measures its steps: `"exact"` (default) or `"fast"` (the fingers'
    /// penetrations interpolated on a grid of signed distances; `hand::RemovalConfig::fast`):
    /// more candidates per second, other rows (README, Development, for both on the
    /// development set). Every verdict stays exact. (Left out of the stored parameters when
    /// exact, so that databases of earlier versions still resume.)
    #[serde(skip_serializing_if = "RemovalMode::is_exact")]
    pub removal: RemovalMode,
    /// Which candidates the physics simulation validates (`"selected"`, `"fc"` or `"none"`).
    /// Default `"selected"`: the valid candidates of each (grasp, target, method) best first by
    /// the selection score until one holds (at most `validate_limit`), and the selected grasp is
    /// the best that holds (else the best, with `sim_pass` false); `"fc"` simulates every valid
    /// candidate and selects the same way; `"none"` selects by the score alone.
    pub validate: ValidateMode,
    /// The most candidates `validate = "selected"` simulates per (grasp, target, method).
    /// Default 12.
    pub validate_limit: usize,
    /// Simulate first, best first, the valid candidates whose epsilon is at least this, then
    /// the others (a pre-selection by epsilon: among the valid candidates of
    /// `datasets/generate.toml`, 36 % of those with epsilon >= 0.03 hold, 15 % of all).
    /// Default 0: the selection score's order alone.
    pub validate_min_epsilon: f64,
    /// Functional first: simulate only the valid candidates whose selection score is at most
    /// `(1 + validate_band)` times the best one's, so that a holding grasp never replaces one
    /// scored clearly better; the selected grasp is the best-scored of them that holds, else
    /// the best-scored (`sim_pass` false). Default: none (every valid candidate may be
    /// simulated, up to `validate_limit`).
    pub validate_band: Option<f64>,
    /// The physics test's protocol (`[parameters.physics]`): the object's density, the motors'
    /// squeeze and compliance, the load. Default: `validate::ValidateConfig`'s defaults.
    pub physics: Physics,
    /// Early termination (`[parameters.early_stop]`, or `--early-stop` for the defaults).
    /// Default: off, the exhaustive database.
    pub early_stop: Option<EarlyStop>,
    /// The most candidates a run may produce (at most `variants` x (1 + h_p + h_r) per warped
    /// unit, 1 + h_p + h_r per naive one); a bigger manifest is refused before any work.
    /// Default 100,000,000 (about 20 GB of database).
    pub max_candidates: u64,
    /// The length unit of every mesh file's coordinates (`"m"`, `"cm"`, `"mm"` or `"in"`; scans
    /// and CAD exports often use millimetres). Default `"m"`.
    pub units: Units,
    /// The largest mesh file read (MB); bigger ones are refused before any work. Default 512.
    pub max_mesh_mb: f64,
    /// The most surflets one object may need at the paper's density; an object with a larger
    /// surface fails its units with its area (usually a mesh in millimetres read as metres).
    /// Default 2,000,000 (about 10.6 m^2).
    pub max_surflets: usize,
}

/// Whether candidates approach to contact before closing (`parameters.approach`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ApproachMode {
    /// No approach: the fingers close where collision removal left the open hand.
    #[default]
    None,
    /// Both: each pose gives the candidate without the approach and the one with it.
    Both,
}

impl ApproachMode {
    /// Every mode.
    pub const ALL: [Self; 2] = [Self::None, Self::Both];

    /// The name the manifest and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Both => "both",
        }
    }
}

impl std::str::FromStr for ApproachMode {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// How collision removal measures its steps (`parameters.removal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RemovalMode {
    /// Exact queries (boxes from the object's surface samples), every push to the end.
    #[default]
    Exact,
    /// Interpolated signed distances for the steps (`hand::RemovalConfig::fast`).
    Fast,
}

impl RemovalMode {
    /// Whether this is the exact removal, the default.
    pub fn is_exact(&self) -> bool {
        *self == Self::Exact
    }
}

/// Which candidates the physics validation simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ValidateMode {
    /// Best first until one holds: the selected grasp of each (grasp, target, method) holds
    /// where any of the first `validate_limit` valid candidates does.
    #[default]
    Selected,
    /// Every valid (collision-free, force-closure) candidate; the selection as for `Selected`.
    Fc,
    /// None: the simulation columns stay null.
    None,
}

impl ValidateMode {
    /// Every mode.
    pub const ALL: [Self; 3] = [Self::Selected, Self::Fc, Self::None];

    /// The name the manifest and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Selected => "selected",
            Self::Fc => "fc",
            Self::None => "none",
        }
    }
}

impl std::str::FromStr for ValidateMode {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// The settings of the physics test a manifest may change (`[parameters.physics]`); the rest of
/// [`ValidateConfig`] keeps its defaults and the friction is `parameters.friction`. A database
/// stores these in its `physics` metadata (JSON), and its `sim_pass` answers this protocol,
/// not the default one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Physics {
    /// The object's density (kg/m^3). Default 500 ([`ValidateConfig::density`]).
    pub density: f64,
    /// How far the simulated contact mesh may depart from the exact one (m); 0 simulates the
    /// exact mesh (the default; 0.0005 is 7 times faster, see [`ValidateConfig::mesh_tolerance`]).
    pub mesh_tolerance: f64,
    /// The share of its effort each closing joint squeezes with at the grasp. Default 0.5
    /// ([`ValidateConfig::squeeze`]).
    pub squeeze: f64,
    /// How the motors squeeze: `"uniform"`, `"balanced"` or `"contacts"` (each touching link
    /// `squeeze_depth` past its contact). Default: [`ValidateConfig::squeeze_rule`].
    pub squeeze_rule: Squeeze,
    /// How far past its contact each touching link aims with `squeeze_rule = "contacts"` (m).
    /// Default 0.01 ([`ValidateConfig::squeeze_depth`]).
    pub squeeze_depth: f64,
    /// How far a revolute joint's motor is from its target when it exerts its full effort
    /// (rad); each motor's stiffness is its effort over this. Default 0.5
    /// ([`ValidateConfig::compliance`]).
    pub compliance: f64,
    /// The load, as a multiple of the object's weight (of `load_mass`'s, if set); 0 tests the
    /// squeeze alone. Default 1 ([`ValidateConfig::load_factor`]).
    pub load_factor: f64,
    /// The mass (kg) whose weight, times `load_factor`, the load is instead of the object's;
    /// 0.1 is DexGraspBench's fixed load (0.98 N). Default none ([`ValidateConfig::load_mass`]).
    pub load_mass: Option<f64>,
}

impl Default for Physics {
    fn default() -> Self {
        let d = ValidateConfig::default();
        Self {
            density: d.density,
            mesh_tolerance: d.mesh_tolerance,
            squeeze: d.squeeze,
            squeeze_rule: d.squeeze_rule,
            squeeze_depth: d.squeeze_depth,
            compliance: d.compliance,
            load_factor: d.load_factor,
            load_mass: d.load_mass,
        }
    }
}

impl Physics {
    /// The physics test's settings: these, with `friction` (mu) and the other defaults.
    pub fn config(&self, friction: f64) -> ValidateConfig {
        ValidateConfig {
            friction,
            density: self.density,
            mesh_tolerance: self.mesh_tolerance,
            squeeze: self.squeeze,
            squeeze_rule: self.squeeze_rule,
            squeeze_depth: self.squeeze_depth,
            compliance: self.compliance,
            load_factor: self.load_factor,
            load_mass: self.load_mass,
            ..ValidateConfig::default()
        }
    }
}

/// Early termination of the warped method (the naive baseline always runs in full).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EarlyStop {
    /// Stop a variant at a valid candidate with a selection score (the `f_g` column) at most
    /// this. Default 0.06: the median score of the selected functional grasps of the default
    /// evaluation with the default `selection` (0.059; with eq. 9 it is about 0.08).
    pub f_g: f64,
    /// Skip pose sampling and realignment of a variant whose optimised f_c exceeds this.
    /// Default: none (on the default evaluation f_c does not separate functional from failed
    /// variants).
    pub f_c: Option<f64>,
    /// Stop a (grasp, target) after this many variants reached a candidate within `f_g`; the
    /// remaining variants become one `skipped` row each. Default 1.
    pub after: usize,
    /// Stop a variant's pose sampling after this many evaluated samples in a row (collision
    /// removal failures included) that brought no valid candidate scored below its best so
    /// far; the remaining samples become `skipped` rows, realignment still runs. Default: none
    /// (README, Development, for what 20 did on the development set; left out of the stored
    /// parameters when none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patience: Option<usize>,
}

impl Default for EarlyStop {
    fn default() -> Self {
        Self { f_g: 0.06, f_c: None, after: 1, patience: None }
    }
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            variants: 8,
            pose_samples: 100,
            sample_share: 1.0,
            realignments: 9,
            friction: 0.5,
            cone_edges: 8,
            naive: true,
            volume: false,
            selection: Selection::Contacts,
            pregrasp: Pregrasp::Preshaped,
            approach: ApproachMode::None,
            approach_distance: ApproachConfig::default().max_distance,
            removal: RemovalMode::Exact,
            validate: ValidateMode::Selected,
            validate_limit: 12,
            validate_min_epsilon: 0.0,
            validate_band: None,
            physics: Physics::default(),
            early_stop: None,
            max_candidates: 100_000_000,
            units: Units::Metres,
            max_mesh_mb: 512.0,
            max_surflets: 2_000_000,
        }
    }
}

/// A source object and its grasps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceObject {
    /// Its name in the database.
    pub name: String,
    /// Its category: it is transferred onto the targets of the same category.
    pub category: String,
    /// Its mesh, resolved (links and `..` followed) where it exists.
    pub mesh: PathBuf,
    /// Its grasps: name and file.
    pub grasps: Vec<(String, PathBuf)>,
}

/// A target object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetObject {
    /// Its name in the database (the `target_object` column), unique among the manifest's
    /// targets: the name the manifest gives it, else one derived from its path
    /// ([`unique_names`](super::unique_names)).
    pub name: String,
    /// Its category.
    pub category: String,
    /// Its mesh, resolved (links and `..` followed) where it exists.
    pub mesh: PathBuf,
    /// Its part-label sidecar ([`load_part_labels`](crate::io::load_part_labels)), resolved,
    /// if the manifest gives one: the judge then checks the key contacts on its parts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parts: Option<PathBuf>,
}

/// A validated manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateManifest {
    /// The manifest file.
    pub path: PathBuf,
    /// The hand description.
    pub hand: PathBuf,
    /// The run seed.
    pub seed: u64,
    /// Stage parameters.
    pub parameters: Parameters,
    /// Source objects.
    pub sources: Vec<SourceObject>,
    /// Target objects, in manifest order (globs sorted by name).
    pub targets: Vec<TargetObject>,
    /// A hash of the manifest's text (hex), for the database metadata.
    pub hash: String,
}

impl GenerateManifest {
    /// The manifest of one transfer: `source` (with one grasp) onto `target`, for
    /// [`transfer_one`](super::transfer_one) and `warpgrasp transfer`. It has no file: `path` is
    /// empty and `hash` is that of its contents.
    pub fn single(
        hand: PathBuf,
        source: SourceObject,
        target: TargetObject,
        seed: u64,
        parameters: Parameters,
    ) -> Self {
        // Paths by their Debug text (any path has one), the parameters as the metadata stores
        // them.
        let text = format!(
            "{hand:?} {source:?} {target:?} {seed} {}",
            serde_json::to_string(&parameters).expect("parameters serialise")
        );
        Self {
            path: PathBuf::new(),
            hand,
            seed,
            parameters,
            sources: vec![source],
            targets: vec![target],
            hash: format!("{:016x}", super::hash::stable_hash(&[&text])),
        }
    }
}

/// A mesh's path resolved (links and `..` followed) where it exists, as given otherwise: one
/// file is one object, however a manifest or a command line spells it.
pub(crate) fn resolve_path(path: PathBuf) -> PathBuf {
    path.canonicalize().unwrap_or(path)
}

/// Reads and validates a manifest. Every missing file, duplicate name, empty glob, category
/// without targets and bad parameter is reported in one error, each with its key.
pub fn load_manifest(path: impl AsRef<Path>) -> Result<GenerateManifest> {
    load_manifest_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn load_manifest_at(path: &Path) -> Result<GenerateManifest> {
    let file: ManifestFile = crate::io::load_toml(path, "manifest")?;
    let text = std::fs::read(path).map_err(|source| Error::Io { path: path.into(), source })?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut problems = Vec::new();
    let hand = folder.join(&file.hand);
    exists(&mut problems, "hand".into(), &hand);
    let sources = resolve_sources(&file.source, folder, &mut problems);
    let targets = resolve_targets(&file.target, folder, &mut problems);
    let mut names: Vec<&str> = sources.iter().map(|s| s.name.as_str()).collect();
    names.sort_unstable();
    for pair in names.windows(2).filter(|p| p[0] == p[1]) {
        problems.push(format!("source: the name {:?} is used twice", pair[0]));
    }
    for s in &sources {
        if s.grasps.is_empty() {
            problems.push(format!("source {:?}: no grasps", s.name));
        }
        if !targets.iter().any(|t| t.category == s.category && t.mesh != s.mesh) {
            problems.push(format!("source {:?}: no target of category {:?}", s.name, s.category));
        }
    }
    parameter_problems(&file.parameters, &mut problems);
    limit_problems(&file.parameters, &sources, &targets, &mut problems);
    if !problems.is_empty() {
        return Err(Error::InvalidFile {
            path: path.into(),
            kind: "manifest",
            detail: format!("{} problems:\n  {}", problems.len(), problems.join("\n  ")),
        });
    }
    Ok(GenerateManifest {
        path: path.into(),
        hand,
        seed: file.seed,
        parameters: file.parameters,
        sources,
        targets,
        hash: format!("{:016x}", super::hash::stable_hash(&[&String::from_utf8_lossy(&text)])),
    })
}

/// Notes a problem where the file `p`, listed under `key`, does not exist.
fn exists(problems: &mut Vec<String>, key: String, p: &Path) {
    if !p.is_file() {
        problems.push(format!("{key}: {} does not exist", p.display()));
    }
}

/// The manifest's sources, their paths resolved against `folder`.
fn resolve_sources(
    entries: &[SourceFile],
    folder: &Path,
    problems: &mut Vec<String>,
) -> Vec<SourceObject> {
    let mut sources = Vec::new();
    for (i, s) in entries.iter().enumerate() {
        let mesh = folder.join(&s.mesh);
        exists(problems, format!("source[{i}] ({}).mesh", s.name), &mesh);
        let mesh = resolve_path(mesh);
        let mut grasps = Vec::new();
        for (j, g) in s.grasps.iter().enumerate() {
            let grasp = folder.join(&g.file);
            exists(problems, format!("source[{i}] ({}).grasps[{j}] ({})", s.name, g.name), &grasp);
            grasps.push((g.name.clone(), grasp));
        }
        sources.push(SourceObject {
            name: s.name.clone(),
            category: s.category.clone(),
            mesh,
            grasps,
        });
    }
    sources
}

/// The manifest's targets (meshes and globs), their paths resolved against `folder` and each
/// named ([`unique_names`]); clashing names and bad part labels are problems.
fn resolve_targets(
    entries: &[TargetFile],
    folder: &Path,
    problems: &mut Vec<String>,
) -> Vec<TargetObject> {
    // Targets as listed (unnamed for now), each with the name the manifest gives it, if any,
    // and the key that lists it.
    let mut targets = Vec::new();
    let mut given: Vec<(PathBuf, Option<String>)> = Vec::new();
    let mut keys = Vec::new();
    let mut list = |category: &str,
                    mesh: PathBuf,
                    name: Option<String>,
                    parts: Option<PathBuf>,
                    key: String| {
        let mesh = resolve_path(mesh);
        let parts = parts.map(resolve_path);
        targets.push(TargetObject { name: String::new(), category: category.into(), mesh, parts });
        given.push((targets.last().expect("just pushed").mesh.clone(), name));
        keys.push(key);
    };
    for (i, t) in entries.iter().enumerate() {
        for (j, m) in t.meshes.iter().enumerate() {
            let key = format!("target[{i}].meshes[{j}]");
            let (mesh, name, parts) = match m {
                MeshEntry::Path(mesh) => (folder.join(mesh), None, None),
                MeshEntry::Table(t) => {
                    (folder.join(&t.mesh), t.name.clone(), t.parts.as_ref().map(|p| folder.join(p)))
                }
            };
            exists(problems, key.clone(), &mesh);
            if let Some(parts) = &parts {
                exists(problems, format!("{key}.parts"), parts);
            }
            list(&t.category, mesh, name, parts, key);
        }
        if let Some(pattern) = &t.glob {
            let matched = glob(folder, pattern);
            if matched.is_empty() {
                problems.push(format!("target[{i}].glob: {pattern:?} matches no file"));
            }
            for mesh in matched {
                list(&t.category, mesh, None, None, format!("target[{i}].glob"));
            }
        }
    }
    for (target, name) in targets.iter_mut().zip(unique_names(&given)) {
        target.name = name;
    }
    problems.extend(name_clashes(&targets, &keys));
    problems.extend(targets.iter().zip(&keys).filter_map(|(t, key)| part_problem(t, key)));
    targets
}

/// The parameters out of their ranges.
fn parameter_problems(p: &Parameters, problems: &mut Vec<String>) {
    if p.variants == 0 {
        problems.push("parameters.variants must be at least 1".into());
    }
    if !(p.sample_share > 0.0 && p.sample_share <= 1.0) {
        problems.push(format!(
            "parameters.sample_share = {} must be in (0, 1]: the share of pose samples closed",
            p.sample_share
        ));
    }
    if !(p.friction.is_finite() && p.friction > 0.0) {
        problems.push(format!("parameters.friction = {} must be positive", p.friction));
    }
    if !p.validate_min_epsilon.is_finite() {
        problems.push(format!(
            "parameters.validate_min_epsilon = {} must be a number",
            p.validate_min_epsilon
        ));
    }
    if let Some(band) = p.validate_band
        && !(band.is_finite() && band >= 0.0)
    {
        problems.push(format!("parameters.validate_band = {band} must be at least 0"));
    }
    if !(p.approach_distance.is_finite() && p.approach_distance > 0.0) {
        problems.push(format!(
            "parameters.approach_distance = {} must be a positive distance (m)",
            p.approach_distance
        ));
    }
    if !(p.max_mesh_mb.is_finite() && p.max_mesh_mb > 0.0) {
        problems.push(format!("parameters.max_mesh_mb = {} must be positive", p.max_mesh_mb));
    }
    if p.cone_edges < 3 {
        problems.push(format!("parameters.cone_edges = {} must be at least 3", p.cone_edges));
    }
    let physics = [
        ("density", p.physics.density),
        ("squeeze", p.physics.squeeze),
        ("compliance", p.physics.compliance),
        ("squeeze_depth", p.physics.squeeze_depth),
    ];
    for (key, value) in physics {
        if !(value.is_finite() && value > 0.0) {
            problems.push(format!("parameters.physics.{key} = {value} must be positive"));
        }
    }
    if let Some(mass) = p.physics.load_mass
        && !(mass.is_finite() && mass > 0.0)
    {
        problems.push(format!("parameters.physics.load_mass = {mass} must be positive"));
    }
    if !(p.physics.mesh_tolerance.is_finite() && p.physics.mesh_tolerance >= 0.0) {
        problems.push(format!(
            "parameters.physics.mesh_tolerance = {} must be at least 0 (m; 0 simulates the exact \
             mesh)",
            p.physics.mesh_tolerance
        ));
    }
    if !(p.physics.load_factor.is_finite() && p.physics.load_factor >= 0.0) {
        problems.push(format!(
            "parameters.physics.load_factor = {} must be at least 0",
            p.physics.load_factor
        ));
    }
    if let Some(e) = &p.early_stop {
        if !(e.f_g.is_finite() && e.f_g >= 0.0) {
            problems.push(format!("parameters.early_stop.f_g = {} must be at least 0", e.f_g));
        }
        if e.f_c.is_some_and(|f| !(f.is_finite() && f > 0.0)) {
            problems.push("parameters.early_stop.f_c must be positive".into());
        }
        if e.after == 0 {
            problems.push("parameters.early_stop.after must be at least 1".into());
        }
        if e.patience == Some(0) {
            problems.push("parameters.early_stop.patience must be at least 1".into());
        }
    }
}

/// The limits a manifest exceeds, with the numbers, so that a typo cannot start a month-long
/// run or read a huge file.
fn limit_problems(
    p: &Parameters,
    sources: &[SourceObject],
    targets: &[TargetObject],
    problems: &mut Vec<String>,
) {
    let meshes = sources
        .iter()
        .map(|s| (format!("source {:?}", s.name), &s.mesh))
        .chain(targets.iter().map(|t| (format!("target {:?}", t.name), &t.mesh)));
    for (key, mesh) in meshes {
        let mb = std::fs::metadata(mesh).map_or(0.0, |m| m.len() as f64 / 1e6);
        if mb > p.max_mesh_mb {
            problems.push(format!(
                "{key}: {} is {mb:.1} MB, over parameters.max_mesh_mb = {}; raise it to read it",
                mesh.display(),
                p.max_mesh_mb
            ));
        }
    }
    let per_variant = 1 + p.pose_samples as u64 + p.realignments as u64;
    let pairs: u64 = sources
        .iter()
        .map(|s| {
            let targets =
                targets.iter().filter(|t| t.category == s.category && t.mesh != s.mesh).count();
            (s.grasps.len() * targets) as u64
        })
        .sum();
    let candidates = pairs * per_variant * (p.variants as u64 + if p.naive { 1 } else { 0 });
    if candidates > p.max_candidates {
        problems.push(format!(
            "the manifest would produce up to {candidates} candidates ({pairs} grasp-target \
             pairs x ({} variants{}) x {per_variant}), over parameters.max_candidates = {}; \
             raise it to run",
            p.variants,
            if p.naive { " + naive" } else { "" },
            p.max_candidates
        ));
    }
}

/// The problems of targets that still share a name, each naming both files and
/// the keys that list them. Every target's checkpoints, seeds and rows are keyed by its name, so
/// a shared one would silently merge two objects.
fn name_clashes(targets: &[TargetObject], keys: &[String]) -> Vec<String> {
    let mut problems = Vec::new();
    // The first target of each name.
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, a) in targets.iter().enumerate() {
        if let Some(&j) = first.get(a.name.as_str()) {
            let same = targets[j].mesh == a.mesh;
            problems.push(format!(
                "{} and {}: two targets named {:?} ({} and {}){}",
                keys[j],
                keys[i],
                a.name,
                targets[j].mesh.display(),
                a.mesh.display(),
                if same {
                    ": the same file, listed twice"
                } else {
                    "; give each a name: { name = \"...\", mesh = \"...\" }"
                }
            ));
        } else {
            first.insert(&a.name, i);
        }
    }
    problems
}

/// The files matching `FOLDER/PREFIX*SUFFIX` (one `*`, in the file name only), sorted by name.
fn glob(folder: &Path, pattern: &str) -> Vec<PathBuf> {
    let pattern = folder.join(pattern);
    let (Some(dir), Some(name)) = (pattern.parent(), pattern.file_name()) else {
        return Vec::new();
    };
    let name = name.to_string_lossy();
    let (prefix, suffix) = name.split_once('*').unwrap_or((&name, ""));
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().map(|n| n.to_string_lossy()).is_some_and(|n| {
                n.len() >= prefix.len() + suffix.len()
                    && n.starts_with(prefix)
                    && n.ends_with(suffix)
            })
        })
        .collect();
    found.sort();
    found
}

/// What is wrong with a target's part-label sidecar that can be told without its mesh: it does
/// not parse, or names a part its category lacks. (Whether it labels every vertex is checked
/// when the mesh is loaded.)
fn part_problem(target: &TargetObject, key: &str) -> Option<String> {
    let parts = target.parts.as_ref().filter(|p| p.exists())?;
    let labels = match crate::io::load_part_labels(parts) {
        Ok(labels) => labels,
        Err(e) => return Some(format!("{key}.parts: {e}")),
    };
    let category = crate::datasets::category(&target.category).ok()?;
    let unknown: Vec<&String> =
        labels.parts.iter().filter(|name| category.part(name).is_none()).collect();
    (!unknown.is_empty()).then(|| {
        format!(
            "{key}.parts: {} names {unknown:?}, not parts of {} (its parts: {:?})",
            parts.display(),
            category.name,
            category.parts
        )
    })
}
