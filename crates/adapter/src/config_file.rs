//! Reading a configuration file from disk; parsing and checking it is mac-adapter-core's
//! [`mac_adapter_core::config`].

use mac_adapter_core::config::{parse_toml, AdapterConfig, FieldError, ValidConfig};
use serde::de::DeserializeOwned;
use std::path::Path;

fn read_text(path: &Path) -> Result<String, FieldError> {
    std::fs::read_to_string(path).map_err(|e| FieldError {
        field: "(file)".into(),
        message: format!("{}: {e}", path.display()),
    })
}

/// Reads and parses a TOML file of any configuration type.
pub fn read_file<T: DeserializeOwned>(path: &Path) -> Result<T, FieldError> {
    parse_toml(&read_text(path)?)
}

/// Reads an adapter file and validates it ([`AdapterConfig::from_toml`]).
pub fn from_file(path: &Path) -> Result<ValidConfig, FieldError> {
    AdapterConfig::from_toml(&read_text(path)?)
}
