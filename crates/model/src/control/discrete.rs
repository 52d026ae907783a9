//! Sampled controllers in estimator form, with the applied plant input as a separate input.
//!
//! The continuous estimator is `x_hat' = (A - L C) x_hat + (B - L D) u_a + L y` with the
//! *applied* modal input `u_a`, and the command is `u = -K x_hat`. Keeping `u_a` separate
//! lets an inactive controller keep estimating with `u_a = 0` (which is what the plant then
//! really receives) and makes switching on bumpless. Discretising this two-input system
//! gives the runtime form
//!
//! ```text
//! u      = cz z + dy y               (command, used as u_a when active)
//! z[k+1] = ad z + bu u_a + by y
//! ```
//!
//! For ZOH the estimator output is `x_hat = z` (`cz = -K`, `dy = 0`); for Tustin the
//! bilinear map has a direct term from `[u_a, y]` to `x_hat`, and the scalar loop
//! `u = -K (Cd z + Du u + Dy y)` is solved once here.

use crate::lti::c2d::{c2d_tustin, c2d_zoh};
use crate::lti::StateSpace;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// How a continuous controller is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    Zoh,
    Tustin,
}

/// A SISO sampled controller in estimator form (row-major plain vectors for runtime use).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EstimatorForm {
    /// Number of states.
    pub n: usize,
    /// Sample time (s).
    pub h: f64,
    pub method: Method,
    /// `n x n`, row-major.
    pub ad: Vec<f64>,
    pub bu: Vec<f64>,
    pub by: Vec<f64>,
    pub cz: Vec<f64>,
    pub dy: f64,
}

impl EstimatorForm {
    /// Samples the estimator of the reduced model `red` with gains `k` (1 x n) and `l` (n x 1).
    pub fn new(
        red: &StateSpace,
        k: &DMatrix<f64>,
        l: &DMatrix<f64>,
        h: f64,
        method: Method,
    ) -> Result<Self, String> {
        let n = red.order();
        if red.n_inputs() != 1 || red.n_outputs() != 1 || k.shape() != (1, n) || l.shape() != (n, 1)
        {
            return Err("EstimatorForm: SISO model with K 1 x n and L n x 1 expected".into());
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("EstimatorForm: sample time {h} must be positive"));
        }
        let ae = &red.a - l * &red.c;
        let mut be = DMatrix::zeros(n, 2);
        be.set_column(0, &(&red.b - l * &red.d).column(0));
        be.set_column(1, &l.column(0));
        let est = StateSpace::unnamed(ae, be, DMatrix::identity(n, n), DMatrix::zeros(n, 2));
        let (ad, bd, cz, dy) = match method {
            Method::Zoh => {
                let d = c2d_zoh(&est, h);
                (d.a, d.b, -k, 0.0)
            }
            Method::Tustin => {
                let d = c2d_tustin(&est, h)?;
                // u = -K (Cd z + Du u + Dy y)  =>  u (1 + K Du) = -K Cd z - K Dy y
                let kdu = (k * d.d.column(0))[(0, 0)];
                let kdy = (k * d.d.column(1))[(0, 0)];
                let den = 1.0 + kdu;
                if den.abs() < 1e-12 {
                    return Err("EstimatorForm: Tustin loop 1 + K Du is singular".into());
                }
                (d.a, d.b, -(k * &d.c) / den, -kdy / den)
            }
        };
        Ok(EstimatorForm {
            n,
            h,
            method,
            ad: ad.transpose().as_slice().to_vec(),
            bu: bd.column(0).iter().copied().collect(),
            by: bd.column(1).iter().copied().collect(),
            cz: cz.row(0).iter().copied().collect(),
            dy,
        })
    }

    pub fn ad_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n, self.n, &self.ad)
    }

    /// The controller as a discrete system from `y` to `u` when active (`u_a = u`):
    /// `z+ = (ad + bu cz) z + (by + bu dy) y`, `u = cz z + dy y`. Returns `(A, B, C, D)`.
    pub fn closed_form(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
        let bu = DMatrix::from_column_slice(self.n, 1, &self.bu);
        let by = DMatrix::from_column_slice(self.n, 1, &self.by);
        let cz = DMatrix::from_row_slice(1, self.n, &self.cz);
        (self.ad_matrix() + &bu * &cz, by + bu * self.dy, cz, self.dy)
    }
}
