//! FMI 2.0 co-simulation export layer, written once for every model.
//!
//! A model implements [`FmuModel`]; a binding crate (a `cdylib`) writes
//! `fmi2::export_fmu!(MyModel);` and gets every FMI 2.0 common and co-simulation
//! function, each a one-line delegation to a generic function in [`abi`].
//! The layer checks value references, the call sequence, step continuity and
//! pointers; logs through the importer's callback; snapshots and serialises FMU
//! state; and contains panics (`fmi2Fatal`). Binding crates must keep the default
//! `panic = "unwind"` for that containment to work.

pub mod abi;
pub mod binding;
pub mod declare;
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
pub use model::{FmuModel, ModelError};
pub use number::Compact;
pub use state_machine::Phase;
pub use types::Status;
pub use variables::{Causality, Initial, VarType, Variability, VariableInfo};

/// Export every FMI 2.0 common and co-simulation function for `$model`.
///
/// Use once, at the root of a `cdylib` crate. The functions and their signatures come from the
/// one list in [`for_each_fmi2_function!`]; each export is a one-line delegation to the generic
/// function of the same name in [`abi`].
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::for_each_fmi2_function!(__export_fmu_fns, ($model));
    };
}

/// Implementation detail of [`export_fmu!`]: the functions themselves.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmu_fns {
    (($model:ty); $($export:ident: $typedef:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            /// # Safety
            /// FMI 2.0 caller contract.
            #[no_mangle]
            pub unsafe extern "C" fn $export($($arg: $ty),*) -> $ret {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::abi::$generic::<$model>($($arg),*) }
            }
        )*
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_accessors {
    ($ty:ident, $t:ty, $get:ident, $check:ident, $set:ident,
     $dget:ident, $dcheck:ident, $dset:ident, $hook:ident) => {
        fn $get(&self, vr: u32) -> Result<$t, $crate::ModelError> {
            self.$dget(vr)
        }

        fn $check(&self, vr: u32, v: $t) -> Result<(), $crate::ModelError> {
            Self::$dcheck(vr, v)
        }

        fn $set(&mut self, vr: u32, v: $t) -> Result<(), $crate::ModelError> {
            Self::$dcheck(vr, v)?;
            self.$dset(vr, v)?;
            let input = $crate::variables::lookup::<Self>($crate::VarType::$ty, vr)
                .is_some_and(|info| info.causality == $crate::Causality::Input);
            if !input {
                self.$hook();
            }
            Ok(())
        }
    };
}

/// Inside `impl FmuModel for ...`: the identity and variable table items, taken from the
/// declarations ([`declare!`] gives `MODEL_IDENTIFIER`, `VARIABLES` and `variable_index`;
/// `GUID` comes from [`description_guid!`]), all in scope.
///
/// With `on_parameter_set = method`, also the get/check/set methods of the three types, from
/// the declared accessors: a set is checked first (a refused value changes nothing, the last
/// good value is kept), and once a variable that is not an input has been set, the model's
/// `method(&mut self)` runs (to keep the outputs' pre-initialisation preview current). An
/// input changes no output before the next step, so it runs nothing.
#[macro_export]
macro_rules! generated_interface {
    (on_parameter_set = $hook:ident) => {
        $crate::generated_interface!();
        $crate::__fmi2_accessors!(
            Real,
            f64,
            get_real,
            check_real,
            set_real,
            declared_get_real,
            declared_check_real,
            declared_set_real,
            $hook
        );
        $crate::__fmi2_accessors!(
            Integer,
            i32,
            get_integer,
            check_integer,
            set_integer,
            declared_get_integer,
            declared_check_integer,
            declared_set_integer,
            $hook
        );
        $crate::__fmi2_accessors!(
            Boolean,
            bool,
            get_boolean,
            check_boolean,
            set_boolean,
            declared_get_boolean,
            declared_check_boolean,
            declared_set_boolean,
            $hook
        );
    };
    () => {
        const GUID: &'static str = GUID;
        const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

        fn variables() -> &'static [$crate::VariableInfo] {
            VARIABLES
        }

        fn variable_index(ty: $crate::VarType, vr: u32) -> Option<usize> {
            variable_index(ty, vr)
        }
    };
}
