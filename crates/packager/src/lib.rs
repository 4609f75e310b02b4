//! Packaging: `.fmu` archives (checklist items 1-2) and the SSP of the paper's experiment, both
//! deterministic (sorted entries, fixed timestamps and permissions), so the same inputs give the
//! same bytes.

pub mod archive;
pub mod ssp;

use std::path::{Path, PathBuf};

/// One FMU to package.
pub struct FmuSpec {
    /// `modelDescription/<id>.xml`, the interface source of truth.
    pub model_description: PathBuf,
    /// The cdylib cargo built (`lib<crate>.so`).
    pub library: PathBuf,
}

/// The model identifier declared in a model description.
pub fn model_identifier(xml_path: &Path) -> Result<String, String> {
    let text =
        std::fs::read_to_string(xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let md = fmi2_description::parse(&text).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    md.co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.clone())
        .ok_or_else(|| format!("{}: no CoSimulation element", xml_path.display()))
}

/// Writes `<out>/<modelIdentifier>.fmu` and returns its path.
pub fn package_fmu(spec: &FmuSpec, out: &Path) -> Result<PathBuf, String> {
    let id = model_identifier(&spec.model_description)?;
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
    let xml = read(&spec.model_description)?;
    let library = read(&spec.library)?;
    let index = documentation_index(&id);
    let entries = vec![
        ("modelDescription.xml".to_string(), xml),
        (format!("binaries/linux64/{id}.so"), library),
        ("documentation/index.html".to_string(), index.into_bytes()),
        (
            "documentation/LICENSE.txt".to_string(),
            LICENSE_TEXT.as_bytes().to_vec(),
        ),
    ];
    let path = out.join(format!("{id}.fmu"));
    archive::write_zip(&path, entries)?;
    Ok(path)
}

const LICENSE_TEXT: &str = "This FMU is part of the mixing-adaptive project and is licensed under \
MIT OR Apache-2.0, at your option. It statically links the Rust standard library (MIT OR \
Apache-2.0) and crates under MIT/Apache-2.0 licenses: nalgebra (Apache-2.0), serde, postcard, \
crc32fast, percent-encoding, rand, rand_chacha, rand_distr.\n";

fn documentation_index(id: &str) -> String {
    let about = match id {
        "MixingAdaptiveController" => {
            "Mixing adaptive controller for the Quanser Qball-X4 (Büyükkabasakal et al., ECC 2015): \
             seven LQR candidate pitch/roll controllers blended by bump functions of a \
             least-squares estimate of 1/J, fixed LQR altitude and yaw loops, an outer position \
             loop, PWM outputs u1..u4 (eq. 5). Sample-and-hold on a fixed grid of period \
             sample_period (0.5 ms); a communication step runs every sample that falls inside it \
             on the inputs held at its start. Set trajectory = 1 to fly the paper's square."
        }
        _ => {
            "Nonlinear Qball-X4 quadrotor (eq. 2; eq. 1's coupling and drag terms as options) with \
             first-order actuators (eq. 3), integrated by RK4 sub-steps of at most max_substep. \
             Inputs u1..u4 (PWM) are held over each communication step. Optional seeded \
             measurement noise."
        }
    };
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head>\n\
         <body><h1>{id}</h1><p>{about}</p><p>FMI 2.0 co-simulation, linux64. See LICENSE.txt.</p>\
         </body></html>\n"
    )
}
