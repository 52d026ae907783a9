//! The two faces agree; threads; instantiation cycles and resident memory.

use super::subject::Subject;
use crate::fmi3::{fmi3FMUState, page_size, rss_pages_trimmed, Fmu, ERROR, OK};
use rijke_fmi_export::VarKind;
use std::ptr;

/// The FMI 3.0 face's outputs equal the FMI 2.0 face's bit for bit on the same run (same
/// binary), and so does every other Float64/Int32/Boolean variable at the end.
pub fn faces_agree(s: &Subject, n: usize) {
    let f3 = s.fmu();
    f3.init();
    let f2 = s.fmu2();
    f2.init();
    let (b3, t3) = s.run(&f3, 0.0, 0, n);
    let (b2, t2) = f2.run_bits(
        &s.scalars(s.inputs),
        s.input,
        &s.scalars(s.outputs),
        (0.0, s.h),
        0,
        n,
    );
    assert_eq!(t3, t2);
    assert_eq!(b3.len(), b2.len());
    assert!(b3 == b2, "{}: FMI 3.0 and FMI 2.0 outputs differ", s.name);
    for (d, decl) in s.layout.decls.iter().enumerate() {
        let vr3 = d as u32 + 1;
        let sc = s.scalars(&[decl.name]);
        match decl.kind {
            VarKind::Real => {
                let a: Vec<u64> = f3
                    .get_f64(&[vr3])
                    .unwrap()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect();
                let b: Vec<u64> = f2
                    .get_real(&sc)
                    .unwrap()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect();
                assert_eq!(a, b, "{}", decl.name);
            }
            VarKind::Integer => {
                assert_eq!(f3.get_i32(&[vr3]).unwrap(), f2.get_integer(&sc).unwrap());
            }
            VarKind::Boolean => {
                let a: Vec<i32> = f3
                    .get_bool(&[vr3])
                    .unwrap()
                    .iter()
                    .map(|&x| x as i32)
                    .collect();
                assert_eq!(a, f2.get_boolean(&sc).unwrap(), "{}", decl.name);
            }
            VarKind::String => {}
        }
    }
    assert_eq!(f3.get_f64(&[0]).unwrap(), vec![t2]);
    assert_eq!(f2.last_successful_time().unwrap(), t3);
}

/// 8 instances in 8 threads give the sequential results (each thread its own input phase).
pub fn threads(s: &Subject, n: usize) {
    let one = |k: usize| {
        let f = s.fmu();
        f.init();
        f.run_bits(
            &s.input_vrs(),
            |j| (s.input)(j + 7 * k),
            &s.output_vrs(),
            (0.0, s.h),
            0,
            n,
        )
        .0
    };
    let sequential: Vec<Vec<u64>> = (0..8).map(one).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..8).map(|k| sc.spawn(move || one(k))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(threaded == sequential, "{}: threaded runs differ", s.name);
    assert_ne!(sequential[0], sequential[1], "different inputs must differ");
}

/// `n` instantiate/set/GetFMUState/serialize/illegal call/free cycles and `full` cycles
/// with initialization, steps, a state round trip and Reset: the resident memory does not
/// grow (run alone in its test binary). Returns the table rows.
pub fn cycles_and_rss(s: &Subject, n: usize, full: usize) -> Vec<String> {
    let a = s.api();
    let res = s.res3();
    let input = s.input_vrs();
    let x = (s.input)(0);
    crate::mem::fix_mmap_threshold();
    let cycle = || {
        let f = Fmu::new(a, &s.token, res.as_deref(), s.layout);
        assert_eq!(f.set_f64(&input, &x), OK);
        let mut st: fmi3FMUState = ptr::null_mut();
        assert_eq!(f.get_state(&mut st), OK);
        let _ = f.snapshot_bytes();
        // leave `st` live: FreeInstance must free it; an illegal call logs and terminates
        assert_eq!(f.step(0.0, s.h), ERROR);
    };
    for _ in 0..n / 20 + 1 {
        cycle();
    }
    let before = rss_pages_trimmed();
    for _ in 0..n {
        cycle();
    }
    let g1 = (rss_pages_trimmed() as i64 - before as i64) * page_size() as i64 / 1024;
    let mut rows = vec![format!(
        "| {n} instantiate/set/GetFMUState/serialize/illegal DoStep/free cycles | RSS growth {g1} KiB |"
    )];
    assert!(
        g1 < 1024,
        "{}: RSS grew by {g1} KiB over {n} cycles",
        s.name
    );
    let full_cycle = || {
        let f = Fmu::new(a, &s.token, res.as_deref(), s.layout);
        f.init();
        s.run(&f, 0.0, 0, 4);
        let mut st: fmi3FMUState = ptr::null_mut();
        assert_eq!(f.get_state(&mut st), OK);
        let b = f.serialize(st);
        assert_eq!(f.load_blob(&b), OK);
        assert_eq!(f.reset(), OK);
    };
    for _ in 0..full / 10 + 1 {
        full_cycle();
    }
    // The floor of a window of cycles (a plant build's transient workspaces spread the
    // RSS after a single cycle by several MB; a leak raises the floor).
    let window = (full / 4).max(1);
    let rss: Vec<usize> = (0..full)
        .map(|_| {
            full_cycle();
            rss_pages_trimmed()
        })
        .collect();
    let floor = |w: &[usize]| w.iter().copied().min().unwrap_or(0) as i64;
    let g2 = (floor(&rss[full - window..]) - floor(&rss[..window])) * page_size() as i64 / 1024;
    rows.push(format!(
        "| {full} instantiate/initialize/4 steps/state round trip/reset/free cycles | RSS floor growth {g2} KiB |"
    ));
    assert!(
        g2 < 1200,
        "{}: the RSS floor grew by {g2} KiB over {full} full cycles",
        s.name
    );
    rows
}
