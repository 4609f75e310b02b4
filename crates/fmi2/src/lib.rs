//! FMI 2.0 and FMI 3.0 co-simulation export layer, written once for every model.
//!
//! A binding crate (a `cdylib`) declares its variables with [`declare!`], which implements
//! [`Interface`] and exports every FMI 2.0 common and co-simulation function and every FMI 3.0
//! function (each a one-line delegation to a generic function in [`abi`] or [`fmi3::abi`]), and
//! implements [`FmuModel`], the behaviour. One binary serves both standards: an importer finds
//! the `fmi2*` or the `fmi3*` symbols it looks for, and each instance keeps to the standard it
//! was made through.
//! The layer checks value references, the call sequence, step continuity and
//! pointers; logs through the importer's callback; snapshots and serialises FMU
//! state; and contains panics (`fmi2Fatal`). Binding crates must keep the default
//! `panic = "unwind"` for that containment to work.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod abi;
pub mod declare;
pub mod fmi3;
#[doc(hidden)]
pub use fmi3::abi as abi3;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod number;
pub mod owned_states;
pub mod panic_guard;
pub mod state_machine;
pub mod types;
pub mod uri;
pub mod variables;

pub use instance::Instance;
pub use logger::REQUIRED_LOG_CATEGORIES;
pub use model::{FmuModel, Interface, ModelError};
pub use number::Compact;
pub use state_machine::Phase;
pub use types::Status;
pub use variables::{Causality, Initial, VarType, Variability, Variable3, VariableInfo};

#[doc = include_str!("declare.md")]
pub use fmi2_macros::declare;

/// Export every FMI 2.0 common and co-simulation function, and every FMI 3.0 function, for
/// `$model`.
///
/// Use once, at the root of a `cdylib` crate. The functions and their signatures come from the
/// lists in [`for_each_fmi2_function!`] and [`for_each_fmi3_function!`]; each export is a
/// one-line delegation to the generic function of the same name in [`abi`] or [`fmi3::abi`].
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::for_each_fmi2_function!(__export_fmu_fns, ($model, abi));
        $crate::for_each_fmi3_function!(__export_fmu_fns, ($model, abi3));
    };
}

/// Implementation detail of [`export_fmu!`]: the functions themselves.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmu_fns {
    (($model:ty, $module:ident); $($export:ident: $typedef:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            /// # Safety
            /// The FMI caller contract of the function's standard.
            #[no_mangle]
            pub unsafe extern "C" fn $export($($arg: $ty),*) -> $ret {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::$module::$generic::<$model>($($arg),*) }
            }
        )*
    };
}
