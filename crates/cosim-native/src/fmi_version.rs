//! [`FmiVersion`]: the standard a component's FMU is loaded through, read from the
//! `fmiVersion` of its model description.

use fmi::schema::traits::FmiModelDescription;
use std::fmt;

/// The FMI standard an FMU declares, of those this master runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 co-simulation.
    V2,
    /// FMI 3.0 co-simulation.
    V3,
}

impl FmiVersion {
    /// The version of the `fmiVersion` a model description declares; others than 2.x and 3.x
    /// are refused.
    pub fn of(model_description: &str) -> Result<FmiVersion, String> {
        let min: fmi::schema::minimal::MinModelDescription =
            fmi::schema::deserialize(model_description)
                .map_err(|e| format!("cannot read the model description's fmiVersion: {e}"))?;
        let version = min.version().map_err(|e| {
            format!(
                "fmiVersion '{}' is not a version: {e}",
                min.version_string()
            )
        })?;
        match version.major {
            2 => Ok(FmiVersion::V2),
            3 => Ok(FmiVersion::V3),
            _ => Err(format!(
                "fmiVersion '{}': this master runs FMI 2.0 and FMI 3.0 FMUs",
                min.version_string()
            )),
        }
    }
}

impl fmt::Display for FmiVersion {
    /// As the standard writes it in `fmiVersion`: "2.0" or "3.0".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        })
    }
}
