//! Continuous-time synthesis per mode: balanced truncation to order 12 keeping the unstable
//! part exactly, output-weighted LQR (`lqry`, Q = R = 1) and a Kalman estimator with process
//! noise at the plant input (Qn = 10000, Rn = 1) (paper Sect. 4, spec section 6 steps 4-7).

use crate::lti::balred::balred;
use crate::lti::riccati::{care_residual, kalman, lqg_controller, lqry};
use crate::lti::StateSpace;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Order of the reduced models (paper Sect. 4).
pub const REDUCED_ORDER: usize = 12;
/// `lqry` output and input weights.
pub const Q_LQRY: f64 = 1.0;
pub const R_LQRY: f64 = 1.0;
/// Kalman process-noise (at the plant input) and measurement-noise intensities.
pub const QN_KALMAN: f64 = 10000.0;
pub const RN_KALMAN: f64 = 1.0;

/// Relative residuals of the matrix equations solved during synthesis.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Residuals {
    /// Controllability and observability gramians of the stable part (balanced truncation).
    pub lyap: (f64, f64),
    /// LQR control Riccati equation.
    pub care_lqr: f64,
    /// Kalman filter Riccati equation.
    pub care_kalman: f64,
}

/// One modal LQG design in continuous time.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ContinuousDesign {
    /// The reduced model (12 states: reduced stable part, then the exact unstable part).
    pub reduced: StateSpace,
    /// Hankel singular values of the stable part of the minimal model, descending.
    pub hankel_sv: Vec<f64>,
    pub n_unstable: usize,
    /// State feedback `u = -K x_hat` (1 x 12).
    pub k: DMatrix<f64>,
    /// Estimator gain (12 x 1): `x_hat' = A x_hat + B u + L (y - C x_hat - D u)`.
    pub l: DMatrix<f64>,
    pub residuals: Residuals,
}

impl ContinuousDesign {
    /// The controller as one block from `y` to `u` (estimator with its own output fed back).
    pub fn controller(&self) -> StateSpace {
        lqg_controller(&self.reduced, &self.k, &self.l).expect("dimensions checked at synthesis")
    }
}

/// The synthesis choices of one design: reduced order and LQG weights.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// Order of the reduced model (it keeps every unstable state).
    pub order: usize,
    /// `lqry` output weight Q and input weight R.
    pub q: f64,
    pub r: f64,
    /// Kalman process-noise (at the plant input) and measurement-noise intensities.
    pub qn: f64,
    pub rn: f64,
}

impl Default for Weights {
    /// The paper's values.
    fn default() -> Self {
        Weights {
            order: REDUCED_ORDER,
            q: Q_LQRY,
            r: R_LQRY,
            qn: QN_KALMAN,
            rn: RN_KALMAN,
        }
    }
}

impl Weights {
    /// Positive, finite weights and an order of at least 1; the message names the value.
    pub fn validate(&self) -> Result<(), String> {
        for (name, x) in [
            ("Q", self.q),
            ("R", self.r),
            ("Qn", self.qn),
            ("Rn", self.rn),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("{name} = {x}: must be finite and > 0"));
            }
        }
        if self.order == 0 {
            return Err("reduced order 0: must be at least the number of unstable states".into());
        }
        Ok(())
    }
}

/// Reduces `minimal` to the paper's order and synthesises the LQG controller with the
/// paper's weights.
pub fn synthesise(minimal: &StateSpace) -> Result<ContinuousDesign, String> {
    synthesise_with(minimal, &Weights::default())
}

/// Reduces `minimal` to `w.order` and synthesises the LQG controller with `w`'s weights.
pub fn synthesise_with(minimal: &StateSpace, w: &Weights) -> Result<ContinuousDesign, String> {
    w.validate()?;
    if minimal.n_inputs() != 1 || minimal.n_outputs() != 1 {
        return Err("synthesise: the modal model must be SISO".into());
    }
    if minimal.d.amax() != 0.0 {
        return Err("synthesise: expected a strictly proper modal model".into());
    }
    if w.order > minimal.order() {
        return Err(format!(
            "reduced order {} exceeds the minimal model's {} states",
            w.order,
            minimal.order()
        ));
    }
    let br = balred(minimal, w.order)?;
    let red = br.sys;
    let q = DMatrix::from_element(1, 1, w.q);
    let r = DMatrix::from_element(1, 1, w.r);
    let (k, x) = lqry(&red, &q, &r)?;
    let qn = DMatrix::from_element(1, 1, w.qn);
    let rn = DMatrix::from_element(1, 1, w.rn);
    let (l, pm) = kalman(&red, &qn, &rn)?;
    // With D = 0 lqry is a plain CARE with state weight C'QC; the Kalman CARE is its dual.
    let care_lqr = care_residual(&red.a, &red.b, &(red.c.transpose() * &q * &red.c), &r, &x);
    let care_kalman = care_residual(
        &red.a.transpose(),
        &red.c.transpose(),
        &(&red.b * &qn * red.b.transpose()),
        &rn,
        &pm,
    );
    Ok(ContinuousDesign {
        reduced: red,
        hankel_sv: br.hankel_sv,
        n_unstable: br.n_unstable,
        k,
        l,
        residuals: Residuals {
            lyap: br.lyap_residuals,
            care_lqr,
            care_kalman,
        },
    })
}
