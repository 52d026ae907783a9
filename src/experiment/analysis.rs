//! Measured criteria over time windows of a recorded run: envelopes, spectra, decay rates,
//! spin (phase between cos and sin components).

use rustfft::{num_complex::Complex, FftPlanner};

/// A recorded run: time, pressure at microphone 3, modal pressures cos 5, sin 5, cos 6 (Pa).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub t: Vec<f64>,
    pub p3: Vec<f64>,
    pub modal: [Vec<f64>; 3],
}

impl Trace {
    pub fn push(&mut self, t: f64, p3: f64, modal: [f64; 3]) {
        self.t.push(t);
        self.p3.push(p3);
        for (series, v) in self.modal.iter_mut().zip(modal) {
            series.push(v);
        }
    }

    /// Sample indices with `a <= t < b`.
    pub fn window(&self, a: f64, b: f64) -> std::ops::Range<usize> {
        let lo = self.t.partition_point(|&t| t < a);
        let hi = self.t.partition_point(|&t| t < b);
        lo..hi
    }

    pub fn dt(&self) -> f64 {
        if self.t.len() < 2 {
            return 0.0;
        }
        (self.t[self.t.len() - 1] - self.t[0]) / (self.t.len() - 1) as f64
    }
}

/// Largest absolute value of `x` over the window.
pub fn peak(x: &[f64], w: std::ops::Range<usize>) -> f64 {
    x[w].iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// RMS of `x` over the window.
pub fn rms(x: &[f64], w: std::ops::Range<usize>) -> f64 {
    let n = w.len().max(1) as f64;
    (x[w].iter().map(|v| v * v).sum::<f64>() / n).sqrt()
}

/// Single-sided amplitude spectrum with a Hann window, scaled so that a sinusoid of amplitude
/// `a` shows a peak of `a`. Returns (frequencies in Hz, amplitudes).
pub fn amplitude_spectrum(x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n < 4 {
        return (vec![], vec![]);
    }
    let w: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / (n - 1) as f64).cos())
        .collect();
    let wsum: f64 = w.iter().sum();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&w)
        .map(|(v, w)| Complex::new(v * w, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let half = n / 2 + 1;
    let f = (0..half).map(|k| k as f64 / (n as f64 * dt)).collect();
    let a = buf[..half].iter().map(|z| 2.0 * z.norm() / wsum).collect();
    (f, a)
}

/// Peak of the amplitude spectrum within `[fmin, fmax]`: (frequency, amplitude).
pub fn spectral_peak(x: &[f64], dt: f64, fmin: f64, fmax: f64) -> (f64, f64) {
    let (f, a) = amplitude_spectrum(x, dt);
    f.iter()
        .zip(&a)
        .filter(|(f, _)| **f >= fmin && **f <= fmax)
        .fold(
            (0.0, 0.0),
            |best, (f, a)| if *a > best.1 { (*f, *a) } else { best },
        )
}

/// Envelope: peak |x| over consecutive windows of `len` samples; (centre time, value).
pub fn envelope(t: &[f64], x: &[f64], len: usize) -> Vec<(f64, f64)> {
    x.chunks(len)
        .zip(t.chunks(len))
        .map(|(c, tc)| {
            (
                0.5 * (tc[0] + tc[tc.len() - 1]),
                c.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            )
        })
        .collect()
}

/// Power spectral density by Welch's method: Hann-windowed segments of `seg` samples with
/// 50 % overlap, one-sided, in units of x^2/Hz (so that its integral is the mean square).
/// The same `seg` for two signals gives the same resolution and normalisation, so their
/// noise floors and peaks compare directly. Returns (frequencies in Hz, density).
pub fn welch_psd(x: &[f64], dt: f64, seg: usize) -> (Vec<f64>, Vec<f64>) {
    let seg = seg.min(x.len());
    if seg < 4 {
        return (vec![], vec![]);
    }
    let w: Vec<f64> = (0..seg)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / seg as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let fft = FftPlanner::new().plan_fft_forward(seg);
    let half = seg / 2 + 1;
    let mut acc = vec![0.0; half];
    let mut count = 0usize;
    let hop = seg / 2;
    let mut start = 0;
    while start + seg <= x.len() {
        let mut buf: Vec<Complex<f64>> = x[start..start + seg]
            .iter()
            .zip(&w)
            .map(|(v, w)| Complex::new(v * w, 0.0))
            .collect();
        fft.process(&mut buf);
        for (a, z) in acc.iter_mut().zip(&buf[..half]) {
            *a += z.norm_sqr();
        }
        count += 1;
        start += hop;
    }
    let scale = dt / (w2 * count as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (seg.is_multiple_of(2) && k == half - 1) {
                1.0
            } else {
                2.0
            };
            a * scale * one_sided
        })
        .collect();
    let f = (0..half).map(|k| k as f64 / (seg as f64 * dt)).collect();
    (f, psd)
}

/// Peak of a spectrum within `[fmin, fmax]`: (frequency, value).
pub fn band_peak(f: &[f64], v: &[f64], fmin: f64, fmax: f64) -> (f64, f64) {
    f.iter()
        .zip(v)
        .filter(|(f, _)| **f >= fmin && **f <= fmax)
        .fold(
            (0.0, 0.0),
            |best, (f, a)| if *a > best.1 { (*f, *a) } else { best },
        )
}

/// Amplitude of an oscillation over a window: `sqrt(2)` times its RMS (exact for a
/// sinusoid, insensitive to where the peaks fall).
pub fn amplitude(x: &[f64], w: std::ops::Range<usize>) -> f64 {
    std::f64::consts::SQRT_2 * rms(x, w)
}

/// A fitted exponential decay of one mode after its switch-on.
#[derive(Clone, Debug, PartialEq)]
pub struct DecayFit {
    /// Envelope (peak over 10 ms) at the switch-on (Pa).
    pub amplitude_on: f64,
    /// Fitted rate (1/s): least squares on ln envelope over `window`.
    pub rate: f64,
    /// The fitted span: from the switch-on until the envelope reaches `stop_level`.
    pub window: (f64, f64),
    /// Coefficient of determination of the fit.
    pub r2: f64,
}

/// The envelope of mode `i` (peak over windows of 10 ms) from `a` to `b`: (centre time, Pa).
pub fn modal_envelope(tr: &Trace, i: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    let len = ((0.01 / tr.dt()).round() as usize).max(1);
    let w = tr.window(a, b);
    envelope(&tr.t[w.clone()], &tr.modal[i][w], len)
}

/// Fits the decay of mode `i` switched on at `t_on`, from the switch-on until its envelope
/// falls to `stop_level` (Pa) or `t_end`. `None` when fewer than three envelope points lie
/// above `stop_level` (nothing to fit).
pub fn decay_fit(tr: &Trace, i: usize, t_on: f64, t_end: f64, stop_level: f64) -> Option<DecayFit> {
    let env = modal_envelope(tr, i, t_on, t_end);
    let a0 = env.first()?.1;
    let pts: Vec<(f64, f64)> = env
        .iter()
        .take_while(|(_, a)| *a > stop_level)
        .map(|(t, a)| (*t, a.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let rate = sxy / sxx;
    Some(DecayFit {
        amplitude_on: a0,
        rate,
        window: (t_on, pts.last().map_or(t_on, |p| p.0)),
        r2: if syy > 0.0 {
            sxy * sxy / (sxx * syy)
        } else {
            1.0
        },
    })
}

/// Phase lag (degrees, in (-180, 180]) of `y` behind `x` at their common dominant frequency,
/// from the cross spectrum over the window.
pub fn phase_lag_deg(x: &[f64], y: &[f64], dt: f64) -> f64 {
    let n = x.len().min(y.len());
    let mut bx: Vec<Complex<f64>> = x[..n].iter().map(|v| Complex::new(*v, 0.0)).collect();
    let mut by: Vec<Complex<f64>> = y[..n].iter().map(|v| Complex::new(*v, 0.0)).collect();
    let fft = FftPlanner::new().plan_fft_forward(n);
    fft.process(&mut bx);
    fft.process(&mut by);
    let _ = dt;
    let k = (1..n / 2)
        .max_by(|&a, &b| {
            (bx[a].norm() * by[a].norm())
                .partial_cmp(&(bx[b].norm() * by[b].norm()))
                .unwrap()
        })
        .unwrap_or(1);
    (bx[k] * by[k].conj()).arg().to_degrees()
}
