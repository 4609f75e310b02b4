//! The one error the configuration's checks give: the dotted field and what is wrong with it,
//! and the helpers every section's check uses.

use mixing_adaptive::ConfigError;

/// A configuration problem, naming the field by its dotted path: the core's field error.
pub use mixing_adaptive::ConfigError as FieldError;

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
