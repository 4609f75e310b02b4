//! The one error the configuration's checks give: the dotted field and what is wrong with it,
//! and the helpers every section's check uses.

use mixing_adaptive::ConfigError;
use std::fmt;

/// A configuration problem, naming the field by its dotted path.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for FieldError {}

impl FieldError {
    pub fn new(field: &str, message: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// `Err` naming `field`: the one way the configuration's checks fail.
pub fn err<T>(field: &str, message: impl Into<String>) -> Result<T, FieldError> {
    Err(FieldError::new(field, message))
}

pub fn prefixed(prefix: &str, e: ConfigError) -> FieldError {
    FieldError {
        field: format!("{prefix}.{}", e.field),
        message: e.message,
    }
}

pub fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        err(field, format!("{v} must be a finite number > 0"))
    }
}

pub fn non_negative(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        err(field, format!("{v} must be a finite number ≥ 0"))
    }
}
