//! Bad value references and bad values.

use super::assert::assert_rejected;
use super::states::{drive, St};
use super::subject::Subject;
use crate::blob;
use crate::fmi3::{fmi3Binary, fmi3FMUState, len_of, Fmu, OK};
use rijke_fmi_export::{Causality, VarKind, Variability};
use std::ffi::c_int;
use std::ptr;

/// Unknown value references, wrong types, nValues mismatches, setting `time`, the absent
/// types with value references.
pub fn bad_references(s: &Subject) {
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let nd = s.layout.decls.len() as u32;
    let first_of = |k: VarKind| {
        s.layout
            .decls
            .iter()
            .position(|d| d.kind == k)
            .map(|d| d as u32 + 1)
    };
    let real = s.vr(s.outputs[0]);
    let n_real = len_of(s.layout, real);
    let input = s.vr(s.inputs[0]);
    let n_in = len_of(s.layout, input);
    let int = first_of(VarKind::Integer);
    let boolean = first_of(VarKind::Boolean);
    let string = first_of(VarKind::String);
    let mut rows = Vec::new();
    let mut case = |what: &str, needles: &[&str], call: &dyn Fn(&Fmu) -> c_int| {
        assert_eq!(f.set_state(st), OK, "{what}: {}", f.rec.dump());
        f.rec.clear();
        let r = call(&f);
        assert_rejected(&f, r, needles, what);
        rows.push(what.to_string());
    };
    for bad in [nd + 1, nd + 1000, u32::MAX] {
        let b = bad.to_string();
        case(
            "GetFloat64 unknown",
            &["fmi3GetFloat64", "unknown value reference", &b],
            &|f| f.get_f64(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetFloat64 unknown",
            &["fmi3SetFloat64", "unknown value reference", &b],
            &|f| f.set_f64(&[bad], &[0.0]),
        );
        case(
            "GetInt32 unknown",
            &["fmi3GetInt32", "unknown value reference", &b],
            &|f| f.get_i32(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetInt32 unknown",
            &["fmi3SetInt32", "unknown value reference", &b],
            &|f| f.set_i32(&[bad], &[0]),
        );
        case(
            "GetBoolean unknown",
            &["fmi3GetBoolean", "unknown value reference", &b],
            &|f| f.get_bool(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetBoolean unknown",
            &["fmi3SetBoolean", "unknown value reference", &b],
            &|f| f.set_bool(&[bad], &[true]),
        );
        case(
            "GetString unknown",
            &["fmi3GetString", "unknown value reference", &b],
            &|f| f.get_string(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetString unknown",
            &["fmi3SetString", "unknown value reference", &b],
            &|f| f.set_string(&[bad], &["x"]),
        );
    }
    // a valid reference followed by an unknown one: nothing is read or set
    case(
        "GetFloat64 valid + unknown",
        &["unknown value reference"],
        &|f| {
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe {
                let v = [real, nd + 1];
                let mut out = vec![0.0; n_real + 1];
                (f.api.get_float64)(f.c, v.as_ptr(), 2, out.as_mut_ptr(), n_real + 1)
            }
        },
    );
    // wrong types
    let name_of = |vr: u32| s.layout.decls[vr as usize - 1].name;
    let rn = format!("'{}'", name_of(real));
    case(
        "GetInt32 of a Float64",
        &["fmi3GetInt32", &rn, "is a Float64, not a Int32"],
        &|f| {
            let mut out = vec![0i32; n_real];
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe { (f.api.get_int32)(f.c, [real].as_ptr(), 1, out.as_mut_ptr(), n_real) }
        },
    );
    case(
        "GetBoolean of time",
        &["fmi3GetBoolean", "'time'", "Float64"],
        &|f| {
            let mut out = [0u8; 1];
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe { (f.api.get_boolean)(f.c, [0].as_ptr(), 1, out.as_mut_ptr(), 1) }
        },
    );
    case(
        "SetInt32 of a Float64 input",
        &["fmi3SetInt32", "is a Float64, not a Int32"],
        &|f| f.set_i32(&[input], &vec![0; n_in]),
    );
    case(
        "SetString of a Float64 input",
        &["fmi3SetString", "is a Float64, not a String"],
        &|f| f.set_string(&[input], &vec!["1"; n_in]),
    );
    if let Some(int) = int {
        let n = format!("'{}'", name_of(int));
        case(
            "GetFloat64 of an Int32",
            &["fmi3GetFloat64", &n, "is a Int32, not a Float64"],
            &|f| f.get_f64(&[int]).err().unwrap_or(OK),
        );
        case(
            "SetBoolean of an Int32",
            &["fmi3SetBoolean", &n, "not a Boolean"],
            &|f| f.set_bool(&[int], &[true]),
        );
    }
    if let Some(b) = boolean {
        let n = format!("'{}'", name_of(b));
        case(
            "GetInt32 of a Boolean",
            &["fmi3GetInt32", &n, "is a Boolean, not a Int32"],
            &|f| f.get_i32(&[b]).err().unwrap_or(OK),
        );
        case(
            "SetFloat64 of a Boolean",
            &["fmi3SetFloat64", &n, "not a Float64"],
            &|f| f.set_f64(&[b], &[1.0]),
        );
    }
    if let Some(sv) = string {
        let n = format!("'{}'", name_of(sv));
        case(
            "GetFloat64 of a String",
            &["fmi3GetFloat64", &n, "is a String, not a Float64"],
            &|f| f.get_f64(&[sv]).err().unwrap_or(OK),
        );
    }
    // the types without variables, with value references
    for (func, what) in [
        ("fmi3GetFloat32", "Float32"),
        ("fmi3GetInt8", "Int8"),
        ("fmi3GetUInt64", "UInt64"),
        ("fmi3SetFloat32", "Float32"),
        ("fmi3SetUInt16", "UInt16"),
        ("fmi3GetBinary", "Binary"),
        ("fmi3SetBinary", "Binary"),
    ] {
        for vr in [0, real, nd + 1] {
            let label = format!("{func} of value reference {vr}");
            let needles: &[&str] = if vr == nd + 1 { &[func] } else { &[func, what] };
            case(&label, needles, &|f| {
                let n = len_of(s.layout, vr);
                // SAFETY: live instance; buffers large enough for `n` elements of any type.
                unsafe {
                    let mut buf = vec![0u64; n + 1];
                    let p = buf.as_mut_ptr();
                    let sizes = vec![1usize; n + 1];
                    let bins: Vec<fmi3Binary> = vec![[0u8].as_ptr(); n + 1];
                    let v = [vr];
                    match func {
                        "fmi3GetFloat32" => (f.api.get_float32)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetInt8" => (f.api.get_int8)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetUInt64" => (f.api.get_uint64)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3SetFloat32" => (f.api.set_float32)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3SetUInt16" => (f.api.set_uint16)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetBinary" => (f.api.get_binary)(
                            f.c,
                            v.as_ptr(),
                            1,
                            buf.as_mut_ptr().cast(),
                            p.add(0).cast(),
                            n,
                        ),
                        _ => {
                            (f.api.set_binary)(f.c, v.as_ptr(), 1, sizes.as_ptr(), bins.as_ptr(), n)
                        }
                    }
                }
            });
        }
    }
    // nValues mismatches
    for dn in [-1isize, 1, 100] {
        let n = (n_real as isize + dn).max(0) as usize;
        let label = format!("GetFloat64 nValues {n} for {n_real} elements");
        let want = format!("nValues = {n}");
        case(&label, &["fmi3GetFloat64", &want], &|f| {
            let mut out = vec![0.0; n.max(1)];
            // SAFETY: live instance; `out` holds `n` elements.
            unsafe { (f.api.get_float64)(f.c, [real].as_ptr(), 1, out.as_mut_ptr(), n) }
        });
        let n = (n_in as isize + dn).max(0) as usize;
        let label = format!("SetFloat64 nValues {n} for {n_in} elements");
        let want = format!("nValues = {n}");
        case(&label, &["fmi3SetFloat64", &want], &|f| {
            let v = vec![0.0; n.max(1)];
            // SAFETY: live instance; `v` holds `n` elements.
            unsafe { (f.api.set_float64)(f.c, [input].as_ptr(), 1, v.as_ptr(), n) }
        });
    }
    // time: readable, not settable
    case(
        "SetFloat64 of time",
        &["fmi3SetFloat64", "'time' cannot be set"],
        &|f| f.set_f64(&[0], &[1.0]),
    );
    case(
        "SetFloat64 of an input and time",
        &["fmi3SetFloat64", "'time' cannot be set"],
        &|f| {
            let mut v = vec![0.0; n_in];
            v.push(1.0);
            f.set_f64(&[input, 0], &v)
        },
    );
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![t], "time after two steps");
    let both = f.get_f64(&[0, real, 0]).unwrap();
    assert_eq!(both.len(), n_real + 2);
    assert_eq!((both[0], both[n_real + 1]), (t, t));
    // the rejected sets changed nothing: the continuation equals the clean run's
    let (after, _) = s.run(&f, t, 2, 3);
    assert_eq!(after, s.reference(5)[2 * s.n_out()..].to_vec());
    assert_eq!(f.free_state(&mut st), OK);
    s.check_recovery(&f, "after bad references");
    assert!(rows.len() > 40, "{}", rows.len());
}

/// Values each settable Float64/Int32 variable must refuse: NaN, infinities and values
/// outside `min`/`max`.
fn bad_values_of(d: &rijke_fmi_export::VarDecl) -> Vec<(String, f64)> {
    let mut v = Vec::new();
    if d.kind == VarKind::Real {
        v.push(("NaN".into(), f64::NAN));
        v.push(("inf".into(), f64::INFINITY));
        v.push(("-inf".into(), f64::NEG_INFINITY));
    }
    if let Some(min) = d.min {
        let below = if d.kind == VarKind::Integer {
            min - 1.0
        } else {
            min - min.abs().max(1.0) * 1e-3
        };
        if d.kind == VarKind::Real || below >= i32::MIN as f64 {
            v.push((format!("{below:e} < min"), below));
        }
    }
    if let Some(max) = d.max {
        let above = if d.kind == VarKind::Integer {
            max + 1.0
        } else {
            max + max.abs().max(1.0) * 1e-3
        };
        if d.kind == VarKind::Real || above <= i32::MAX as f64 {
            v.push((format!("{above:e} > max"), above));
        }
    }
    v
}

/// NaN/Inf and out-of-range values for every settable Float64 and Int32 variable (in
/// Instantiated, in InitializationMode, and for inputs and tunables in StepMode): fmi3Error
/// naming the variable, nothing set, Terminated; Reset and a clean run afterwards.
pub fn bad_values(s: &Subject) -> Vec<String> {
    let f = s.fmu();
    let mut rows = Vec::new();
    for (d, decl) in s.layout.decls.iter().enumerate() {
        let vr = d as u32 + 1;
        let n = decl.len() as usize;
        let settable_in = |st: St| match st {
            St::Instantiated | St::InitializationMode => {
                decl.causality == Causality::Input || decl.causality == Causality::Parameter
            }
            St::StepMode => {
                decl.causality == Causality::Input
                    || (decl.causality == Causality::Parameter
                        && decl.effective_variability() == Variability::Tunable)
            }
            St::Terminated => false,
        };
        if !matches!(decl.kind, VarKind::Real | VarKind::Integer)
            || decl.effective_variability() == Variability::Constant
        {
            continue;
        }
        for st in [St::Instantiated, St::InitializationMode, St::StepMode] {
            if !settable_in(st) {
                continue;
            }
            for (what, x) in bad_values_of(decl) {
                assert_eq!(f.reset(), OK);
                drive(s, &f, st);
                let before = f.snapshot_bytes();
                f.rec.clear();
                // the first element keeps a valid value: the call is atomic
                let r = if decl.kind == VarKind::Real {
                    let mut v = vec![x; n];
                    if n > 1 {
                        v[0] = 0.0f64
                            .clamp(decl.min.unwrap_or(f64::MIN), decl.max.unwrap_or(f64::MAX));
                    }
                    f.set_f64(&[vr], &v)
                } else {
                    f.set_i32(&[vr], &vec![x as i32; n])
                };
                let label = format!("{} = {what} in {st:?}", decl.name);
                assert_rejected(&f, r, &[&format!("'{}", decl.name)], &label);
                // Nothing was set: the getters (legal in Terminated) return the old values,
                // and the FMU state equals the one before but for the calling-sequence state.
                let after = f.snapshot_bytes();
                let magic = blob::MAGIC_FMI3;
                let (b, a) = (
                    blob::decode(&before, magic, &s.token, s.layout),
                    blob::decode(&after, magic, &s.token, s.layout),
                );
                assert_eq!(b.values, a.values, "{label}: a value was set");
                assert_eq!(b.model, a.model, "{label}: the model changed");
                rows.push(format!("| {label} | fmi3Error, nothing set, Terminated |"));
            }
        }
    }
    s.check_recovery(&f, "after bad values");
    assert!(!rows.is_empty());
    rows
}
