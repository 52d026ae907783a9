//! Fuzzing the FMI 3.0 API.

use super::states::St;
use super::subject::Subject;
use crate::fmi3::{fmi3FMUState, fmi3String, n_values, Rng, DISCARD, ERROR, OK};
use std::ptr;

/// Bounded random calls over the FMI 3.0 API: only valid statuses, never Fatal, no
/// non-finite Float64 handed out, and the instance recovers with Reset. Returns a summary.
pub fn fuzz(s: &Subject, n: usize, seed: u64) -> String {
    let mut rng = Rng(seed);
    let f = s.fmu();
    let a = f.api;
    let c = f.c;
    let nd = s.layout.decls.len() as u64;
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut freed: Vec<fmi3FMUState> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = vec![Vec::new(), s.fmu().snapshot_bytes()];
    let mut counts = [0usize; 5];
    let (mut resets, mut inits) = (0, 0);
    let mut t = 0.0;
    // The calling-sequence state as far as known (None: after SetFMUState), and the
    // input step counter of the progress calls.
    let mut phase = Some(St::Instantiated);
    let mut k = 0usize;
    let pick_state =
        |rng: &mut Rng, states: &[fmi3FMUState], freed: &[fmi3FMUState]| match rng.below(4) {
            0 if !freed.is_empty() => rng.pick(freed),
            1 => ptr::null_mut(),
            _ if !states.is_empty() => rng.pick(states),
            _ => ptr::null_mut(),
        };
    for _ in 0..n {
        let nvr = rng.pick(&[0usize, 1, 1, 2, 3]);
        let vrs: Vec<u32> = (0..nvr)
            .map(|_| {
                if rng.chance(0.1) {
                    rng.pick(&[nd as u32 + 1, 9999, u32::MAX])
                } else {
                    rng.below(nd + 1) as u32
                }
            })
            .collect();
        // nValues: usually the right total, sometimes off
        let right = n_values(s.layout, &vrs);
        let nv = if rng.chance(0.85) {
            right
        } else {
            rng.below(right as u64 + 3) as usize
        };
        let cap = nv.max(right) + 1;
        let reals: Vec<f64> = (0..cap)
            .map(|_| if rng.chance(0.3) { rng.real() } else { 0.1 })
            .collect();
        let ints: Vec<i32> = (0..cap)
            .map(|_| rng.pick(&[0, 1, -1, 7, i32::MAX, i32::MIN]))
            .collect();
        let bools: Vec<bool> = (0..cap).map(|_| rng.chance(0.5)).collect();
        let null = rng.chance(0.05);
        let vp = if null { ptr::null() } else { vrs.as_ptr() };
        let h = match rng.below(6) {
            0 => -s.h,
            1 => 0.0,
            2 => rng.real(),
            _ => s.h * (1 + rng.below(3)) as f64,
        };
        let tt = if rng.chance(0.9) { t } else { rng.real() };
        let mut out_r = vec![f64::NAN; cap];
        let mut out_i = vec![0i32; cap];
        let mut out_b = vec![0u8; cap];
        let mut out_s: Vec<fmi3String> = vec![ptr::null(); cap];
        // Now and then the next call of a normal calling sequence, so that the random
        // calls also meet an initialized, stepping instance.
        if rng.chance(0.3) {
            let r = match phase {
                Some(St::Instantiated) => f.enter(),
                Some(St::InitializationMode) => f.exit(),
                Some(St::StepMode) => {
                    let _ = f.set_f64(&s.input_vrs(), &(s.input)(k));
                    k += 1;
                    f.step(t, s.h)
                }
                _ => f.reset(),
            };
            assert!(
                (0..=3).contains(&r),
                "{}: progress call: status {r}",
                s.name
            );
            counts[r as usize] += 1;
            phase = match (r, phase) {
                (ERROR, _) => Some(St::Terminated),
                (DISCARD, p) => p,
                (_, Some(St::Instantiated)) => Some(St::InitializationMode),
                (_, Some(St::InitializationMode)) => {
                    inits += 1;
                    t = 0.0;
                    Some(St::StepMode)
                }
                (_, Some(St::StepMode)) => {
                    t += s.h;
                    Some(St::StepMode)
                }
                _ => {
                    resets += 1;
                    t = 0.0;
                    Some(St::Instantiated)
                }
            };
            f.rec.clear();
            continue;
        }
        let func = rng.below(30);
        // SAFETY: every non-NULL pointer is valid for its length (buffers hold `cap` >= nv
        // elements); FMU-state pointers are live or freed ones of this instance (checked by
        // the layer before any use).
        let r = unsafe {
            match func {
                0 | 1 => (a.set_float64)(c, vp, nvr, reals.as_ptr(), nv),
                2 | 3 => (a.get_float64)(c, vp, nvr, out_r.as_mut_ptr(), nv),
                4 => (a.set_int32)(c, vp, nvr, ints.as_ptr(), nv),
                5 => (a.get_int32)(c, vp, nvr, out_i.as_mut_ptr(), nv),
                6 => (a.set_boolean)(c, vp, nvr, bools.as_ptr(), nv),
                7 => (a.get_boolean)(c, vp, nvr, out_b.as_mut_ptr(), nv),
                8 => (a.get_string)(c, vp, nvr, out_s.as_mut_ptr(), nv),
                9 => (a.enter_initialization_mode)(
                    c,
                    rng.chance(0.5),
                    rng.real(),
                    if rng.chance(0.8) { 0.0 } else { rng.real() },
                    rng.chance(0.3),
                    if rng.chance(0.5) {
                        rng.real().abs()
                    } else {
                        1e6
                    },
                ),
                10 => {
                    let r = (a.exit_initialization_mode)(c);
                    if r == OK {
                        inits += 1;
                        let mut x = [0.0];
                        if (a.get_float64)(c, [0].as_ptr(), 1, x.as_mut_ptr(), 1) == OK {
                            t = x[0];
                        }
                    }
                    r
                }
                11..=13 => {
                    let mut o = [7u8; 3];
                    let mut lst = f64::NAN;
                    let p = o.as_mut_ptr();
                    let r = (a.do_step)(c, tt, h, rng.chance(0.5), p, p.add(1), p.add(2), &mut lst);
                    if r == OK {
                        t = tt + h;
                        assert_eq!(lst, t);
                    }
                    if r <= DISCARD {
                        assert!(o[0] == 0 && o[2] == 0 && o[1] <= 1, "DoStep out {o:?}");
                        assert!(lst.is_finite());
                    }
                    r
                }
                14 => (a.terminate)(c),
                15 => {
                    resets += 1;
                    t = 0.0;
                    (a.reset)(c)
                }
                16 => {
                    let mut st = if rng.chance(0.3) {
                        pick_state(&mut rng, &states, &freed)
                    } else {
                        ptr::null_mut()
                    };
                    let was = st;
                    let r = (a.get_fmu_state)(c, &mut st);
                    if r == OK && was.is_null() {
                        states.push(st);
                    }
                    r
                }
                17 => {
                    let r = (a.set_fmu_state)(c, pick_state(&mut rng, &states, &freed));
                    if r == OK {
                        let mut x = [0.0];
                        if (a.get_float64)(c, [0].as_ptr(), 1, x.as_mut_ptr(), 1) == OK {
                            t = x[0];
                        }
                    }
                    r
                }
                18 => {
                    let mut st = pick_state(&mut rng, &states, &freed);
                    let was = st;
                    let r = (a.free_fmu_state)(c, &mut st);
                    if r == OK && !was.is_null() {
                        states.retain(|&x| x != was);
                        freed.push(was);
                    }
                    r
                }
                19 => {
                    let st = pick_state(&mut rng, &states, &freed);
                    let mut size = 0usize;
                    let r = (a.serialized_fmu_state_size)(c, st, &mut size);
                    if r == OK {
                        let mut buf = vec![0u8; size + rng.below(3) as usize];
                        let cut = if rng.chance(0.2) { size / 2 } else { buf.len() };
                        let r2 = (a.serialize_fmu_state)(c, st, buf.as_mut_ptr(), cut);
                        if r2 == OK {
                            buf.truncate(size);
                            blobs.push(buf);
                            if blobs.len() > 8 {
                                blobs.remove(2);
                            }
                        }
                        r2
                    } else {
                        r
                    }
                }
                20 => {
                    let mut b = blobs[rng.below(blobs.len() as u64) as usize].clone();
                    match rng.below(5) {
                        0 if !b.is_empty() => {
                            let i = rng.below(b.len() as u64) as usize;
                            b[i] ^= 1 << rng.below(8);
                        }
                        1 => b.truncate(rng.below(b.len() as u64 + 1) as usize),
                        2 => b = (0..rng.below(200)).map(|_| rng.next() as u8).collect(),
                        _ => {}
                    }
                    let mut st = if rng.chance(0.3) {
                        pick_state(&mut rng, &states, &freed)
                    } else {
                        ptr::null_mut()
                    };
                    let was = st;
                    let r = (a.deserialize_fmu_state)(c, b.as_ptr(), b.len(), &mut st);
                    if r == OK && was.is_null() {
                        states.push(st);
                    }
                    r
                }
                21 => (a.set_debug_logging)(c, rng.chance(0.5), 0, ptr::null()),
                22 => {
                    let mut x = [0.0f32; 4];
                    (a.get_float32)(c, vp, nvr, x.as_mut_ptr(), nv.min(4))
                }
                23 => (a.enter_event_mode)(c),
                24 => (a.enter_step_mode)(c),
                25 => {
                    let mut x = [0.0f64; 4];
                    (a.get_continuous_states)(c, x.as_mut_ptr(), rng.below(5) as usize)
                }
                26 => {
                    let mut o = [0u8; 5];
                    let mut x = 0.0;
                    let p = o.as_mut_ptr();
                    (a.update_discrete_states)(c, p, p.add(1), p.add(2), p.add(3), p.add(4), &mut x)
                }
                27 => {
                    let strs = [c"0".as_ptr(); 8];
                    (a.set_string)(c, vp, nvr, strs.as_ptr(), nv.min(8))
                }
                28 => {
                    let mut x = [0.0f64; 4];
                    let k = [s.vr(s.inputs[0])];
                    (a.get_directional_derivative)(
                        c,
                        vp,
                        nvr,
                        k.as_ptr(),
                        1,
                        [1.0].as_ptr(),
                        1,
                        x.as_mut_ptr(),
                        nv.min(4),
                    )
                }
                _ => (a.set_time)(c, rng.real()),
            }
        };
        assert!(
            (0..=3).contains(&r),
            "{}: call {func}: status {r} ({})",
            s.name,
            f.rec.dump()
        );
        counts[r as usize] += 1;
        if (func == 2 || func == 3) && r == OK {
            assert!(
                out_r[..nv].iter().all(|x| x.is_finite()),
                "{}: GetFloat64 handed out {:?}",
                s.name,
                &out_r[..nv]
            );
        }
        phase = match (r, func) {
            (ERROR, _) => Some(St::Terminated),
            (OK, 9) => Some(St::InitializationMode),
            (OK, 10) => Some(St::StepMode),
            (OK, 14) => Some(St::Terminated),
            (OK, 15) => Some(St::Instantiated),
            (OK, 17) => None,
            _ => phase,
        };
        if r == ERROR {
            // FMI 3.0: every error enters Terminated (from where Reset recovers).
            if rng.chance(0.5) {
                resets += 1;
                // SAFETY: `c` is the live instance of `a`.
                let r = unsafe { (a.reset)(c) };
                assert_eq!(r, OK, "Reset after error: {}", f.rec.dump());
                t = 0.0;
                phase = Some(St::Instantiated);
            }
        }
        f.rec.clear();
    }
    s.check_recovery(&f, "after fuzzing");
    for mut st in states {
        assert_eq!(f.free_state(&mut st), OK);
    }
    assert!(
        counts[OK as usize] > n / 10,
        "{}: too few successful calls: {counts:?}",
        s.name
    );
    format!(
        "{n} calls (seed {seed:#x}): OK {}, Warning {}, Discard {}, Error {}, Fatal {}; {resets} resets, {inits} initializations, {k} stepping steps",
        counts[0], counts[1], counts[2], counts[3], counts[4]
    )
}
