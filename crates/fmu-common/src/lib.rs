//! Shared by the FMU bindings: a core configuration error (raised by the core at
//! exitInitializationMode) reported under the FMU variable that sets the field, so the message
//! names what the user actually set. The map comes from the binding's declarations.

#![deny(rustdoc::broken_intra_doc_links)]

use fmi2::declare::{variable_for_field, Declared};
use fmi2::ModelError;

/// A core configuration error as the FMU reports it: the variable's name (from the model's
/// declarations), then the message.
pub fn config_error<M: Declared>(e: &mixing_adaptive::ConfigError) -> ModelError {
    ModelError::new(format!(
        "{}: {}",
        variable_for_field::<M>(&e.field),
        e.message
    ))
}
