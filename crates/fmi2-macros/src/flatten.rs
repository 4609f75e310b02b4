//! Arrays to FMI 2.0 scalar variables, and dependency names to value references.
//!
//! Element `n` (1-based, as in the FMI name `k_v[n]`) of an array gets the name `base[n]`, the
//! constant `BASE_n`, `{n}` in its doc comment replaced by `n`, and `i` in its accessor replaced
//! by `n - 1` (the Rust index). Members of an `arrays` block alternate, so their value references
//! and model-description order are element 1 of each member, then element 2, and so on.

use std::collections::HashMap;

use proc_macro2::{Group, Literal, Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::{Block, Ident, LitStr};

use crate::parse::{Access, Member, Model};

/// One FMI 2.0 scalar variable.
pub struct Var<'a> {
    pub member: &'a Member,
    pub konst: Ident,
    pub vr: u32,
    pub name: String,
    pub doc: String,
    pub access: Access,
    /// InitialUnknowns dependencies, resolved.
    pub after: Option<Vec<u32>>,
}

/// The variables in model-description order, and each set's value references.
pub fn flatten(model: &Model) -> syn::Result<(Vec<Var<'_>>, Vec<Vec<u32>>)> {
    let mut vars = Vec::new();
    // What a dependency name stands for: a scalar, an array or an element constant, or a set.
    let mut names: HashMap<String, Vec<u32>> = HashMap::new();
    for g in &model.groups {
        let width = g.members.len() as u32;
        for (k, m) in g.members.iter().enumerate() {
            let vr0 = g.first + k as u32;
            let Some(len) = g.len else {
                names.insert(m.konst.to_string(), vec![vr0]);
                continue;
            };
            let all = (0..len as u32).map(|j| vr0 + j * width).collect();
            names.insert(m.konst.to_string(), all);
            for j in 0..len as u32 {
                names.insert(format!("{}_{}", m.konst, j + 1), vec![vr0 + j * width]);
            }
        }
        let elements = g.len.unwrap_or(1);
        for j in 0..elements {
            for (k, m) in g.members.iter().enumerate() {
                let vr = g.first + j as u32 * width + k as u32;
                let doc = m.doc.iter().map(|l| format!("{l} ")).collect::<String>();
                vars.push(match g.len {
                    None => Var {
                        member: m,
                        konst: m.konst.clone(),
                        vr,
                        name: m.name.value(),
                        doc,
                        access: m.access.clone(),
                        after: None,
                    },
                    Some(_) => Var {
                        member: m,
                        konst: Ident::new(&format!("{}_{}", m.konst, j + 1), m.konst.span()),
                        vr,
                        name: format!("{}[{}]", m.name.value(), j + 1),
                        doc: doc.replace("{n}", &(j + 1).to_string()),
                        access: indexed(&m.access, j),
                        after: None,
                    },
                });
            }
        }
    }
    let mut sets = Vec::new();
    for s in &model.sets {
        let vrs = resolve(&names, &s.members)?;
        sets.push(vrs.clone());
        if names.insert(s.name.to_string(), vrs).is_some() {
            return Err(syn::Error::new(
                s.name.span(),
                "this name is already declared",
            ));
        }
    }
    for v in &mut vars {
        if let Some(deps) = &v.member.after {
            v.after = Some(resolve(&names, deps)?);
        }
    }
    Ok((vars, sets))
}

fn resolve(names: &HashMap<String, Vec<u32>>, list: &[Ident]) -> syn::Result<Vec<u32>> {
    let mut out = Vec::new();
    for n in list {
        let vrs = names.get(&n.to_string()).ok_or_else(|| {
            syn::Error::new(
                n.span(),
                "not a declared variable, array or set (sets must come before their use)",
            )
        })?;
        out.extend(vrs);
    }
    Ok(out)
}

/// The accessor of element `j` (0-based): every `i` becomes the literal `j`.
fn indexed(access: &Access, j: usize) -> Access {
    let block = |b: &Block| -> Block {
        syn::parse2(substitute(b.to_token_stream(), j))
            .expect("substituting a literal keeps a block")
    };
    match access {
        Access::None => Access::None,
        Access::Place(p) => Access::Place(substitute(p.clone(), j)),
        Access::Via { get, v, set } => Access::Via {
            get: block(get),
            v: v.clone(),
            set: block(set),
        },
    }
}

fn substitute(tokens: TokenStream, j: usize) -> TokenStream {
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Ident(id) if id == "i" => {
                let mut lit = Literal::usize_unsuffixed(j);
                lit.set_span(id.span());
                TokenTree::Literal(lit)
            }
            TokenTree::Group(g) => {
                let mut out = Group::new(g.delimiter(), substitute(g.stream(), j));
                out.set_span(g.span());
                TokenTree::Group(out)
            }
            other => other,
        })
        .collect()
}

/// A string literal for generated code.
pub fn lit(s: &str) -> LitStr {
    LitStr::new(s, Span::call_site())
}
