//! The Rust items of a declaration: constants, the variable tables, the declared accessors,
//! the `Declared` impl and, for an exported model, the `Interface` impl and the C exports.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::{Expr, Ident};

use crate::flatten::{lit, Var};
use crate::parse::{Access, Guid, Model};

const TYPES: [(&str, &str); 3] = [("Real", "f64"), ("Integer", "i32"), ("Boolean", "bool")];

pub fn emit(model: &Model, vars: &[Var], sets: &[Vec<u32>]) -> TokenStream {
    let m = &model.ty;
    let id = &model.id;
    let infos: Vec<TokenStream> = vars.iter().map(info).collect();
    let consts = vars.iter().map(|v| {
        let (k, vr, doc) = (&v.konst, v.vr, &v.doc);
        quote! {
            #[doc = #doc]
            #[allow(dead_code)]
            pub const #k: u32 = #vr;
        }
    });
    let arrays = array_consts(model);
    let fmi3 = match &model.fmi3_arrays {
        None => interface3(model, vars, false, quote!()),
        Some(pred) => {
            let arrays = interface3(model, vars, true, quote!(#[cfg(#pred)]));
            let scalars = interface3(model, vars, false, quote!(#[cfg(not(#pred))]));
            quote!(#arrays #scalars)
        }
    };
    let sets = model.sets.iter().zip(sets).map(|(s, vrs)| {
        let name = &s.name;
        let doc = s.doc.iter().map(|l| quote!(#[doc = #l]));
        quote! {
            #(#doc)*
            #[allow(dead_code)]
            pub const #name: &[u32] = &[#(#vrs),*];
        }
    });
    let index_arms = vars.iter().map(|v| {
        let (ty, vr) = (&v.member.ty, v.vr);
        quote! {
            (::fmi2::VarType::#ty, #vr) => Some(const {
                ::fmi2::declare::index_of(&__FMI2_TABLE, ::fmi2::VarType::#ty, #vr)
            }),
        }
    });
    let declarations = vars
        .iter()
        .zip(&infos)
        .map(|(v, info)| declaration(v, info));
    let accessors = TYPES
        .iter()
        .map(|&(ty, rust)| accessors(model, vars, ty, rust));
    let doc = model
        .doc
        .iter()
        .map(|l| format!("{l} "))
        .collect::<String>();
    let (start, stop, step) = (
        &model.experiment[0],
        &model.experiment[1],
        &model.experiment[2],
    );
    let config = &model.config;
    let guid = model.guid.as_ref().map(|g| match g {
        Guid::From(path) => quote! {
            /// Interface GUID, checked by fmi2Instantiate: the one the committed description
            /// carries.
            pub const GUID: &str = ::fmi2::description_guid!(include_bytes!(#path));
        },
        Guid::Literal(s) => quote! {
            /// Interface GUID, checked by fmi2Instantiate.
            pub const GUID: &str = #s;
        },
    });
    let exported = model
        .exported
        .as_ref()
        .map(|hook| interface(model, vars, hook.as_ref()));
    let n = vars.len();
    quote! {
        /// modelName and modelIdentifier.
        pub const MODEL_IDENTIFIER: &str = #id;
        #guid
        #(#consts)*
        #(#arrays)*
        #(#sets)*

        const __FMI2_TABLE: [::fmi2::VariableInfo; #n] = ::fmi2::declare::sorted([#(#infos),*]);

        /// All variables, sorted by (type, value reference).
        pub static VARIABLES: &[::fmi2::VariableInfo] = &__FMI2_TABLE;

        /// Index into `VARIABLES` of (type, value reference); the match compiles to jump tables.
        pub fn variable_index(ty: ::fmi2::VarType, vr: u32) -> Option<usize> {
            match (ty, vr) {
                #(#index_arms)*
                _ => None,
            }
        }

        #fmi3

        /// Every declaration, in the order of the model description.
        pub static DECLARATIONS: &[::fmi2::declare::Declaration] = &[#(#declarations),*];

        // A `via get { … }` block is written with braces, as the syntax asks.
        #[allow(dead_code, unused_variables, unused_braces)]
        impl #m {
            #(#accessors)*

            /// Every stored input and parameter passes the check of its fmi2Set* call (for a
            /// restored FMU state).
            pub(crate) fn declared_check_stored(&self) -> Result<(), ::fmi2::ModelError> {
                for d in DECLARATIONS.iter().filter(|d| d.is_known()) {
                    let vr = d.info.vr;
                    match d.info.ty {
                        ::fmi2::VarType::Real => {
                            Self::declared_check_real(vr, self.declared_get_real(vr)?)?
                        }
                        ::fmi2::VarType::Integer => {
                            Self::declared_check_integer(vr, self.declared_get_integer(vr)?)?
                        }
                        ::fmi2::VarType::Boolean => {
                            Self::declared_check_boolean(vr, self.declared_get_boolean(vr)?)?
                        }
                        ::fmi2::VarType::String => {}
                    }
                }
                Ok(())
            }
        }

        impl ::fmi2::declare::Declared for #m {
            const MODEL: ::fmi2::declare::ModelInfo = ::fmi2::declare::ModelInfo {
                identifier: #id,
                doc: #doc,
                default_experiment: [#start, #stop, #step],
                core_config: stringify!(#config),
            };
            fn declarations() -> &'static [::fmi2::declare::Declaration] {
                DECLARATIONS
            }
        }

        #exported
    }
}

fn info(v: &Var) -> TokenStream {
    let (name, vr, ty) = (&v.name, v.vr, &v.member.ty);
    let (c, var) = (
        causality(&v.member.causality),
        variability(&v.member.variability),
    );
    quote! {
        ::fmi2::VariableInfo {
            name: #name,
            vr: #vr,
            ty: ::fmi2::VarType::#ty,
            causality: #c,
            variability: #var,
        }
    }
}

fn causality(c: &Ident) -> TokenStream {
    let variant = match c.to_string().as_str() {
        "parameter" => "Parameter",
        "calculatedParameter" => "CalculatedParameter",
        "input" => "Input",
        "output" => "Output",
        "local" => "Local",
        "independent" => "Independent",
        _ => return syn::Error::new(c.span(), "unknown causality").to_compile_error(),
    };
    let variant = Ident::new(variant, c.span());
    quote!(::fmi2::Causality::#variant)
}

fn variability(v: &Ident) -> TokenStream {
    let s = v.to_string();
    if !["constant", "fixed", "tunable", "discrete", "continuous"].contains(&s.as_str()) {
        return syn::Error::new(v.span(), "unknown variability").to_compile_error();
    }
    let variant = Ident::new(&capitalised(&s), v.span());
    quote!(::fmi2::Variability::#variant)
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

fn is_known(v: &Var) -> bool {
    matches!(
        v.member.causality.to_string().as_str(),
        "input" | "parameter"
    )
}

fn bounds(v: &Var) -> TokenStream {
    match (&v.member.range, v.member.ty.to_string().as_str()) {
        (None, _) => quote!(::fmi2::declare::Bounds::None),
        (Some(r), "Real") => quote! {
            ::fmi2::declare::Bounds::Real { min: #r.min, max: #r.max }
        },
        (Some(Expr::Range(r)), "Integer") if r.start.is_some() && r.end.is_some() => {
            let (lo, hi) = (&r.start, &r.end);
            quote!(::fmi2::declare::Bounds::Integer { min: #lo, max: #hi })
        }
        (Some(r), _) => syn::Error::new_spanned(
            r,
            "a range is a constant with min/max (Real) or lo..=hi (Integer)",
        )
        .to_compile_error(),
    }
}

fn option<T: quote::ToTokens>(x: Option<T>) -> TokenStream {
    match x {
        Some(x) => quote!(Some(#x)),
        None => quote!(None),
    }
}

fn declaration(v: &Var, info: &TokenStream) -> TokenStream {
    let m = v.member;
    let initial = match &m.initial {
        None => {
            let c = causality(&m.causality);
            quote!(::fmi2::declare::default_initial(#c))
        }
        Some(i) => {
            let variant = Ident::new(&capitalised(&i.to_string()), i.span());
            quote!(Some(::fmi2::Initial::#variant))
        }
    };
    let doc = &v.doc;
    let unit = option(m.unit.as_ref());
    let bounds = bounds(v);
    let accessor = option(match &v.access {
        Access::Place(p) => Some(quote!(stringify!(#p))),
        _ => None,
    });
    let field = option(m.field.as_ref());
    let deps = option(v.after.as_ref().map(|d| quote!(&[#(#d),*])));
    quote! {
        ::fmi2::declare::Declaration {
            info: #info,
            initial: #initial,
            doc: #doc,
            unit: #unit,
            bounds: #bounds,
            accessor: #accessor,
            field: #field,
            initial_dependencies: #deps,
        }
    }
}

/// `declared_get_*`, `declared_set_*` and `declared_check_*` of one type: a match on the value
/// reference over the variables of that type (inputs and parameters only for set and check).
fn accessors(model: &Model, vars: &[Var], ty: &str, rust: &str) -> TokenStream {
    let this = &model.this;
    let t: syn::Type = syn::parse_str(rust).expect("a primitive type");
    let lower = ty.to_ascii_lowercase();
    let (get, set, check) = (
        format_ident!("declared_get_{lower}"),
        format_ident!("declared_set_{lower}"),
        format_ident!("declared_check_{lower}"),
    );
    let of_type: Vec<&Var> = vars.iter().filter(|v| v.member.ty == ty).collect();
    let gets = of_type.iter().filter_map(|v| {
        let vr = v.vr;
        match &v.access {
            Access::None => None,
            Access::Place(p) => Some(quote!(#vr => Ok(#p),)),
            Access::Via { get, .. } => Some(quote!(#vr => Ok(#get),)),
        }
    });
    let known: Vec<&&Var> = of_type.iter().filter(|v| is_known(v)).collect();
    let sets = known.iter().filter_map(|v| {
        let vr = v.vr;
        match &v.access {
            Access::None => None,
            Access::Place(p) => Some(quote!(#vr => { #p = value; Ok(()) })),
            Access::Via { v, set, .. } => Some(quote!(#vr => { let #v = value; #set; Ok(()) })),
        }
    });
    let checks = known.iter().map(|v| {
        let (vr, name) = (v.vr, lit(&v.name));
        let b = bounds(v);
        match ty {
            "Real" => quote!(#vr => ::fmi2::declare::check_real(#name, value, #b),),
            "Integer" => quote!(#vr => ::fmi2::declare::check_integer(#name, value, #b),),
            _ => quote!(#vr => Ok(()),),
        }
    });
    let doc_get = format!("The {ty} variable `vr` (declared accessor).");
    let doc_set =
        format!("Stores `value` in the {ty} input or parameter `vr` (no check: see `{check}`).");
    let doc_check = format!("The declared range check of the {ty} input or parameter `vr`.");
    quote! {
        #[doc = #doc_get]
        pub(crate) fn #get(&self, vr: u32) -> Result<#t, ::fmi2::ModelError> {
            let #this = self;
            match vr {
                #(#gets)*
                _ => Err(::fmi2::ModelError::unknown_vr(vr)),
            }
        }
        #[doc = #doc_set]
        pub(crate) fn #set(&mut self, vr: u32, value: #t) -> Result<(), ::fmi2::ModelError> {
            let #this = self;
            match vr {
                #(#sets)*
                _ => Err(::fmi2::ModelError::unknown_vr(vr)),
            }
        }
        #[doc = #doc_check]
        pub(crate) fn #check(vr: u32, value: #t) -> Result<(), ::fmi2::ModelError> {
            match vr {
                #(#checks)*
                _ => Err(::fmi2::ModelError::unknown_vr(vr)),
            }
        }
    }
}

/// The `Interface` impl from the declared accessors (a set is checked first, so a refused
/// value changes nothing), and the C exports. Once a variable that is not an input has been
/// set, `hook` runs (to keep the outputs' pre-initialisation preview current); an input changes
/// no output before the next step, so it runs nothing.
fn interface(model: &Model, vars: &[Var], hook: Option<&Ident>) -> TokenStream {
    let m = &model.ty;
    let methods = TYPES.iter().map(|&(ty, rust)| {
        let t: syn::Type = syn::parse_str(rust).expect("a primitive type");
        let lower = ty.to_ascii_lowercase();
        let (get, set, check) = (
            format_ident!("get_{lower}"),
            format_ident!("set_{lower}"),
            format_ident!("check_{lower}"),
        );
        let (dget, dset, dcheck) = (
            format_ident!("declared_get_{lower}"),
            format_ident!("declared_set_{lower}"),
            format_ident!("declared_check_{lower}"),
        );
        let inputs: Vec<u32> = vars
            .iter()
            .filter(|v| v.member.ty == ty && v.member.causality == "input")
            .map(|v| v.vr)
            .collect();
        let after = hook.map(|h| {
            if inputs.is_empty() {
                quote!(self.#h();)
            } else {
                quote!(if !matches!(vr, #(#inputs)|*) { self.#h(); })
            }
        });
        quote! {
            fn #get(&self, vr: u32) -> Result<#t, ::fmi2::ModelError> {
                self.#dget(vr)
            }
            fn #check(&self, vr: u32, v: #t) -> Result<(), ::fmi2::ModelError> {
                Self::#dcheck(vr, v)
            }
            fn #set(&mut self, vr: u32, v: #t) -> Result<(), ::fmi2::ModelError> {
                Self::#dcheck(vr, v)?;
                self.#dset(vr, v)?;
                #after
                Ok(())
            }
        }
    });
    quote! {
        impl ::fmi2::Interface for #m {
            const GUID: &'static str = GUID;
            const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

            fn variables() -> &'static [::fmi2::VariableInfo] {
                VARIABLES
            }

            fn variable_index(ty: ::fmi2::VarType, vr: u32) -> Option<usize> {
                variable_index(ty, vr)
            }

            fn variables3() -> Result<&'static [::fmi2::Variable3], &'static str> {
                VARIABLES3
            }

            fn variable3_index(vr: u32) -> Option<usize> {
                variable3_index(vr)
            }

            const FMI3_IS_FMI2: bool = self::FMI3_IS_FMI2;

            #(#methods)*
        }

        ::fmi2::export_fmu!(#m);
    }
}

/// One `Variable3` per scalar and, with `arrays`, per array (without, per array element: the
/// FMI 2.0 scalar `base[n]`), sorted by value reference. FMI 3.0 wants value references unique
/// across types, and 0 is `time`'s: declarations that break either (FMI 2.0 allows both) give
/// no 3.0 interface, and the message says why.
fn variables3(
    model: &Model,
    vars: &[Var],
    arrays: bool,
) -> Result<(Vec<TokenStream>, Vec<u32>), String> {
    let mut out: Vec<(u32, TokenStream)> = Vec::new();
    let mut seen = std::collections::HashMap::new();
    // Each 2.0 value reference to the 3.0 variable it is (an element of).
    let mut variable_of = std::collections::HashMap::new();
    for g in &model.groups {
        let width = g.members.len() as u32;
        for k in 0..width {
            for j in 0..g.len.unwrap_or(1) as u32 {
                let vr = g.first + k + j * width;
                variable_of.insert(vr, if arrays { g.first + k } else { vr });
            }
        }
    }
    for g in &model.groups {
        let width = g.members.len() as u32;
        for (k, m) in g.members.iter().enumerate() {
            let vr0 = g.first + k as u32;
            let len = g.len.unwrap_or(1) as u32;
            let elements: Vec<u32> = (0..len).map(|j| vr0 + j * width).collect();
            for &vr in &elements {
                if vr == 0 {
                    return Err(format!(
                        "{} has value reference 0, which is FMI 3.0's `time`",
                        m.name.value()
                    ));
                }
                if let Some(other) = seen.insert(vr, m.name.value()) {
                    return Err(format!(
                        "{} and {other} share value reference {vr}; FMI 3.0 wants them unique across types",
                        m.name.value()
                    ));
                }
            }
            let doc = m.doc.iter().map(|l| l.trim()).collect::<Vec<_>>().join(" ");
            let causality = m.causality.to_string();
            let exact = m.initial.as_ref().is_some_and(|i| i == "exact");
            let initial_unknown =
                (causality == "output" && !exact) || causality == "calculatedParameter";
            let initial_dependencies = |vr: u32| {
                let after = vars
                    .iter()
                    .find(|v| v.vr == vr)
                    .and_then(|v| v.after.as_ref());
                match after {
                    None => quote!(None),
                    Some(deps) => {
                        let mut deps: Vec<u32> = deps.iter().map(|d| variable_of[d]).collect();
                        deps.sort_unstable();
                        deps.dedup();
                        quote!(Some(&[#(#deps),*]))
                    }
                }
            };
            let ty = &m.ty;
            let variable = |name: String, vr: u32, elements: &[u32], dimension, doc: String| {
                let deps = initial_dependencies(vr);
                quote! {
                    ::fmi2::Variable3 {
                        name: #name,
                        vr: #vr,
                        ty: ::fmi2::VarType::#ty,
                        elements: &[#(#elements),*],
                        dimension: #dimension,
                        doc: #doc,
                        initial_unknown: #initial_unknown,
                        initial_dependencies: #deps,
                    }
                }
            };
            match g.len {
                None => out.push((
                    vr0,
                    variable(m.name.value(), vr0, &elements, quote!(None), doc),
                )),
                Some(n) if arrays => {
                    let n = n as u32;
                    let doc = doc.replace("{n}", &format!("1..{n}"));
                    out.push((
                        vr0,
                        variable(m.name.value(), vr0, &elements, quote!(Some(#n)), doc),
                    ));
                }
                Some(_) => {
                    for (j, &vr) in elements.iter().enumerate() {
                        let name = format!("{}[{}]", m.name.value(), j + 1);
                        let doc = doc.replace("{n}", &(j + 1).to_string());
                        out.push((vr, variable(name, vr, &[vr], quote!(None), doc)));
                    }
                }
            }
        }
    }
    out.sort_by_key(|(vr, _)| *vr);
    let vrs = out.iter().map(|(vr, _)| *vr).collect();
    Ok((out.into_iter().map(|(_, t)| t).collect(), vrs))
}

/// `VARIABLES3` and `variable3_index` of one presentation of the arrays, under `cfg`.
fn interface3(model: &Model, vars: &[Var], arrays: bool, cfg: TokenStream) -> TokenStream {
    let no_arrays = model.groups.iter().all(|g| g.len.is_none());
    let (variables3, index3_arms, is_fmi2) = match variables3(model, vars, arrays) {
        Ok((v, vrs)) => {
            let arms = vrs
                .iter()
                .enumerate()
                .map(|(i, vr)| quote!(#vr => Some(#i),));
            (
                quote!(Ok(&[#(#v),*])),
                quote!(#(#arms)*),
                !arrays || no_arrays,
            )
        }
        Err(why) => (quote!(Err(#why)), quote!(), false),
    };
    quote! {
        /// The FMI 3.0 variables (scalars and arrays), sorted by value reference; or why the
        /// declarations give no FMI 3.0 interface.
        #cfg
        pub static VARIABLES3: Result<&[::fmi2::Variable3], &str> = #variables3;

        /// Index into `VARIABLES3` of a value reference; the match compiles to a jump table.
        #cfg
        #[allow(dead_code)]
        pub fn variable3_index(vr: u32) -> Option<usize> {
            match vr {
                #index3_arms
                _ => None,
            }
        }

        /// Whether the FMI 3.0 interface presents the declared arrays as arrays (otherwise as
        /// the FMI 2.0 scalars `base[n]`).
        #cfg
        #[allow(dead_code)]
        pub const FMI3_ARRAYS: bool = #arrays;

        /// Every FMI 3.0 variable but `time` is the FMI 2.0 variable of its value reference
        /// (`fmi2::Interface::FMI3_IS_FMI2`).
        #cfg
        #[allow(dead_code)]
        pub const FMI3_IS_FMI2: bool = #is_fmi2;
    }
}

/// The constant of every array: its elements' value references in order.
fn array_consts(model: &Model) -> Vec<TokenStream> {
    let mut out = Vec::new();
    for g in &model.groups {
        let Some(len) = g.len else { continue };
        let width = g.members.len() as u32;
        for (k, m) in g.members.iter().enumerate() {
            let konst = &m.konst;
            let vrs = (0..len as u32).map(|j| g.first + k as u32 + j * width);
            let doc = format!("The value references of `{}[1..={len}]`.", m.name.value());
            out.push(quote! {
                #[doc = #doc]
                #[allow(dead_code)]
                pub const #konst: [u32; #len] = [#(#vrs),*];
            });
        }
    }
    out
}
