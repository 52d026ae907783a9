//! The nonlinear time-domain plant: the exact linear network, saturation of each grid's
//! heat-release input, white noise at each grid's downstream velocity.
//!
//! Saturation scheme (spec section 7): the whole linear loop, heat release `q` driven by
//! `u_us` itself, stays inside the exact propagation; only the dead-zone excess
//! `d = u_us - sat(u_us)` is fed back, held over each internal step. `d` is zero until a
//! grid saturates, so the linear regime is exact and only the saturated part carries a
//! hold error (measured against finer internal steps in the tests).

use super::channels::Channels;
use super::config::{PlantConfig, Propagation};
use super::exact::Propagator;
use super::fast::{FastPropagator, UnitInfo};
use super::initial::{initial_state, initial_state_fast};
use super::noise::Noise;
use super::simd::Isa;
use crate::rig::modal::{mic_basis, CONTROLLED};
use crate::rig::network::{self, Network};
use crate::rig::params::{N_SPEAKERS, N_TUBES};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Relative tolerance for treating a step as a whole number of internal steps.
const STEP_TOL: f64 = 1e-9;

/// Everything that evolves: restore it and the plant continues bit-identically.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlantState {
    pub time: f64,
    /// State in the propagator's decoupled coordinates.
    pub z: Vec<f64>,
    pub noise: Noise,
}

/// The reference propagation: dense exponentials of the decoupled components.
#[derive(Clone, Debug)]
struct Reference {
    prop: Propagator,
    z: DVector<f64>,
    u: DVector<f64>,
    ch: Channels,
}

#[derive(Clone, Debug)]
enum Engine {
    Reference(Box<Reference>),
    Fast(Box<FastPropagator>),
}

/// The time-domain plant.
#[derive(Clone, Debug)]
pub struct Plant {
    cfg: PlantConfig,
    engine: Engine,
    noise: Noise,
    time: f64,
    /// Latest outputs.
    p_mic: [f64; N_TUBES],
    u_us: [f64; N_TUBES],
    e_modal: [[f64; N_TUBES]; 3],
    /// The speaker voltages held since the last step.
    v_act: [f64; N_SPEAKERS],
    /// What a failed step restores (buffers reused from step to step; `None` only while a
    /// step runs, or before the first).
    rollback: Option<Box<Rollback>>,
    /// The split of the last communication step (kept: `f64::round` and `floor` are calls
    /// into libm on the x86-64 baseline, which has no SSE4.1 rounding instruction).
    split: Option<StepSplit>,
}

/// A communication step `h` cut into `whole` internal steps of `dt`, then a `remainder`
/// computed from `h` (not from absolute times) so that a fixed communication step reuses
/// one discretisation.
#[derive(Clone, Copy, Debug)]
struct StepSplit {
    h: f64,
    dt: f64,
    whole: f64,
    remainder: f64,
    with_remainder: bool,
}

impl StepSplit {
    fn of(h: f64, dt: f64) -> StepSplit {
        let ratio = h / dt;
        let mut whole = ratio.round();
        if (ratio - whole).abs() > STEP_TOL * ratio.max(1.0) {
            whole = ratio.floor();
        }
        let remainder = h - whole * dt;
        StepSplit {
            h,
            dt,
            whole,
            remainder,
            with_remainder: whole * dt < h && remainder > STEP_TOL * dt,
        }
    }
}

/// The plant before the current step.
#[derive(Clone, Debug)]
struct Rollback {
    v_act: [f64; N_SPEAKERS],
    /// Time and noise always; the state vector `z` only for steps of several internal steps
    /// (the fast propagation undoes a single internal step in O(1)).
    state: PlantState,
}

impl Plant {
    /// Builds the plant (network, decomposition, discretisation, initial state), its fast
    /// propagation with this process's instruction set ([`Isa::selected`]).
    pub fn new(cfg: PlantConfig) -> Result<Self, String> {
        Self::with_isa(cfg, Isa::selected())
    }

    /// Like [`new`](Self::new) with a given instruction set for the fast propagation (to
    /// compare the sets in one process; everything else should use `new`, so that every
    /// plant of a machine computes the same bits). An error if the CPU lacks the set.
    pub fn with_isa(cfg: PlantConfig, isa: Isa) -> Result<Self, String> {
        cfg.validate()?;
        if !isa.is_available() {
            return Err(format!("this CPU does not run {}", isa.name()));
        }
        let net: Network = network::build(&cfg.rig, cfg.rig.speakers.gain)?;
        let reference = || -> Result<Engine, String> {
            Ok(Engine::Reference(Box::new(Reference::new(&cfg, &net)?)))
        };
        let engine = match cfg.propagation {
            Propagation::Reference => reference()?,
            Propagation::Fast => match FastPropagator::with_isa(&net, cfg.internal_dt(), isa) {
                Ok(mut fast) => {
                    initial_state_fast(&cfg, &mut fast)?;
                    Engine::Fast(Box::new(fast))
                }
                // A rig whose units do not decouple is still exact by the reference.
                Err(_) if !cfg.rig.is_symmetric() => reference()?,
                Err(e) => return Err(e),
            },
        };
        let noise = Noise::new(cfg.noise_seed, cfg.noise_rms, N_TUBES);
        let mut plant = Plant {
            rollback: None,
            split: None,
            noise,
            engine,
            time: 0.0,
            p_mic: [0.0; N_TUBES],
            u_us: [0.0; N_TUBES],
            e_modal: CONTROLLED.map(|m| {
                let e = mic_basis(m);
                std::array::from_fn(|k| e[k])
            }),
            v_act: [0.0; N_SPEAKERS],
            cfg,
        };
        plant.prepare_inputs(0.0);
        plant.update_outputs();
        Ok(plant)
    }

    /// The propagation in use (`Reference` for an asymmetric rig the fast units do not fit,
    /// whatever was asked).
    pub fn propagation(&self) -> Propagation {
        match self.engine {
            Engine::Reference(_) => Propagation::Reference,
            Engine::Fast(_) => Propagation::Fast,
        }
    }

    /// The instruction set of the fast propagation (`None` for the reference).
    pub fn isa(&self) -> Option<Isa> {
        match &self.engine {
            Engine::Fast(f) => Some(f.isa()),
            Engine::Reference(_) => None,
        }
    }

    /// The eigenvalues near the unstable modes ([`super::modes::unstable_modes`]), from the
    /// fast propagator's decomposition (the reference engine decomposes the rig anew).
    pub fn modes_near_unstable(&self) -> Result<Vec<super::modes::ModeNear>, String> {
        match &self.engine {
            Engine::Fast(f) => super::modes::modes_of(f),
            Engine::Reference(_) => super::modes::unstable_modes(&self.cfg.rig),
        }
    }

    /// The fast propagator's units (sizes, conditioning), empty for the reference.
    pub fn unit_info(&self) -> Vec<UnitInfo> {
        match &self.engine {
            Engine::Fast(f) => f.unit_info(),
            Engine::Reference(_) => Vec::new(),
        }
    }

    /// Minimum floating-point operations per internal step of the fast formulation
    /// (`None` for the reference).
    pub fn flops_per_step(&self, with_excess: bool, with_voltage: bool) -> Option<usize> {
        match &self.engine {
            Engine::Fast(f) => Some(f.flops_per_step(with_excess, with_voltage)),
            Engine::Reference(_) => None,
        }
    }

    /// Bytes read per internal step by the fast formulation with the excess and the
    /// voltages active or zero (`None` for the reference).
    pub fn bytes_per_step(&self, with_excess: bool, with_voltage: bool) -> Option<usize> {
        match &self.engine {
            Engine::Fast(f) => Some(f.bytes_per_step(with_excess, with_voltage)),
            Engine::Reference(_) => None,
        }
    }

    /// Bytes written per internal step by the fast formulation: its new state (`None` for
    /// the reference).
    pub fn state_bytes_per_step(&self) -> Option<usize> {
        match &self.engine {
            Engine::Fast(f) => Some(f.state_bytes()),
            Engine::Reference(_) => None,
        }
    }

    /// The state in the network's own coordinates (`network::build` state order).
    pub fn physical_state(&self) -> DVector<f64> {
        match &self.engine {
            Engine::Fast(f) => f.physical_state(),
            Engine::Reference(r) => &r.prop.basis * &r.z,
        }
    }

    /// Takes over time, noise and state of another plant with the same configuration but
    /// possibly another propagation (the state passes through the network's coordinates).
    pub fn import(&mut self, other: &Plant) -> Result<(), String> {
        let x = other.physical_state();
        match &mut self.engine {
            Engine::Fast(f) => f.set_physical_state(&x)?,
            Engine::Reference(r) => {
                if x.len() != r.z.len() {
                    return Err("state sizes differ".into());
                }
                r.z = r.prop.basis.tr_mul(&x);
            }
        }
        self.time = other.time;
        self.noise = other.noise.clone();
        self.prepare_inputs(self.time);
        self.update_outputs();
        Ok(())
    }

    pub fn config(&self) -> &PlantConfig {
        &self.cfg
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Microphone pressures (Pa) at the current time.
    pub fn p_mic(&self) -> &[f64; N_TUBES] {
        &self.p_mic
    }
    /// Heat-release inputs before saturation (m/s).
    pub fn u_us(&self) -> &[f64; N_TUBES] {
        &self.u_us
    }
    /// Modal pressures cos 5, sin 5, cos 6 (Pa): `e_mic^T p_mic`.
    pub fn modal_pressures(&self) -> [f64; 3] {
        self.e_modal
            .map(|e| e.iter().zip(&self.p_mic).map(|(a, b)| a * b).sum())
    }

    /// Sizes of the independently propagated components (units of the fast propagation).
    pub fn component_sizes(&self) -> Vec<usize> {
        match &self.engine {
            Engine::Reference(r) => r.prop.component_sizes(),
            Engine::Fast(f) => f.unit_sizes(),
        }
    }

    /// Changes the noise level from now on (the random sequence itself is unchanged).
    pub fn set_noise_rms(&mut self, rms: f64) {
        self.cfg.noise_rms = rms;
        self.noise.set_rms(rms);
    }

    /// How many internal steps a communication step `h` takes (a remainder counts as one).
    pub fn internal_steps(&mut self, h: f64) -> f64 {
        let s = self.split_of(h);
        s.whole + f64::from(u8::from(s.with_remainder))
    }

    /// The split of `h` into internal steps. The internal step is fixed with the
    /// configuration, so the split is kept for the next call with the same `h` (a division
    /// per step on its path to everything else showed in the step's profile).
    fn split_of(&mut self, h: f64) -> StepSplit {
        match self.split {
            Some(s) if s.h.to_bits() == h.to_bits() => s,
            _ => *self.split.insert(StepSplit::of(h, self.cfg.internal_dt())),
        }
    }

    /// Advances by `h > 0` with the speaker voltages `v_act` held. On an error the plant is
    /// left exactly as it was before the call.
    pub fn step(&mut self, v_act: &[f64; N_SPEAKERS], h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("step size {h} must be finite and > 0"));
        }
        if let Some(j) = v_act.iter().position(|v| !v.is_finite()) {
            return Err(format!("v_act[{}] = {} is not finite", j + 1, v_act[j]));
        }
        let StepSplit {
            dt,
            whole,
            remainder,
            with_remainder,
            ..
        } = self.split_of(h);
        let internal = whole as u64 + u64::from(with_remainder);

        let undo_in_place = internal == 1 && matches!(self.engine, Engine::Fast(_));
        let mut rb = self
            .rollback
            .take()
            .unwrap_or_else(|| Box::new(Rollback::empty()));
        rb.v_act = self.v_act;
        if undo_in_place {
            rb.state.time = self.time;
            rb.state.noise.copy_from(&self.noise);
        } else {
            self.save_into(&mut rb.state);
        }
        self.set_voltages(v_act);
        let t0 = self.time;
        let mut finite = true;
        for k in 0..whole as u64 {
            finite = self.internal_step(t0 + k as f64 * dt, dt);
            if !finite {
                break;
            }
        }
        if finite && with_remainder {
            finite = self.internal_step(t0 + whole * dt, remainder);
        }
        let result = if finite {
            self.time = t0 + h;
            self.prepare_inputs(self.time);
            self.update_outputs();
            Ok(())
        } else {
            let failed_at = self.time;
            self.roll_back(&rb, undo_in_place)?;
            Err(format!(
                "the plant state is not finite after the step from t = {failed_at} by {h} s \
                 (the step is undone)"
            ))
        };
        self.rollback = Some(rb);
        result
    }

    fn roll_back(&mut self, rb: &Rollback, undo_in_place: bool) -> Result<(), String> {
        if undo_in_place {
            let Engine::Fast(f) = &mut self.engine else {
                return Err("in-place undo needs the fast propagation".into());
            };
            if !f.undo() {
                return Err("the step cannot be undone".into());
            }
            self.noise.copy_from(&rb.state.noise);
            self.time = rb.state.time;
            self.set_voltages(&rb.v_act);
            self.prepare_inputs(self.time);
            self.update_outputs();
            Ok(())
        } else {
            self.restore(&rb.state)?;
            self.set_voltages(&rb.v_act);
            self.update_outputs();
            Ok(())
        }
    }

    fn set_voltages(&mut self, v_act: &[f64; N_SPEAKERS]) {
        self.v_act = *v_act;
        match &mut self.engine {
            Engine::Reference(r) => {
                for (j, &i) in r.ch.v_act.iter().enumerate() {
                    r.u[i] = v_act[j];
                }
            }
            Engine::Fast(f) => f.set_voltages(v_act),
        }
    }

    /// One internal step from `t`; returns whether the state stayed finite.
    fn internal_step(&mut self, t: f64, dt: f64) -> bool {
        // The fast propagator knows whether the inputs it prepared still hold (cleared by
        // every internal step, every state change, voltages that reach u_us). They hold
        // only at a communication step's start, from the end of the last call or a restore,
        // for `self.time` (the noise changes only where its inputs are prepared), and are
        // not prepared twice.
        let ready = matches!(&self.engine, Engine::Fast(f) if f.is_prepared());
        if !ready {
            self.prepare_inputs(t);
        }
        match &mut self.engine {
            Engine::Reference(r) => {
                r.prop.step(&mut r.z, &r.u, dt);
                r.z.iter().all(|v| v.is_finite())
            }
            Engine::Fast(f) => f.step(dt),
        }
    }

    /// Noise sample and dead-zone excess for the interval starting at `t`. The noise is a
    /// function of absolute time (sample `floor(t / noise_dt)`), whatever the stepping.
    fn prepare_inputs(&mut self, t: f64) {
        // `as u64` truncates, which is the floor of a value clamped at zero (and NaN gives
        // 0, as floor and max did), without the libm call of `f64::floor`.
        let k = (t / self.cfg.noise_dt + 1e-6).max(0.0) as u64;
        self.noise.advance_to(k);
        let s = self.cfg.u_sat;
        match &mut self.engine {
            Engine::Reference(r) => r.prepare(&self.noise.value, s, &mut self.u_us),
            Engine::Fast(f) => f.prepare(&self.noise.value, s, &mut self.u_us),
        }
    }

    fn update_outputs(&mut self) {
        match &self.engine {
            Engine::Reference(r) => {
                for t in 0..N_TUBES {
                    self.p_mic[t] = r.prop.output(r.ch.p_mic[t], &r.z, &r.u);
                }
            }
            Engine::Fast(f) => f.p_mic(&mut self.p_mic),
        }
    }

    /// A snapshot of everything that evolves.
    /// Like [`state`](Self::state), into an existing snapshot without reallocating its
    /// state vector (the FMU takes one before every step to roll back a failed one).
    pub fn save_into(&self, out: &mut PlantState) {
        out.time = self.time;
        match &self.engine {
            Engine::Reference(r) => {
                out.z.clear();
                out.z.extend(r.z.iter());
            }
            Engine::Fast(f) => f.state_into(&mut out.z),
        }
        out.noise.copy_from(&self.noise);
    }

    pub fn state(&self) -> PlantState {
        PlantState {
            time: self.time,
            z: match &self.engine {
                Engine::Reference(r) => r.z.iter().copied().collect(),
                Engine::Fast(f) => f.state(),
            },
            noise: self.noise.clone(),
        }
    }

    /// Restores a snapshot taken from a plant with the same configuration.
    pub fn restore(&mut self, s: &PlantState) -> Result<(), String> {
        if s.z.iter().any(|v| !v.is_finite()) || !s.time.is_finite() {
            return Err("state contains non-finite values".into());
        }
        match &mut self.engine {
            Engine::Reference(r) => {
                if s.z.len() != r.z.len() {
                    return Err(format!(
                        "state has {} entries, the plant {}",
                        s.z.len(),
                        r.z.len()
                    ));
                }
                r.z.copy_from_slice(&s.z);
            }
            Engine::Fast(f) => f.set_state(&s.z)?,
        }
        self.time = s.time;
        self.noise = s.noise.clone();
        self.prepare_inputs(self.time);
        self.update_outputs();
        Ok(())
    }
}

impl Rollback {
    fn empty() -> Rollback {
        Rollback {
            v_act: [0.0; N_SPEAKERS],
            state: PlantState {
                time: 0.0,
                z: Vec::new(),
                noise: Noise::new(0, 0.0, 0),
            },
        }
    }
}

impl Reference {
    fn new(cfg: &PlantConfig, net: &Network) -> Result<Self, String> {
        let prop = Propagator::new(net, cfg.internal_dt());
        let ch = Channels::of(&net.ss)?;
        // The explicit dead-zone update needs u_us free of direct feedthrough from d.
        for &i in &ch.u_us {
            for &j in &ch.excess {
                if prop.feedthrough(i, j) != 0.0 {
                    return Err("u_us has direct feedthrough from the dead-zone input".into());
                }
            }
        }
        let z = initial_state(cfg, net, &prop)?;
        Ok(Reference {
            u: DVector::zeros(net.ss.n_inputs()),
            prop,
            z,
            ch,
        })
    }

    #[allow(clippy::needless_range_loop)]
    fn prepare(&mut self, noise: &[f64], s: f64, u_us: &mut [f64; N_TUBES]) {
        for (t, &i) in self.ch.noise.iter().enumerate() {
            self.u[i] = noise[t];
        }
        for &i in &self.ch.excess {
            self.u[i] = 0.0;
        }
        for t in 0..N_TUBES {
            let uu = self.prop.output(self.ch.u_us[t], &self.z, &self.u);
            u_us[t] = uu;
            self.u[self.ch.excess[t]] = uu - uu.clamp(-s, s);
        }
    }
}
