//! Modal plant models (paper Eq. 17) and their minimal realisation through the symmetry
//! blocks (spec section 6, step 3).
//!
//! The projection of the 976-state model on `e_act` / `e_mic` keeps all 976 states, most of
//! them uncontrollable or unobservable. The 12-fold symmetry gives the controllable and
//! observable part directly: the symmetry block of the pattern with its modal speaker
//! (83 states for m = 5: 32 tube + 44 annulus (m = 5, 7) + 7 speaker; 61 for m = 6). The only
//! state left that is neither seen nor driven is the structural zero (uniform slug flow of
//! the block's tube, spec section 4), removed exactly here: 82 and 60 states.
//!
//! The paper reports 81 and 59, one state fewer. Here the staircase `minreal` on the
//! block finds 82 / 60 for every tolerance from 1e-10 to 1e-5 (it collapses at 1e-4), so
//! no single mode is uncontrollable or unobservable. The weakest ones sit at the
//! `sqrt(eps)` = 1.5e-8 level MATLAB's `minreal` uses: by the PBH test (smallest singular
//! value of `[A - sI, B]` / `[A - sI; C]` relative to `||A||`), the m = 5 mode at 2241 Hz
//! has controllability 1.7e-8 and the real speaker Pade pole at -12156 1/s observability
//! 2.7e-8 (m = 6: the same pole, 2.7e-8); the smallest Hankel singular value of the stable
//! part is below `1e-15 sigma_1`. A tolerance-based reduction of the much larger, badly
//! conditioned 976-state projection plausibly drops one of these, which changes the
//! frequency response far below the resolution of the paper's Fig. 9.

use crate::lti::eig::eigen;
use crate::lti::minreal::minreal;
use crate::lti::StateSpace;
use crate::rig::modal::Azimuthal;
use crate::rig::network;
use crate::rig::params::RigParams;
use crate::rig::symmetry::{self, STRUCTURAL_ZERO_TOL};
use nalgebra::{DMatrix, DVector};

/// The SISO modal model `v_act[pattern] -> p_mic[pattern] / (rho c)_us` of the symmetry
/// block of `pattern` with its own modal speaker (speaker gain `speaker_gain`).
///
/// The output is the modal pressure scaled with the characteristic impedance (units of
/// velocity), as in the paper's Sect. 3 ("the pressure is scaled with rho c"): with K = 1 the
/// input is a velocity too, so "all variables have a similar magnitude" and Q = R = 1,
/// Qn = 10000, Rn = 1 give controllers whose poles stay below the 4096 Hz Nyquist frequency.
/// In Pa the same weights give estimator poles near 1e6 rad/s that destabilise the
/// unmodelled high-frequency dynamics of the full plant.
pub fn symmetry_model(
    p: &RigParams,
    pattern: Azimuthal,
    speaker_gain: f64,
) -> Result<StateSpace, String> {
    let blk = symmetry::block(p, pattern, Some(pattern), speaker_gain)?;
    let l = pattern.label();
    let mut sys = blk
        .ss
        .select(&[&network::v_act(&l)], &[&network::p_mic(&l)])?;
    let scale = measurement_scale(p);
    sys.c /= scale;
    sys.d /= scale;
    Ok(sys)
}

/// Pa per unit of the controllers' measurement: the upstream characteristic impedance
/// `(rho c)_us` (the microphones sit in the cold gas).
pub fn measurement_scale(p: &RigParams) -> f64 {
    p.gas.impedance(p.tubes[0].t_us)
}

/// A modal model with its structural zeros removed.
#[derive(Clone, Debug)]
pub struct MinimalModel {
    pub sys: StateSpace,
    /// How many eigenvalues with `|s| < STRUCTURAL_ZERO_TOL` were removed.
    pub removed: usize,
    /// Largest `|w^T B| / (|w| |B|)` and `|C v| / (|C| |v|)` over the removed modes (left
    /// eigenvector `w`, right `v`): round-off level when they are truly uncontrollable
    /// and unobservable.
    pub max_coupling: f64,
}

/// Orthonormal basis (columns) of the orthogonal complement of the columns of `w`.
fn complement(w: &DMatrix<f64>) -> DMatrix<f64> {
    let n = w.nrows();
    let k = w.ncols();
    // Full QR of [w | I] by SVD of w w^T: the eigenvectors with zero eigenvalue span w^perp.
    let eig = (w * w.transpose()).symmetric_eigen();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[a].partial_cmp(&eig.eigenvalues[b]).unwrap());
    DMatrix::from_fn(n, n - k, |i, j| eig.eigenvectors[(i, idx[j])])
}

/// Removes the structural zero eigenvalues of a modal model exactly.
///
/// A mode that is not controllable has a left eigenvector `w` with `w^T B = 0`; the
/// orthogonal complement of `w` is then `A`-invariant and contains `B`, so restricting
/// `(A, B, C)` to an orthonormal basis `Q` of it (`Q^T A Q`, `Q^T B`, `C Q`) keeps the
/// transfer function unchanged. The couplings are reported so a caller can check that the
/// removed modes were indeed not excited.
pub fn remove_structural_zeros(sys: &StateSpace) -> Result<MinimalModel, String> {
    let (vals, _) = eigen(&sys.a)?;
    let (valst, left) = eigen(&sys.a.transpose())?;
    let zeros: Vec<usize> = valst
        .iter()
        .enumerate()
        .filter(|(_, z)| z.norm() < STRUCTURAL_ZERO_TOL)
        .map(|(i, _)| i)
        .collect();
    let nz_right = vals
        .iter()
        .filter(|z| z.norm() < STRUCTURAL_ZERO_TOL)
        .count();
    if nz_right != zeros.len() {
        return Err("inconsistent structural-zero count between A and A^T".into());
    }
    if zeros.is_empty() {
        return Ok(MinimalModel {
            sys: sys.clone(),
            removed: 0,
            max_coupling: 0.0,
        });
    }
    // Real left eigenvectors of the (real) zero eigenvalues.
    let w = DMatrix::from_fn(sys.order(), zeros.len(), |i, j| left[(i, zeros[j])].re);
    let wq = w.clone().qr().q();
    let bn = sys.b.norm().max(f64::MIN_POSITIVE);
    let cn = sys.c.norm().max(f64::MIN_POSITIVE);
    let mut max_coupling = (wq.transpose() * &sys.b).norm() / bn;
    // Right eigenvectors for the observability check.
    let (vals_r, right) = eigen(&sys.a)?;
    for (i, z) in vals_r.iter().enumerate() {
        if z.norm() < STRUCTURAL_ZERO_TOL {
            let v = DVector::from_fn(sys.order(), |k, _| right[(k, i)].re);
            max_coupling = max_coupling.max((&sys.c * &v).norm() / (cn * v.norm()));
        }
    }
    let q = complement(&wq);
    let red = StateSpace::new(
        q.transpose() * &sys.a * &q,
        q.transpose() * &sys.b,
        &sys.c * &q,
        sys.d.clone(),
        sys.inputs.clone(),
        sys.outputs.clone(),
    );
    Ok(MinimalModel {
        sys: red,
        removed: zeros.len(),
        max_coupling,
    })
}

/// The minimal modal model of `pattern` (symmetry block, structural zero removed).
pub fn minimal_model(
    p: &RigParams,
    pattern: Azimuthal,
    speaker_gain: f64,
) -> Result<MinimalModel, String> {
    remove_structural_zeros(&symmetry_model(p, pattern, speaker_gain)?)
}

/// Order the staircase `minreal` (default tolerance) finds for the symmetry-block model:
/// the independent cross-check of [`minimal_model`].
pub fn staircase_order(
    p: &RigParams,
    pattern: Azimuthal,
    speaker_gain: f64,
) -> Result<usize, String> {
    Ok(minreal(&symmetry_model(p, pattern, speaker_gain)?, -1.0)?.order())
}

/// The least controllable-and-observable mode of a model: for each eigenvalue `s_i` with
/// left/right eigenvectors `w_i`, `v_i` (normalised), the modal residue weight
/// `|C v_i| |w_i^T B| / |w_i^T v_i|`, relative to the largest. Returns `(s_i, weight)`
/// of the smallest, the mode a tolerance-based minimal realisation would drop first.
pub fn weakest_mode(sys: &StateSpace) -> Result<(num_complex::Complex64, f64), String> {
    let (vals, right) = eigen(&sys.a)?;
    // Left eigenvectors as rows of V^{-1}: exact pairing with the right ones.
    let vinv = right
        .clone()
        .try_inverse()
        .ok_or("eigenvector matrix singular")?;
    let bc = sys.b.map(|x| num_complex::Complex64::new(x, 0.0));
    let cc = sys.c.map(|x| num_complex::Complex64::new(x, 0.0));
    let weights: Vec<f64> = (0..vals.len())
        .map(|i| {
            let cv = (&cc * right.column(i))[(0, 0)].norm();
            let wb = (vinv.row(i) * &bc)[(0, 0)].norm();
            cv * wb
        })
        .collect();
    let wmax = weights.iter().cloned().fold(0.0, f64::max);
    let (i, w) = weights
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.partial_cmp(b.1).unwrap())
        .ok_or("empty model")?;
    Ok((vals[i], w / wmax))
}
