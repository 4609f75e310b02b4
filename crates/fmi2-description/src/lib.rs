//! FMI 2.0 `modelDescription.xml` handling for tools and tests: write it (and the FMI 3.0 one)
//! from a model's declarations (`fmi2::declare!`), parse the subset we use, validate it against the
//! standard's rules, and derive the interface GUID.

#![deny(rustdoc::broken_intra_doc_links)]

mod guid;
pub mod model;
pub mod rules;
mod units;
mod validate;
mod write;
mod write3;

pub use guid::{canonical_interface, interface_guid, set_guid_in_xml};
pub use model::*;
pub use validate::validate;
pub use write::{check_committed, model_description, WRITE_COMMAND, WRITE_ENV};
pub use write3::{check_committed3, model_description3};

/// The log categories every FMU built on crate `fmi2` declares and uses (defined there).
pub use fmi2::REQUIRED_LOG_CATEGORIES;

/// Parse failure, with quick-xml's explanation.
#[derive(Debug)]
pub struct Error(pub String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "invalid modelDescription.xml: {}", self.0)
    }
}

impl std::error::Error for Error {}

/// Parse a model description (no validation: see [`validate`]).
pub fn parse(xml: &str) -> Result<ModelDescription, Error> {
    quick_xml::de::from_str(xml).map_err(|e| Error(e.to_string()))
}
