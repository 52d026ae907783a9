//! Resident memory of the test process.

use std::ffi::c_int;

/// Resident set size in pages (/proc/self/statm, second field).
pub fn rss_pages() -> usize {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    s.split_whitespace().nth(1).unwrap().parse().unwrap()
}

extern "C" {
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
