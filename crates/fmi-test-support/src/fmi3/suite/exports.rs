//! Exports and instantiation.

use super::subject::Subject;
use crate::fmi3::{
    instantiate_raw, instantiate_with, record, Fmu, InstantiateArgs, Recorder, ERROR, OK,
};
use std::ffi::{c_void, CStr, CString};
use std::ptr;

/// Every function of `fmi3Functions.h` is exported; GetVersion; Model Exchange and
/// Scheduled Execution instantiation return NULL with a message.
pub fn exports(s: &Subject) {
    let lib = crate::build::library(&s.so);
    assert_eq!(rijke_fmi_sys::fmi3::Functions::SYMBOLS.len(), 75);
    for name in rijke_fmi_sys::fmi3::Functions::SYMBOLS {
        // SAFETY: only checks that the symbol exists.
        let sym = unsafe { lib.get::<*const c_void>(name.as_bytes()) };
        assert!(sym.is_ok(), "{}: missing {name}", s.name);
    }
    let a = s.api();
    // SAFETY: a static string.
    let v = unsafe { CStr::from_ptr((a.get_version)()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
    let rec = Recorder::default();
    let env = &rec as *const Recorder as *mut c_void;
    let name = CString::new("x").unwrap();
    let tok = CString::new(s.token.clone()).unwrap();
    // SAFETY: valid strings and callbacks; the environment is `rec`.
    unsafe {
        let me = (a.instantiate_model_exchange)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            Some(record),
        );
        assert!(me.is_null());
        let se = (a.instantiate_scheduled_execution)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            Some(record),
            None,
            None,
            None,
        );
        assert!(se.is_null());
        // Without a logger: NULL, silently.
        let me = (a.instantiate_model_exchange)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            None,
        );
        assert!(me.is_null());
    }
    for f in [
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateScheduledExecution",
    ] {
        assert!(rec.contains(&[f, "not supported"]), "{f}: {}", rec.dump());
    }
}

/// fmi3InstantiateCoSimulation with bad arguments: NULL and a message, never a crash; a
/// NULL logger is legal (the instance works silently).
pub fn instantiate_arguments(s: &Subject) {
    let a = s.api();
    let res = s.res3();
    let base = InstantiateArgs::new(&s.token, res.as_deref());
    let cases: Vec<(&str, InstantiateArgs, &str)> = vec![
        (
            "NULL name",
            InstantiateArgs {
                name: None,
                ..base.clone()
            },
            "instanceName",
        ),
        (
            "empty name",
            InstantiateArgs {
                name: Some(""),
                ..base.clone()
            },
            "instanceName",
        ),
        (
            "wrong token",
            InstantiateArgs {
                token: Some("{wrong}"),
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "NULL token",
            InstantiateArgs {
                token: None,
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "FMI 2.0 GUID as token",
            InstantiateArgs {
                token: Some(&s.guid),
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "eventModeUsed",
            InstantiateArgs {
                event_mode_used: true,
                ..base.clone()
            },
            "eventModeUsed",
        ),
        (
            "required intermediate variables",
            InstantiateArgs {
                required_intermediate: &[1, 2],
                ..base.clone()
            },
            "intermediate",
        ),
    ];
    for (what, args, needle) in cases {
        let rec = Recorder::default();
        let c = instantiate_with(&a, &args, &rec);
        assert!(c.is_null(), "{what}: must return NULL");
        assert!(
            rec.contains(&["fmi3InstantiateCoSimulation", needle]),
            "{what}: {}",
            rec.dump()
        );
        assert!(rec.take().iter().all(|e| e.status == ERROR));
        // the same without a logger: NULL, no crash
        let c = instantiate_with(
            &a,
            &InstantiateArgs {
                with_logger: false,
                ..args
            },
            &rec,
        );
        assert!(c.is_null(), "{what} (no logger): must return NULL");
    }
    // earlyReturnAllowed is accepted (the FMU never returns early).
    let rec = Box::<Recorder>::default();
    let c = instantiate_with(
        &a,
        &InstantiateArgs {
            early_return_allowed: true,
            ..base.clone()
        },
        &rec,
    );
    assert!(!c.is_null(), "{}", rec.dump());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    f.init();
    assert_eq!(s.run(&f, 0.0, 0, 3).0, s.reference(3));
    drop(f);
    // No logger: works, and errors are silent.
    let rec = Box::<Recorder>::default();
    let c = instantiate_with(
        &a,
        &InstantiateArgs {
            with_logger: false,
            ..base.clone()
        },
        &rec,
    );
    assert!(!c.is_null());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    assert_eq!(f.step(0.0, s.h), ERROR);
    assert!(f.rec.take().is_empty());
    assert_eq!(f.reset(), OK);
    f.init();
    assert_eq!(s.run(&f, 0.0, 0, 3).0, s.reference(3));
    // loggingOn = false: events are silent, errors are still reported.
    let (c, rec) = instantiate_raw(&a, &s.token, res.as_deref(), false);
    assert!(!c.is_null());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    f.init();
    assert!(f.rec.take().iter().all(|e| e.status != OK));
    assert_eq!(f.exit(), ERROR);
    assert!(f
        .rec
        .contains(&["fmi3ExitInitializationMode", "illegal call"]));
    // FreeInstance(NULL) is a no-op.
    // SAFETY: NULL is allowed.
    unsafe { (a.free_instance)(ptr::null_mut()) };
}
