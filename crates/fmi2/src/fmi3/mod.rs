//! FMI 3.0 co-simulation over the same instance, model traits and rules as FMI 2.0.
//!
//! What it offers: co-simulation with `fmi3DoStep` (never returning early), Float64, Int32 and
//! Boolean variables with arrays, the FMI 3.0 independent variable `time`, FMU state get, set
//! and serialisation (a state serialised through FMI 2.0 is refused here, and the other way
//! round), and `fmi3GetVariableDependencies` from the declarations. What it leaves out, each
//! answered with fmi3Error and a message: event mode, configuration mode (no structural
//! parameters), clocks, intermediate update, directional and adjoint derivatives, model
//! exchange and scheduled execution. A co-simulation FMU without events needs none of them.
//!
//! [`types`] holds the C types and the one list of signatures; [`calls`] the state masks and
//! [`calls::FMI3`], the table that makes an [`crate::Instance`] speak FMI 3.0; [`abi`] the
//! exported calls; `values` the walk from 3.0 value references to the 2.0 elements.

pub mod abi;
pub mod calls;
pub mod types;
mod values;

pub use values::{type_name, variable, TIME};
