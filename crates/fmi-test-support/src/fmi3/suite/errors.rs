//! After an error (Terminated); log categories.

use super::assert::assert_rejected;
use super::subject::Subject;
use crate::blob;
use crate::fmi3::{fmi3FMUState, Fmu, ERROR, OK};
use rijke_fmi_export::VarKind;
use std::ptr;

/// After an error the instance is in Terminated: the getters of every type, GetFMUState
/// and serialization work and report the values of before the error; SetFMUState brings
/// the saved StepMode back and the run continues bit for bit; Terminate is illegal.
pub fn terminated_after_error(s: &Subject) {
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let of = |k: VarKind| -> Vec<u32> {
        (0..s.layout.decls.len())
            .filter(|&d| s.layout.decls[d].kind == k)
            .map(|d| d as u32 + 1)
            .collect()
    };
    let (reals, ints, bools, strs) = (
        of(VarKind::Real),
        of(VarKind::Integer),
        of(VarKind::Boolean),
        of(VarKind::String),
    );
    let read = |f: &Fmu| {
        (
            f.get_f64(&reals)
                .unwrap()
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>(),
            f.get_i32(&ints).unwrap(),
            f.get_bool(&bools).unwrap(),
            f.get_string(&strs).unwrap(),
            f.get_f64(&[0]).unwrap(),
        )
    };
    let before = read(&f);
    let blob = f.snapshot_bytes();
    f.rec.clear();
    let r = f.step(t + 1.0, s.h);
    assert_rejected(
        &f,
        r,
        &["fmi3DoStep", "differs from the FMU time"],
        "wrong time",
    );
    assert_eq!(read(&f), before, "getters after an error");
    let after = f.snapshot_bytes();
    let (b, a) = (
        blob::decode(&blob, blob::MAGIC_FMI3, &s.token, s.layout),
        blob::decode(&after, blob::MAGIC_FMI3, &s.token, s.layout),
    );
    assert_eq!((b.values, b.model), (a.values, a.model));
    for (what, r) in [
        ("Terminate", f.terminate()),
        ("ExitInitializationMode", f.exit()),
        ("DoStep", f.step(t, s.h)),
    ] {
        assert_eq!(r, ERROR, "{what} in Terminated");
    }
    assert!(f
        .rec
        .contains(&["fmi3Terminate", "illegal call in state Terminated"]));
    assert_eq!(f.set_state(st), OK, "{}", f.rec.dump());
    assert_eq!(
        s.run(&f, t, 2, 3).0,
        s.reference(5)[2 * s.n_out()..].to_vec()
    );
    assert_eq!(f.free_state(&mut st), OK);
}

/// Log categories: unknown ones are refused; with logging off the calling-sequence events
/// are silent while errors are still reported; one category alone; logAll.
pub fn logging(s: &Subject) {
    let f = s.fmu();
    f.rec.clear();
    assert_eq!(f.debug_logging(false, &[]), OK);
    f.init();
    assert!(
        f.rec.take().iter().all(|e| e.status != OK),
        "events logged with logging off"
    );
    let r = f.step(1.0, s.h);
    assert_eq!(r, ERROR);
    let e = f.rec.take();
    assert!(
        e.len() == 1 && e[0].category == "logStatusError" && e[0].msg.contains("fmi3DoStep"),
        "{e:#?}"
    );
    assert_eq!(f.reset(), OK);
    assert!(
        f.rec.take().is_empty(),
        "Reset event logged with logging off"
    );
    assert_eq!(f.debug_logging(true, &["logEvents"]), OK);
    f.init();
    let e = f.rec.take();
    assert!(
        !e.is_empty() && e.iter().all(|x| x.category == "logEvents"),
        "{e:#?}"
    );
    assert!(e
        .iter()
        .any(|x| x.msg.contains("fmi3ExitInitializationMode")));
    assert_eq!(f.debug_logging(false, &["logEvents"]), OK);
    assert_eq!(f.terminate(), OK);
    assert!(f.rec.take().is_empty());
    assert_eq!(f.debug_logging(true, &["logAll"]), OK);
    assert_eq!(f.reset(), OK);
    assert!(f.rec.contains(&["fmi3Reset"]), "{}", f.rec.dump());
    // several categories at once
    let cats = [
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
    ];
    assert_eq!(f.debug_logging(true, &cats), OK, "{}", f.rec.dump());
    let r = f.debug_logging(true, &["logEvents", "noSuchCategory"]);
    assert_rejected(
        &f,
        r,
        &[
            "fmi3SetDebugLogging",
            "unknown log category 'noSuchCategory'",
        ],
        "unknown",
    );
    s.check_recovery(&f, "after logging");
}
