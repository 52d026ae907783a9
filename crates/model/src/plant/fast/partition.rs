//! The partition of the network's states into units.

use super::{COUPLING_TOL, N_POUT};
use crate::lti::sparse::Sparse;
use crate::plant::exact::tube_pattern_columns;
use crate::rig::network::Network;
use nalgebra::DMatrix;

/// The partition of the states into units: the feeders (state sets that drive units but do
/// not depend on them: the speaker-pattern states) and, per unit, its own states with the
/// feeder it reads (if any). Units are the closures of the tube patterns under "depends
/// on" (an asymmetric rig couples patterns: their common closure is one unit), then the
/// closures of what is left.
type Partition = (Vec<Vec<usize>>, Vec<(Vec<usize>, Option<usize>)>);

/// The states reachable from `seed` (itself included) along `edges[i]` (i to each listed j).
fn reachable(seed: &[usize], edges: &[Vec<usize>]) -> Vec<bool> {
    let mut inside = vec![false; edges.len()];
    let mut stack = seed.to_vec();
    for &s in seed {
        inside[s] = true;
    }
    while let Some(i) = stack.pop() {
        for &j in &edges[i] {
            if !inside[j] {
                inside[j] = true;
                stack.push(j);
            }
        }
    }
    inside
}

/// For each pattern output, the unit computing it and its row there.
pub(super) type Owners = [(usize, usize); N_POUT];

/// `at[s, s]` (rows and columns in the order of `s`), dense.
pub(super) fn block(at: &Sparse<f64>, s: &[usize]) -> DMatrix<f64> {
    let mut local = vec![usize::MAX; at.nrows()];
    for (k, &i) in s.iter().enumerate() {
        local[i] = k;
    }
    let mut a = DMatrix::zeros(s.len(), s.len());
    for (j, &sj) in s.iter().enumerate() {
        for &(i, v) in at.column(sj) {
            if local[i] != usize::MAX {
                a[(local[i], j)] = v;
            }
        }
    }
    a
}

pub(super) fn unit_partition(net: &Network, at: &Sparse<f64>) -> Result<Partition, String> {
    let n = at.nrows();
    let amax = at.amax();
    // Down the columns (the storage order): each row's list still ascends.
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); n];
    for j in 0..n {
        for &(i, v) in at.column(j) {
            if i != j && v.abs() > COUPLING_TOL * amax {
                deps[i].push(j);
            }
        }
    }
    let mut dependents: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, d) in deps.iter().enumerate() {
        for &j in d {
            dependents[j].push(i);
        }
    }
    let closure = |seed: &[usize]| -> Vec<usize> {
        let inside = reachable(seed, &deps);
        (0..n).filter(|&i| inside[i]).collect()
    };
    // Tube pattern b: its closure S_b splits into the feeder F_b (states that do not
    // depend on the pattern: the speaker-pattern states) and the rest R_b.
    let mut feeders: Vec<Vec<usize>> = Vec::new();
    let mut specs: Vec<(Vec<usize>, Option<usize>)> = Vec::new();
    let mut covered = vec![false; n];
    let mut closures: Vec<Vec<usize>> = Vec::new();
    for seed in tube_pattern_columns(net) {
        let s = closure(&seed);
        if closures.contains(&s) {
            continue;
        }
        closures.push(s.clone());
        // The states that reach the pattern (itself included): one search backwards along
        // "depends on" from the seed (not a closure per state: quadratic in a coupled unit).
        let reaches = reachable(&seed, &dependents);
        let (r, f): (Vec<usize>, Vec<usize>) = s.iter().partition(|&&i| reaches[i]);
        for &i in &s {
            covered[i] = true;
        }
        let fi = if f.is_empty() {
            None
        } else if let Some(k) = feeders.iter().position(|x| *x == f) {
            Some(k)
        } else {
            feeders.push(f);
            Some(feeders.len() - 1)
        };
        specs.push((r, fi));
    }
    for i in 0..n {
        if !covered[i] {
            let s = closure(&[i]);
            for &j in &s {
                covered[j] = true;
            }
            specs.push((s, None));
        }
    }
    let total: usize = feeders.iter().map(|s| s.len()).sum::<usize>()
        + specs.iter().map(|s| s.0.len()).sum::<usize>();
    if total > n + n / 2 {
        return Err(format!(
            "the units overlap too much ({total} states for {n}): not a symmetric rig"
        ));
    }
    Ok((feeders, specs))
}
