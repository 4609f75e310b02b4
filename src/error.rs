//! The core's error type, in a leaf module so that every module that validates can use it
//! without depending on the configuration module.

use std::fmt;

/// A configuration value that cannot be used, naming the field (dotted path). The one field error
/// of the workspace: the adapter's configuration checks give it too.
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

impl ConfigError {
    pub fn new(field: &str, message: impl Into<String>) -> Self {
        ConfigError {
            field: field.into(),
            message: message.into(),
        }
    }
}
