//! The eigenvalues of a rig near the symmetric rig's unstable modes (cos/sin m = 5 at
//! 557 Hz, cos m = 6 at 560 Hz), labelled by the microphone patterns their eigenvectors
//! excite: what an asymmetry does to them (the split of the m = 5 pair, the growth rates),
//! from the decomposition the fast plant propagates (bounded, see `lti::eig`).

use super::fast::FastPropagator;
use crate::rig::modal::{tube_patterns, Azimuthal, CONTROLLED};
use crate::rig::{network, RigParams};
use serde::Serialize;
use std::f64::consts::PI;

/// The band searched (Hz): m = 4 (545 Hz) to beyond m = 6 (560 Hz).
pub const BAND_HZ: (f64, f64) = (540.0, 580.0);
/// Modes decaying faster than this (1/s) are left out (acoustic modes of the tubes alone).
pub const MIN_GROWTH: f64 = -20.0;
/// A mode whose controlled patterns (cos/sin 5, cos 6) carry more than this fraction of its
/// microphone pressure is labelled by the larger of its m = 5 and m = 6 parts.
pub const LABEL_FRACTION: f64 = 0.5;

/// One eigenvalue near the unstable modes.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ModeNear {
    /// `m5a`, `m5b` (the m = 5 pair, lower frequency first), `m6`, or `other`; a rig so
    /// asymmetric that more modes qualify gives `m5` / `m6'` to the further ones.
    pub label: String,
    pub freq_hz: f64,
    /// Real part of the eigenvalue (1/s).
    pub growth_rate: f64,
    /// Fractions of `|p_mic|^2` of its eigenvector in the cos 5, sin 5 and cos 6 patterns.
    pub fraction: [f64; 3],
}

/// The modes of `p` in [`BAND_HZ`] growing faster than [`MIN_GROWTH`], by frequency.
pub fn unstable_modes(p: &RigParams) -> Result<Vec<ModeNear>, String> {
    p.validate()?;
    let net = network::build(p, p.speakers.gain)?;
    modes_of(&FastPropagator::new(&net, 1.0 / 8192.0)?)
}

/// [`unstable_modes`] from a fast propagator of the rig's network (the plant's own: its
/// decomposition does not depend on the step or the instruction set).
pub fn modes_of(fast: &FastPropagator) -> Result<Vec<ModeNear>, String> {
    let pats = tube_patterns();
    let at = |az: Azimuthal| pats.iter().position(|q| *q == az).expect("a tube pattern");
    let idx = CONTROLLED.map(at);
    let mut out: Vec<ModeNear> = fast
        .modes_in_band(BAND_HZ.0, BAND_HZ.1)?
        .into_iter()
        .filter(|(l, _)| l.re > MIN_GROWTH)
        .map(|(l, amp)| {
            let total: f64 = amp.iter().map(|z| z.norm_sqr()).sum();
            let fraction = idx.map(|i| {
                if total > 0.0 {
                    amp[i].norm_sqr() / total
                } else {
                    0.0
                }
            });
            ModeNear {
                label: String::new(),
                freq_hz: l.im / (2.0 * PI),
                growth_rate: l.re,
                fraction,
            }
        })
        .collect();
    out.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    let mut m5 = 0;
    let mut m6 = 0;
    for m in &mut out {
        let (f5, f6) = (m.fraction[0] + m.fraction[1], m.fraction[2]);
        m.label = if f5 + f6 <= LABEL_FRACTION {
            "other".into()
        } else if f5 >= f6 {
            m5 += 1;
            match m5 {
                1 => "m5a".into(),
                2 => "m5b".into(),
                _ => "m5".into(),
            }
        } else {
            m6 += 1;
            if m6 == 1 {
                "m6".into()
            } else {
                "m6'".into()
            }
        };
    }
    Ok(out)
}

/// The frequency split of the m = 5 pair (Hz), if both are found.
pub fn m5_split_hz(modes: &[ModeNear]) -> Option<f64> {
    let f = |l: &str| modes.iter().find(|m| m.label == l).map(|m| m.freq_hz);
    Some(f("m5b")? - f("m5a")?)
}
