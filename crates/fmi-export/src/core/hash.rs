//! The two hashes of the layer: the 64-bit checksum of serialized FMU states (FNV-1a, from
//! the `fnv` crate) and the 128-bit FNV-1a behind the FMI 2.0 GUID and the FMI 3.0
//! instantiation token (`fnv` has no 128-bit variant).

use std::hash::Hasher;

/// FNV-1a 64 of `data`.
pub fn checksum64(data: &[u8]) -> u64 {
    let mut h = fnv::FnvHasher::default();
    h.write(data);
    h.finish()
}

/// FNV-1a 128 of `data`.
pub fn fnv1a128(data: &[u8]) -> u128 {
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for &b in data {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
    }
    h
}

/// `{8-4-4-4-12}` hex of the FNV-1a 128 of `text`: the GUID / instantiation token of a
/// description serialized without it.
pub fn token_of(text: &str) -> String {
    let x = format!("{:032x}", fnv1a128(text.as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn fnv1a_reference_values() {
        // Published FNV-1a test vectors.
        assert_eq!(super::checksum64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(super::checksum64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(
            super::fnv1a128(b"a"),
            0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964
        );
    }
}
