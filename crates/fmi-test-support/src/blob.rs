//! Crafting serialized FMU states (a master could produce any of these; the checksum is not
//! a security feature). Everything goes through `rijke_fmi_export::core::snapshot` and
//! `core::hash::checksum64`.
//!
//! Header layout (see `core::snapshot`): magic (8), format version (4), GUID/token length
//! (4) and bytes, payload length (8) and payload, FNV-1a 64 checksum (8).

use rijke_fmi_export::core::hash::checksum64;
use rijke_fmi_export::core::snapshot::{self, Snapshot};
use rijke_fmi_export::Layout;

pub use rijke_fmi_export::core::snapshot::{MAGIC_FMI2, MAGIC_FMI3};

/// Parse a valid blob of the FMU with `magic`, `token` and `layout` (panics if invalid).
pub fn decode(blob: &[u8], magic: &[u8; 8], token: &str, layout: &Layout) -> Snapshot {
    snapshot::deserialize(blob, magic, token, layout).expect("valid blob")
}

/// Serialize a snapshot for the FMU with `magic` and `token`.
pub fn encode(s: &Snapshot, magic: &[u8; 8], token: &str) -> Vec<u8> {
    snapshot::serialize(s, magic, token)
}

/// Decode, edit, encode again (valid header and checksum).
pub fn craft(
    blob: &[u8],
    magic: &[u8; 8],
    token: &str,
    layout: &Layout,
    edit: impl FnOnce(&mut Snapshot),
) -> Vec<u8> {
    let mut s = decode(blob, magic, token, layout);
    edit(&mut s);
    encode(&s, magic, token)
}

/// Recompute the trailing checksum after an edit of the bytes before it.
pub fn fix_checksum(blob: &mut [u8]) {
    let n = blob.len();
    let sum = checksum64(&blob[..n - 8]);
    blob[n - 8..].copy_from_slice(&sum.to_le_bytes());
}

/// The same bytes under another GUID/token of the same length (all `'0'`), checksum
/// recomputed: a state of "another FMU".
pub fn with_foreign_token(blob: &[u8]) -> Vec<u8> {
    let mut b = blob.to_vec();
    let gl = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
    b[16..16 + gl].copy_from_slice(&vec![b'0'; gl]);
    fix_checksum(&mut b);
    b
}

/// The same bytes under another magic (the other FMI version's), checksum recomputed.
pub fn with_magic(blob: &[u8], magic: &[u8; 8]) -> Vec<u8> {
    let mut b = blob.to_vec();
    b[..8].copy_from_slice(magic);
    fix_checksum(&mut b);
    b
}

/// Trailing bytes after the payload (checksum recomputed): rejected as trailing garbage.
pub fn with_trailing_byte(blob: &[u8]) -> Vec<u8> {
    let n = blob.len();
    let mut b = blob[..n - 8].to_vec();
    b.push(0);
    b.extend_from_slice(&[0; 8]);
    fix_checksum(&mut b);
    b
}
