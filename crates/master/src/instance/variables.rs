//! Getting and setting variable values, by value reference and by name.

use super::{b2, Instance};
use crate::description::{Value, VarType};
use crate::error::{Error, Result};
use crate::library::{c_string, Api};
use rijke_fmi_sys::fmi2::fmi2False;
use std::ffi::{c_char, c_int, CString};

impl Instance {
    fn check_len(&self, function: &str, vrs: &[u32], n: usize) -> Result<()> {
        if matches!(self.api, Api::V2(_)) && vrs.len() != n {
            return Err(Error::Config(format!(
                "{}: {function}: {} value references but room for {n} values",
                self.name,
                vrs.len()
            )));
        }
        Ok(())
    }

    /// GetReal / GetFloat64 into `out` (FMI 2.0: one value per reference; FMI 3.0: all
    /// elements of each).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        let function = fname!(self.api, "fmi2GetReal", "fmi3GetFloat64");
        self.check_len(function, vrs, out.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)
    }

    /// The number of values `vrs` transfer.
    fn count(&self, vrs: &[u32]) -> usize {
        match self.api {
            Api::V2(_) => vrs.len(),
            Api::V3(_) => {
                let d = self.fmu.description();
                vrs.iter()
                    .map(|vr| {
                        d.variables
                            .iter()
                            .find(|v| v.value_reference == *vr)
                            .map_or(1, |v| v.count() as usize)
                    })
                    .sum()
            }
        }
    }

    /// GetReal / GetFloat64.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.count(vrs)];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// SetReal / SetFloat64.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetReal", "fmi3SetFloat64");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `values` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(f) => (f.set_float64)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        };
        self.check(function, s)
    }

    /// GetInteger / GetInt32.
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let function = fname!(self.api, "fmi2GetInteger", "fmi3GetInt32");
        let mut out = vec![0; self.count(vrs)];
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_int32)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)?;
        Ok(out)
    }

    /// SetInteger / SetInt32.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetInteger", "fmi3SetInt32");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `values` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(f) => (f.set_int32)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        };
        self.check(function, s)
    }

    /// GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let function = fname!(self.api, "fmi2GetBoolean", "fmi3GetBoolean");
        let n = self.count(vrs);
        self.clear_messages();
        let (s, out) = match &self.api {
            Api::V2(f) => {
                let mut out = vec![fmi2False; n];
                // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
                let s =
                    unsafe { (f.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                (s, out.into_iter().map(|b| b != fmi2False).collect())
            }
            Api::V3(f) => {
                // Read as bytes: a byte other than 0/1 from the FMU is then no UB.
                let mut out = vec![0u8; n];
                // SAFETY: as above.
                let s = unsafe {
                    (f.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n)
                };
                (s, out.into_iter().map(|b| b != 0).collect())
            }
        };
        self.check(function, s)?;
        Ok(out)
    }

    /// SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetBoolean", "fmi3SetBoolean");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        let s = match &self.api {
            Api::V2(f) => {
                let raw: Vec<c_int> = values.iter().map(|&b| b2(b)).collect();
                // SAFETY: `c` is live; `vrs` and `raw` hold the lengths passed.
                unsafe { (f.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), raw.as_ptr()) }
            }
            // SAFETY: as above.
            Api::V3(f) => unsafe {
                (f.set_boolean)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                )
            },
        };
        self.check(function, s)
    }

    /// GetString (copied out immediately: the FMU's buffers are only valid until the next
    /// call).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let function = fname!(self.api, "fmi2GetString", "fmi3GetString");
        let mut out: Vec<*const c_char> = vec![std::ptr::null(); self.count(vrs)];
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)?;
        // SAFETY: after OK each pointer is NULL or a NUL-terminated string owned by the
        // FMU, valid until the next call into it; copied here.
        Ok(out.into_iter().map(|p| unsafe { c_string(p) }).collect())
    }

    /// SetString.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetString", "fmi3SetString");
        self.check_len(function, vrs, values.len())?;
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::Config(format!("{}: a string value contains a NUL byte", self.name))
            })?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `ptrs` hold the lengths passed, the strings outlive
        // the call (the FMU copies them).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()),
                Api::V3(f) => {
                    (f.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), ptrs.len())
                }
            }
        };
        self.check(function, s)
    }

    /// Read the scalar `name` (any type; an element of an FMI 3.0 array is read with its
    /// array).
    pub fn get(&mut self, name: &str) -> Result<Value> {
        let v = self.variable(name)?.clone();
        let (vr, k) = (v.value_reference, v.index() as usize);
        Ok(match v.var_type {
            VarType::Real => Value::Real(self.get_real(&[vr])?[k]),
            VarType::Integer | VarType::Enumeration => Value::Integer(self.get_integer(&[vr])?[k]),
            VarType::Boolean => Value::Boolean(self.get_boolean(&[vr])?[k]),
            VarType::String => Value::String(self.get_string(&[vr])?.swap_remove(k)),
            VarType::Unsupported(t) => return Err(unsupported(&self.name, name, t)),
        })
    }

    /// Write the scalar `name`; the value's type must match the variable's (an Integer is
    /// accepted for a Real). An element of an FMI 3.0 array is written with its array (the
    /// other elements keep their current values).
    pub fn set(&mut self, name: &str, value: &Value) -> Result<()> {
        let v = self.variable(name)?.clone();
        let (vr, k) = (v.value_reference, v.index() as usize);
        let whole = v.element.is_some();
        let mismatch = || {
            Error::Config(format!(
                "{}.{name} is a {:?} variable, cannot set it to {value:?}",
                self.name, v.var_type
            ))
        };
        match (v.var_type, value) {
            (VarType::Real, Value::Real(_) | Value::Integer(_)) => {
                let x = value.as_f64().expect("numeric");
                let mut all = if whole {
                    self.get_real(&[vr])?
                } else {
                    vec![0.0]
                };
                all[k] = x;
                self.set_real(&[vr], &all)
            }
            (VarType::Integer | VarType::Enumeration, Value::Integer(i)) => {
                let mut all = if whole {
                    self.get_integer(&[vr])?
                } else {
                    vec![0]
                };
                all[k] = *i;
                self.set_integer(&[vr], &all)
            }
            (VarType::Boolean, Value::Boolean(b)) => {
                let mut all = if whole {
                    self.get_boolean(&[vr])?
                } else {
                    vec![false]
                };
                all[k] = *b;
                self.set_boolean(&[vr], &all)
            }
            (VarType::String, Value::String(s)) => {
                let mut all = if whole {
                    self.get_string(&[vr])?
                } else {
                    vec![String::new()]
                };
                all[k] = s.clone();
                let refs: Vec<&str> = all.iter().map(String::as_str).collect();
                self.set_string(&[vr], &refs)
            }
            (VarType::Unsupported(t), _) => Err(unsupported(&self.name, name, t)),
            _ => Err(mismatch()),
        }
    }
}

fn unsupported(instance: &str, name: &str, t: &str) -> Error {
    Error::Config(format!(
        "{instance}.{name}: variables of type {t} are not supported by this master"
    ))
}
