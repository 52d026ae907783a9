//! FMU states.

use super::assert::{assert_rejected, assert_terminated};
use super::subject::{resource_path, Subject};
use crate::blob;
use crate::fmi2;
use crate::fmi3::{api_of, file_uri, fmi3FMUState, Fmu, ERROR, OK};
use std::ptr;

/// Round trips (get/set, serialize/deserialize, into a fresh instance) continue bit for
/// bit; corrupted, truncated, empty, trailing-garbage, foreign-token and other-version
/// blobs are rejected with a message, *FMUState stays NULL, and the instance (Terminated
/// after each rejection) recovers with SetFMUState.
pub fn fmu_states(s: &Subject) -> Vec<String> {
    let mut rows = Vec::new();
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 5);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let blob = f.serialize(st);
    let (cont, t2) = s.run(&f, t, 5, 5);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(s.run(&f, t, 5, 5).0, cont, "get/set round trip");
    // overwrite in place
    let old = st;
    assert_eq!(f.get_state(&mut st), OK);
    assert_eq!(st, old, "GetFMUState overwrites *FMUState in place");
    let mut d: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.deserialize(&blob, &mut d), OK);
    assert_eq!(f.serialize(d), blob, "serialize(deserialize(b)) == b");
    assert_eq!(f.set_state(d), OK);
    assert_eq!(s.run(&f, t, 5, 5).0, cont, "deserialize round trip");
    assert_eq!(f.free_state(&mut d), OK);
    assert!(d.is_null());
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![t2]);
    // a state of another instance is rejected
    let g = s.fmu();
    g.rec.clear();
    let r = g.set_state(st);
    assert_rejected(
        &g,
        r,
        &["fmi3SetFMUState", "not a state of this instance"],
        "foreign pointer",
    );
    assert_eq!(f.free_state(&mut st), OK);
    // into a fresh instance, after Reset, after an error (Terminated)
    for how in ["fresh instance", "after Reset", "Terminated after an error"] {
        let g = s.fmu();
        match how {
            "after Reset" => {
                g.init();
                s.run(&g, 0.0, 0, 2);
                assert_eq!(g.reset(), OK);
            }
            "Terminated after an error" => {
                assert_eq!(g.step(0.0, s.h), ERROR);
                assert_terminated(&g, how);
            }
            _ => {}
        }
        assert_eq!(g.load_blob(&blob), OK, "{how}: {}", g.rec.dump());
        assert_eq!(s.run(&g, t, 5, 5).0, cont, "{how}: continuation differs");
        rows.push(format!(
            "| serialize, deserialize into {how}, continue 5 steps | bit-identical |"
        ));
    }
    // bad blobs
    let g = s.fmu();
    g.init();
    s.run(&g, 0.0, 0, 1);
    let mut good: fmi3FMUState = ptr::null_mut();
    assert_eq!(g.get_state(&mut good), OK);
    let reference_state = g.snapshot_bytes();
    let reject = |what: &str, b: &[u8], needles: &[&str]| {
        g.rec.clear();
        let mut out: fmi3FMUState = ptr::null_mut();
        let r = g.deserialize(b, &mut out);
        assert!(out.is_null(), "{what}: *FMUState set");
        let mut n = vec!["fmi3DeserializeFMUState"];
        n.extend_from_slice(needles);
        assert_rejected(&g, r, &n, what);
        // the live state is still there: back to StepMode with it
        assert_eq!(g.set_state(good), OK, "{what}: {}", g.rec.dump());
    };
    let mut lens: Vec<usize> = (0..64).collect();
    lens.extend((64..blob.len()).step_by(97));
    lens.push(blob.len() - 1);
    let mut k = 0;
    for n in lens {
        reject(&format!("truncated to {n}"), &blob[..n], &[]);
        k += 1;
    }
    for i in (0..blob.len()).step_by(7).chain([blob.len() - 1]) {
        let mut b = blob.clone();
        b[i] ^= 0x5a;
        reject(&format!("byte {i} flipped"), &b, &[]);
        k += 1;
    }
    reject("empty", &[], &["too short"]);
    reject(
        "checksum",
        &{
            let mut b = blob.clone();
            b[40] ^= 1;
            b
        },
        &["checksum"],
    );
    reject(
        "foreign token",
        &blob::with_foreign_token(&blob),
        &["another FMU"],
    );
    reject(
        "trailing byte",
        &blob::with_trailing_byte(&blob),
        &["trailing"],
    );
    // the same model's FMI 2.0 state (same binary) into the FMI 3.0 face, as written and
    // relabelled with the FMI 3.0 magic
    let f2 = s.fmu2();
    f2.init();
    let blob2 = f2.snapshot_bytes();
    reject("FMI 2.0 state of the same model", &blob2, &["bad magic"]);
    reject(
        "FMI 2.0 state with the FMI 3.0 magic",
        &blob::with_magic(&blob2, blob::MAGIC_FMI3),
        &["another FMU"],
    );
    // and this FMI 3.0 state into the FMI 2.0 face: rejected, the FMI 2.0 instance keeps
    // its state (FMI 2.0 rules)
    for (what, b, needle) in [
        ("FMI 3.0 state", blob.clone(), "bad magic"),
        (
            "FMI 3.0 state with the FMI 2.0 magic",
            blob::with_magic(&blob, blob::MAGIC_FMI2),
            "another FMU",
        ),
    ] {
        f2.rec.clear();
        let mut out: rijke_fmi_sys::fmi2::fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            f2.deserialize(&b, &mut out),
            fmi2::ERROR,
            "{what} into FMI 2.0"
        );
        assert!(out.is_null());
        assert!(
            f2.rec.contains(&["fmi2DeSerializeFMUstate", needle]),
            "{what}: {}",
            f2.rec.dump()
        );
        assert_eq!(f2.step(0.0, s.h), fmi2::OK, "FMI 2.0 instance still steps");
        assert_eq!(f2.reset(), fmi2::OK);
        f2.init();
    }
    // another FMU's states, both ways
    if let Some(o) = &s.foreign {
        let of = Fmu::new(
            api_of(&o.so),
            &o.token,
            o.resources.as_deref().map(resource_path).as_deref(),
            o.layout,
        );
        of.init();
        let oblob = of.snapshot_bytes();
        reject("another FMU's FMI 3.0 state", &oblob, &["another FMU"]);
        of.rec.clear();
        let mut out: fmi3FMUState = ptr::null_mut();
        let r = of.deserialize(&blob, &mut out);
        assert!(out.is_null());
        assert_rejected(
            &of,
            r,
            &["fmi3DeserializeFMUState", "another FMU"],
            "into the other FMU",
        );
        let of2 = fmi2::Fmu::new(
            fmi2::api_of(&o.so),
            &o.guid,
            o.resources.as_deref().map(file_uri).as_deref(),
        );
        of2.init();
        reject(
            "another FMU's FMI 2.0 state",
            &of2.snapshot_bytes(),
            &["bad magic"],
        );
        k += 3;
    }
    // the instance is untouched by all of it
    assert_eq!(g.snapshot_bytes(), reference_state);
    assert_eq!(s.run(&g, s.h, 1, 3).0, s.reference(4)[s.n_out()..].to_vec());
    assert_eq!(g.free_state(&mut good), OK);
    rows.push(format!(
        "| {k} truncated/flipped/empty/foreign/other-version blobs | all fmi3Error, *FMUState NULL, SetFMUState recovers |"
    ));
    // Reset, then a normal run
    s.check_recovery(&g, "after bad blobs");
    rows
}
