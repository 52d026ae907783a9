//! Stepping: DoStep and the status queries after it.

use super::{b2, Instance};
use crate::error::Result;
use crate::library::Api;
use rijke_fmi_sys::fmi2::{fmi2False, fmi2StatusKind};
use std::ffi::c_int;

impl Instance {
    /// DoStep(t, h): on success the master time becomes `t + h`. Discard is an error like
    /// Error.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        // Promise not to roll back only when no saved state could be used for it.
        let no_prior = self.live_states.is_empty();
        self.clear_messages();
        let (function, s) = match &self.api {
            // SAFETY: `c` is live; plain value arguments.
            Api::V2(f) => ("fmi2DoStep", unsafe {
                (f.do_step)(self.c, t, h, b2(no_prior))
            }),
            Api::V3(f) => {
                let (mut event, mut term, mut early) = (0u8, 0u8, 0u8);
                let mut last = t;
                // SAFETY: `c` is live; the out arguments are valid, writable locals.
                let s = unsafe {
                    (f.do_step)(
                        self.c, t, h, no_prior, &mut event, &mut term, &mut early, &mut last,
                    )
                };
                self.terminate_requested = term != 0;
                self.last_successful_time = last;
                ("fmi3DoStep", s)
            }
        };
        self.check(function, s)?;
        self.time = t + h;
        Ok(())
    }

    /// The time up to which the last step succeeded (FMI 2.0
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, FMI 3.0 DoStep's `lastSuccessfulTime`).
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let Api::V2(f) = &self.api else {
            return Ok(self.last_successful_time);
        };
        let mut t = 0.0;
        self.clear_messages();
        // SAFETY: `c` is live; `t` is a valid out pointer.
        let s = unsafe {
            (f.get_real_status)(
                self.c,
                fmi2StatusKind::fmi2LastSuccessfulTime as c_int,
                &mut t,
            )
        };
        self.check("fmi2GetRealStatus", s)?;
        Ok(t)
    }

    /// Whether the FMU asked to end the simulation (FMI 2.0
    /// `fmi2GetBooleanStatus(fmi2Terminated)`, FMI 3.0 DoStep's `terminateSimulation`).
    pub fn terminated_status(&mut self) -> Result<bool> {
        let Api::V2(f) = &self.api else {
            return Ok(self.terminate_requested);
        };
        let mut b = fmi2False;
        self.clear_messages();
        // SAFETY: `c` is live; `b` is a valid out pointer.
        let s = unsafe {
            (f.get_boolean_status)(self.c, fmi2StatusKind::fmi2Terminated as c_int, &mut b)
        };
        self.check("fmi2GetBooleanStatus", s)?;
        Ok(b != fmi2False)
    }
}
