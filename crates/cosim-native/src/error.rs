//! [`Error`], what the master's runs, loads and extractions fail with at the crate boundary.

/// Why a run, a load or an extraction did not finish. Its `Display` is the message the CLI
/// prints after `cosim-native: error: ` (or, for an interrupt, after `cosim-native: `).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// SIGINT or SIGTERM stopped it (after [`crate::stop_on_signals`]); the temporary files are
    /// removed by then.
    #[error("{}", crate::INTERRUPTED_MESSAGE)]
    Interrupted,
    /// The input, an FMU or the system was refused or failed, as the message says.
    #[error("{0}")]
    Refused(String),
}

impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::Refused(message)
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Error {
        Error::Refused(message.to_string())
    }
}
