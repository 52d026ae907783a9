//! Saved FMU states: get, set, free, serialize, deserialize.

use super::Instance;
use crate::error::{Error, Result, Status};
use crate::library::Api;
use rijke_fmi_sys::fmi2::fmi2FMUstate;
use std::ffi::c_void;

/// A saved FMU state, valid only with the instance that produced it.
/// Freed by [`Instance::free_state`] or when the instance is dropped.
#[derive(Debug)]
pub struct FmuState {
    ptr: *mut c_void,
    owner: u64,
    /// Master time of the snapshot (`None` for a deserialized state).
    time: Option<f64>,
}

impl FmuState {
    /// Simulation time of the snapshot, when known.
    pub fn time(&self) -> Option<f64> {
        self.time
    }
}

impl Instance {
    fn own(&self, state: &FmuState, function: &str) -> Result<()> {
        if state.owner == self.id {
            Ok(())
        } else {
            Err(Error::Config(format!(
                "{}: {function}: the FMU state belongs to another instance",
                self.name
            )))
        }
    }

    /// GetFMUstate: a new snapshot.
    pub fn get_state(&mut self) -> Result<FmuState> {
        let function = fname!(self.api, "fmi2GetFMUstate", "fmi3GetFMUState");
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `p` is NULL, so the FMU allocates a new state.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_fmu_state)(self.c, &mut p),
                Api::V3(f) => (f.get_fmu_state)(self.c, &mut p),
            }
        };
        self.check(function, s)?;
        if p.is_null() {
            return Err(self.null_state(function));
        }
        self.live_states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
            time: Some(self.time),
        })
    }

    fn null_state(&self, function: &'static str) -> Error {
        Error::Fmi {
            instance: self.name.clone(),
            function,
            time: self.time,
            status: Some(Status::Ok),
            messages: vec!["returned OK but no FMU state".to_string()],
        }
    }

    /// SetFMUstate: restore a snapshot of this instance (and its master time).
    pub fn set_state(&mut self, state: &FmuState) -> Result<()> {
        let function = fname!(self.api, "fmi2SetFMUstate", "fmi3SetFMUState");
        self.own(state, function)?;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` was produced by this instance and not freed
        // (checked by ownership; freeing consumes the `FmuState`).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_fmu_state)(self.c, state.ptr),
                Api::V3(f) => (f.set_fmu_state)(self.c, state.ptr),
            }
        };
        self.check(function, s)?;
        match state.time {
            Some(t) => self.time = t,
            None => {
                if let Ok(t) = self.last_successful_time() {
                    self.time = t;
                }
            }
        }
        Ok(())
    }

    /// FreeFMUstate.
    pub fn free_state(&mut self, state: FmuState) -> Result<()> {
        let function = fname!(self.api, "fmi2FreeFMUstate", "fmi3FreeFMUState");
        self.own(&state, function)?;
        self.live_states.retain(|&p| p != state.ptr);
        let mut p = state.ptr;
        self.clear_messages();
        // SAFETY: `c` is live; `p` is a state of this instance, freed once (it left
        // `live_states` and the `FmuState` is consumed).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.free_fmu_state)(self.c, &mut p),
                Api::V3(f) => (f.free_fmu_state)(self.c, &mut p),
            }
        };
        self.check(function, s)
    }

    /// SerializedFMUstateSize + SerializeFMUstate.
    pub fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let (fsize, fser) = match self.api {
            Api::V2(_) => ("fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate"),
            Api::V3(_) => ("fmi3SerializedFMUStateSize", "fmi3SerializeFMUState"),
        };
        self.own(state, fser)?;
        let mut size = 0usize;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` is a live state of this instance.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.serialized_fmu_state_size)(self.c, state.ptr, &mut size),
                Api::V3(f) => (f.serialized_fmu_state_size)(self.c, state.ptr, &mut size),
            }
        };
        self.check(fsize, s)?;
        let mut buf = vec![0u8; size];
        self.clear_messages();
        // SAFETY: `buf` has room for `size` bytes as the FMU requested.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => {
                    (f.serialize_fmu_state)(self.c, state.ptr, buf.as_mut_ptr().cast(), size)
                }
                Api::V3(f) => (f.serialize_fmu_state)(self.c, state.ptr, buf.as_mut_ptr(), size),
            }
        };
        self.check(fser, s)?;
        Ok(buf)
    }

    /// DeSerializeFMUstate: a new state of this instance from serialized bytes.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let function = fname!(
            self.api,
            "fmi2DeSerializeFMUstate",
            "fmi3DeserializeFMUState"
        );
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `bytes` holds `bytes.len()` bytes; `p` is NULL, so the FMU
        // allocates a new state.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => {
                    (f.deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut p)
                }
                Api::V3(f) => {
                    (f.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut p)
                }
            }
        };
        self.check(function, s)?;
        if p.is_null() {
            return Err(self.null_state(function));
        }
        self.live_states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
            time: None,
        })
    }
}
