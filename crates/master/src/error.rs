//! The master's error type: every failure names what failed (file, FMU instance, FMI
//! function, simulation time, bad argument).

use std::fmt;
use std::path::PathBuf;

/// A status returned by an FMI function or passed to the logger, in either version (FMI
/// 2.0 and 3.0 share the codes 0..4; 5, Pending, is FMI 2.0 only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    /// The status of a raw C value (`None`: not a valid status).
    pub fn from_raw(s: std::ffi::c_int) -> Option<Status> {
        Some(match s {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            _ => return None,
        })
    }

    /// The standard's name with the version prefix of `function` (`fmi2Error`,
    /// `fmi3Error`).
    pub fn name_for(self, function: &str) -> String {
        let prefix = function.get(..4).unwrap_or("fmi");
        let s = match self {
            Status::Ok => "OK",
            Status::Warning => "Warning",
            Status::Discard => "Discard",
            Status::Error => "Error",
            Status::Fatal => "Fatal",
            Status::Pending => "Pending",
        };
        format!("{prefix}{s}")
    }
}

/// Result alias of the master.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// An error of the co-simulation master.
#[derive(Debug)]
pub enum Error {
    /// Reading or writing a file failed.
    Io {
        /// What was being done, e.g. `cannot open FMU /tmp/a.fmu`.
        context: String,
        source: std::io::Error,
    },
    /// The file is not a usable FMU archive (bad zip, missing modelDescription.xml or binary).
    Archive { path: PathBuf, message: String },
    /// modelDescription.xml is malformed or not an FMI 2.0 / 3.0 Co-Simulation description.
    Description { message: String },
    /// The shared library could not be loaded or lacks an FMI function.
    Library { path: PathBuf, message: String },
    /// An FMI function returned a status other than OK / Warning.
    Fmi {
        /// Instance name (model identifier or file stem).
        instance: String,
        /// FMI function, e.g. `fmi2DoStep`, `fmi3DoStep`.
        function: &'static str,
        /// Simulation time of the call.
        time: f64,
        /// Returned status (`None`: the function returned NULL or an unknown status value).
        status: Option<Status>,
        /// Messages the FMU logged during the call.
        messages: Vec<String>,
    },
    /// A bad argument or configuration (unknown variable, bad connection, bad step size...).
    Config(String),
    /// An SSP package that cannot be run: the message names the element or file.
    Ssp { path: PathBuf, message: String },
}

impl Error {
    pub(crate) fn io(context: impl Into<String>, source: std::io::Error) -> Error {
        Error::Io {
            context: context.into(),
            source,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { context, source } => write!(f, "{context}: {source}"),
            Error::Archive { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Description { message } => write!(f, "modelDescription.xml: {message}"),
            Error::Library { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Fmi {
                instance,
                function,
                time,
                status,
                messages,
            } => {
                write!(f, "{instance}: {function} failed at t = {time}: ")?;
                if messages.is_empty() {
                    match status {
                        Some(s) => write!(
                            f,
                            "returned {} (the FMU logged no message)",
                            s.name_for(function)
                        ),
                        None => write!(f, "failed (the FMU logged no message)"),
                    }
                } else {
                    write!(f, "{}", messages.join("; "))
                }
            }
            Error::Config(m) => f.write_str(m),
            Error::Ssp { path, message } => write!(f, "{}: {message}", path.display()),
        }
    }
}

/// The messages already include their cause (an I/O error's text), so no `source()`.
impl std::error::Error for Error {}
