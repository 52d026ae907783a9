//! Summary figures of a run, its CSV, and its PNG figures (Figs. 13-15).

use super::analysis::{amplitude_spectrum, decay, peak, spectral_peak, Trace};
use super::scenario::Scenario;
use crate::plot::{write_png, Panel, Series};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Band in which the spectral peak of the thermoacoustic modes is measured (Hz).
pub const PEAK_BAND: (f64, f64) = (400.0, 700.0);
/// Length of the "controlled" window at the end of a run (s).
pub const LAST_WINDOW: f64 = 2.0;

const LABELS: [&str; 3] = ["cos m=5", "sin m=5", "cos m=6"];

/// Decay of one mode after its switch-on.
#[derive(Clone, Debug, Serialize)]
pub struct Decay {
    pub mode: &'static str,
    pub t_on: f64,
    /// Time to fall to 1/e of the amplitude at switch-on (s).
    pub e_folding_time: f64,
    /// Fitted exponential rate (1/s).
    pub rate: f64,
}

/// The printed summary of a run.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub scenario: &'static str,
    /// Window before the first switch-on used as "uncontrolled" (s).
    pub uncontrolled_window: (f64, f64),
    /// Peak |p_mic[3]| and modal peaks (Pa) there.
    pub limit_cycle_p3: f64,
    pub limit_cycle_modal: [f64; 3],
    /// Frequency (Hz) and amplitude (Pa) of the spectral peak at microphone 3.
    pub peak_frequency: f64,
    pub peak_amplitude: f64,
    /// Same in the last 2 s.
    pub controlled_peak_frequency: f64,
    pub controlled_peak_amplitude: f64,
    /// Reduction of the spectral peak (dB).
    pub reduction_db: f64,
    pub decays: Vec<Decay>,
}

/// Measures a run. The uncontrolled window is the second before the first switch-on (the
/// paper's 3 to 4 s for Fig. 13) or, with `whole_uncontrolled`, all of it from t = 0.
pub fn summarise(sc: &Scenario, tr: &Trace, whole_uncontrolled: bool) -> Summary {
    let dt = tr.dt();
    let t_first = sc.first_switch().unwrap_or(sc.stop);
    let a = if whole_uncontrolled {
        0.0
    } else {
        (t_first - 1.0).max(0.0)
    };
    let w = tr.window(a, t_first);
    let before = spectral_peak(&tr.p3[w.clone()], dt, PEAK_BAND.0, PEAK_BAND.1);
    let wl = tr.window(sc.stop - LAST_WINDOW, sc.stop + 1.0);
    let after = spectral_peak(&tr.p3[wl], dt, PEAK_BAND.0, PEAK_BAND.1);
    let mut decays = Vec::new();
    let mut order: Vec<(usize, f64)> = sc
        .t_on
        .iter()
        .enumerate()
        .filter_map(|(i, t)| t.map(|t| (i, t)))
        .collect();
    order.sort_by(|x, y| x.1.partial_cmp(&y.1).unwrap());
    for (i, t_on) in order {
        if let Some((te, rate)) = decay(tr, i, t_on, (t_on + 2.0).min(sc.stop), 1e-3) {
            decays.push(Decay {
                mode: LABELS[i],
                t_on,
                e_folding_time: te,
                rate,
            });
        }
    }
    Summary {
        scenario: sc.name,
        uncontrolled_window: (a, t_first),
        limit_cycle_p3: peak(&tr.p3, w.clone()),
        limit_cycle_modal: [0, 1, 2].map(|i| peak(&tr.modal[i], w.clone())),
        peak_frequency: before.0,
        peak_amplitude: before.1,
        controlled_peak_frequency: after.0,
        controlled_peak_amplitude: after.1,
        reduction_db: 20.0 * (before.1 / after.1).log10(),
        decays,
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        writeln!(f, "{}:", self.scenario)?;
        writeln!(
            f,
            "  uncontrolled ({:.1} to {:.1} s): peak |p_mic[3]| {:.1} Pa; modal peaks cos5 {:.1}, sin5 {:.1}, cos6 {:.1} Pa",
            self.uncontrolled_window.0,
            self.uncontrolled_window.1,
            self.limit_cycle_p3,
            self.limit_cycle_modal[0],
            self.limit_cycle_modal[1],
            self.limit_cycle_modal[2]
        )?;
        writeln!(
            f,
            "  spectral peak at mic 3: {:.2} Hz, {:.2} Pa; last {LAST_WINDOW} s: {:.2} Hz, {:.2e} Pa; reduction {:.1} dB",
            self.peak_frequency,
            self.peak_amplitude,
            self.controlled_peak_frequency,
            self.controlled_peak_amplitude,
            self.reduction_db
        )?;
        for d in &self.decays {
            writeln!(
                f,
                "  {} on at {:.1} s: 1/e in {:.3} s, decay rate {:.1} 1/s",
                d.mode, d.t_on, d.e_folding_time, d.rate
            )?;
        }
        Ok(())
    }
}

/// `time,p_mic[3],p_m5c,p_m5s,p_m6c`, one row per communication point.
pub fn write_csv(path: &Path, tr: &Trace) -> Result<(), String> {
    let f =
        std::fs::File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let mut w = std::io::BufWriter::new(f);
    let err = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    writeln!(w, "time,p_mic[3],p_m5c,p_m5s,p_m6c").map_err(err)?;
    for k in 0..tr.t.len() {
        writeln!(
            w,
            "{},{},{},{},{}",
            tr.t[k], tr.p3[k], tr.modal[0][k], tr.modal[1][k], tr.modal[2][k]
        )
        .map_err(err)?;
    }
    Ok(())
}

/// Pressure at microphone 3 and the three modal amplitudes in kPa, switch times marked
/// (the layout of Figs. 13 and 14). Plots the extremes of each pixel column so that the
/// oscillation envelope is drawn faithfully.
pub fn write_time_figure(path: &Path, sc: &Scenario, tr: &Trace) -> Result<(), String> {
    let markers: Vec<(f64, String)> = sc
        .t_on
        .iter()
        .zip(LABELS)
        .filter_map(|(t, l)| t.map(|t| (t, format!("{l} on"))))
        .collect();
    let cols = 1800usize;
    let stride = (tr.t.len() / cols).max(1);
    let minmax = |x: &[f64]| -> Vec<(f64, f64)> {
        let mut pts = Vec::with_capacity(2 * tr.t.len() / stride + 2);
        for (c, tc) in x.chunks(stride).zip(tr.t.chunks(stride)) {
            let lo = c.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = c.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            pts.push((tc[0], lo * 1e-3));
            pts.push((tc[0], hi * 1e-3));
        }
        pts
    };
    let mut panels = vec![Panel::new(
        &format!("{}: pressure at microphone 3", sc.name),
        "time (s)",
        "p_mic[3] (kPa)",
    )
    .with(Series::line("", minmax(&tr.p3)))];
    for (i, l) in LABELS.iter().enumerate() {
        panels.push(
            Panel::new(&format!("modal amplitude {l}"), "time (s)", "p (kPa)")
                .with(Series::line("", minmax(&tr.modal[i]))),
        );
    }
    for p in panels.iter_mut() {
        p.markers = markers.clone();
    }
    write_png(path, 1200, 260, &panels)
}

/// Spectrum at microphone 3 without control (before the first switch-on) and with all
/// controllers (the last 2 s), in dB re 1 Pa (Fig. 15).
pub fn write_spectrum_figure(path: &Path, sc: &Scenario, tr: &Trace) -> Result<(), String> {
    let dt = tr.dt();
    let t_first = sc.first_switch().unwrap_or(sc.stop);
    let before = amplitude_spectrum(&tr.p3[tr.window(0.0, t_first)], dt);
    let after = amplitude_spectrum(&tr.p3[tr.window(sc.stop - LAST_WINDOW, sc.stop + 1.0)], dt);
    let db = |(f, a): (Vec<f64>, Vec<f64>)| -> Vec<(f64, f64)> {
        f.into_iter()
            .zip(a)
            .filter(|(f, _)| *f > 20.0 && *f <= 1000.0)
            .map(|(f, a)| (f, 20.0 * a.max(1e-12).log10()))
            .collect()
    };
    let panel = Panel::new(
        &format!("{}: spectrum at microphone 3", sc.name),
        "frequency (Hz)",
        "amplitude (dB re 1 Pa)",
    )
    .with(Series::line(
        format!("without control (0 to {t_first} s)"),
        db(before),
    ))
    .with(Series::line(
        format!("all controllers on (last {LAST_WINDOW} s)"),
        db(after),
    ));
    write_png(path, 1000, 500, &[panel])
}
