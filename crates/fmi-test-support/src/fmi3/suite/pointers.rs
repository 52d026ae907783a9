//! NULL pointers.

use super::assert::assert_rejected;
use super::states::{call_valid, matrix_functions};
use super::subject::Subject;
use crate::fmi3::{fmi3FMUState, fmi3String, len_of, Fmu, ERROR, OK};
use std::ffi::c_int;
use std::ptr;

/// NULL instance for every instance function, NULL arrays and NULL out pointers.
pub fn null_pointers(s: &Subject) {
    let a = s.api();
    let blob = s.fmu().snapshot_bytes();
    // NULL instance: Error, no crash (there is no instance to log to).
    let null = Fmu {
        api: a,
        c: ptr::null_mut(),
        rec: Box::default(),
        layout: s.layout,
    };
    for func in matrix_functions() {
        if matches!(func, "fmi3GetVersion" | "fmi3FreeInstance") {
            continue;
        }
        let mut saved: fmi3FMUState = ptr::null_mut();
        let r = call_valid(s, &null, func, 0.0, &mut saved, &blob);
        assert_eq!(r, ERROR, "{func}(NULL instance)");
    }
    drop(null);
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let vout = s.vr(s.outputs[0]);
    let n_out = len_of(s.layout, vout);
    let v = [vout];
    let x = vec![0.0; n_out];
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    type Case<'a> = (&'a str, &'a str, Box<dyn Fn(&Fmu) -> c_int + 'a>);
    let cases: Vec<Case> = vec![
        (
            "GetFloat64 NULL valueReferences",
            "fmi3GetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float64)(f.c, ptr::null(), 1, x.clone().as_mut_ptr(), n_out) }
            }),
        ),
        (
            "GetFloat64 NULL values",
            "fmi3GetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float64)(f.c, v.as_ptr(), 1, ptr::null_mut(), n_out) }
            }),
        ),
        (
            "SetFloat64 NULL values",
            "fmi3SetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_float64)(f.c, v.as_ptr(), 1, ptr::null(), n_out) }
            }),
        ),
        (
            "SetFloat64 NULL valueReferences",
            "fmi3SetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_float64)(f.c, ptr::null(), 1, x.as_ptr(), n_out) }
            }),
        ),
        (
            "GetInt32 NULL values",
            "fmi3GetInt32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_int32)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetInt32 NULL values",
            "fmi3SetInt32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_int32)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "GetBoolean NULL values",
            "fmi3GetBoolean",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_boolean)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetBoolean NULL values",
            "fmi3SetBoolean",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_boolean)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "GetString NULL values",
            "fmi3GetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_string)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetString NULL values",
            "fmi3SetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_string)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "SetString NULL string",
            "fmi3SetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let p: [fmi3String; 1] = [ptr::null()];
                    (f.api.set_string)(f.c, v.as_ptr(), 1, p.as_ptr(), 1)
                }
            }),
        ),
        (
            "GetFloat32 NULL values",
            "fmi3GetFloat32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float32)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "GetBinary NULL values",
            "fmi3GetBinary",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.get_binary)(f.c, v.as_ptr(), 1, ptr::null_mut(), ptr::null_mut(), 1)
                }
            }),
        ),
        (
            "SetBinary NULL values",
            "fmi3SetBinary",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_binary)(f.c, v.as_ptr(), 1, ptr::null(), ptr::null(), 1) }
            }),
        ),
        (
            "SetDebugLogging NULL categories",
            "fmi3SetDebugLogging",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_debug_logging)(f.c, true, 2, ptr::null()) }
            }),
        ),
        (
            "SetDebugLogging NULL category name",
            "fmi3SetDebugLogging",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let p: [fmi3String; 1] = [ptr::null()];
                    (f.api.set_debug_logging)(f.c, true, 1, p.as_ptr())
                }
            }),
        ),
        (
            "SetDebugLogging unknown category",
            "unknown log category",
            Box::new(|f: &Fmu| f.debug_logging(true, &["noSuchCategory"])),
        ),
        (
            "GetFMUState NULL pointer",
            "fmi3GetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "GetFMUState foreign *FMUState",
            "fmi3GetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let mut bogus = 8usize as fmi3FMUState;
                    (f.api.get_fmu_state)(f.c, &mut bogus)
                }
            }),
        ),
        (
            "SetFMUState NULL",
            "fmi3SetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "SetFMUState not a state of this instance",
            "fmi3SetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_fmu_state)(f.c, 8usize as fmi3FMUState) }
            }),
        ),
        (
            "FreeFMUState NULL pointer",
            "fmi3FreeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.free_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "SerializedFMUStateSize NULL size",
            "fmi3SerializedFMUStateSize",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialized_fmu_state_size)(f.c, st, ptr::null_mut()) }
            }),
        ),
        (
            "SerializedFMUStateSize NULL state",
            "fmi3SerializedFMUStateSize",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialized_fmu_state_size)(f.c, ptr::null_mut(), &mut 0) }
            }),
        ),
        (
            "SerializeFMUState NULL data",
            "fmi3SerializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialize_fmu_state)(f.c, st, ptr::null_mut(), 1 << 24) }
            }),
        ),
        (
            "SerializeFMUState too small",
            "too small",
            Box::new(|f: &Fmu| f.serialize_into(st, 10)),
        ),
        (
            "DeserializeFMUState NULL data",
            "fmi3DeserializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.deserialize_fmu_state)(f.c, ptr::null(), 100, &mut ptr::null_mut())
                }
            }),
        ),
        (
            "DeserializeFMUState NULL state pointer",
            "fmi3DeserializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.deserialize_fmu_state)(f.c, blob.as_ptr(), blob.len(), ptr::null_mut())
                }
            }),
        ),
        (
            "DoStep NULL out pointers",
            "fmi3DoStep",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.do_step)(
                        f.c,
                        t,
                        s.h,
                        false,
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                    )
                }
            }),
        ),
    ];
    for (what, needle, call) in &cases {
        // each case from StepMode at time t, through the saved state
        assert_eq!(f.set_state(st), OK, "{what}: {}", f.rec.dump());
        f.rec.clear();
        let r = call(&f);
        assert_rejected(&f, r, &[needle], what);
    }
    drop(cases);
    // NULL arrays with zero lengths are fine.
    assert_eq!(f.set_state(st), OK);
    // SAFETY: zero-length arrays are not touched.
    unsafe {
        assert_eq!((a.get_float64)(f.c, ptr::null(), 0, ptr::null_mut(), 0), OK);
        assert_eq!((a.set_float64)(f.c, ptr::null(), 0, ptr::null(), 0), OK);
        assert_eq!((a.get_string)(f.c, ptr::null(), 0, ptr::null_mut(), 0), OK);
        assert_eq!((a.set_debug_logging)(f.c, true, 0, ptr::null()), OK);
        let mut z: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            (a.free_fmu_state)(f.c, &mut z),
            OK,
            "FreeFMUState(&NULL) is a no-op"
        );
    }
    // and the instance continues as if nothing had happened
    let (after, _) = s.run(&f, t, 2, 3);
    assert_eq!(after, s.reference(5)[2 * s.n_out()..].to_vec());
    assert_eq!(f.free_state(&mut st), OK);
    s.check_recovery(&f, "after NULL pointers");
}
