//! A small FMI 2.0 and 3.0 Co-Simulation master: open `.fmu` archives of either version,
//! instantiate and drive them through one safe API, couple several FMUs (of mixed versions)
//! with a fixed-step Jacobi loop, drive inputs from a table, run SSP 1.0 packages ([`ssp`])
//! and write the results as CSV. Model descriptions are read
//! with the typed schema of `rijke-fmi-schema`, the FMI functions resolved through the one
//! function table of `rijke-fmi-sys`.
//!
//! ```no_run
//! use rijke_master::{Fmu, InstanceOptions};
//! let fmu = Fmu::open("toy_lowpass.fmu".as_ref())?;
//! let mut a = fmu.instantiate("A", InstanceOptions::default())?;
//! a.setup_experiment(None, 0.0, Some(1.0))?;
//! a.enter_initialization_mode()?;
//! a.exit_initialization_mode()?;
//! a.do_step(0.0, 0.01)?;
//! # Ok::<(), rijke_master::Error>(())
//! ```

pub mod archive;
pub mod cosim;
pub mod description;
pub mod error;
pub mod input;
pub mod instance;
pub mod library;
pub mod results;
pub mod ssp;

pub use archive::FmuArchive;
pub use cosim::{
    connections_by_name, instance_names, Connection, CosimConfig, Progress, Simulation,
    SimulationState, StartValue, VarRef,
};
pub use description::{
    Causality, CoSimulation, DefaultExperiment, Element, FmiVersion, Initial, ModelDescription,
    ScalarVariable, Value, VarType, Variability,
};
pub use error::{Error, Result, Status};
pub use input::InputTable;
pub use instance::{FmuState, Instance, InstanceOptions, LogRecord, LogSink};
pub use library::Library;
pub use results::{CsvWriter, Results};
pub use ssp::Ssp;

use std::path::Path;
use std::sync::Arc;

/// An opened FMU: unpacked archive, parsed description, loaded library. Shared (`Arc`) by its
/// instances, which keep it alive; the temporary directory is removed when the last owner
/// drops it.
#[derive(Debug)]
pub struct Fmu {
    description: ModelDescription,
    // Declared before `archive`: the library is unloaded before its files are deleted.
    library: Library,
    archive: FmuArchive,
}

impl Fmu {
    /// Unpack `path`, parse its modelDescription.xml and load its Co-Simulation binary.
    pub fn open(path: &Path) -> Result<Arc<Fmu>> {
        let archive = FmuArchive::unpack(path)?;
        let description =
            ModelDescription::parse(&archive.model_description_xml()?).map_err(|e| {
                Error::Archive {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                }
            })?;
        let so = archive.binary(description.model_identifier(), description.fmi_version)?;
        let library = Library::load(&so, description.fmi_version)?;
        Ok(Arc::new(Fmu {
            description,
            library,
            archive,
        }))
    }

    /// The parsed model description.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The loaded library.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// The unpacked archive.
    pub fn archive(&self) -> &FmuArchive {
        &self.archive
    }

    /// Instantiate a Co-Simulation instance called `name`.
    pub fn instantiate(self: &Arc<Self>, name: &str, options: InstanceOptions) -> Result<Instance> {
        Instance::new(Arc::clone(self), name, options)
    }
}
