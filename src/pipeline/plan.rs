//! The plan of a run: every unit of work (source grasp x target object x method) resolved once
//! from the manifest into an owned [`Unit`] that knows its [`TransferKey`], its seeds, its
//! checkpoint name and the run's [`StageConfigs`], and the shard selection. No stage reads the
//! manifest: only the plan and the run's metadata are made from it.

use std::path::PathBuf;
use std::sync::Arc;

use super::configs::StageConfigs;
use super::hash::stable_hash;
use super::manifest::{GenerateManifest, SourceObject, TargetObject};
use crate::error::{Error, Result};
use crate::output::{RowIds, TransferKey, TransferPair};
use crate::replan::Method;

/// Which of the plan's objects a unit reads: the indices of its source object, of the grasp
/// among that source's grasps and of its target object in [`Plan::sources`] and
/// [`Plan::targets`]: the slots of the run's shared caches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Slots {
    pub(crate) source: usize,
    pub(crate) grasp: usize,
    pub(crate) target: usize,
}

/// One unit of work: a source grasp onto a target object by one method.
#[derive(Debug, Clone)]
pub struct Unit {
    /// What it transfers.
    pub key: TransferKey,
    /// The files it reads: the source mesh, the grasp file, the target mesh.
    pub files: [PathBuf; 3],
    slots: Slots,
    seed: u64,
    checkpoint: String,
    configs: Arc<StageConfigs>,
}

impl Unit {
    /// A file-name-safe key for the unit's checkpoint: its key's parts, readable, and a hash of
    /// them and of the files it reads (by their resolved paths), so that two units never share
    /// a checkpoint even where names could.
    pub fn checkpoint(&self) -> &str {
        &self.checkpoint
    }

    /// The seed of one variant's candidates (the naive method's is variant 0's), from the run
    /// seed and every part of the key.
    pub fn variant_seed(&self, variant: usize) -> u64 {
        let (run, variant) = (self.seed.to_string(), variant.to_string());
        let [a, b, c, d, e] = self.key.parts();
        stable_hash(&[&run, a, b, c, d, e, &variant])
    }

    /// The run's stage settings.
    pub fn configs(&self) -> &StageConfigs {
        &self.configs
    }

    /// The ids of the unit's rows of contact variant `variant`.
    pub fn row_ids(&self, variant: u32) -> RowIds {
        RowIds { key: self.key.clone(), variant }
    }

    pub(crate) fn slots(&self) -> Slots {
        self.slots
    }
}

/// Every unit of a manifest (or of one shard of it), with the objects they read and the stage
/// settings they share.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The hand description.
    pub hand: PathBuf,
    /// The source objects, as the manifest lists them.
    pub sources: Vec<SourceObject>,
    /// The target objects, as the manifest lists them.
    pub targets: Vec<TargetObject>,
    /// The stage settings, built once.
    pub configs: Arc<StageConfigs>,
    /// The units, sorted by key.
    pub units: Vec<Unit>,
}

impl Plan {
    /// Every unit of `manifest`, sorted by key: each source grasp onto every target of its
    /// category other than its own mesh, warped and, where `parameters.naive`, naive.
    pub fn new(manifest: &GenerateManifest) -> Self {
        let mut plan = Self::empty(manifest);
        let methods: &[Method] =
            if manifest.parameters.naive { &Method::ALL } else { &[Method::Warped] };
        for (s, source) in manifest.sources.iter().enumerate() {
            for grasp in 0..source.grasps.len() {
                for (t, target) in manifest.targets.iter().enumerate() {
                    if target.category != source.category || target.mesh == source.mesh {
                        continue;
                    }
                    for &method in methods {
                        plan.push(Slots { source: s, grasp, target: t }, method, manifest.seed);
                    }
                }
            }
        }
        plan.units.sort_by(|a, b| a.key.cmp(&b.key));
        plan
    }

    /// The one unit of a manifest of one transfer
    /// ([`GenerateManifest::single`]): its first source's first grasp onto its first target by
    /// `method`, which may be the source's own mesh.
    pub fn single(manifest: &GenerateManifest, method: Method) -> Result<Self> {
        let mut plan = Self::empty(manifest);
        let source = manifest.sources.first().filter(|s| !s.grasps.is_empty());
        if source.is_none() || manifest.targets.is_empty() {
            return Err(Error::InvalidParameter {
                name: "manifest",
                detail: "a transfer needs a source object with a grasp and a target object".into(),
            });
        }
        plan.push(Slots { source: 0, grasp: 0, target: 0 }, method, manifest.seed);
        Ok(plan)
    }

    /// The plan of one shard: the units `shard` takes, in the same order.
    pub fn shard(mut self, shard: Shard) -> Self {
        self.units.retain(|unit| shard.takes(&unit.key));
        self
    }

    fn empty(manifest: &GenerateManifest) -> Self {
        Self {
            hand: manifest.hand.clone(),
            sources: manifest.sources.clone(),
            targets: manifest.targets.clone(),
            configs: Arc::new(StageConfigs::new(&manifest.parameters, manifest.seed)),
            units: Vec::new(),
        }
    }

    fn push(&mut self, slots: Slots, method: Method, seed: u64) {
        let source = &self.sources[slots.source];
        let (grasp, grasp_file) = &source.grasps[slots.grasp];
        let target = &self.targets[slots.target];
        let pair = TransferPair {
            category: source.category.clone(),
            source_object: source.name.clone(),
            source_grasp: grasp.clone(),
            target_object: target.name.clone(),
        };
        let key = TransferKey { pair, method };
        let files = [source.mesh.clone(), grasp_file.clone(), target.mesh.clone()];
        let checkpoint = checkpoint_name(&key, &files);
        let configs = Arc::clone(&self.configs);
        self.units.push(Unit { key, files, slots, seed, checkpoint, configs });
    }
}

/// The checkpoint name of the unit `key` reading `files`.
fn checkpoint_name(key: &TransferKey, files: &[PathBuf; 3]) -> String {
    let parts = key.parts();
    let files = files.each_ref().map(|p| p.to_string_lossy());
    let hashed: Vec<&str> = parts.iter().copied().chain(files.iter().map(|f| f.as_ref())).collect();
    let clean = |s: &str| {
        s.chars()
            .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' })
            .collect::<String>()
    };
    format!(
        "{}--{:016x}",
        parts.iter().map(|s| clean(s)).collect::<Vec<_>>().join("--"),
        stable_hash(&hashed)
    )
}

/// A share of the work: shard `index` of `count` (0-based) takes the units whose key's stable
/// hash is `index` modulo `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole run.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether the unit `key` belongs to this shard.
    pub fn takes(&self, key: &TransferKey) -> bool {
        stable_hash(&key.parts()) % self.count as u64 == self.index as u64
    }
}

/// A shard that is not `I/N` with `0 <= I < N`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{text:?}: {problem}")]
pub struct ShardError {
    text: String,
    problem: String,
}

impl std::str::FromStr for Shard {
    type Err = ShardError;

    /// Parses `I/N` (0-based I < N).
    fn from_str(s: &str) -> std::result::Result<Self, ShardError> {
        let bad = |problem: String| ShardError { text: s.into(), problem };
        let (i, n) = s.split_once('/').ok_or_else(|| bad("expected I/N, e.g. 0/4".into()))?;
        let number = |part: &str| {
            part.trim().parse::<usize>().map_err(|_| bad(format!("{part:?} is not a number")))
        };
        let (index, count) = (number(i)?, number(n)?);
        if count == 0 || index >= count {
            return Err(bad("need 0 <= I < N".into()));
        }
        Ok(Self { index, count })
    }
}
