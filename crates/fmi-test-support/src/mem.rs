//! Resident memory of the test process.

use std::ffi::c_int;

/// Resident set size in pages (/proc/self/statm, second field).
pub fn rss_pages() -> usize {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    s.split_whitespace().nth(1).unwrap().parse().unwrap()
}

extern "C" {
    /// glibc: set an allocator parameter.
    fn mallopt(param: c_int, value: c_int) -> c_int;
    /// glibc: return free heap memory to the system (so that RSS measures live memory, not
    /// the allocator's retained free lists).
    fn malloc_trim(pad: usize) -> c_int;
}

/// Resident set size in pages after `malloc_trim(0)`.
pub fn rss_pages_trimmed() -> usize {
    // SAFETY: plain glibc call without pointers.
    unsafe { malloc_trim(0) };
    rss_pages()
}

pub fn page_size() -> usize {
    4096
}

/// glibc's `M_MMAP_THRESHOLD` (malloc.h).
const M_MMAP_THRESHOLD: c_int = -3;

/// Fixes glibc's mmap threshold at its initial 128 KiB. By default glibc raises it to the size
/// of each freed mmapped block (up to 32 MiB), so after some cycles a plant build's
/// multi-MB transient workspaces move from mmap onto the heap once, and the RSS floor steps up
/// by several MB (seen: +7 MB within 100 cycles in some environments, 0 in others, both flat
/// afterwards). That step is the allocator's, not a leak; with the threshold fixed a leak is
/// what raises the floor.
pub fn fix_mmap_threshold() {
    // SAFETY: plain glibc call without pointers; called before the cycles allocate.
    let ok = unsafe { mallopt(M_MMAP_THRESHOLD, 128 * 1024) };
    assert_eq!(ok, 1, "mallopt(M_MMAP_THRESHOLD) failed");
}
