//! The one rule that turns a run's seed into the seeds of an alignment: the source's surflets,
//! the target's and the pose clustering. `generate`, `transfer`, `align` and `warp` all follow it,
//! so that `warpgrasp align` shows the alignment a database was made with.

use super::config::AlignConfig;

/// The seeds of aligning a source object to a target object under one run seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AlignSeeds {
    /// The source object's surflet sampling: the run seed.
    pub source: u64,
    /// The target object's surflet sampling: the run seed plus one (wrapping at `u64::MAX`), so
    /// that an object aligned to a copy of itself is sampled afresh.
    pub target: u64,
    /// The alignment's pair and mean-shift sampling ([`AlignConfig::seed`]):
    /// the run seed.
    pub align: u64,
}

impl AlignSeeds {
    /// The seeds under run seed `seed`.
    pub fn new(seed: u64) -> Self {
        Self { source: seed, target: seed.wrapping_add(1), align: seed }
    }

    /// The alignment's settings under these seeds: the defaults, seeded [`align`](Self::align).
    pub fn config(&self) -> AlignConfig {
        AlignConfig { seed: self.align, ..AlignConfig::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest seed wraps instead of overflowing (a debug build panicked on it).
    #[test]
    fn the_largest_seed_wraps() {
        let seeds = AlignSeeds::new(u64::MAX);
        assert_eq!((seeds.source, seeds.target, seeds.align), (u64::MAX, 0, u64::MAX));
        assert_eq!(AlignSeeds::new(7).target, 8);
    }
}
