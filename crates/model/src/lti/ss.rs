//! Continuous-time state-space systems with named input and output signals.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// `x' = A x + B u`, `y = C x + D u`, with a name for every input and output signal.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

impl StateSpace {
    /// Builds a system and checks that the dimensions agree.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        inputs: Vec<String>,
        outputs: Vec<String>,
    ) -> Self {
        let n = a.nrows();
        assert_eq!(a.ncols(), n, "A must be square");
        assert_eq!(b.nrows(), n, "B rows");
        assert_eq!(c.ncols(), n, "C cols");
        assert_eq!(d.nrows(), c.nrows(), "D rows");
        assert_eq!(d.ncols(), b.ncols(), "D cols");
        assert_eq!(inputs.len(), b.ncols(), "input names");
        assert_eq!(outputs.len(), c.nrows(), "output names");
        StateSpace {
            a,
            b,
            c,
            d,
            inputs,
            outputs,
        }
    }

    /// A static gain `y = D u`.
    pub fn gain(d: DMatrix<f64>, inputs: Vec<String>, outputs: Vec<String>) -> Self {
        let (p, m) = d.shape();
        Self::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, m),
            DMatrix::zeros(p, 0),
            d,
            inputs,
            outputs,
        )
    }

    /// Same system with generated names `prefix[i]` (1-based) for unnamed signals.
    pub fn unnamed(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Self {
        let inputs = (1..=b.ncols()).map(|i| format!("u[{i}]")).collect();
        let outputs = (1..=c.nrows()).map(|i| format!("y[{i}]")).collect();
        Self::new(a, b, c, d, inputs, outputs)
    }

    pub fn order(&self) -> usize {
        self.a.nrows()
    }
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Renames the signals, e.g. to attach an element's instance index.
    pub fn with_names(mut self, inputs: Vec<String>, outputs: Vec<String>) -> Self {
        assert_eq!(inputs.len(), self.n_inputs());
        assert_eq!(outputs.len(), self.n_outputs());
        self.inputs = inputs;
        self.outputs = outputs;
        self
    }

    /// Prefixes every signal name with `prefix`.
    pub fn prefixed(mut self, prefix: &str) -> Self {
        for s in self.inputs.iter_mut().chain(self.outputs.iter_mut()) {
            *s = format!("{prefix}{s}");
        }
        self
    }

    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|s| s == name)
    }
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|s| s == name)
    }

    /// The subsystem from the named inputs to the named outputs (same states).
    pub fn select(&self, inputs: &[&str], outputs: &[&str]) -> Result<Self, String> {
        let iu: Vec<usize> = inputs
            .iter()
            .map(|n| self.input_index(n).ok_or(format!("no input {n}")))
            .collect::<Result<_, _>>()?;
        let iy: Vec<usize> = outputs
            .iter()
            .map(|n| self.output_index(n).ok_or(format!("no output {n}")))
            .collect::<Result<_, _>>()?;
        Ok(self.select_indices(&iu, &iy))
    }

    /// The subsystem from inputs `iu` to outputs `iy` (same states).
    pub fn select_indices(&self, iu: &[usize], iy: &[usize]) -> Self {
        let b = self.b.select_columns(iu);
        let c = self.c.select_rows(iy);
        let d = self.d.select_rows(iy).select_columns(iu);
        Self::new(
            self.a.clone(),
            b,
            c,
            d,
            iu.iter().map(|&i| self.inputs[i].clone()).collect(),
            iy.iter().map(|&i| self.outputs[i].clone()).collect(),
        )
    }

    /// Input transformation `u = T v`: new input names given.
    pub fn input_transform(&self, t: &DMatrix<f64>, names: Vec<String>) -> Self {
        Self::new(
            self.a.clone(),
            &self.b * t,
            self.c.clone(),
            &self.d * t,
            names,
            self.outputs.clone(),
        )
    }

    /// Output transformation `z = T y`: new output names given.
    pub fn output_transform(&self, t: &DMatrix<f64>, names: Vec<String>) -> Self {
        Self::new(
            self.a.clone(),
            self.b.clone(),
            t * &self.c,
            t * &self.d,
            self.inputs.clone(),
            names,
        )
    }

    /// State transformation `x = T z` (T invertible, `t_inv` its inverse).
    pub fn similarity(&self, t: &DMatrix<f64>, t_inv: &DMatrix<f64>) -> Self {
        Self::new(
            t_inv * &self.a * t,
            t_inv * &self.b,
            &self.c * t,
            self.d.clone(),
            self.inputs.clone(),
            self.outputs.clone(),
        )
    }
}
