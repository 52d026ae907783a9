//! The dense units (the fallback of badly conditioned ones, the speaker feeders).

use crate::lti::c2d::c2d_zoh;
use crate::lti::StateSpace;
use crate::plant::simd::Isa;
use nalgebra::DMatrix;

/// Twelve doubles and their padding in vector-aligned storage (a transform's result, or a
/// group's inputs in the lanes).
#[repr(C, align(64))]
pub(super) struct Row(pub(super) [f64; 16]);

impl Row {
    pub(super) fn zero() -> Row {
        Row([0.0; 16])
    }
}

#[derive(Clone, Debug)]
pub(super) struct Dense {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    pub(super) c: DMatrix<f64>,
    lanes: usize,
    /// Where its own state (padded like a column: the padding stays zero, as do Phi's
    /// padding rows) and its columns of `[Phi Gamma]` start in the propagator's packed
    /// buffers (doubles), beside the modal units' (so the step's buffer swap covers it too),
    /// if it is stepped on its own: it has outputs, or feeds a unit outside the groups.
    pub(super) x_at: Option<usize>,
    pub(super) coef_at: usize,
    /// Where each copy of its state stepped in a group's lanes starts and that group's
    /// lanes (state `i` at `start + i lanes`), one per member it feeds.
    pub(super) copies: Vec<(usize, usize)>,
}

impl Dense {
    pub(super) fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, isa: Isa) -> Dense {
        Dense {
            a,
            b,
            c,
            lanes: isa.lanes(),
            x_at: None,
            coef_at: 0,
            copies: Vec::new(),
        }
    }

    pub(super) fn n(&self) -> usize {
        self.a.nrows()
    }

    /// Doubles of its padded state (and of each of its columns).
    pub(super) fn rows(&self) -> usize {
        self.n().div_ceil(self.lanes) * self.lanes
    }

    /// Doubles of its columns of `[Phi Gamma]`.
    pub(super) fn coef_len(&self) -> usize {
        self.rows() * (self.n() + self.b.ncols())
    }

    /// Its state in the propagator's state buffer (without the padding): its own, or its
    /// first copy in a group's lanes (the copies are equal).
    pub(super) fn x<'a>(&self, q: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        let (at, stride) = match self.x_at {
            Some(at) => (at, 1),
            None => self.copies[0],
        };
        (0..self.n()).map(move |i| q[at + i * stride])
    }

    pub(super) fn set_x(&self, q: &mut [f64], x: &[f64]) {
        let n = self.n();
        if let Some(at) = self.x_at {
            let xp = &mut q[at..at + self.rows()];
            xp.fill(0.0);
            xp[..n].copy_from_slice(x);
        }
        for &(c, lanes) in &self.copies {
            for (i, &v) in x.iter().enumerate() {
                q[c + i * lanes] = v;
            }
        }
    }

    /// Its columns of `[Phi Gamma]` for the step `dt`, each padded to whole vectors.
    pub(super) fn coefficients(&self, dt: f64) -> Vec<f64> {
        let n = self.n();
        let sys = StateSpace::unnamed(
            self.a.clone(),
            self.b.clone(),
            DMatrix::zeros(0, n),
            DMatrix::zeros(0, self.b.ncols()),
        );
        let d = c2d_zoh(&sys, dt);
        let rows = self.rows();
        let mut cols = vec![0.0; self.coef_len()];
        for (j, col) in d.a.column_iter().chain(d.b.column_iter()).enumerate() {
            cols[j * rows..j * rows + n].copy_from_slice(col.as_slice());
        }
        cols
    }
}
