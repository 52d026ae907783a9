//! Eigenvalue tables and frequency responses of the complete model, as the CLI reports them.

use super::modal::{act_basis, mic_basis, tube_patterns, Azimuthal, Trig};
use super::network::{self, Network};
use super::params::RigParams;
use super::symmetry::{eigenvalues_by_symmetry, Origin, STRUCTURAL_ZERO_TOL};
use crate::lti::eig::eigenvalues;
use crate::lti::freq::HessenbergEvaluator;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

/// One eigenvalue as reported (only `freq_hz >= 0` of each conjugate pair).
#[derive(Clone, Debug, Serialize)]
pub struct EigenRow {
    pub freq_hz: f64,
    /// Real part (1/s).
    pub growth_rate: f64,
    /// Azimuthal order of the tube pattern (acoustic) or annulus mode (inert); null for the
    /// speakers and for an asymmetric rig.
    pub m: Option<usize>,
    /// "cos" / "sin" where `m` is given.
    pub trig: Option<&'static str>,
    /// "acoustic", "inert annulus", "speaker", "structural zero" or "unlabelled".
    pub kind: &'static str,
}

fn trig_name(t: Trig) -> &'static str {
    match t {
        Trig::Cos => "cos",
        Trig::Sin => "sin",
    }
}

/// All eigenvalues of the complete model with `freq_hz >= 0`, sorted by frequency. A
/// symmetric rig goes through the symmetry blocks (labelled); otherwise the full matrix.
pub fn eigen_rows(p: &RigParams) -> Result<Vec<EigenRow>, String> {
    let mut rows = Vec::new();
    if p.is_symmetric() {
        for e in eigenvalues_by_symmetry(p)? {
            if e.value.im < 0.0 {
                continue;
            }
            let (m, trig, kind) = match e.origin {
                _ if e.structural_zero => (None, None, "structural zero"),
                Origin::Acoustic(az) => (Some(az.m), Some(trig_name(az.trig)), "acoustic"),
                Origin::Inert(az) => (Some(az.m), Some(trig_name(az.trig)), "inert annulus"),
                Origin::Speaker => (None, None, "speaker"),
            };
            rows.push(EigenRow {
                freq_hz: e.value.im / (2.0 * PI),
                growth_rate: e.value.re,
                m,
                trig,
                kind,
            });
        }
    } else {
        let net = network::build(p, p.speakers.gain)?;
        for v in eigenvalues(&net.ss.a)? {
            if v.im < 0.0 {
                continue;
            }
            rows.push(EigenRow {
                freq_hz: v.im / (2.0 * PI),
                growth_rate: v.re,
                m: None,
                trig: None,
                kind: if v.norm() < STRUCTURAL_ZERO_TOL {
                    "structural zero"
                } else {
                    "unlabelled"
                },
            });
        }
    }
    rows.sort_by(|a, b| {
        a.freq_hz
            .partial_cmp(&b.freq_hz)
            .unwrap()
            .then(a.growth_rate.partial_cmp(&b.growth_rate).unwrap())
    });
    Ok(rows)
}

/// The low-frequency axial half-wave family (the paper's Fig. 12): for each tube pattern,
/// its lowest-frequency acoustic eigenvalue above 50 Hz.
pub fn half_wave_family(rows: &[EigenRow]) -> Vec<EigenRow> {
    let mut out: Vec<EigenRow> = Vec::new();
    for pat in tube_patterns() {
        if let Some(r) = rows.iter().find(|r| {
            r.kind == "acoustic"
                && r.m == Some(pat.m)
                && r.trig == Some(trig_name(pat.trig))
                && r.freq_hz > 50.0
        }) {
            out.push(r.clone());
        }
    }
    out
}

/// The paper's value (Hz) for the half-wave family member of order m, where it gives one.
pub fn paper_frequency(m: usize) -> Option<f64> {
    match m {
        0 => Some(162.0),
        1 => Some(234.0),
        2 => Some(370.0),
        4 => Some(547.0),
        5 => Some(558.0),
        6 => Some(561.0),
        _ => None,
    }
}

/// Parses a modal label `5c` / `5s` into its pattern.
pub fn parse_pattern(label: &str) -> Option<Azimuthal> {
    let (num, t) = label.split_at(label.len().checked_sub(1)?);
    let m: usize = num.parse().ok()?;
    match t {
        "c" => Some(Azimuthal::cos(m)),
        "s" => Some(Azimuthal::sin(m)),
        _ => None,
    }
}

/// Restricts the model to one input and one output. Besides the model's own signal names,
/// modal names are accepted: `v_act[5c]` drives the speakers with `e_act(cos 5)`, and
/// `p_mic[6c]` is `e_mic(cos 6)^T p_mic`.
pub fn siso(net: &Network, input: &str, output: &str) -> Result<crate::lti::StateSpace, String> {
    let ss = &net.ss;
    let modal = |name: &str, prefix: &str| -> Option<Azimuthal> {
        name.strip_prefix(prefix)?
            .strip_suffix(']')
            .and_then(parse_pattern)
    };
    let with_input = if let Some(i) = ss.input_index(input) {
        ss.select_indices(&[i], &(0..ss.n_outputs()).collect::<Vec<_>>())
    } else if let Some(az) = modal(input, "v_act[") {
        let e = act_basis(az);
        let mut t = DMatrix::zeros(ss.n_inputs(), 1);
        for j in 0..6 {
            let idx = ss
                .input_index(&network::v_act(&(j + 1).to_string()))
                .ok_or("model has no v_act inputs")?;
            t[(idx, 0)] = e[j];
        }
        ss.input_transform(&t, vec![input.to_string()])
    } else {
        return Err(format!(
            "unknown input '{input}' (known: {}, or v_act[<m>c|s])",
            ss.inputs.join(", ")
        ));
    };
    if let Some(i) = with_input.output_index(output) {
        Ok(with_input.select_indices(&[0], &[i]))
    } else if let Some(az) = modal(output, "p_mic[") {
        let e = mic_basis(az);
        let mut t = DMatrix::zeros(1, with_input.n_outputs());
        for k in 0..12 {
            let idx = with_input
                .output_index(&network::p_mic(&(k + 1).to_string()))
                .ok_or("model has no p_mic outputs")?;
            t[(0, idx)] = e[k];
        }
        Ok(with_input.output_transform(&t, vec![output.to_string()]))
    } else {
        Err(format!(
            "unknown output '{output}' (known: {}, or p_mic[<m>c|s])",
            with_input.outputs.join(", ")
        ))
    }
}

/// Frequency response of one input-output pair of the complete model at `f_hz`.
pub fn frequency_response(
    net: &Network,
    input: &str,
    output: &str,
    f_hz: &[f64],
) -> Result<Vec<Complex64>, String> {
    let sys = siso(net, input, output)?;
    let ev = HessenbergEvaluator::new(&sys);
    Ok(ev.freqresp_ij(f_hz, 0, 0))
}
