//! The 12-fold rotational symmetry. In the real orthonormal DFT basis of the tubes
//! (cos 0, cos/sin 1..5, cos 6: the microphone patterns), the acoustic part block-
//! diagonalises: tube pattern `cos m` couples only to the annulus modes `cos m'` with
//! `m' = +-m (mod 12)` (m and 12 - m). Each block is one "tube" (32 states) seen through the
//! pattern, plus its annulus modes; the annulus modes that vanish at every tube (sin 6,
//! sin 12) are inert, and the speakers only feed the annulus (block-triangular), so
//! the spectrum is the union of the blocks, the inert modes and the speakers.

use super::annulus::{modes, Mode};
use super::modal::{act_basis, mic_basis, tube_patterns, Azimuthal};
use super::network::{assemble, Network, SpeakerSpec, TubeSpec};
use super::params::{RigParams, N_SPEAKERS, N_TUBES};
use crate::lti::eig::eigenvalues;
use num_complex::Complex64;
use serde::Serialize;

/// Coupling below this (relative to 1) counts as zero: the DFT orthogonality is exact up
/// to round-off.
const COUPLING_TOL: f64 = 1e-9;

/// Eigenvalues with modulus below this (rad/s) are the structural zeros of spec section 4
/// (uniform slug flow at zero pressure, one per tube). Acoustic modes sit above 2 pi 100.
pub const STRUCTURAL_ZERO_TOL: f64 = 1e-3;

fn tube_points(pattern: Azimuthal) -> Vec<(f64, f64)> {
    let e = mic_basis(pattern);
    (0..N_TUBES)
        .map(|k| (RigParams::tube_angle(k), e[k]))
        .collect()
}

/// The annulus modes that couple to the given tube pattern.
pub fn block_modes(p: &RigParams, pattern: Azimuthal) -> Vec<Mode> {
    let pts = tube_points(pattern);
    modes(p)
        .into_iter()
        .filter(|m| {
            let g: f64 = pts.iter().map(|&(phi, w)| w * m.az.eval(phi)).sum();
            g.abs() > COUPLING_TOL
        })
        .collect()
}

/// The annulus modes seen by no tube.
pub fn inert_modes(p: &RigParams) -> Vec<Mode> {
    let patterns = tube_patterns();
    modes(p)
        .into_iter()
        .filter(|m| {
            patterns.iter().all(|&pat| {
                let g: f64 = tube_points(pat)
                    .iter()
                    .map(|&(phi, w)| w * m.az.eval(phi))
                    .sum();
                g.abs() <= COUPLING_TOL
            })
        })
        .collect()
}

/// The symmetry block of tube pattern `pattern`. With `actuation = Some(a)` it includes one
/// modal speaker driven by `v_act[a]` through the speaker pattern `e_act(a)`; its outputs are
/// the modal pressure `p_mic[pattern] = e_mic^T p_mic` and `u_us[pattern]`; its inputs the modal
/// noise and dead-zone channels (and the modal voltage). Needs a symmetric rig.
pub fn block(
    p: &RigParams,
    pattern: Azimuthal,
    actuation: Option<Azimuthal>,
    speaker_gain: f64,
) -> Result<Network, String> {
    p.validate()?;
    if !p.is_symmetric() {
        return Err("symmetry blocks need identical tubes".into());
    }
    let tube = TubeSpec {
        label: pattern.label(),
        tube: &p.tubes[0],
        points: tube_points(pattern),
    };
    let speakers: Vec<SpeakerSpec> = actuation
        .into_iter()
        .map(|a| {
            let e = act_basis(a);
            SpeakerSpec {
                label: a.label(),
                points: (0..N_SPEAKERS)
                    .map(|j| (RigParams::speaker_angle(j), e[j]))
                    .collect(),
            }
        })
        .collect();
    assemble(
        p,
        &[tube],
        &speakers,
        &block_modes(p, pattern),
        speaker_gain,
    )
}

/// What an eigenvalue belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Origin {
    /// An acoustic mode of the tube pattern `cos/sin m`.
    Acoustic(Azimuthal),
    /// An annulus mode no tube sees (sin 6, sin 12).
    Inert(Azimuthal),
    /// A speaker pole.
    Speaker,
}

#[derive(Clone, Debug, Serialize)]
pub struct LabelledEigenvalue {
    pub value: Complex64,
    pub origin: Origin,
    /// One of the 12 structural zeros (see `STRUCTURAL_ZERO_TOL`).
    pub structural_zero: bool,
}

/// All eigenvalues of the complete model, computed block by block and labelled.
pub fn eigenvalues_by_symmetry(p: &RigParams) -> Result<Vec<LabelledEigenvalue>, String> {
    let mut out = Vec::new();
    let label = |v: Complex64, origin| LabelledEigenvalue {
        value: v,
        origin,
        structural_zero: v.norm() < STRUCTURAL_ZERO_TOL,
    };
    for pat in tube_patterns() {
        let b = block(p, pat, None, 1.0)?;
        for v in eigenvalues(&b.ss.a)? {
            out.push(label(v, Origin::Acoustic(pat)));
        }
    }
    for m in inert_modes(p) {
        // [[0, w], [-w, -alpha]]: s = -alpha/2 +- i sqrt(w^2 - alpha^2/4)
        let re = -0.5 * m.damping;
        let im = (m.omega * m.omega - re * re).max(0.0).sqrt();
        out.push(label(Complex64::new(re, im), Origin::Inert(m.az)));
        out.push(label(Complex64::new(re, -im), Origin::Inert(m.az)));
    }
    let sp = super::elements::speaker(&p.speakers, 1.0, p.pade.speaker);
    let sp_ev = eigenvalues(&sp.a)?;
    for _ in 0..N_SPEAKERS {
        for &v in &sp_ev {
            out.push(label(v, Origin::Speaker));
        }
    }
    Ok(out)
}
