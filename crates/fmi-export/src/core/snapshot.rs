//! FMU state snapshots and their serialized form.
//!
//! # Serialized format (version 1, all integers little-endian)
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `b"RJKFMI2S"` (FMI 2.0 face) or `b"RJKFMI3S"` (FMI 3.0 face) |
//! | 4 | format version (`u32`, = 1) |
//! | 4 + n | GUID length (`u32`) and GUID (UTF-8) of the FMU that wrote it |
//! | 8 | payload length (`u64`) |
//! | payload | layer state, variable values, model bytes (see [`encode_payload`]) |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Deserialization checks magic, version, GUID, lengths, checksum, and then every field of the
//! payload (state code, value count and types against the variable layout, UTF-8 strings,
//! no trailing bytes), so a truncated, corrupted or foreign blob is rejected.

use super::hash::checksum64;
use super::machine::State;
use super::model::Experiment;
use super::vars::{Layout, Value};

/// Magic of the FMI 2.0 face's serialized states.
pub const MAGIC_FMI2: &[u8; 8] = b"RJKFMI2S";
/// Magic of the FMI 3.0 face's serialized states.
pub const MAGIC_FMI3: &[u8; 8] = b"RJKFMI3S";
pub const FORMAT_VERSION: u32 = 1;

/// Layer state saved with an FMU state.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerState {
    pub state: State,
    pub time: f64,
    pub experiment: Experiment,
    pub last_successful_time: f64,
    pub terminate_requested: bool,
}

/// What GetFMUstate hands out (boxed, behind the opaque FMU-state pointer).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub layer: LayerState,
    /// One value per value reference, in order.
    pub values: Vec<Value>,
    /// [`CoSimModel::save_state`](crate::CoSimModel::save_state).
    pub model: Vec<u8>,
}

/// Check that `values` fit the layout (count and types) and that every Real is finite (a
/// restored NaN/Inf would otherwise be handed out by fmi2GetReal or fed to the model).
pub fn check_values(layout: &Layout, values: &[Value]) -> Result<(), String> {
    if values.len() != layout.scalars.len() {
        return Err(format!(
            "state has {} variables, the FMU has {}",
            values.len(),
            layout.scalars.len()
        ));
    }
    for (vr, v) in values.iter().enumerate() {
        let (d, e) = layout.lookup(vr as u32).ok_or("bad layout")?;
        if d.kind != v.kind() {
            return Err(format!(
                "state value {vr} is a {}, variable '{}' is a {}",
                v.kind().name(),
                d.element_name(e),
                d.kind.name()
            ));
        }
        if let Value::Real(x) = v {
            if !x.is_finite() {
                return Err(format!(
                    "state value {vr} (variable '{}') is {x}, not finite",
                    d.element_name(e)
                ));
            }
        }
    }
    Ok(())
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            Some(x) => {
                self.u8(1);
                self.f64(x);
            }
            None => self.u8(0),
        }
    }
    fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
}

struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or_else(|| format!("truncated at byte {}", self.pos))?;
        let s = &self.data[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn u64(&mut self) -> Result<u64, String> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("invalid boolean byte {b}")),
        }
    }
    fn opt_f64(&mut self) -> Result<Option<f64>, String> {
        Ok(if self.bool()? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = usize::try_from(self.u64()?).map_err(|_| "length overflow".to_string())?;
        self.take(n)
    }
    fn finish(&self) -> Result<(), String> {
        if self.pos == self.data.len() {
            Ok(())
        } else {
            Err(format!("{} trailing bytes", self.data.len() - self.pos))
        }
    }
}

/// Payload: state (u8), time, start time, stop time (flag + f64), tolerance (flag + f64),
/// last successful time, terminate flag (u8), number of values (u32), each value as type tag
/// (u8: 0 Real f64, 1 Integer i32, 2 Boolean u8, 3 String length-prefixed UTF-8), model bytes
/// (u64 length + bytes).
pub fn encode_payload(s: &Snapshot) -> Vec<u8> {
    let mut w = Writer(Vec::new());
    w.u8(s.layer.state as u8);
    w.f64(s.layer.time);
    w.f64(s.layer.experiment.start_time);
    w.opt_f64(s.layer.experiment.stop_time);
    w.opt_f64(s.layer.experiment.tolerance);
    w.f64(s.layer.last_successful_time);
    w.u8(s.layer.terminate_requested as u8);
    w.u32(s.values.len() as u32);
    for v in &s.values {
        match v {
            Value::Real(x) => {
                w.u8(0);
                w.f64(*x);
            }
            Value::Integer(x) => {
                w.u8(1);
                w.u32(*x as u32);
            }
            Value::Boolean(x) => {
                w.u8(2);
                w.u8(*x as u8);
            }
            Value::String(x) => {
                w.u8(3);
                w.bytes(x.as_bytes());
            }
        }
    }
    w.bytes(&s.model);
    w.0
}

fn decode_payload(data: &[u8], layout: &Layout) -> Result<Snapshot, String> {
    let mut r = Reader { data, pos: 0 };
    let code = r.u8()?;
    let state = State::from_u8(code)
        .filter(|s| !matches!(s, State::StepInProgress | State::Error | State::Fatal))
        .ok_or_else(|| format!("invalid state code {code}"))?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let stop_time = r.opt_f64()?;
    let tolerance = r.opt_f64()?;
    let last_successful_time = r.f64()?;
    let terminate_requested = r.bool()?;
    let n = r.u32()? as usize;
    if n != layout.scalars.len() {
        return Err(format!(
            "state has {n} variables, the FMU has {}",
            layout.scalars.len()
        ));
    }
    let mut values = Vec::with_capacity(n);
    for _ in 0..n {
        values.push(match r.u8()? {
            0 => Value::Real(r.f64()?),
            1 => Value::Integer(r.u32()? as i32),
            2 => Value::Boolean(r.bool()?),
            3 => Value::String(
                String::from_utf8(r.bytes()?.to_vec()).map_err(|_| "invalid UTF-8 string")?,
            ),
            t => return Err(format!("invalid value tag {t}")),
        });
    }
    check_values(layout, &values)?;
    let model = r.bytes()?.to_vec();
    r.finish()?;
    Ok(Snapshot {
        layer: LayerState {
            state,
            time,
            experiment: Experiment {
                tolerance,
                start_time,
                stop_time,
            },
            last_successful_time,
            terminate_requested,
        },
        values,
        model,
    })
}

/// The full serialized form (header, payload, checksum).
pub fn serialize(s: &Snapshot, magic: &[u8; 8], guid: &str) -> Vec<u8> {
    let payload = encode_payload(s);
    let mut w = Writer(Vec::with_capacity(payload.len() + 64));
    w.0.extend_from_slice(magic);
    w.u32(FORMAT_VERSION);
    w.u32(guid.len() as u32);
    w.0.extend_from_slice(guid.as_bytes());
    w.bytes(&payload);
    let sum = checksum64(&w.0);
    w.u64(sum);
    w.0
}

/// Parse and validate a serialized state for the FMU with `magic`, `guid` and `layout`.
pub fn deserialize(
    data: &[u8],
    magic: &[u8; 8],
    guid: &str,
    layout: &Layout,
) -> Result<Snapshot, String> {
    if data.len() < magic.len() + 4 + 4 + 8 + 8 {
        return Err(format!("too short ({} bytes)", data.len()));
    }
    let (body, sum) = data.split_at(data.len() - 8);
    let mut r = Reader { data: body, pos: 0 };
    if r.take(8)? != magic {
        return Err("not a serialized FMU state of this layer and FMI version (bad magic)".into());
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "unsupported format version {version} (expected {FORMAT_VERSION})"
        ));
    }
    let glen = r.u32()? as usize;
    let g = r.take(glen)?;
    let mut s = [0u8; 8];
    s.copy_from_slice(sum);
    if u64::from_le_bytes(s) != checksum64(body) {
        return Err("checksum mismatch (corrupted data)".into());
    }
    if g != guid.as_bytes() {
        return Err(format!(
            "state belongs to another FMU (GUID {}, expected {guid})",
            String::from_utf8_lossy(g)
        ));
    }
    let payload = r.bytes()?;
    r.finish()?;
    decode_payload(payload, layout)
}
