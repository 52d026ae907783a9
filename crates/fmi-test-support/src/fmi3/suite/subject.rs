//! The FMU under test: [`Subject`], the [`Foreign`] FMU whose states it must reject,
//! and the FMI 3.0 resource path of a directory.

use crate::fmi2;
use crate::fmi3::{api_of, file_uri, n_values, vr_of, Api, Fmu, OK};
use rijke_fmi_export::Layout;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Another FMU of the workspace, for foreign FMU states.
pub struct Foreign {
    pub so: PathBuf,
    pub token: String,
    pub guid: String,
    /// The FMI 3.0 resource path (a directory) and the FMI 2.0 location (a file URI).
    pub resources: Option<PathBuf>,
    pub layout: &'static Layout,
}

/// One FMU under test.
pub struct Subject {
    /// The model identifier (library name).
    pub name: &'static str,
    pub so: PathBuf,
    /// FMI 3.0 instantiation token and FMI 2.0 GUID.
    pub token: String,
    pub guid: String,
    pub layout: &'static Layout,
    /// The unpacked `resources/` directory, if the model needs one.
    pub resources: Option<PathBuf>,
    /// Communication step of the runs.
    pub h: f64,
    /// Float64 inputs set before every step (declaration names), and their values at step k
    /// (all elements, in order).
    pub inputs: &'static [&'static str],
    pub input: fn(usize) -> Vec<f64>,
    /// Float64 outputs compared bit for bit (declaration names).
    pub outputs: &'static [&'static str],
    /// Another FMU whose states this one must reject.
    pub foreign: Option<Foreign>,
    /// Steps of the reference run (the runs after recovery use a prefix).
    pub reference_steps: usize,
    reference: OnceLock<Vec<u64>>,
}

/// The FMI 3.0 resource path of a directory: absolute, with a trailing separator.
pub fn resource_path(dir: &Path) -> String {
    let abs = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    format!("{}/", abs.display())
}

impl Subject {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &'static str,
        so: PathBuf,
        token: String,
        guid: String,
        layout: &'static Layout,
        resources: Option<PathBuf>,
        h: f64,
        inputs: &'static [&'static str],
        input: fn(usize) -> Vec<f64>,
        outputs: &'static [&'static str],
    ) -> Self {
        Subject {
            name,
            so,
            token,
            guid,
            layout,
            resources,
            h,
            inputs,
            input,
            outputs,
            foreign: None,
            reference_steps: 20,
            reference: OnceLock::new(),
        }
    }

    pub fn with_foreign(mut self, f: Foreign) -> Self {
        self.foreign = Some(f);
        self
    }

    pub fn api(&self) -> Api {
        api_of(&self.so)
    }
    pub fn api2(&self) -> fmi2::Api {
        fmi2::api_of(&self.so)
    }
    pub fn res3(&self) -> Option<String> {
        self.resources.as_deref().map(resource_path)
    }
    pub fn res2(&self) -> Option<String> {
        self.resources.as_deref().map(file_uri)
    }
    /// A fresh FMI 3.0 instance.
    pub fn fmu(&self) -> Fmu {
        Fmu::new(self.api(), &self.token, self.res3().as_deref(), self.layout)
    }
    /// A fresh FMI 2.0 instance of the same binary.
    pub fn fmu2(&self) -> fmi2::Fmu {
        fmi2::Fmu::new(self.api2(), &self.guid, self.res2().as_deref())
    }
    pub fn vr(&self, name: &str) -> u32 {
        vr_of(self.layout, name)
    }
    pub fn input_vrs(&self) -> Vec<u32> {
        self.inputs.iter().map(|n| self.vr(n)).collect()
    }
    pub fn output_vrs(&self) -> Vec<u32> {
        self.outputs.iter().map(|n| self.vr(n)).collect()
    }
    /// The FMI 2.0 value references (scalar indices) of the same inputs or outputs.
    pub fn scalars(&self, names: &[&str]) -> Vec<u32> {
        names
            .iter()
            .flat_map(|n| {
                let d = self.layout.decls.iter().position(|d| d.name == *n).unwrap();
                let first = self.layout.first[d];
                first..first + self.layout.decls[d].len()
            })
            .collect()
    }
    pub(super) fn n_out(&self) -> usize {
        n_values(self.layout, &self.output_vrs())
    }
    /// `n` steps from `t0` (step index from `k0`) with the reference input.
    pub fn run(&self, f: &Fmu, t0: f64, k0: usize, n: usize) -> (Vec<u64>, f64) {
        f.run_bits(
            &self.input_vrs(),
            self.input,
            &self.output_vrs(),
            (t0, self.h),
            k0,
            n,
        )
    }
    /// The output bits of a clean run of `n` steps (n <= reference_steps).
    pub fn reference(&self, n: usize) -> Vec<u64> {
        let r = self.reference.get_or_init(|| {
            let f = self.fmu();
            f.init();
            self.run(&f, 0.0, 0, self.reference_steps).0
        });
        r[..n * self.n_out()].to_vec()
    }
    /// After Reset (asserted here): init and 3 steps, bit-identical to a clean run.
    pub fn check_recovery(&self, f: &Fmu, what: &str) {
        assert_eq!(f.reset(), OK, "{what}: Reset: {}", f.rec.dump());
        f.init();
        assert_eq!(
            self.run(f, 0.0, 0, 3).0,
            self.reference(3),
            "{what}: run after Reset differs from a clean run"
        );
    }
}
