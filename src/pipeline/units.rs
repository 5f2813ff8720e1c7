//! Work units: one per (source grasp, target object, method), with ids that make rows unique, a
//! stable hash for sharding and seeding, and the shard selection.

use super::manifest::GenerateManifest;
use crate::replan::Method;

/// FNV-1a over the parts (each followed by a separator): stable across runs, platforms and
/// Rust versions, unlike `std`'s hasher.
pub fn stable_hash(parts: &[&str]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for byte in part.bytes().chain([0xff]) {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// One unit of work.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Unit {
    /// Category of the source and target.
    pub category: String,
    /// Index into `GenerateManifest::sources`.
    pub source: usize,
    /// Index into that source's grasps.
    pub grasp: usize,
    /// Index into `GenerateManifest::targets`.
    pub target: usize,
    /// How the grasp is transferred.
    pub method: Method,
}

impl Unit {
    /// The unit's ids as strings: category, source object, grasp, target object, method.
    pub fn ids<'a>(&self, manifest: &'a GenerateManifest) -> [&'a str; 5] {
        let source = &manifest.sources[self.source];
        [
            &source.category,
            &source.name,
            &source.grasps[self.grasp].0,
            &manifest.targets[self.target].name,
            self.method.name(),
        ]
    }

    /// A file-name-safe key for the unit's checkpoint: its ids, readable, and a hash of the ids
    /// and of the files it reads (source mesh, grasp, target mesh, by their resolved paths), so
    /// that two units never share a key even where names could.
    pub fn key(&self, manifest: &GenerateManifest) -> String {
        let ids = self.ids(manifest);
        let source = &manifest.sources[self.source];
        let files =
            [&source.mesh, &source.grasps[self.grasp].1, &manifest.targets[self.target].mesh]
                .map(|p| p.to_string_lossy());
        let hashed: Vec<&str> =
            ids.iter().copied().chain(files.iter().map(|f| f.as_ref())).collect();
        let clean = |s: &str| {
            s.chars()
                .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' })
                .collect::<String>()
        };
        format!(
            "{}--{:016x}",
            ids.iter().map(|s| clean(s)).collect::<Vec<_>>().join("--"),
            stable_hash(&hashed)
        )
    }

    /// The seed of one variant's candidates, from the run seed and every id.
    pub fn seed(&self, manifest: &GenerateManifest, variant: usize) -> u64 {
        let ids = self.ids(manifest);
        let (run, variant) = (manifest.seed.to_string(), variant.to_string());
        stable_hash(&[&run, ids[0], ids[1], ids[2], ids[3], ids[4], &variant])
    }
}

/// Every unit of the manifest, sorted by ids: each source grasp onto every target of its
/// category (other than its own mesh), warped and, if asked, naive.
pub fn all_units(manifest: &GenerateManifest) -> Vec<Unit> {
    let mut units = Vec::new();
    for (s, source) in manifest.sources.iter().enumerate() {
        for grasp in 0..source.grasps.len() {
            for (t, target) in manifest.targets.iter().enumerate() {
                if target.category != source.category || target.mesh == source.mesh {
                    continue;
                }
                let methods: &[Method] =
                    if manifest.parameters.naive { &Method::ALL } else { &[Method::Warped] };
                for &method in methods {
                    units.push(Unit {
                        category: source.category.clone(),
                        source: s,
                        grasp,
                        target: t,
                        method,
                    });
                }
            }
        }
    }
    units.sort_by(|a, b| a.ids(manifest).cmp(&b.ids(manifest)));
    units
}

/// A share of the work: shard `index` of `count` (0-based) takes the units whose stable hash is
/// `index` modulo `count`.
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

    /// Whether `unit` belongs to this shard.
    pub fn takes(&self, unit: &Unit, manifest: &GenerateManifest) -> bool {
        stable_hash(&unit.ids(manifest)) % self.count as u64 == self.index as u64
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// Parses `I/N` (0-based I < N).
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| format!("{s:?}: expected I/N, e.g. 0/4"))?;
        let index: usize = i.trim().parse().map_err(|_| format!("{s:?}: {i:?} is not a number"))?;
        let count: usize = n.trim().parse().map_err(|_| format!("{s:?}: {n:?} is not a number"))?;
        if count == 0 || index >= count {
            return Err(format!("{s:?}: need 0 <= I < N"));
        }
        Ok(Self { index, count })
    }
}
