//! SSP 1.0 packages: a `.ssp` archive (`SystemStructure.ssd` at its root, FMUs and
//! parameter sets under `resources/`) turned into what a [`Simulation`] needs: named FMU
//! instances, output -> input connections, start values from the parameter bindings, and
//! the experiment (time span, step).
//!
//! Supported: one flat system of FMU components (FMI 2.0 or 3.0, Co-Simulation), connectors
//! typed or untyped, connections between components without transformations, parameter
//! bindings on components and on the system (`.ssv` files or inline), `prefix`. Rejected
//! with a message naming the element: nested systems, system connectors, signal
//! dictionaries, transformations, unit conversions, parameter mappings, sources outside
//! the package. Stricter than SSP on one point: a parameter that names no variable is an
//! error (SSP ignores it, which would hide a misspelt name).
//!
//! [`Simulation`]: crate::Simulation

mod connections;
mod parameters;

use crate::cosim::{Connection, CosimConfig, StartValue};
use crate::error::{Error, Result};
use crate::Fmu;
use rijke_fmi_schema::ssp::ssd::{Element, SystemStructureDescription, FMU_MIME_TYPE};
use rijke_fmi_schema::ssp::SSD_FILE;
use std::collections::HashSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Time span and communication step of a run; `None`: not given at this level.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Experiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
}

impl Experiment {
    /// Each field of `self`, or of `fallback` where `self` has none.
    pub fn or(self, fallback: Experiment) -> Experiment {
        Experiment {
            start_time: self.start_time.or(fallback.start_time),
            stop_time: self.stop_time.or(fallback.stop_time),
            step_size: self.step_size.or(fallback.step_size),
        }
    }
}

/// A parameter set of the package (an `.ssv` file).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSet {
    /// The `name` attribute of its `ssv:ParameterSet`.
    pub name: String,
    /// Its path in the package.
    pub source: String,
    /// Its values as start values `Component.variable=value`, checked against the FMUs.
    pub values: Vec<StartValue>,
    /// The time span and step of its `rijke.Experiment` annotation, if any.
    pub experiment: Experiment,
}

/// An opened SSP: the FMUs are loaded, everything is checked against their descriptions.
#[derive(Debug)]
pub struct Ssp {
    path: PathBuf,
    /// The SSD's `name`.
    pub name: String,
    /// Component names (the instance names) and their FMUs, in document order.
    pub components: Vec<(String, Arc<Fmu>)>,
    /// The SSD's connections.
    pub connections: Vec<Connection>,
    /// The values of the SSD's parameter bindings in the order they apply (component
    /// bindings, then system bindings: later values take priority).
    pub bindings: Vec<StartValue>,
    /// Every `.ssv` file in the package.
    pub parameter_sets: Vec<ParameterSet>,
    /// The SSD's default experiment (the step from its `rijke.Experiment` annotation).
    pub experiment: Experiment,
}

/// The open archive and what messages call it.
pub(crate) struct Package {
    pub path: PathBuf,
    zip: zip::ZipArchive<std::fs::File>,
}

impl Package {
    pub fn error(&self, message: impl Into<String>) -> Error {
        Error::Ssp {
            path: self.path.clone(),
            message: message.into(),
        }
    }

    fn open(path: &Path) -> Result<Package> {
        let file = std::fs::File::open(path)
            .map_err(|e| Error::io(format!("cannot open SSP {}", path.display()), e))?;
        let zip = zip::ZipArchive::new(file).map_err(|e| Error::Ssp {
            path: path.to_path_buf(),
            message: format!("not a valid SSP (zip) archive: {e}"),
        })?;
        Ok(Package {
            path: path.to_path_buf(),
            zip,
        })
    }

    /// Whether the package has the file `name`.
    pub fn has(&self, name: &str) -> bool {
        self.zip.index_for_name(name).is_some()
    }

    /// The bytes of the file `name` (`what` names the referring element in messages).
    pub fn read(&mut self, name: &str, what: &str) -> Result<Vec<u8>> {
        let mut f = self.zip.by_name(name).map_err(|_| Error::Ssp {
            path: self.path.clone(),
            message: format!("{what}: {name} is not in the package"),
        })?;
        let mut out = Vec::new();
        f.read_to_end(&mut out).map_err(|e| Error::Ssp {
            path: self.path.clone(),
            message: format!("{what}: cannot read {name}: {e}"),
        })?;
        Ok(out)
    }

    /// The text of the file `name`.
    pub fn read_text(&mut self, name: &str, what: &str) -> Result<String> {
        let bytes = self.read(name, what)?;
        String::from_utf8(bytes).map_err(|_| self.error(format!("{what}: {name} is not UTF-8")))
    }

    /// The files whose names end with `suffix`, sorted.
    pub fn files_ending(&self, suffix: &str) -> Vec<String> {
        let mut v: Vec<String> = self
            .zip
            .file_names()
            .filter_map(|n| n.ok().map(|n| n.into_owned()))
            .filter(|n| n.ends_with(suffix))
            .collect();
        v.sort();
        v
    }
}

/// A `source` URI as a path inside the package (relative, no `..`, no scheme).
pub(crate) fn package_path(source: &str) -> Option<String> {
    let s = source.strip_prefix("./").unwrap_or(source);
    let bad = s.is_empty()
        || s.contains("://")
        || s.starts_with('/')
        || s.contains('#')
        || s.split('/').any(|p| p == "..");
    (!bad).then(|| s.to_string())
}

impl Ssp {
    /// Opens `path`: reads and checks `SystemStructure.ssd`, loads the FMUs, checks
    /// connectors, connections and every parameter set against their descriptions.
    pub fn open(path: &Path) -> Result<Ssp> {
        let mut pkg = Package::open(path)?;
        if !pkg.has(SSD_FILE) {
            return Err(pkg.error(format!("the archive has no {SSD_FILE} at its top level")));
        }
        let xml = pkg.read_text(SSD_FILE, "the package")?;
        let ssd = SystemStructureDescription::from_xml(&xml, SSD_FILE)
            .map_err(|e| pkg.error(e.to_string()))?;
        reject_unsupported(&pkg, &ssd)?;
        let components = load_components(&mut pkg, &ssd)?;
        let models = connections::Models::new(&ssd, &components, &pkg)?;
        let connections = models.connections(&ssd, &pkg)?;
        let bindings = parameters::bindings(&mut pkg, &ssd, &models)?;
        let parameter_sets = parameters::parameter_sets(&mut pkg, &models)?;
        let experiment = default_experiment(&ssd);
        Ok(Ssp {
            path: path.to_path_buf(),
            name: ssd.name.clone(),
            components,
            connections,
            bindings,
            parameter_sets,
            experiment,
        })
    }

    /// The file this was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The parameter set called `name`; the error lists the package's sets.
    pub fn parameter_set(&self, name: &str) -> Result<&ParameterSet> {
        self.parameter_sets
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| Error::Ssp {
                path: self.path.clone(),
                message: format!(
                    "no parameter set '{name}' (the package has: {})",
                    self.parameter_sets
                        .iter()
                        .map(|s| format!("{} ({})", s.name, s.source))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
    }

    /// The start values of a run: the bindings, then those of the parameter set `set`
    /// (applied last, so they take priority).
    pub fn start_values(&self, set: Option<&str>) -> Result<Vec<StartValue>> {
        let mut v = self.bindings.clone();
        if let Some(name) = set {
            v.extend(self.parameter_set(name)?.values.iter().cloned());
        }
        Ok(v)
    }

    /// The experiment of a run: the parameter set's annotation where it says something,
    /// else the SSD's default experiment, else the first FMU's DefaultExperiment.
    pub fn experiment(&self, set: Option<&str>) -> Result<Experiment> {
        let from_set = match set {
            Some(name) => self.parameter_set(name)?.experiment,
            None => Experiment::default(),
        };
        let fmu = self
            .components
            .iter()
            .find_map(|(_, f)| f.description().default_experiment)
            .map(|d| Experiment {
                start_time: d.start_time,
                stop_time: d.stop_time,
                step_size: d.step_size,
            })
            .unwrap_or_default();
        Ok(from_set.or(self.experiment).or(fmu))
    }

    /// A configuration running the system with the parameter set `set` (if any): the
    /// experiment's times, the start values, the SSD's connections only.
    pub fn config(&self, set: Option<&str>) -> Result<CosimConfig> {
        let e = self.experiment(set)?;
        let missing = |what: &str| Error::Ssp {
            path: self.path.clone(),
            message: format!(
                "no {what}: neither the parameter set, the SSD's DefaultExperiment nor an FMU \
                 gives one"
            ),
        };
        let mut c = CosimConfig::new(
            e.stop_time.ok_or_else(|| missing("stop time"))?,
            e.step_size.ok_or_else(|| missing("step size"))?,
        );
        c.start_time = e.start_time.unwrap_or(0.0);
        c.start_values = self.start_values(set)?;
        c.connections = self.connections.clone();
        c.connect_by_name = false;
        Ok(c)
    }

    /// The instances to simulate: component names and FMUs.
    pub fn instances(&self) -> Vec<(String, Arc<Fmu>)> {
        self.components.clone()
    }
}

/// What this master does not run, named.
fn reject_unsupported(pkg: &Package, ssd: &SystemStructureDescription) -> Result<()> {
    let sys = &ssd.system;
    if sys
        .connectors
        .as_ref()
        .is_some_and(|c| !c.connectors.is_empty())
    {
        return Err(pkg.error(format!(
            "<ssd:System name=\"{}\"> has connectors of its own: system connectors (inputs \
             and outputs of the whole system) are not supported by this master",
            sys.name
        )));
    }
    let mut names = HashSet::new();
    for e in sys.elements.iter().flat_map(|e| &e.elements) {
        let what = match e {
            Element::Component(_) => None,
            Element::System(s) => Some(format!(
                "<ssd:System name=\"{}\">: nested systems are not supported by this master",
                s.name
            )),
            Element::SignalDictionaryReference(r) => Some(format!(
                "<ssd:SignalDictionaryReference name=\"{}\">: signal dictionaries are not \
                 supported by this master",
                r.name
            )),
        };
        if let Some(w) = what {
            return Err(pkg.error(w));
        }
        if !names.insert(e.name()) {
            return Err(pkg.error(format!(
                "two elements of <ssd:System name=\"{}\"> are called '{}'",
                sys.name,
                e.name()
            )));
        }
    }
    Ok(())
}

/// Extracts and opens the FMU of every component.
fn load_components(
    pkg: &mut Package,
    ssd: &SystemStructureDescription,
) -> Result<Vec<(String, Arc<Fmu>)>> {
    let dir = tempfile::Builder::new()
        .prefix("rijke-ssp-")
        .tempdir()
        .map_err(|e| Error::io("cannot create a temporary directory", e))?;
    let mut out = Vec::new();
    for e in ssd.system.elements.iter().flat_map(|e| &e.elements) {
        let Element::Component(c) = e else { continue };
        let what = format!("<ssd:Component name=\"{}\">", c.name);
        if let Some(t) = c.mime_type.as_deref().filter(|t| *t != FMU_MIME_TYPE) {
            return Err(pkg.error(format!(
                "{what}: type {t} is not supported (only FMUs, {FMU_MIME_TYPE})"
            )));
        }
        if c.implementation.as_deref() == Some("ModelExchange") {
            return Err(pkg.error(format!(
                "{what}: implementation=\"ModelExchange\" is not supported (Co-Simulation only)"
            )));
        }
        let source = package_path(&c.source).ok_or_else(|| {
            pkg.error(format!(
                "{what}: source \"{}\" is not a relative path inside the package",
                c.source
            ))
        })?;
        if !pkg.has(&source) {
            return Err(pkg.error(format!("{what}: its FMU {source} is not in the package")));
        }
        let bytes = pkg.read(&source, &what)?;
        let file_name = Path::new(&source)
            .file_name()
            .map(|n| n.to_os_string())
            .unwrap_or_else(|| "component.fmu".into());
        let sub = dir.path().join(out.len().to_string());
        std::fs::create_dir_all(&sub)
            .map_err(|e| Error::io(format!("cannot create {}", sub.display()), e))?;
        let file = sub.join(file_name);
        std::fs::write(&file, bytes)
            .map_err(|e| Error::io(format!("cannot write {}", file.display()), e))?;
        let fmu = Fmu::open(&file).map_err(|e| pkg.error(format!("{what} ({source}): {e}")))?;
        out.push((c.name.clone(), fmu));
    }
    if out.is_empty() {
        return Err(pkg.error("the system has no FMU component"));
    }
    Ok(out)
}

/// The SSD's `DefaultExperiment`, with the step of its `rijke.Experiment` annotation.
fn default_experiment(ssd: &SystemStructureDescription) -> Experiment {
    let Some(d) = &ssd.default_experiment else {
        return Experiment::default();
    };
    let note = d.annotations.as_ref().and_then(|a| a.find_experiment());
    Experiment {
        start_time: d.start_time.map(|x| x.0),
        stop_time: d.stop_time.map(|x| x.0),
        step_size: note.and_then(|n| n.step_size).map(|x| x.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_stay_inside_the_package() {
        assert_eq!(
            package_path("resources/A.fmu").as_deref(),
            Some("resources/A.fmu")
        );
        assert_eq!(
            package_path("./resources/A.fmu").as_deref(),
            Some("resources/A.fmu")
        );
        for bad in [
            "",
            "/abs/A.fmu",
            "../A.fmu",
            "file:///A.fmu",
            "resources/x.ssp#v.ssd",
        ] {
            assert_eq!(package_path(bad), None, "{bad}");
        }
    }

    #[test]
    fn experiments_fall_back_field_by_field() {
        let a = Experiment {
            start_time: Some(-10.0),
            stop_time: Some(35.0),
            step_size: None,
        };
        let b = Experiment {
            start_time: Some(0.0),
            stop_time: Some(15.0),
            step_size: Some(0.5),
        };
        assert_eq!(
            a.or(b),
            Experiment {
                start_time: Some(-10.0),
                stop_time: Some(35.0),
                step_size: Some(0.5)
            }
        );
    }
}
