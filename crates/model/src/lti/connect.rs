//! Interconnection of state-space systems: series, append, and a named-signal network
//! (like MATLAB's `connect`) that resolves algebraic loops between direct feedthroughs.

use super::sparse::{add_left_product, left_product, sparse_right, Sparse};
use super::ss::StateSpace;
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;

/// `sys2 * sys1`: the outputs of `sys1` drive the inputs of `sys2` in order.
pub fn series(sys1: &StateSpace, sys2: &StateSpace) -> StateSpace {
    assert_eq!(
        sys1.n_outputs(),
        sys2.n_inputs(),
        "series: dimension mismatch"
    );
    let (n1, n2) = (sys1.order(), sys2.order());
    let n = n1 + n2;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (n1, n1)).copy_from(&sys1.a);
    a.view_mut((n1, n1), (n2, n2)).copy_from(&sys2.a);
    a.view_mut((n1, 0), (n2, n1))
        .copy_from(&(&sys2.b * &sys1.c));
    let mut b = DMatrix::zeros(n, sys1.n_inputs());
    b.view_mut((0, 0), (n1, sys1.n_inputs())).copy_from(&sys1.b);
    b.view_mut((n1, 0), (n2, sys1.n_inputs()))
        .copy_from(&(&sys2.b * &sys1.d));
    let mut c = DMatrix::zeros(sys2.n_outputs(), n);
    c.view_mut((0, 0), (sys2.n_outputs(), n1))
        .copy_from(&(&sys2.d * &sys1.c));
    c.view_mut((0, n1), (sys2.n_outputs(), n2))
        .copy_from(&sys2.c);
    StateSpace::new(
        a,
        b,
        c,
        &sys2.d * &sys1.d,
        sys1.inputs.clone(),
        sys2.outputs.clone(),
    )
}

/// Block-diagonal union of several systems (inputs and outputs concatenated).
pub fn append(systems: &[StateSpace]) -> StateSpace {
    let n: usize = systems.iter().map(|s| s.order()).sum();
    let m: usize = systems.iter().map(|s| s.n_inputs()).sum();
    let p: usize = systems.iter().map(|s| s.n_outputs()).sum();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, m);
    let mut c = DMatrix::zeros(p, n);
    let mut d = DMatrix::zeros(p, m);
    let (mut i, mut j, mut k) = (0, 0, 0);
    let mut inputs = Vec::with_capacity(m);
    let mut outputs = Vec::with_capacity(p);
    for s in systems {
        let (ns, ms, ps) = (s.order(), s.n_inputs(), s.n_outputs());
        a.view_mut((i, i), (ns, ns)).copy_from(&s.a);
        b.view_mut((i, j), (ns, ms)).copy_from(&s.b);
        c.view_mut((k, i), (ps, ns)).copy_from(&s.c);
        d.view_mut((k, j), (ps, ms)).copy_from(&s.d);
        inputs.extend(s.inputs.iter().cloned());
        outputs.extend(s.outputs.iter().cloned());
        i += ns;
        j += ms;
        k += ps;
    }
    StateSpace::new(a, b, c, d, inputs, outputs)
}

/// A link: the output signal `from`, times `gain`, is added to the input signal `to`.
#[derive(Clone, Debug)]
pub struct Link {
    pub from: String,
    pub to: String,
    pub gain: f64,
}

impl Link {
    pub fn new(from: impl Into<String>, to: impl Into<String>) -> Self {
        Link {
            from: from.into(),
            to: to.into(),
            gain: 1.0,
        }
    }
    pub fn scaled(from: impl Into<String>, to: impl Into<String>, gain: f64) -> Self {
        Link {
            from: from.into(),
            to: to.into(),
            gain,
        }
    }
}

/// Closes `links` on the appended `blocks`. Block inputs named in `external` become the
/// inputs of the result (they may also receive links); every other block input must be
/// driven by at least one link. `outputs` selects the result's outputs among the block
/// outputs and the block inputs (an input signal is observable as the value it receives).
pub fn connect(
    blocks: &[StateSpace],
    links: &[Link],
    external: &[String],
    outputs: &[String],
) -> Result<StateSpace, String> {
    let all = append(blocks);
    let (n, nu, ny) = (all.order(), all.n_inputs(), all.n_outputs());
    let in_idx = unique_index(&all.inputs, "input")?;
    let out_idx = unique_index(&all.outputs, "output")?;

    // u = M y + N w
    let mut m = DMatrix::<f64>::zeros(nu, ny);
    let mut driven = vec![false; nu];
    for l in links {
        let &j = out_idx
            .get(l.from.as_str())
            .ok_or(format!("link from unknown output '{}'", l.from))?;
        let &i = in_idx
            .get(l.to.as_str())
            .ok_or(format!("link to unknown input '{}'", l.to))?;
        m[(i, j)] += l.gain;
        driven[i] = true;
    }
    let mut nmat = DMatrix::<f64>::zeros(nu, external.len());
    for (k, name) in external.iter().enumerate() {
        let &i = in_idx
            .get(name.as_str())
            .ok_or(format!("unknown external input '{name}'"))?;
        nmat[(i, k)] = 1.0;
        driven[i] = true;
    }
    if let Some(i) = driven.iter().position(|d| !d) {
        return Err(format!(
            "input '{}' is neither linked nor external",
            all.inputs[i]
        ));
    }

    // y = E (C x + D N w), E = (I - D M)^-1: the algebraic loops through feedthroughs.
    let i_dm = DMatrix::<f64>::identity(ny, ny) - &all.d * &m;
    let lu = i_dm.lu();
    let e = lu
        .try_inverse()
        .ok_or("algebraic loop is singular (I - D M not invertible)")?;
    let me = &m * &e; // nu x ny
                      // u = K x + L w with K = M E C, L = M E D N + N
    let k = sparse_right(&me, &all.c);
    let l = &me * (&all.d * &nmat) + &nmat;
    let ec = sparse_right(&e, &all.c);
    let edn = &e * (&all.d * &nmat);

    // A + B K into A's own buffer (the network matrices are large: no second one).
    let b_cols = Sparse::columns(&all.b);
    let b = left_product(&b_cols, &l);
    let mut a = all.a;
    add_left_product(&mut a, &b_cols, &k);

    let mut c = DMatrix::zeros(outputs.len(), n);
    let mut d = DMatrix::zeros(outputs.len(), external.len());
    for (r, name) in outputs.iter().enumerate() {
        if let Some(&j) = out_idx.get(name.as_str()) {
            c.row_mut(r).copy_from(&ec.row(j));
            d.row_mut(r).copy_from(&edn.row(j));
        } else if let Some(&i) = in_idx.get(name.as_str()) {
            c.row_mut(r).copy_from(&k.row(i));
            d.row_mut(r).copy_from(&l.row(i));
        } else {
            return Err(format!("unknown output signal '{name}'"));
        }
    }
    Ok(StateSpace::new(
        a,
        b,
        c,
        d,
        external.to_vec(),
        outputs.to_vec(),
    ))
}

fn unique_index<'a>(names: &'a [String], what: &str) -> Result<HashMap<&'a str, usize>, String> {
    let mut map = HashMap::with_capacity(names.len());
    for (i, s) in names.iter().enumerate() {
        if map.insert(s.as_str(), i).is_some() {
            return Err(format!("duplicate {what} signal '{s}'"));
        }
    }
    Ok(map)
}

/// Output of a system for a constant input at steady state: `y = (D - C A^-1 B) u`.
pub fn dc_gain(sys: &StateSpace) -> Option<DMatrix<f64>> {
    let ainv_b = sys.a.clone().lu().solve(&sys.b)?;
    Some(&sys.d - &sys.c * ainv_b)
}

/// Evaluates `y = C x + D u` (a convenience for tests and probes).
pub fn output(sys: &StateSpace, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
    &sys.c * x + &sys.d * u
}
