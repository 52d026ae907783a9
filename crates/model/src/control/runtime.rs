//! The sampled modal controller as it runs (inside an FMU): no allocation per sample after
//! construction, no panics on any input, plain `f64` vectors, `Clone`, and its whole state
//! can be saved and restored.
//!
//! Per sample: modal decomposition `p_m = e_mic_m^T p_mic` (Eq. 15), one estimator-form
//! controller per mode, recombination `v_act = sum_m e_act_m v_m / scale` (Eq. 16).
//!
//! **Inactive controllers.** A controller is active iff `enabled && t >= t_on`. While
//! inactive its estimator keeps running on the measured modal pressure with the applied
//! input it really has, zero, and its output is not applied: the estimate stays
//! consistent with the plant, so switching on is bumpless (no transient from a stale
//! estimate). When active, the applied input is its own command.
//!
//! **Bad input.** A non-finite microphone sample is treated as 0 Pa for that sample; if a
//! controller state ever becomes non-finite it is reset to zero. Neither can panic.

use super::design::Design;
use super::discrete::EstimatorForm;
use serde::{Deserialize, Serialize};

/// One mode's sampled controller and its state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeRuntime {
    pub label: String,
    pub e_mic: [f64; 12],
    pub e_act: [f64; 6],
    /// Private: `ad_cols` is derived from it.
    form: EstimatorForm,
    pub enabled: bool,
    /// Switch-on time (s).
    pub t_on: f64,
    /// Estimator state.
    pub z: Vec<f64>,
    /// Scratch for the state update (kept to avoid allocating per sample).
    #[serde(skip)]
    scratch: Vec<f64>,
    /// `form.ad` column by column, for the state update (derived: not serialised, rebuilt
    /// when missing).
    #[serde(skip)]
    ad_cols: Vec<f64>,
}

/// The `n x n` row-major `ad` stored column by column.
fn columns(ad: &[f64], n: usize) -> Vec<f64> {
    (0..n * n).map(|k| ad[(k % n) * n + k / n]).collect()
}

/// `out[r] = bu[r] ua + by[r] y + sum_j ad[r, j] z[j]` (`ad_cols`: `ad` by columns), summed
/// in that order for every row, as one `out += ad[:, j] z[j]` per column: each row's sum
/// is a chain of dependent adds (latency-bound row by row), while a column's update runs
/// over all rows at once, in vectors. Each row's order and roundings (mul, then add: no
/// fused mul-add) are those of the row-by-row loop, so the bits are too.
fn update_rows(
    ad_cols: &[f64],
    bu: &[f64],
    by: &[f64],
    z: &[f64],
    ua: f64,
    y: f64,
    out: &mut [f64],
) {
    if let Ok(out) = <&mut [f64; 12]>::try_from(&mut *out) {
        // The paper's order 12: the sums stay in registers.
        let mut acc = [0.0; 12];
        for ((a, &b), &c) in acc.iter_mut().zip(bu).zip(by) {
            *a = b * ua + c * y;
        }
        for (col, &zj) in ad_cols.chunks_exact(12).zip(z) {
            for (a, &c) in acc.iter_mut().zip(col) {
                *a += c * zj;
            }
        }
        *out = acc;
        return;
    }
    for ((o, &b), &c) in out.iter_mut().zip(bu).zip(by) {
        *o = b * ua + c * y;
    }
    for (col, &zj) in ad_cols.chunks_exact(out.len()).zip(z) {
        for (o, &a) in out.iter_mut().zip(col) {
            *o += a * zj;
        }
    }
}

/// The saveable state of a [`ModalController`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    pub enabled: Vec<bool>,
    pub t_on: Vec<f64>,
    pub z: Vec<Vec<f64>>,
}

/// All modal controllers together.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModalController {
    pub modes: Vec<ModeRuntime>,
    /// Volts = modal actuation / scale.
    pub scale: f64,
    /// Controller input = modal pressure (Pa) / measurement_scale.
    pub measurement_scale: f64,
    pub h: f64,
    /// Last modal pressures and modal commands (applied ones; 0 when inactive).
    pub last_p: Vec<f64>,
    pub last_v: Vec<f64>,
}

impl ModalController {
    /// From a design; every controller disabled, `t_on = 0`.
    pub fn new(design: &Design) -> Result<Self, String> {
        let mut modes = Vec::new();
        for m in &design.modes {
            let f = &m.controller;
            let n = f.n;
            if m.e_mic.len() != 12
                || m.e_act.len() != 6
                || f.ad.len() != n * n
                || f.bu.len() != n
                || f.by.len() != n
                || f.cz.len() != n
            {
                return Err(format!("design mode {}: inconsistent dimensions", m.label));
            }
            let mut e_mic = [0.0; 12];
            e_mic.copy_from_slice(&m.e_mic);
            let mut e_act = [0.0; 6];
            e_act.copy_from_slice(&m.e_act);
            modes.push(ModeRuntime {
                label: m.label.clone(),
                e_mic,
                e_act,
                form: f.clone(),
                enabled: false,
                t_on: 0.0,
                z: vec![0.0; n],
                scratch: vec![0.0; n],
                ad_cols: columns(&f.ad, n),
            });
        }
        if !(design.actuation_scale.is_finite() && design.actuation_scale != 0.0) {
            return Err("actuation scale must be finite and nonzero".into());
        }
        if !(design.measurement_scale.is_finite() && design.measurement_scale > 0.0) {
            return Err("measurement scale must be finite and positive".into());
        }
        let k = modes.len();
        Ok(ModalController {
            modes,
            scale: design.actuation_scale,
            measurement_scale: design.measurement_scale,
            h: 1.0 / design.sample_rate_hz,
            last_p: vec![0.0; k],
            last_v: vec![0.0; k],
        })
    }

    /// Enables or disables mode `i` with switch-on time `t_on` (ignored if out of range).
    pub fn set(&mut self, i: usize, enabled: bool, t_on: f64) {
        if let Some(m) = self.modes.get_mut(i) {
            m.enabled = enabled;
            m.t_on = t_on;
        }
    }

    /// Whether mode `i` is active at time `t`.
    pub fn active(&self, i: usize, t: f64) -> bool {
        self.modes.get(i).is_some_and(|m| m.enabled && t >= m.t_on)
    }

    /// One sample at time `t`: returns the six speaker voltages.
    pub fn step(&mut self, t: f64, p_mic: &[f64; 12]) -> [f64; 6] {
        let mut v_act = [0.0; 6];
        for (i, m) in self.modes.iter_mut().enumerate() {
            let mut y = 0.0;
            for (e, &p) in m.e_mic.iter().zip(p_mic) {
                y += e * if p.is_finite() { p } else { 0.0 };
            }
            let y_pa = y;
            let y = y / self.measurement_scale;
            let active = m.enabled && t >= m.t_on;
            let f = &m.form;
            let n = f.n;
            // A deserialised controller may carry inconsistent vectors: skip it rather than
            // index out of bounds; the scratch (not serialised) is sized once.
            if f.ad.len() != n * n
                || f.bu.len() != n
                || f.by.len() != n
                || f.cz.len() != n
                || m.z.len() != n
            {
                continue;
            }
            if m.scratch.len() != n {
                m.scratch.resize(n, 0.0);
            }
            if m.ad_cols.len() != n * n {
                m.ad_cols = columns(&f.ad, n);
            }
            let mut u = f.dy * y;
            for j in 0..n {
                u += f.cz[j] * m.z[j];
            }
            let ua = if active && u.is_finite() { u } else { 0.0 };
            update_rows(&m.ad_cols, &f.bu, &f.by, &m.z, ua, y, &mut m.scratch);
            if m.scratch.iter().all(|x| x.is_finite()) {
                m.z.copy_from_slice(&m.scratch);
            } else {
                m.z.iter_mut().for_each(|x| *x = 0.0);
            }
            for (v, e) in v_act.iter_mut().zip(&m.e_act) {
                *v += e * ua / self.scale;
            }
            if let Some(p) = self.last_p.get_mut(i) {
                *p = y_pa;
            }
            if let Some(v) = self.last_v.get_mut(i) {
                *v = ua;
            }
        }
        v_act
    }

    /// Resets every estimator state to zero.
    pub fn reset(&mut self) {
        for m in &mut self.modes {
            m.z.iter_mut().for_each(|x| *x = 0.0);
        }
    }

    pub fn state(&self) -> ControllerState {
        ControllerState {
            enabled: self.modes.iter().map(|m| m.enabled).collect(),
            t_on: self.modes.iter().map(|m| m.t_on).collect(),
            z: self.modes.iter().map(|m| m.z.clone()).collect(),
        }
    }

    /// Restores a state saved by [`state`](Self::state); errors on a dimension mismatch.
    pub fn restore(&mut self, s: &ControllerState) -> Result<(), String> {
        let k = self.modes.len();
        if s.enabled.len() != k || s.t_on.len() != k || s.z.len() != k {
            return Err("controller state: wrong number of modes".into());
        }
        for (m, z) in self.modes.iter().zip(&s.z) {
            if z.len() != m.z.len() {
                return Err(format!(
                    "controller state: mode {} has wrong order",
                    m.label
                ));
            }
        }
        for (i, m) in self.modes.iter_mut().enumerate() {
            m.enabled = s.enabled[i];
            m.t_on = s.t_on[i];
            m.z.copy_from_slice(&s.z[i]);
        }
        Ok(())
    }

    /// The state as bytes: per mode `enabled` (1 byte), `t_on`, then `z` (f64 LE).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        for m in &self.modes {
            out.push(m.enabled as u8);
            out.extend_from_slice(&m.t_on.to_le_bytes());
            for x in &m.z {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out
    }

    /// The length of [`to_bytes`](Self::to_bytes).
    pub fn bytes_len(&self) -> usize {
        self.modes.iter().map(|m| 1 + 8 * (1 + m.z.len())).sum()
    }

    /// Restores from [`to_bytes`](Self::to_bytes); errors (no change) on a length mismatch
    /// or a non-finite switch-on time or estimator state (which [`step`](Self::step) would
    /// otherwise silently reset to zero), naming the mode and the value.
    pub fn from_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        let need = self.bytes_len();
        if bytes.len() != need {
            return Err(format!(
                "controller state: {} bytes, expected {need}",
                bytes.len()
            ));
        }
        let f64_at = |o: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[o..o + 8]);
            f64::from_le_bytes(b)
        };
        let mut o = 0;
        let mut parsed = Vec::with_capacity(self.modes.len());
        for m in &self.modes {
            let enabled = bytes[o] != 0;
            let t_on = f64_at(o + 1);
            if !t_on.is_finite() {
                return Err(format!(
                    "controller state: switch-on time t_on of mode {} is {t_on}, not finite",
                    m.label
                ));
            }
            o += 9;
            let mut z = Vec::with_capacity(m.z.len());
            for j in 0..m.z.len() {
                let x = f64_at(o);
                if !x.is_finite() {
                    return Err(format!(
                        "controller state: estimator state z[{j}] of mode {} is {x}, not finite",
                        m.label
                    ));
                }
                z.push(x);
                o += 8;
            }
            parsed.push((enabled, t_on, z));
        }
        for (m, (enabled, t_on, z)) in self.modes.iter_mut().zip(parsed) {
            m.enabled = enabled;
            m.t_on = t_on;
            m.z.copy_from_slice(&z);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The row-by-row loop the update must match bit for bit (the estimator's formula).
    fn by_rows(ad: &[f64], bu: &[f64], by: &[f64], z: &[f64], ua: f64, y: f64) -> Vec<f64> {
        let n = z.len();
        (0..n)
            .map(|r| {
                let mut acc = bu[r] * ua + by[r] * y;
                for j in 0..n {
                    acc += ad[r * n + j] * z[j];
                }
                acc
            })
            .collect()
    }

    #[test]
    fn column_update_has_the_bits_of_the_row_sums() {
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            // Spread over many binades, both signs: rounding differences would show.
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            (u - 0.5) * 10f64.powi((s % 7) as i32 - 3)
        };
        // 12 takes the register path, the others the general one.
        for n in [12, 7, 13, 1] {
            let ad: Vec<f64> = (0..n * n).map(|_| next()).collect();
            let (bu, by, z): (Vec<f64>, Vec<f64>, Vec<f64>) = (
                (0..n).map(|_| next()).collect(),
                (0..n).map(|_| next()).collect(),
                (0..n).map(|_| next()).collect(),
            );
            let (ua, y) = (next(), next());
            let mut out = vec![0.0; n];
            update_rows(&columns(&ad, n), &bu, &by, &z, ua, y, &mut out);
            let want = by_rows(&ad, &bu, &by, &z, ua, y);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out), bits(&want), "n = {n}");
        }
    }
}
