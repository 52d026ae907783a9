//! Construction: the units of the network's partition, their schedule, and the
//! coefficients of a step size.

use super::dense::Dense;
use super::modal::{Modal, ModalFeed};
use super::partition::{block, unit_partition, Owners};
use super::patterns::{
    channel_indices, feedthrough, pattern_bases, pattern_matrices, transform_rows,
};
use super::schedule::{lane_groups, scale_noise_gains, schedule, TaskKind};
use super::unit::{decompose, merge_isolated_units, Decomposition, Kind, Unit, UnitSpec};
use super::{FastPropagator, CACHE, COUPLING_TOL, MAX_COND, N_PIN, N_POUT, PIN_N, PIN_V};
use crate::lti::eig::{condition_1, inverse, packed_columns};
use crate::lti::sparse::{sparse_left, sparse_right, Sparse};
use crate::plant::exact::Transformed;
use crate::plant::kernel;
use crate::plant::simd::{Isa, Packed, Token};
use crate::rig::network::Network;
use crate::rig::params::N_TUBES;
use nalgebra::DMatrix;
use num_complex::Complex64;

impl FastPropagator {
    /// Decomposes the network and prepares the step `dt`, for this process's instruction
    /// set ([`Isa::selected`]).
    pub fn new(net: &Network, dt: f64) -> Result<Self, String> {
        Self::with_isa(net, dt, Isa::selected())
    }

    /// Like [`new`](Self::new) with a given instruction set (for comparisons between sets:
    /// results differ between them in the last bits); an error if the CPU lacks it.
    pub fn with_isa(net: &Network, dt: f64, isa: Isa) -> Result<Self, String> {
        let simd = isa
            .token()
            .ok_or(format!("this CPU does not run {}", isa.name()))?;
        let ss = &net.ss;
        let Transformed { t, at, bt, ct } = Transformed::of(net);
        let (e_tube, e_sp) = pattern_bases();
        let (in_idx, out_idx) = channel_indices(ss)?;
        let (b_pat, c_pat) = pattern_matrices((&bt, &ct), (&in_idx, &out_idx), &e_tube, &e_sp);
        let feed = feedthrough(ss, &in_idx, &out_idx)?;
        let (feeders, specs) = unit_partition(net, &at)?;
        let (mut units, owner) = Self::units(&at, &b_pat, &c_pat, feeders, specs, simd)?;
        // The units' places in the packed buffers (in unit order: feeders first), a group's
        // where its first member is.
        let mut groups = lane_groups(&units, isa.lanes(), isa.half_lanes());
        for g in &mut groups {
            g.unit_noise = scale_noise_gains(&mut units, g, dt);
        }
        // A dense unit is stepped on its own unless it only feeds group members (which step
        // it in their lanes) and has no outputs.
        let grouped = |k: usize| groups.iter().any(|g| g.members.contains(&k));
        let feeds = |i: usize, k: usize| matches!(&units[k].kind, Kind::Modal(m) if m.feed.as_ref().is_some_and(|f| f.unit == i));
        let own: Vec<bool> = (0..units.len())
            .map(|i| {
                let mut fed = (0..units.len()).filter(|&k| feeds(i, k)).peekable();
                !units[i].outputs.is_empty() || fed.peek().is_none() || !fed.all(grouped)
            })
            .collect();
        let (mut coef_len, mut q_len, mut max_out) = (0, 0, 0);
        for (i, u) in units.iter_mut().enumerate() {
            let member = groups
                .iter_mut()
                .find_map(|g| g.members.iter().position(|&m| m == i).map(|l| (g, l)));
            match &mut u.kind {
                Kind::Modal(m) if member.is_some() => {
                    let (g, lane) = member.expect("a member");
                    if lane == 0 {
                        g.coef_at = coef_len;
                        g.q_at = q_len;
                        coef_len += g.coef_len();
                        q_len += g.state_len();
                    }
                    m.coef_at = g.coef_at;
                    m.q_at = g.q_at;
                    m.lane = Some((lane, g.lanes));
                }
                Kind::Modal(m) => {
                    m.coef_at = coef_len;
                    m.q_at = q_len;
                    coef_len += m.shape.coef_len();
                    q_len += m.shape.state_len();
                    if let Some(f) = &mut m.feed {
                        f.c_at = coef_len;
                        coef_len += f.c_feed.len();
                    }
                }
                Kind::Dense(d) if own[i] => {
                    d.coef_at = coef_len;
                    d.x_at = Some(q_len);
                    coef_len += d.coef_len();
                    q_len += d.rows();
                }
                Kind::Dense(_) => {}
            }
            max_out = max_out.max(u.outputs.len());
        }
        for g in &groups {
            for (l, f) in g.feeders.iter().enumerate() {
                if let Some(f) = *f {
                    if let Kind::Dense(d) = &mut units[f].kind {
                        d.copies.push((g.q_at + g.modes_len() + l, g.lanes));
                    }
                }
            }
        }
        let (tasks, io) = schedule(&units, &groups);
        let rows = transform_rows(isa);
        let mut tube_cols = Packed::zeros(N_TUBES * rows);
        let mut pat_cols = Packed::zeros(N_TUBES * rows);
        for k in 0..N_TUBES {
            for b in 0..N_TUBES {
                tube_cols.as_mut_slice()[k * rows + b] = e_tube[k][b];
                pat_cols.as_mut_slice()[b * rows + k] = e_tube[k][b];
            }
        }
        // The dense tasks (feeders among them) come first.
        let fed_from = tasks
            .iter()
            .rposition(|t| matches!(t.kind, TaskKind::Dense { .. }))
            .map_or(0, |t| t + 1);
        let u_us_reads_v = feed[1].reads(PIN_V..PIN_N);
        let dense_owners = (0..units.len())
            .filter(|&i| matches!(units[i].kind, Kind::Dense(_)) && !units[i].outputs.is_empty())
            .collect();
        let mut p = FastPropagator {
            units,
            groups,
            tasks,
            io,
            u_unit: [0.0; N_PIN],
            coef_len,
            steps: Vec::new(),
            last: 0,
            q: Packed::zeros(q_len),
            q_prev: Packed::zeros(q_len),
            y_prev: [0.0; N_POUT],
            y_unit: vec![0.0; max_out],
            basis: t,
            e_sp,
            tube_cols,
            pat_cols,
            u_phys: [0.0; N_PIN],
            u_pat: [0.0; N_PIN + 1],
            y_pat: [0.0; N_POUT],
            feed,
            owner,
            undoable: false,
            dense_owners,
            fed_from,
            backwards: false,
            dt,
            simd,
            u_us_reads_v,
            prepared: false,
        };
        p.discretised(dt);
        p.refresh_outputs();
        Ok(p)
    }

    /// The units of a partition, each with its inputs and the outputs it owns (every
    /// pattern output lies inside exactly one unit), isolated ones merged into one.
    fn units(
        at: &Sparse<f64>,
        b_pat: &DMatrix<f64>,
        c_pat: &DMatrix<f64>,
        feeders: Vec<Vec<usize>>,
        specs: Vec<(Vec<usize>, Option<usize>)>,
        simd: Token,
    ) -> Result<(Vec<Unit>, Owners), String> {
        let n = at.nrows();
        let bmax = b_pat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let cmax = c_pat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut owner = [(usize::MAX, 0usize); N_POUT];
        let mut units: Vec<Unit> = Vec::new();
        let n_feed = feeders.len();
        let all: Vec<(Vec<usize>, Option<usize>, bool)> = feeders
            .into_iter()
            .map(|f| (f, None, true))
            .chain(specs.into_iter().map(|(r, f)| (r, f, false)))
            .collect();
        let feeder_states: Vec<Vec<usize>> = all[..n_feed].iter().map(|x| x.0.clone()).collect();
        let mut known = Vec::new();
        for (ui, (r, fi, is_feeder)) in all.into_iter().enumerate() {
            let nr = r.len();
            let mut s = r;
            if let Some(f) = fi {
                s.extend(&feeder_states[f]);
            }
            let a = block(at, &s);
            let bs = b_pat.select_rows(&s);
            let inputs: Vec<usize> = (0..N_PIN)
                .filter(|&j| bs.column(j).iter().any(|v| v.abs() > COUPLING_TOL * bmax))
                .collect();
            let b = bs.select_columns(&inputs);
            let mut inside = vec![false; n];
            for &i in &s[..nr] {
                inside[i] = true;
            }
            let mut outputs = Vec::new();
            for o in 0..N_POUT {
                if owner[o].0 != usize::MAX {
                    continue;
                }
                let support: Vec<usize> = (0..n)
                    .filter(|&j| c_pat[(o, j)].abs() > COUPLING_TOL * cmax)
                    .collect();
                if !support.is_empty() && support.iter().all(|&j| inside[j]) {
                    owner[o] = (ui, outputs.len());
                    outputs.push(o);
                }
            }
            let c = c_pat.select_rows(&outputs).select_columns(&s);
            let spec = UnitSpec {
                span: s,
                nr,
                feeder: fi,
                inputs,
                outputs,
                a,
                b,
                c,
                force_dense: is_feeder,
            };
            units.push(Self::unit(spec, simd, &mut known)?);
        }
        if let Some(o) = owner.iter().position(|o| o.0 == usize::MAX) {
            return Err(format!("pattern output {o} is not inside one unit"));
        }
        let units = merge_isolated_units(units, &mut owner);
        Ok((units, owner))
    }

    fn unit(spec: UnitSpec, simd: Token, known: &mut Vec<Decomposition>) -> Result<Unit, String> {
        let UnitSpec {
            span,
            nr,
            feeder,
            inputs,
            outputs,
            a,
            b,
            c,
            force_dense,
        } = spec;
        let arr = a.view((0, 0), (nr, nr)).into_owned();
        // Real arithmetic on the packed eigenvectors throughout: the inverse and the
        // condition number cost a quarter of their complex counterparts. (The residual
        // A V - V Lambda decides nothing here: [`Unit::residual`] computes it for reports.)
        let (vals, mut u) = decompose(&arr, known)?;
        let cols = packed_columns(&vals);
        for &(j, pair) in &cols {
            let nrm = match pair {
                None => u.column(j).norm(),
                Some(k) => u.column(j).norm().hypot(u.column(k).norm()),
            };
            if nrm > 0.0 {
                u.column_mut(j).unscale_mut(nrm);
                if let Some(k) = pair {
                    u.column_mut(k).unscale_mut(nrm);
                }
            }
        }
        let w = inverse(&u);
        let cond = w.as_ref().map_or(f64::INFINITY, |w| condition_1(&u, w));
        let real_ok = cols
            .iter()
            .all(|&(j, pair)| pair.is_some() || vals[j].im == 0.0);
        let w = w.filter(|_| !force_dense && cond <= MAX_COND && real_ok);
        let cplx = |m: DMatrix<f64>| m.map(|x| Complex64::new(x, 0.0));
        let modal = w.and_then(|w| {
            // The representative of a pair is the member with Im > 0: with s = sign(Im
            // lambda_j), v = u_j + i s u_k and its row of V^-1 is (w_j - i s w_k) / 2, so
            // that x = sum_real u q + sum_pairs 2 Re(v q).
            let m = cols.len();
            let mut lam = Vec::with_capacity(m);
            let mut v = DMatrix::zeros(nr, m);
            let mut vinv = DMatrix::zeros(m, nr);
            for (r, &(j, pair)) in cols.iter().enumerate() {
                match pair {
                    None => {
                        lam.push(vals[j]);
                        for i in 0..nr {
                            v[(i, r)] = Complex64::new(u[(i, j)], 0.0);
                            vinv[(r, i)] = Complex64::new(w[(j, i)], 0.0);
                        }
                    }
                    Some(k) => {
                        let sg = vals[j].im.signum();
                        lam.push(Complex64::new(vals[j].re, vals[j].im.abs()));
                        for i in 0..nr {
                            v[(i, r)] = Complex64::new(u[(i, j)], sg * u[(i, k)]);
                            vinv[(r, i)] = Complex64::new(0.5 * w[(j, i)], -0.5 * sg * w[(k, i)]);
                        }
                    }
                }
            }
            let weight: Vec<f64> = lam
                .iter()
                .map(|l| if l.im == 0.0 { 1.0 } else { 2.0 })
                .collect();
            let nf = span.len() - nr;
            let mut vinv_b = sparse_right(&vinv, &b.rows(0, nr));
            let cv = sparse_left(&c.columns(0, nr), &v);
            let mut feed = None;
            if let Some(fu) = feeder {
                // Sylvester: q = V^-1 x_R - Y~ x_F decouples R from F when
                // Y~_j (lambda_j I - A_FF) = -(V^-1 A_RF)_j.
                let aff = cplx(a.view((nr, nr), (nf, nf)).into_owned());
                let rhs = sparse_right(&vinv, &a.view((0, nr), (nr, nf)));
                let mut ytil = DMatrix::zeros(m, nf);
                for j in 0..m {
                    let mt = (DMatrix::identity(nf, nf) * lam[j] - &aff).transpose();
                    let r = -rhs.row(j).transpose();
                    let y = mt.lu().solve(&r)?;
                    ytil.row_mut(j).copy_from(&y.transpose());
                }
                vinv_b -= sparse_right(&ytil, &b.rows(nr, nf));
                let rows_f = nf.div_ceil(simd.isa().lanes()) * simd.isa().lanes();
                let mut c_feed = Packed::zeros(outputs.len() * rows_f);
                for o in 0..outputs.len() {
                    for i in 0..nf {
                        c_feed.as_mut_slice()[o * rows_f + i] = (0..m)
                            .map(|j| weight[j] * (cv[(o, j)] * ytil[(j, i)]).re)
                            .sum();
                    }
                }
                feed = Some(ModalFeed {
                    unit: fu,
                    states: span[nr..].to_vec(),
                    ytil,
                    c_feed,
                    c_at: 0,
                });
            }
            let c_re = (0..outputs.len())
                .map(|o| (0..m).map(|j| weight[j] * cv[(o, j)].re).collect())
                .collect();
            let c_imn = (0..outputs.len())
                .map(|o| {
                    (0..m)
                        .map(|j| {
                            if lam[j].im == 0.0 {
                                0.0
                            } else {
                                -weight[j] * cv[(o, j)].im
                            }
                        })
                        .collect()
                })
                .collect();
            let shape = kernel::Shape::new(m, vinv_b.ncols(), outputs.len(), simd.isa());
            let md = Modal {
                scale: vec![Complex64::new(1.0, 0.0); lam.len()],
                lam,
                v,
                vinv,
                vinv_b,
                weight,
                c_re,
                c_imn,
                feed,
                shape,
                coef_at: 0,
                q_at: 0,
                lane: None,
            };
            Some(md)
        });
        let (states, kind) = match modal {
            Some(md) => (span[..nr].to_vec(), Kind::Modal(Box::new(md))),
            None => {
                // Dense over the whole span (its own copy of any feeder states).
                let d = Dense::new(a.clone(), b.clone(), c.clone(), simd.isa());
                (span.clone(), Kind::Dense(Box::new(d)))
            }
        };
        Ok(Unit {
            states,
            inputs,
            outputs,
            a,
            c,
            cond,
            kind,
        })
    }

    /// The discretisation index of `dt` (computed for every unit if new).
    pub(super) fn discretised(&mut self, dt: f64) -> usize {
        if self.steps.get(self.last).is_some_and(|s| s.0 == dt) {
            return self.last;
        }
        if let Some(k) = self.steps.iter().position(|s| s.0 == dt) {
            self.last = k;
            return k;
        }
        let mut coef = Packed::zeros(self.coef_len);
        let data = coef.as_mut_slice();
        // Each dense unit's columns once, whether it is stepped on its own or in the lanes
        // of the members it feeds (or both).
        let dense: Vec<Option<Vec<f64>>> = self
            .units
            .iter()
            .map(|u| match &u.kind {
                Kind::Dense(d) => Some(d.coefficients(dt)),
                Kind::Modal(_) => None,
            })
            .collect();
        for g in &self.groups {
            g.pack(&self.units, &dense, dt, data);
        }
        for (u, cols) in self.units.iter().zip(&dense) {
            match &u.kind {
                Kind::Modal(m) if m.lane.is_some() => {}
                Kind::Modal(m) => {
                    let c = m.coefficients(dt);
                    data[m.coef_at..m.coef_at + c.len()].copy_from_slice(c.as_slice());
                    if let Some(f) = &m.feed {
                        let c = f.c_feed.as_slice();
                        data[f.c_at..f.c_at + c.len()].copy_from_slice(c);
                    }
                }
                // A feeder stepped only in the lanes is in its groups' coefficients.
                Kind::Dense(d) if d.x_at.is_none() => {}
                Kind::Dense(d) => {
                    let c = cols.as_ref().expect("a dense unit's columns");
                    data[d.coef_at..d.coef_at + c.len()].copy_from_slice(c);
                }
            }
        }
        if self.steps.len() >= CACHE {
            self.steps.truncate(CACHE - 1);
        }
        self.steps.push((dt, coef));
        self.last = self.steps.len() - 1;
        self.last
    }
}
