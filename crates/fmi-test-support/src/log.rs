//! The log recorder both versions' callbacks write into (the instance environment points
//! to it).

use std::ffi::c_int;
use std::sync::Mutex;

/// One log message.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The status as the FMU passed it (`fmi2Status` / `fmi3Status` as `int`).
    pub status: c_int,
    pub category: String,
    pub msg: String,
}

/// The messages of one instance (or of failed instantiations).
#[derive(Default)]
pub struct Recorder {
    pub entries: Mutex<Vec<Entry>>,
}

/// Error status code, the same in both versions.
const ERROR: c_int = 3;

impl Recorder {
    pub fn push(&self, e: Entry) {
        self.entries.lock().unwrap().push(e);
    }
    pub fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
    pub fn clear(&self) {
        self.entries.lock().unwrap().clear();
    }
    /// Some entry contains all `needles`.
    pub fn contains(&self, needles: &[&str]) -> bool {
        self.entries
            .lock()
            .unwrap()
            .iter()
            .any(|e| needles.iter().all(|n| e.msg.contains(n)))
    }
    /// The last 8 entries, for assertion messages.
    pub fn dump(&self) -> String {
        let e = self.entries.lock().unwrap();
        let n = e.len();
        format!("{:#?}", &e[n.saturating_sub(8)..])
    }
    /// The messages with status Error or worse.
    pub fn errors(&self) -> Vec<String> {
        self.entries
            .lock()
            .unwrap()
            .iter()
            .filter(|e| e.status >= ERROR)
            .map(|e| e.msg.clone())
            .collect()
    }
}
