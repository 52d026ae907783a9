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

/// Decay after a switch-on at `t_on`: the time until the envelope first falls below `1/e` of
/// its value at `t_on`, and the decay rate fitted (least squares on ln envelope) from `t_on`
/// until the envelope reaches `floor_fraction` of its initial value or `t_end`.
pub fn decay(
    tr: &Trace,
    i: usize,
    t_on: f64,
    t_end: f64,
    floor_fraction: f64,
) -> Option<(f64, f64)> {
    let len = ((0.01 / tr.dt()).round() as usize).max(1);
    let w = tr.window(t_on, t_end);
    let env = envelope(&tr.t[w.clone()], &tr.modal[i][w], len);
    let a0 = env.first()?.1;
    if a0 <= 0.0 {
        return None;
    }
    let t_e = env.iter().find(|(_, a)| *a < a0 / std::f64::consts::E)?.0 - t_on;
    let pts: Vec<(f64, f64)> = env
        .iter()
        .take_while(|(_, a)| *a > floor_fraction * a0)
        .map(|(t, a)| (*t, a.ln()))
        .collect();
    if pts.len() < 3 {
        return Some((t_e, f64::NAN));
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some((t_e, num / den))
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
