//! The stable hash behind shards, seeds and checkpoint names: FNV-1a over string parts, the same
//! on every run, platform and Rust version (unlike `std`'s hasher), so that a shard split, a
//! unit's seeds and its checkpoint file name never change between versions.

/// FNV-1a over the parts (each followed by a separator byte, so `["ab", "c"]` and `["a", "bc"]`
/// differ).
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

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a's published test vectors (the 64-bit offset basis and "a"), with our separator
    /// byte 0xff folded in by hand.
    #[test]
    fn is_fnv_1a_with_a_separator() {
        let fnv = |bytes: &[u8]| {
            bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            })
        };
        // FNV-1a 64 of "a" is 0xaf63dc4c8601ec8c (the reference implementation's vector).
        assert_eq!(fnv(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(stable_hash(&["a"]), fnv(b"a\xff"));
        assert_eq!(stable_hash(&[]), 0xcbf2_9ce4_8422_2325);
        assert_ne!(stable_hash(&["ab", "c"]), stable_hash(&["a", "bc"]));
    }
}
