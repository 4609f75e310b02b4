//! `fmi2::declare!`: a model's variables declared once (re-exported by crate `fmi2`, which
//! documents the syntax). A procedural macro rather than `macro_rules!` because arrays need
//! names, value references and constants computed per element, and a named dependency set
//! must be resolved against declarations that may come after its use.
//!
//! `parse` reads the syntax, `flatten` expands arrays to the FMI 2.0 scalar variables and
//! resolves dependency names to value references, `emit` writes the Rust items.

#![deny(rustdoc::broken_intra_doc_links)]

mod emit;
mod flatten;
mod parse;

use proc_macro::TokenStream;

/// See `fmi2::declare!`.
#[proc_macro]
pub fn declare(input: TokenStream) -> TokenStream {
    let model = syn::parse_macro_input!(input as parse::Model);
    match flatten::flatten(&model) {
        Ok((vars, sets)) => emit::emit(&model, &vars, &sets).into(),
        Err(e) => e.to_compile_error().into(),
    }
}
