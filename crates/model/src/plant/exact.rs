//! Exact propagation of the linear network over a step with inputs held (zero-order hold),
//! done per decoupled component. An orthogonal change of basis (a real DFT over the 12
//! tubes for every tube element, and over the 6 speakers) makes the symmetric rig's state
//! matrix block-structured; the connected components of its sparsity pattern are propagated
//! with their own matrix exponentials. An asymmetric rig simply ends up as one component:
//! still exact, only slower.

use super::super::lti::c2d::c2d_zoh;
use crate::lti::sparse::{congruence, left_product, right_product, Sparse};
use crate::lti::StateSpace;
use crate::rig::modal::{act_basis, mic_basis, tube_patterns, Azimuthal};
use crate::rig::network::Network;
use crate::rig::params::{N_SPEAKERS, N_TUBES};
use nalgebra::{DMatrix, DVector};

/// Entries of the transformed state matrix below this fraction of its largest entry are
/// round-off of exact zeros (the DFT orthogonality), not couplings.
const COUPLING_TOL: f64 = 1e-11;

/// The six speaker patterns: an orthonormal basis of R^6 (the others vanish or repeat on the
/// speaker angles).
pub fn speaker_patterns() -> [Azimuthal; 6] {
    [
        Azimuthal::cos(0),
        Azimuthal::cos(1),
        Azimuthal::sin(1),
        Azimuthal::cos(2),
        Azimuthal::sin(2),
        Azimuthal::sin(3),
    ]
}

/// The orthogonal basis change `x = T z` (before grouping into components).
pub(crate) fn symmetry_basis(net: &Network) -> DMatrix<f64> {
    symmetry_basis_columns(net).to_dense()
}

/// [`symmetry_basis`] by its nonzeros (a hundredth of its entries): column `off + b ne + i`
/// of a tube element group is pattern `b` over the twelve tubes' `i`-th states, of the
/// speakers likewise; the annulus is the identity.
pub(crate) fn symmetry_basis_columns(net: &Network) -> Sparse<f64> {
    let n = net.ss.order();
    let o = &net.orders;
    let mut cols: Vec<Vec<(usize, f64)>> = Vec::with_capacity(n);
    let tube_groups = [o.open_ends, o.mic_to_grid, o.grids, o.grid_to_annulus];
    let e_tube: Vec<DVector<f64>> = tube_patterns().iter().map(|&p| mic_basis(p)).collect();
    let mut off = 0;
    for total in tube_groups {
        let ne = total / N_TUBES;
        for e in &e_tube {
            for i in 0..ne {
                cols.push((0..N_TUBES).map(|k| (off + k * ne + i, e[k])).collect());
            }
        }
        off += total;
    }
    cols.extend((off..off + o.annulus).map(|i| vec![(i, 1.0)]));
    off += o.annulus;
    let ns = o.speakers / N_SPEAKERS;
    for pat in speaker_patterns() {
        let e = act_basis(pat);
        for i in 0..ns {
            cols.push((0..N_SPEAKERS).map(|j| (off + j * ns + i, e[j])).collect());
        }
    }
    assert_eq!(cols.len(), n, "the symmetry basis covers every state");
    Sparse::from_columns(n, cols)
}

/// The network in the symmetry basis: `x = T x_T`, `A_T = T^T A T`, `B_T = T^T B`,
/// `C_T = C T` (T orthogonal, by its columns).
pub(crate) struct Transformed {
    pub t: Sparse<f64>,
    pub at: Sparse<f64>,
    pub bt: DMatrix<f64>,
    pub ct: DMatrix<f64>,
}

impl Transformed {
    pub fn of(net: &Network) -> Transformed {
        let ss = &net.ss;
        let cols = symmetry_basis_columns(net);
        let rows = cols.transposed();
        Transformed {
            at: congruence(&ss.a, &cols, &rows),
            bt: left_product(&rows, &ss.b),
            ct: right_product(&ss.c, &cols),
            t: cols,
        }
    }
}

/// The columns of `symmetry_basis` that belong to each tube pattern (in `tube_patterns()`
/// order): the pattern's share of the open ends, segments and grids.
pub(crate) fn tube_pattern_columns(net: &Network) -> Vec<Vec<usize>> {
    let o = &net.orders;
    let tube_groups = [o.open_ends, o.mic_to_grid, o.grids, o.grid_to_annulus];
    let mut cols = vec![Vec::new(); tube_patterns().len()];
    let mut off = 0;
    for total in tube_groups {
        let ne = total / N_TUBES;
        for (b, c) in cols.iter_mut().enumerate() {
            c.extend((0..ne).map(|i| off + b * ne + i));
        }
        off += total;
    }
    cols
}

/// A set of states that evolves on its own (given the inputs).
#[derive(Clone, Debug)]
struct Component {
    /// First state (in the propagator's ordering) and count.
    off: usize,
    n: usize,
    /// The input channels that reach it.
    inputs: Vec<usize>,
    /// Its states other than speaker states (local indices). The speakers are driven by the
    /// voltages alone, so the other states' eigenvectors are zero on them.
    own: Vec<usize>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    /// Discretisations for the step lengths in use, most recent first.
    cache: Vec<(f64, DMatrix<f64>, DMatrix<f64>)>,
}

impl Component {
    fn discretised(&mut self, dt: f64) -> usize {
        if let Some(k) = self.cache.iter().position(|(h, _, _)| *h == dt) {
            return k;
        }
        let sys = StateSpace::unnamed(
            self.a.clone(),
            self.b.clone(),
            DMatrix::zeros(0, self.n),
            DMatrix::zeros(0, self.inputs.len()),
        );
        let d = c2d_zoh(&sys, dt);
        // The first entry is the nominal step; keep it and at most 3 others.
        if self.cache.len() >= 4 {
            self.cache.truncate(3);
        }
        self.cache.push((dt, d.a, d.b));
        self.cache.len() - 1
    }
}

/// The linear network in decoupled coordinates `z`, with sparse output rows.
#[derive(Clone, Debug)]
pub struct Propagator {
    comps: Vec<Component>,
    /// `x = basis z` (orthogonal).
    pub basis: DMatrix<f64>,
    /// Output rows as (state index, coefficient) lists, and the direct feedthrough.
    c_rows: Vec<Vec<(usize, f64)>>,
    d: DMatrix<f64>,
    scratch_u: Vec<DVector<f64>>,
    scratch_z: Vec<DVector<f64>>,
}

impl Propagator {
    /// Decomposes `net` and prepares the discretisation for the step `dt`.
    pub fn new(net: &Network, dt: f64) -> Self {
        let mut p = Self::undiscretised(net);
        for c in p.comps.iter_mut() {
            c.discretised(dt);
        }
        p
    }

    /// The decomposition only (components, basis, outputs): no step prepared yet.
    pub fn undiscretised(net: &Network) -> Self {
        let ss = &net.ss;
        let n = ss.order();
        let Transformed { t, at, bt, ct } = Transformed::of(net);
        let amax = at.amax();
        let at = at.to_dense();

        // Union-find over the couplings of the transformed state matrix.
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while p[r] != r {
                r = p[r];
            }
            let mut j = i;
            while p[j] != r {
                let next = p[j];
                p[j] = r;
                j = next;
            }
            r
        }
        for i in 0..n {
            for j in 0..n {
                if i != j && at[(i, j)].abs() > COUPLING_TOL * amax {
                    let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                    if ri != rj {
                        parent[ri.max(rj)] = ri.min(rj);
                    }
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut root_group = vec![usize::MAX; n];
        for i in 0..n {
            let r = find(&mut parent, i);
            if root_group[r] == usize::MAX {
                root_group[r] = groups.len();
                groups.push(Vec::new());
            }
            groups[root_group[r]].push(i);
        }
        let perm: Vec<usize> = groups.iter().flatten().copied().collect();
        let basis = t.to_dense().select_columns(&perm);
        let bmax = bt.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut comps = Vec::new();
        let mut off = 0;
        let first_speaker = n - net.orders.speakers;
        for g in &groups {
            let a = at.select_rows(g).select_columns(g);
            let own = (0..g.len()).filter(|&p| g[p] < first_speaker).collect();
            let bg = bt.select_rows(g);
            let inputs: Vec<usize> = (0..ss.n_inputs())
                .filter(|&j| bg.column(j).iter().any(|v| v.abs() > COUPLING_TOL * bmax))
                .collect();
            let b = bg.select_columns(&inputs);
            comps.push(Component {
                off,
                n: g.len(),
                inputs,
                own,
                a,
                b,
                cache: Vec::new(),
            });
            off += g.len();
        }
        let cp = ct.select_columns(&perm);
        let cmax = cp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let c_rows = (0..cp.nrows())
            .map(|i| {
                (0..n)
                    .filter(|&j| cp[(i, j)].abs() > COUPLING_TOL * cmax)
                    .map(|j| (j, cp[(i, j)]))
                    .collect()
            })
            .collect();
        let scratch_u = comps
            .iter()
            .map(|c| DVector::zeros(c.inputs.len()))
            .collect();
        let scratch_z = comps.iter().map(|c| DVector::zeros(c.n)).collect();
        Propagator {
            comps,
            basis,
            c_rows,
            d: ss.d.clone(),
            scratch_u,
            scratch_z,
        }
    }

    /// Sizes of the components (for reports).
    pub fn component_sizes(&self) -> Vec<usize> {
        self.comps.iter().map(|c| c.n).collect()
    }

    /// The state matrix of each component with its offset (for eigen-analysis).
    pub fn components(&self) -> impl Iterator<Item = (usize, &DMatrix<f64>, &[usize])> {
        self.comps.iter().map(|c| (c.off, &c.a, c.own.as_slice()))
    }

    /// `z <- Phi(dt) z + Gamma(dt) u` exactly for inputs `u` held over `dt`.
    pub fn step(&mut self, z: &mut DVector<f64>, u: &DVector<f64>, dt: f64) {
        for (k, c) in self.comps.iter_mut().enumerate() {
            let slot = c.discretised(dt);
            let (_, phi, gamma) = &c.cache[slot];
            let uc = &mut self.scratch_u[k];
            for (i, &j) in c.inputs.iter().enumerate() {
                uc[i] = u[j];
            }
            let zc = &mut self.scratch_z[k];
            let cur = z.rows(c.off, c.n);
            zc.gemv(1.0, phi, &cur, 0.0);
            if !c.inputs.is_empty() {
                zc.gemv(1.0, gamma, uc, 1.0);
            }
            z.rows_mut(c.off, c.n).copy_from(zc);
        }
    }

    /// Output `i`: `y_i = C_i z + D_i u`.
    pub fn output(&self, i: usize, z: &DVector<f64>, u: &DVector<f64>) -> f64 {
        let mut y: f64 = self.c_rows[i].iter().map(|&(j, c)| c * z[j]).sum();
        for (j, uj) in u.iter().enumerate() {
            y += self.d[(i, j)] * uj;
        }
        y
    }

    /// Direct feedthrough of input `j` to output `i`.
    pub fn feedthrough(&self, i: usize, j: usize) -> f64 {
        self.d[(i, j)]
    }
}

impl Propagator {
    /// Output row `i` as a dense vector over the `n` states.
    pub fn output_row_dense(&self, i: usize, n: usize) -> DVector<f64> {
        let mut r = DVector::zeros(n);
        for &(j, c) in &self.c_rows[i] {
            r[j] = c;
        }
        r
    }
}
