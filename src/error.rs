//! The core's error type, in a leaf module so that every module that validates can use it
//! without depending on the configuration module.

use std::fmt;

/// A configuration value that cannot be used, naming the field (dotted path).
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    pub field: String,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for ConfigError {}
