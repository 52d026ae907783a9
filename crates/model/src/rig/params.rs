//! Rig parameters with the defaults of `shared/spec/annular-rijke.md` (the paper's values
//! and the spec's documented decisions). Per-tube values are possible: an asymmetric rig is
//! a real use case.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Number of tubes (and microphones) and of speakers.
pub const N_TUBES: usize = 12;
pub const N_SPEAKERS: usize = 6;

/// Gas properties.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Gas {
    /// Mean pressure (Pa). \[decision\]
    pub p0: f64,
    /// Specific gas constant (J/(kg K)). \[decision\]
    pub r_gas: f64,
    /// Ratio of specific heats. \[decision\]
    pub gamma: f64,
}

impl Default for Gas {
    fn default() -> Self {
        Gas {
            p0: 101325.0,
            r_gas: 287.0,
            gamma: 1.4,
        }
    }
}

impl Gas {
    pub fn sound_speed(&self, t: f64) -> f64 {
        (self.gamma * self.r_gas * t).sqrt()
    }
    pub fn density(&self, t: f64) -> f64 {
        self.p0 / (self.r_gas * t)
    }
    /// Characteristic impedance `rho c` (Pa s/m).
    pub fn impedance(&self, t: f64) -> f64 {
        self.density(t) * self.sound_speed(t)
    }
}

/// One tube from its open end to the annulus, with its heating grid.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Tube {
    /// Tube length, open end to annulus (m). [decision, calibrated]
    pub lt: f64,
    /// Grid position from the open end (m). [decision, calibrated]
    pub xg: f64,
    /// Microphone position from the open end (m).
    pub xm: f64,
    /// Inner radius (m).
    pub rt: f64,
    /// Upstream (cold) temperature (K).
    pub t_us: f64,
    /// Downstream (hot) temperature (K); equal to `t_us` when the grid is off.
    pub t_ds: f64,
    /// Heat-release time constant `ct` of `F(s) = gain / (1 + s ct)` (s).
    pub ct: f64,
    /// Heat-release gain of `F(s)` (Eq. 10: 0.5).
    pub heat_gain: f64,
}

impl Default for Tube {
    fn default() -> Self {
        Tube {
            lt: 0.290,
            xg: 0.090,
            xm: 0.045,
            rt: 0.030,
            t_us: 296.0,
            t_ds: 374.0,
            ct: 0.29e-3,
            heat_gain: 0.5,
        }
    }
}

impl Tube {
    pub fn area(&self) -> f64 {
        PI * self.rt * self.rt
    }
}

/// The annular duct.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Annulus {
    /// Axial length (m).
    pub la: f64,
    /// Outer and inner radius (m).
    pub r_outer: f64,
    pub r_inner: f64,
    /// Outlet end correction added to `la` for the axial wavenumbers (m); the paper has none.
    pub end_correction: f64,
    /// Modal damping factor: `alpha_ml = alpha * omega_ml` (Eq. 12).
    pub alpha: f64,
    /// Highest azimuthal order kept (modes m = 0..=m_max).
    pub m_max: usize,
    /// Number of axial orders kept (l = 0..n_axial).
    pub n_axial: usize,
    /// Temperature of the annulus gas (K): the hot downstream temperature.
    pub temperature: f64,
}

impl Default for Annulus {
    fn default() -> Self {
        Annulus {
            la: 0.605,
            r_outer: 0.400,
            r_inner: 0.320,
            end_correction: 0.0,
            alpha: 0.02,
            m_max: 12,
            n_axial: 11,
            temperature: 374.0,
        }
    }
}

impl Annulus {
    pub fn mean_radius(&self) -> f64 {
        0.5 * (self.r_outer + self.r_inner)
    }
    pub fn area(&self) -> f64 {
        PI * (self.r_outer.powi(2) - self.r_inner.powi(2))
    }
}

/// The loudspeakers.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Speakers {
    /// Gain `K` (m/(s V)).
    pub gain: f64,
    /// High-pass corner (Hz) of `(s / (s + 2 pi f))^2`.
    pub corner_hz: f64,
    /// Electro-acoustic delay (s).
    pub delay: f64,
    /// Axial position downstream of the annulus' upstream wall (m). \[decision\]
    pub xsp: f64,
    /// Hole diameter (m). \[decision\]
    pub hole_diameter: f64,
}

impl Default for Speakers {
    fn default() -> Self {
        Speakers {
            gain: 400.0,
            corner_hz: 200.0,
            delay: 0.6e-3,
            xsp: 0.040,
            hole_diameter: 0.040,
        }
    }
}

impl Speakers {
    pub fn hole_area(&self) -> f64 {
        PI * (0.5 * self.hole_diameter).powi(2)
    }
}

/// Pade orders of the delay approximants (Table 1).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PadeOrders {
    /// Round trip open end - microphone.
    pub open_end: usize,
    /// Each direction microphone - grid.
    pub mic_grid: usize,
    /// Each direction grid - annulus.
    pub grid_annulus: usize,
    /// Speaker delay.
    pub speaker: usize,
}

impl Default for PadeOrders {
    fn default() -> Self {
        PadeOrders {
            open_end: 6,
            mic_grid: 4,
            grid_annulus: 8,
            speaker: 5,
        }
    }
}

/// Levine-Schwinger radiation, realised as the positive-real `Z(s) = M s Rr / (M s + Rr)`
/// with `M = end_factor Rt / c_us` and `Rr = 4 end_factor^2` \[decision\].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Radiation {
    pub end_factor: f64,
}

impl Default for Radiation {
    fn default() -> Self {
        Radiation { end_factor: 0.6133 }
    }
}

/// Everything the network model depends on.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RigParams {
    pub gas: Gas,
    /// Tube k sits at angle `(k-1) * 30 deg`; microphone k is in tube k.
    pub tubes: Vec<Tube>,
    pub annulus: Annulus,
    pub speakers: Speakers,
    pub radiation: Radiation,
    pub pade: PadeOrders,
}

impl Default for RigParams {
    fn default() -> Self {
        Self::hot()
    }
}

impl RigParams {
    /// Heating grids on (the paper's unstable configuration).
    pub fn hot() -> Self {
        RigParams {
            gas: Gas::default(),
            tubes: vec![Tube::default(); N_TUBES],
            annulus: Annulus::default(),
            speakers: Speakers::default(),
            radiation: Radiation::default(),
            pade: PadeOrders::default(),
        }
    }

    /// Heating off: the downstream gas is at the upstream temperature everywhere.
    pub fn cold() -> Self {
        let mut p = Self::hot();
        p.set_hot(false);
        p
    }

    /// Switches the grids on (T_ds = 374 K) or off (T_ds = T_us) in every tube and the annulus.
    pub fn set_hot(&mut self, hot: bool) {
        let t_ds = if hot {
            Tube::default().t_ds
        } else {
            self.tubes[0].t_us
        };
        self.set_temperatures(self.tubes[0].t_us, t_ds);
    }

    /// Sets the same upstream and downstream temperatures everywhere.
    pub fn set_temperatures(&mut self, t_us: f64, t_ds: f64) {
        for t in &mut self.tubes {
            t.t_us = t_us;
            t.t_ds = t_ds;
        }
        self.annulus.temperature = t_ds;
    }

    /// Applies `f` to every tube (for the symmetric parameters: Lt, xg, ct, ...).
    pub fn for_each_tube(&mut self, f: impl Fn(&mut Tube)) {
        self.tubes.iter_mut().for_each(f);
    }

    /// Angle of tube / microphone k (0-based), rad.
    pub fn tube_angle(k: usize) -> f64 {
        (k as f64) * 2.0 * PI / N_TUBES as f64
    }

    /// Angle of speaker j (0-based), rad: 30 deg + j * 60 deg.
    pub fn speaker_angle(j: usize) -> f64 {
        PI / 6.0 + (j as f64) * PI / 3.0
    }

    /// True when all tubes are identical (the 12-fold rotational symmetry holds).
    pub fn is_symmetric(&self) -> bool {
        self.tubes.iter().all(|t| t == &self.tubes[0])
    }

    /// Checks physical validity; the message names the offending parameter and its range.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| -> Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v} is invalid: must be finite and > 0"))
            }
        };
        pos("p0", self.gas.p0)?;
        pos("R", self.gas.r_gas)?;
        pos("gamma", self.gas.gamma)?;
        if self.tubes.len() != N_TUBES {
            return Err(format!(
                "{} tubes given, the rig has {N_TUBES}",
                self.tubes.len()
            ));
        }
        for (k, t) in self.tubes.iter().enumerate() {
            let n = k + 1;
            pos(&format!("tube {n} Lt"), t.lt)?;
            pos(&format!("tube {n} xm"), t.xm)?;
            pos(&format!("tube {n} Rt"), t.rt)?;
            pos(&format!("tube {n} T_us"), t.t_us)?;
            pos(&format!("tube {n} T_ds"), t.t_ds)?;
            pos(&format!("tube {n} ct"), t.ct)?;
            if !(t.heat_gain.is_finite() && t.heat_gain >= 0.0) {
                return Err(format!(
                    "tube {n} heat gain = {} is invalid: must be >= 0",
                    t.heat_gain
                ));
            }
            pos(&format!("tube {n} xg"), t.xg)?;
            if t.xm >= t.xg {
                return Err(format!("tube {n}: xm = {} must be < xg = {}", t.xm, t.xg));
            }
            if t.xg >= t.lt {
                return Err(format!("tube {n}: xg = {} must be < Lt = {}", t.xg, t.lt));
            }
        }
        let a = &self.annulus;
        pos("La", a.la)?;
        pos("annulus temperature", a.temperature)?;
        if !(a.r_inner > 0.0 && a.r_inner < a.r_outer && a.r_outer.is_finite()) {
            return Err(format!(
                "annulus radii inner = {}, outer = {}: need 0 < inner < outer",
                a.r_inner, a.r_outer
            ));
        }
        if !(a.alpha.is_finite() && a.alpha >= 0.0) {
            return Err(format!("alpha = {} is invalid: must be >= 0", a.alpha));
        }
        if !(a.end_correction.is_finite() && a.end_correction >= 0.0) {
            return Err(format!(
                "end correction = {} must be >= 0",
                a.end_correction
            ));
        }
        let s = &self.speakers;
        pos("speaker gain K", s.gain)?;
        pos("speaker corner frequency", s.corner_hz)?;
        pos("speaker delay", s.delay)?;
        pos("speaker hole diameter", s.hole_diameter)?;
        if !(s.xsp >= 0.0 && s.xsp <= a.la) {
            return Err(format!("xsp = {} must lie in [0, La = {}]", s.xsp, a.la));
        }
        pos("radiation end factor", self.radiation.end_factor)?;
        for (name, n) in [
            ("Pade order open end", self.pade.open_end),
            ("Pade order mic-grid", self.pade.mic_grid),
            ("Pade order grid-annulus", self.pade.grid_annulus),
            ("Pade order speaker", self.pade.speaker),
        ] {
            if n == 0 || n > 12 {
                return Err(format!("{name} = {n} must be in 1..=12"));
            }
        }
        Ok(())
    }
}
