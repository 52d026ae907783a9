//! What a run shows, measured and labelled with units (`summary.json`, the printed summary),
//! its CSV, and its PNG figures (Figs. 13-15).
//!
//! * Limit cycle: called that only where it has settled (amplitude changing by less than
//!   [`SETTLED`] between the last two half seconds before the first switch-on); where the
//!   run is cut while still growing (Fig. 13 at 4 s) the cycle is measured on an open-loop
//!   continuation of the same plant from the same start, and the window's peak is reported
//!   as what it is.
//! * Spectra: power spectral densities by Welch's method with the same segment length (and
//!   so resolution and normalisation) for the uncontrolled and the controlled window, so
//!   their noise floors compare and the peak reduction is read off directly.
//! * Decays: fitted only where a mode starts at least [`MEASURABLE_DB`] above its noise
//!   floor; elsewhere the summary says why it is not measurable.

use super::analysis::{
    amplitude, band_peak, decay_fit, modal_envelope, peak, welch_psd, DecayFit, Trace,
};
use super::scenario::{Scenario, STEP};
use crate::plot::{write_png, Legend, Note, Panel, Series};
use rijke_model::plant::Plant;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Band in which the spectral peak of the thermoacoustic modes is measured (Hz).
pub const PEAK_BAND: (f64, f64) = (400.0, 700.0);
/// Length of the "controlled" window at the end of a run (s).
pub const LAST_WINDOW: f64 = 2.0;
/// Welch segment length (s): 1 Hz resolution, enough to separate the 557 and 560 Hz modes.
pub const WELCH_SEGMENT: f64 = 1.0;
/// A cycle has settled when its amplitude changes by less than this between the last two
/// half seconds.
pub const SETTLED: f64 = 0.01;
/// A decay is fitted only where the mode starts this far above its noise floor (dB).
pub const MEASURABLE_DB: f64 = 40.0;
/// The fit stops this far above the noise floor (dB), before noise dominates the envelope.
pub const FIT_STOP_DB: f64 = 20.0;
/// How long an open-loop continuation runs to find a settled cycle (s).
const OPEN_LOOP_SPAN: f64 = 8.0;

const LABELS: [&str; 3] = ["cos m=5", "sin m=5", "cos m=6"];
/// Colour of each mode in every figure (indices into the plot palette).
const MODE_COLORS: [usize; 3] = [0, 1, 2];

/// A limit cycle: amplitudes `sqrt(2) RMS` of the modal pressures over a window.
#[derive(Clone, Debug, Serialize)]
pub struct LimitCycle {
    /// Where it was measured: `"run"` (this run, before the first switch-on) or
    /// `"open-loop continuation"` (the plant alone from the same start).
    pub source: &'static str,
    pub window_s: (f64, f64),
    /// cos m=5, sin m=5, cos m=6.
    pub amplitude_pa: [f64; 3],
    /// Peak of the power spectral density of `p_mic[3]` over the window.
    pub frequency_hz: f64,
    /// Largest relative change of an amplitude against the previous half second.
    pub relative_change: f64,
}

/// The spectra of the uncontrolled and the controlled window at microphone 3.
#[derive(Clone, Debug, Serialize)]
pub struct Spectra {
    pub method: String,
    pub resolution_hz: f64,
    pub uncontrolled_window_s: (f64, f64),
    pub uncontrolled_peak_hz: f64,
    /// Power spectral density at the peak, dB re 1 Pa^2/Hz.
    pub uncontrolled_peak_db: f64,
    pub controlled_window_s: (f64, f64),
    pub controlled_peak_hz: f64,
    pub controlled_peak_db: f64,
    /// Reduction of the peak in the 400-700 Hz band.
    pub reduction_db: f64,
}

/// What happened to one mode after its controller switched on.
#[derive(Clone, Debug, Serialize)]
pub struct Decay {
    pub mode: &'static str,
    pub t_on_s: f64,
    /// Envelope (peak over 10 ms) at the switch-on.
    pub amplitude_at_switch_on_pa: f64,
    /// The mode's level in the last 2 s (all controllers on).
    pub noise_floor_pa: f64,
    /// Fitted rate of the envelope (1/s), where measurable.
    pub decay_rate_per_s: Option<f64>,
    /// `-1 / rate`.
    pub e_folding_time_s: Option<f64>,
    pub fit_window_s: Option<(f64, f64)>,
    pub fit_r2: Option<f64>,
    /// Why no rate is given, where none is.
    pub not_measurable: Option<String>,
}

/// The summary of a run: every quantity carries its unit in its name.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub scenario: &'static str,
    /// Before the first switch-on (the paper's 3 to 4 s for Fig. 13, all of it for Fig. 14).
    pub uncontrolled_window_s: (f64, f64),
    /// Peak `|p_mic[3]|` over the uncontrolled window.
    pub uncontrolled_peak_p_mic3_pa: f64,
    /// Peak modal pressures (cos m=5, sin m=5, cos m=6) over the uncontrolled window.
    pub uncontrolled_peak_modal_pa: [f64; 3],
    /// The settled limit cycle (see the module documentation).
    pub limit_cycle: Option<LimitCycle>,
    pub spectra: Spectra,
    pub decays: Vec<Decay>,
}

/// Amplitudes over `[b - 0.5, b)` and their largest relative change against `[b - 1, b - 0.5)`.
fn cycle_at(tr: &Trace, b: f64) -> ([f64; 3], f64) {
    let now = [0, 1, 2].map(|i| amplitude(&tr.modal[i], tr.window(b - 0.5, b)));
    let before = [0, 1, 2].map(|i| amplitude(&tr.modal[i], tr.window(b - 1.0, b - 0.5)));
    let total: f64 = now.iter().sum();
    let change = (0..3)
        .filter(|&i| now[i] > 1e-3 * total)
        .map(|i| (now[i] - before[i]).abs() / now[i])
        .fold(0.0, f64::max);
    (now, change)
}

fn limit_cycle(tr: &Trace, source: &'static str, b: f64) -> LimitCycle {
    let (amplitude_pa, relative_change) = cycle_at(tr, b);
    let seg = (WELCH_SEGMENT.min(0.5) / tr.dt()).round() as usize;
    let (f, p) = welch_psd(&tr.p3[tr.window(b - 0.5, b)], tr.dt(), seg);
    LimitCycle {
        source,
        window_s: (b - 0.5, b),
        amplitude_pa,
        frequency_hz: band_peak(&f, &p, PEAK_BAND.0, PEAK_BAND.1).0,
        relative_change,
    }
}

/// The plant alone from the scenario's start, long enough to settle.
fn open_loop(sc: &Scenario) -> Result<Trace, String> {
    let mut plant = Plant::new(sc.plant.clone())?;
    let mut tr = Trace::default();
    let n = ((OPEN_LOOP_SPAN - sc.start.min(0.0)) / STEP).round() as usize;
    for k in 0..n {
        let t = sc.start + k as f64 * STEP;
        if t >= -1e-12 {
            tr.push(t, plant.p_mic()[2], plant.modal_pressures());
        }
        plant.step(&[0.0; 6], STEP)?;
    }
    Ok(tr)
}

fn db(power: f64) -> f64 {
    10.0 * power.max(1e-300).log10()
}

/// The PSD peaks at microphone 3 in the `uncontrolled` and `controlled` windows (s) and the
/// reduction between them. Both use one Welch segment, [`WELCH_SEGMENT`] or the shorter
/// window, so that their resolution and normalisation agree.
pub fn spectra(tr: &Trace, uncontrolled: (f64, f64), controlled: (f64, f64)) -> Spectra {
    let dt = tr.dt();
    let seg_s = WELCH_SEGMENT
        .min(uncontrolled.1 - uncontrolled.0)
        .min(controlled.1 - controlled.0);
    let seg = (seg_s / dt).round() as usize;
    let (f0, p0) = welch_psd(&tr.p3[tr.window(uncontrolled.0, uncontrolled.1)], dt, seg);
    let before = band_peak(&f0, &p0, PEAK_BAND.0, PEAK_BAND.1);
    // The recorded run ends one step before `controlled.1`: widen so the last sample is in.
    let (f1, p1) = welch_psd(&tr.p3[tr.window(controlled.0, controlled.1 + 1.0)], dt, seg);
    let after = band_peak(&f1, &p1, PEAK_BAND.0, PEAK_BAND.1);
    Spectra {
        method: format!("Welch: Hann segments of {seg_s} s, 50 % overlap, one-sided PSD"),
        resolution_hz: 1.0 / seg_s,
        uncontrolled_window_s: uncontrolled,
        uncontrolled_peak_hz: before.0,
        uncontrolled_peak_db: db(before.1),
        controlled_window_s: controlled,
        controlled_peak_hz: after.0,
        controlled_peak_db: db(after.1),
        reduction_db: db(before.1) - db(after.1),
    }
}

/// Measures a run. The uncontrolled window is the second before the first switch-on or,
/// with `whole_uncontrolled`, all of it from t = 0.
pub fn summarise(sc: &Scenario, tr: &Trace, whole_uncontrolled: bool) -> Summary {
    let t_first = sc.first_switch().unwrap_or(sc.stop);
    let a = if whole_uncontrolled {
        0.0
    } else {
        (t_first - 1.0).max(0.0)
    };
    let w = tr.window(a, t_first);
    let last = (sc.stop - LAST_WINDOW, sc.stop);
    let spectra = spectra(tr, (a, t_first), last);
    let limit_cycle = {
        let here = (t_first >= 1.0).then(|| limit_cycle(tr, "run", t_first));
        match here {
            Some(c) if c.relative_change < SETTLED => Some(c),
            _ => open_loop(sc)
                .ok()
                .map(|ol| limit_cycle(&ol, "open-loop continuation", OPEN_LOOP_SPAN))
                .filter(|c| c.relative_change < SETTLED),
        }
    };
    let mut order: Vec<(usize, f64)> = sc
        .t_on
        .iter()
        .enumerate()
        .filter_map(|(i, t)| t.map(|t| (i, t)))
        .collect();
    order.sort_by(|x, y| x.1.total_cmp(&y.1));
    let decays = order
        .into_iter()
        .map(|(i, t_on)| mode_decay(tr, i, t_on, sc.stop, last))
        .collect();
    Summary {
        scenario: sc.name,
        uncontrolled_window_s: (a, t_first),
        uncontrolled_peak_p_mic3_pa: peak(&tr.p3, w.clone()),
        uncontrolled_peak_modal_pa: [0, 1, 2].map(|i| peak(&tr.modal[i], w.clone())),
        limit_cycle,
        spectra,
        decays,
    }
}

/// What happened to mode `i` after its switch-on at `t_on`: its decay rate where it starts
/// [`MEASURABLE_DB`] above its floor (its peak over `last`), else why not.
pub fn mode_decay(tr: &Trace, i: usize, t_on: f64, stop: f64, last: (f64, f64)) -> Decay {
    let floor = peak(&tr.modal[i], tr.window(last.0, last.1 + 1.0));
    let env = modal_envelope(tr, i, t_on, t_on + 0.02);
    let a0 = env.first().map_or(0.0, |e| e.1);
    let margin_db = 20.0 * (a0 / floor.max(1e-300)).log10();
    let stop_level = floor * 10f64.powf(FIT_STOP_DB / 20.0);
    let fit: Option<DecayFit> = (margin_db >= MEASURABLE_DB)
        .then(|| decay_fit(tr, i, t_on, (t_on + 2.0).min(stop), stop_level))
        .flatten();
    let not_measurable = match (&fit, margin_db >= MEASURABLE_DB) {
        (Some(_), _) => None,
        (None, false) => Some(format!(
            "at switch-on the mode was {a0:.3} Pa, {margin_db:.0} dB above its noise floor of \
             {floor:.3} Pa (at least {MEASURABLE_DB:.0} dB are needed for a decay rate)"
        )),
        (None, true) => Some("fewer than three envelope points above the fit's end".into()),
    };
    Decay {
        mode: LABELS[i],
        t_on_s: t_on,
        amplitude_at_switch_on_pa: a0,
        noise_floor_pa: floor,
        decay_rate_per_s: fit.as_ref().map(|f| f.rate),
        e_folding_time_s: fit.as_ref().map(|f| -1.0 / f.rate),
        fit_window_s: fit.as_ref().map(|f| f.window),
        fit_r2: fit.as_ref().map(|f| f.r2),
        not_measurable,
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let m = self.uncontrolled_peak_modal_pa;
        writeln!(f, "{}:", self.scenario)?;
        writeln!(
            f,
            "  uncontrolled ({:.1} to {:.1} s): peak |p_mic[3]| {:.1} Pa; modal peaks cos5 {:.1}, sin5 {:.1}, cos6 {:.1} Pa",
            self.uncontrolled_window_s.0,
            self.uncontrolled_window_s.1,
            self.uncontrolled_peak_p_mic3_pa,
            m[0],
            m[1],
            m[2]
        )?;
        match &self.limit_cycle {
            Some(c) => writeln!(
                f,
                "  settled limit cycle ({}, {:.1} to {:.1} s): cos5 {:.1}, sin5 {:.1}, cos6 {:.1} Pa at {:.1} Hz",
                c.source,
                c.window_s.0,
                c.window_s.1,
                c.amplitude_pa[0],
                c.amplitude_pa[1],
                c.amplitude_pa[2],
                c.frequency_hz
            )?,
            None => writeln!(f, "  no settled limit cycle found")?,
        }
        let s = &self.spectra;
        writeln!(
            f,
            "  PSD peak at mic 3 ({:.0} Hz resolution): {:.1} Hz, {:.1} dB re 1 Pa^2/Hz; last {LAST_WINDOW} s: {:.1} Hz, {:.1} dB; reduction {:.1} dB",
            s.resolution_hz,
            s.uncontrolled_peak_hz,
            s.uncontrolled_peak_db,
            s.controlled_peak_hz,
            s.controlled_peak_db,
            s.reduction_db
        )?;
        for d in &self.decays {
            match (d.decay_rate_per_s, &d.not_measurable) {
                (Some(r), _) => writeln!(
                    f,
                    "  {} on at {:.1} s (from {:.1} Pa): decay rate {:.1} 1/s (1/e in {:.3} s, r^2 {:.3})",
                    d.mode,
                    d.t_on_s,
                    d.amplitude_at_switch_on_pa,
                    r,
                    -1.0 / r,
                    d.fit_r2.unwrap_or(f64::NAN)
                )?,
                (None, why) => writeln!(
                    f,
                    "  {} on at {:.1} s: no decay rate: {}",
                    d.mode,
                    d.t_on_s,
                    why.as_deref().unwrap_or("not measurable")
                )?,
            }
        }
        Ok(())
    }
}

/// `time,p_mic[3],p_m5c,p_m5s,p_m6c` (s, Pa), one row per communication point.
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

/// Extremes of each of about `cols` pixel columns (so that the oscillation's envelope is
/// drawn faithfully), scaled by `scale`.
fn minmax(t: &[f64], x: &[f64], cols: usize, scale: f64) -> Vec<(f64, f64)> {
    let stride = (t.len() / cols).max(1);
    let mut pts = Vec::with_capacity(2 * t.len() / stride + 2);
    for (c, tc) in x.chunks(stride).zip(t.chunks(stride)) {
        let lo = c.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = c.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        pts.push((tc[0], lo * scale));
        pts.push((tc[0], hi * scale));
    }
    pts
}

/// Figs. 13 and 14: pressure at microphone 3 and the three modal pressures (kPa, the
/// modal panels on one scale), then the modal envelopes in dB re 1 Pa with the fitted decay
/// after each switch-on drawn and its rate written beside it.
pub fn write_time_figure(
    path: &Path,
    sc: &Scenario,
    tr: &Trace,
    s: &Summary,
) -> Result<(), String> {
    let name = sc.name;
    let markers: Vec<(f64, String)> = {
        let mut m: Vec<(f64, String)> = sc
            .t_on
            .iter()
            .zip(LABELS)
            .filter_map(|(t, l)| t.map(|t| (t, format!("{l} on"))))
            .collect();
        m.sort_by(|a, b| a.0.total_cmp(&b.0));
        m
    };
    let cols = 1800;
    let x_range = Some((tr.t[0], *tr.t.last().unwrap_or(&sc.stop)));
    let mut panels = vec![Panel {
        x_range,
        ..Panel::new(
            &format!("{name}: pressure at microphone 3"),
            "time (s)",
            "p_mic[3] (kPa)",
        )
    }
    .with(Series::line("", minmax(&tr.t, &tr.p3, cols, 1e-3)))];
    let modal_max = tr
        .modal
        .iter()
        .flat_map(|m| m.iter())
        .fold(0.0f64, |a, v| a.max(v.abs()))
        * 1e-3;
    for (i, l) in LABELS.iter().enumerate() {
        panels.push(
            Panel {
                y_range: Some((-1.05 * modal_max, 1.05 * modal_max)),
                x_range,
                ..Panel::new(
                    &format!("{name}: modal pressure {l} (common scale)"),
                    "time (s)",
                    "p (kPa)",
                )
            }
            .with(
                Series::line("", minmax(&tr.t, &tr.modal[i], cols, 1e-3)).colored(MODE_COLORS[i]),
            ),
        );
    }
    // Envelopes in dB re 1 Pa, with the fitted decays.
    let mut env = Panel {
        x_range,
        legend: Legend::MiddleLeft,
        ..Panel::new(
            &format!("{name}: modal envelopes (peak over 10 ms) and fitted decays"),
            "time (s)",
            "dB re 1 Pa",
        )
    };
    let t_end = *tr.t.last().unwrap_or(&sc.stop) + STEP;
    for (i, l) in LABELS.iter().enumerate() {
        let pts: Vec<(f64, f64)> = modal_envelope(tr, i, tr.t[0], t_end)
            .into_iter()
            .map(|(t, a)| (t, 20.0 * a.max(1e-6).log10()))
            .collect();
        env = env.with(Series::line(*l, pts).colored(MODE_COLORS[i]));
    }
    for d in &s.decays {
        let i = LABELS.iter().position(|l| *l == d.mode).unwrap_or(0);
        if let (Some(rate), Some((a, b))) = (d.decay_rate_per_s, d.fit_window_s) {
            let a0 = 20.0 * d.amplitude_at_switch_on_pa.log10();
            let slope = 20.0 * rate / std::f64::consts::LN_10;
            env = env.with(
                Series::line("", vec![(a, a0), (b, a0 + slope * (b - a))])
                    .colored(3)
                    .bold(),
            );
            env.notes.push(Note::new(
                (a + 0.01 * (t_end - tr.t[0]), a0 + 3.0),
                format!("{rate:.1} 1/s"),
                MODE_COLORS[i],
            ));
        } else if d.not_measurable.is_some() {
            let a0 = 20.0 * d.amplitude_at_switch_on_pa.max(1e-6).log10();
            let margin = 20.0 * (d.amplitude_at_switch_on_pa / d.noise_floor_pa).log10();
            env.notes.push(Note::new(
                (d.t_on_s - 0.2 * (t_end - tr.t[0]), a0 + 6.0),
                format!("no rate: {margin:.0} dB above its floor"),
                MODE_COLORS[i],
            ));
        }
    }
    panels.push(env);
    for p in panels.iter_mut() {
        p.markers = markers.clone();
    }
    write_png(path, 1200, 270, &panels)
}

/// Fig. 15: power spectral densities at microphone 3 without control (the uncontrolled
/// window) and with all controllers (the last 2 s), same resolution and normalisation, in
/// dB re 1 Pa^2/Hz, the peaks marked.
pub fn write_spectrum_figure(
    path: &Path,
    fig: &str,
    tr: &Trace,
    s: &Summary,
) -> Result<(), String> {
    let dt = tr.dt();
    let seg = (WELCH_SEGMENT / dt).round() as usize;
    let sp = &s.spectra;
    let (a, b) = sp.uncontrolled_window_s;
    let (c, d) = sp.controlled_window_s;
    let curve = |w: std::ops::Range<usize>| -> Vec<(f64, f64)> {
        let (f, p) = welch_psd(&tr.p3[w], dt, seg);
        f.into_iter()
            .zip(p)
            .filter(|(f, _)| *f >= 20.0 && *f <= 1000.0)
            .map(|(f, p)| (f, db(p)))
            .collect()
    };
    let mut panel = Panel {
        legend: Legend::UpperLeft,
        ..Panel::new(
            &format!(
                "{fig}: power spectral density at microphone 3 (Welch, {} Hz resolution)",
                sp.resolution_hz
            ),
            "frequency (Hz)",
            "PSD (dB re 1 Pa^2/Hz)",
        )
    }
    .with(Series::line(
        format!("without control ({a} to {b} s)"),
        curve(tr.window(a, b)),
    ))
    .with(Series::line(
        format!("all controllers on (last {LAST_WINDOW} s, {c} to {d} s)"),
        curve(tr.window(c, d + 1.0)),
    ));
    // Each peak marked by a dot, its text beside it: the controlled one to its left, where
    // both spectra lie far below it (to its right, the uncontrolled curve's side peaks can
    // reach its height, and a text there read as naming one of them).
    let peaks = [
        (sp.uncontrolled_peak_hz, sp.uncontrolled_peak_db),
        (sp.controlled_peak_hz, sp.controlled_peak_db),
    ];
    for (i, &p) in peaks.iter().enumerate() {
        panel.series.push(Series::scatter("", vec![p]).colored(i));
    }
    panel.notes.push(Note::new(
        (sp.uncontrolled_peak_hz + 8.0, sp.uncontrolled_peak_db - 3.0),
        format!(
            "{:.1} Hz: {:.0} dB",
            sp.uncontrolled_peak_hz, sp.uncontrolled_peak_db
        ),
        0,
    ));
    panel.notes.push(Note::ending_at(
        (sp.controlled_peak_hz - 8.0, sp.controlled_peak_db - 1.0),
        format!(
            "peak {:.1} Hz: {:.0} dB (reduction {:.0} dB)",
            sp.controlled_peak_hz, sp.controlled_peak_db, sp.reduction_db
        ),
        1,
    ));
    write_png(path, 1000, 520, &[panel])
}
