//! The declaration syntax (documented on `fmi2::declare!`), as written.

use proc_macro2::TokenStream;
use syn::parse::{Parse, ParseStream};
use syn::{braced, bracketed, parenthesized, Attribute, Block, Expr, Ident, LitInt, LitStr, Token};

/// The whole invocation.
pub struct Model {
    pub doc: Vec<String>,
    pub ty: Ident,
    pub id: LitStr,
    pub this: Ident,
    pub config: Expr,
    pub experiment: [Expr; 3],
    pub guid: Option<Guid>,
    /// `exported`: the model is wired (interface trait and C exports); the hook, if given.
    pub exported: Option<Option<Ident>>,
    /// `fmi3_arrays(<cfg predicate>)`: where the predicate holds, the FMI 3.0 interface presents
    /// each declared array as one array variable; elsewhere (and without the clause) as the
    /// FMI 2.0 scalars `base[n]`.
    pub fmi3_arrays: Option<TokenStream>,
    pub sets: Vec<Set>,
    pub groups: Vec<Group>,
}

pub enum Guid {
    /// The committed description the GUID is read from (path relative to the invoking file).
    From(LitStr),
    Literal(LitStr),
}

/// `set NAME = [A, B, ...];`: dependencies written once, referenced by name.
pub struct Set {
    pub doc: Vec<String>,
    pub name: Ident,
    pub members: Vec<Ident>,
}

/// Arrays of one length whose elements alternate (element 1 of each, then element 2, ...),
/// value references counting up from `first`. A scalar is a group of one member and no length.
pub struct Group {
    pub len: Option<usize>,
    pub first: u32,
    pub members: Vec<Member>,
}

pub struct Member {
    pub doc: Vec<String>,
    pub konst: Ident,
    pub name: LitStr,
    pub ty: Ident,
    pub causality: Ident,
    pub variability: Ident,
    pub initial: Option<Ident>,
    pub unit: Option<LitStr>,
    pub range: Option<Expr>,
    pub field: Option<LitStr>,
    pub after: Option<Vec<Ident>>,
    pub access: Access,
}

#[derive(Clone)]
pub enum Access {
    None,
    Place(TokenStream),
    Via { get: Block, v: Ident, set: Block },
}

fn docs(attrs: &[Attribute]) -> syn::Result<Vec<String>> {
    let mut out = Vec::new();
    for a in attrs {
        if !a.path().is_ident("doc") {
            return Err(syn::Error::new_spanned(
                a,
                "only doc comments are allowed here",
            ));
        }
        if let syn::Meta::NameValue(nv) = &a.meta {
            if let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
            {
                out.push(s.value());
            }
        }
    }
    Ok(out)
}

fn keyword(input: ParseStream, word: &str) -> syn::Result<Ident> {
    let id: Ident = input.call(syn::ext::IdentExt::parse_any)?;
    if id != word {
        return Err(syn::Error::new(id.span(), format!("expected `{word}`")));
    }
    Ok(id)
}

fn peek_word(input: ParseStream, word: &str) -> bool {
    input
        .fork()
        .call(syn::ext::IdentExt::parse_any)
        .is_ok_and(|i: Ident| i == word)
}

impl Parse for Model {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let doc = docs(&input.call(Attribute::parse_outer)?)?;
        keyword(input, "model")?;
        let ty: Ident = input.parse()?;
        let id = {
            let c;
            parenthesized!(c in input);
            c.parse::<LitStr>()?
        };
        input.parse::<Token![as]>()?;
        let this: Ident = input.parse()?;
        input.parse::<Token![,]>()?;
        keyword(input, "config")?;
        let config = {
            // A field path (`s.config`): parsed up to the next comma.
            let mut tokens = TokenStream::new();
            while !input.peek(Token![,]) {
                let tt: proc_macro2::TokenTree = input.parse()?;
                tokens.extend([tt]);
            }
            syn::parse2::<Expr>(tokens)?
        };
        input.parse::<Token![,]>()?;
        keyword(input, "experiment")?;
        let experiment = {
            let c;
            parenthesized!(c in input);
            let list = c.parse_terminated(Expr::parse, Token![,])?;
            let v: Vec<Expr> = list.into_iter().collect();
            <[Expr; 3]>::try_from(v).map_err(|_| {
                syn::Error::new(
                    c.span(),
                    "experiment(start, stop, step) takes three numbers",
                )
            })?
        };
        let mut guid = None;
        let mut exported = None;
        let mut fmi3_arrays = None;
        while input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
            let clause: Ident = input.parse()?;
            match clause.to_string().as_str() {
                "guid_from" | "guid" => {
                    let c;
                    parenthesized!(c in input);
                    let s: LitStr = c.parse()?;
                    guid = Some(if clause == "guid" {
                        Guid::Literal(s)
                    } else {
                        Guid::From(s)
                    });
                }
                "exported" => {
                    let mut hook = None;
                    if input.peek(syn::token::Paren) {
                        let c;
                        parenthesized!(c in input);
                        keyword(&c, "on_parameter_set")?;
                        c.parse::<Token![=]>()?;
                        hook = Some(c.parse()?);
                    }
                    exported = Some(hook);
                }
                "fmi3_arrays" => {
                    let c;
                    parenthesized!(c in input);
                    fmi3_arrays = Some(c.parse::<TokenStream>()?);
                }
                _ => {
                    return Err(syn::Error::new(
                        clause.span(),
                        "expected guid_from(\"…xml\"), guid(\"{…}\"), exported or \
                         fmi3_arrays(<cfg predicate>)",
                    ))
                }
            }
        }
        input.parse::<Token![;]>()?;
        if exported.is_some() && guid.is_none() {
            return Err(syn::Error::new(ty.span(), "an exported model needs a guid"));
        }
        let mut sets = Vec::new();
        let mut groups = Vec::new();
        while !input.is_empty() {
            let attrs = input.call(Attribute::parse_outer)?;
            if peek_word(input, "set") && input.peek2(Ident) {
                keyword(input, "set")?;
                let name: Ident = input.parse()?;
                input.parse::<Token![=]>()?;
                let c;
                bracketed!(c in input);
                let members = c.parse_terminated(Ident::parse, Token![,])?;
                input.parse::<Token![;]>()?;
                sets.push(Set {
                    doc: docs(&attrs)?,
                    name,
                    members: members.into_iter().collect(),
                });
            } else if peek_word(input, "arrays") && input.peek2(syn::token::Bracket) {
                keyword(input, "arrays")?;
                let len = {
                    let c;
                    bracketed!(c in input);
                    c.parse::<LitInt>()?.base10_parse()?
                };
                input.parse::<Token![=]>()?;
                let first = input.parse::<LitInt>()?.base10_parse()?;
                let c;
                braced!(c in input);
                let mut members = Vec::new();
                while !c.is_empty() {
                    let attrs = c.call(Attribute::parse_outer)?;
                    let konst: Ident = c.parse()?;
                    members.push(member(&c, docs(&attrs)?, konst)?);
                }
                if !attrs.is_empty() {
                    return Err(syn::Error::new_spanned(
                        &attrs[0],
                        "document the arrays' members, not the block",
                    ));
                }
                groups.push(Group {
                    len: Some(len),
                    first,
                    members,
                });
            } else {
                let konst: Ident = input.parse()?;
                let len = if input.peek(syn::token::Bracket) {
                    let c;
                    bracketed!(c in input);
                    Some(c.parse::<LitInt>()?.base10_parse()?)
                } else {
                    None
                };
                input.parse::<Token![=]>()?;
                let first = input.parse::<LitInt>()?.base10_parse()?;
                let m = member(input, docs(&attrs)?, konst)?;
                groups.push(Group {
                    len,
                    first,
                    members: vec![m],
                });
            }
        }
        Ok(Model {
            doc,
            ty,
            id,
            this,
            config,
            experiment,
            guid,
            exported,
            fmi3_arrays,
            sets,
            groups,
        })
    }
}

/// `"name": Type causality variability [options] [accessor];` after the constant (and value
/// reference).
fn member(input: ParseStream, doc: Vec<String>, konst: Ident) -> syn::Result<Member> {
    let name: LitStr = input.parse()?;
    input.parse::<Token![:]>()?;
    let ty: Ident = input.parse()?;
    let causality: Ident = input.parse()?;
    let variability: Ident = input.parse()?;
    let mut m = Member {
        doc,
        konst,
        name,
        ty,
        causality,
        variability,
        initial: None,
        unit: None,
        range: None,
        field: None,
        after: None,
        access: Access::None,
    };
    loop {
        if input.peek(syn::token::Bracket) {
            let c;
            bracketed!(c in input);
            m.unit = Some(c.parse()?);
        } else if input.peek(Token![in]) {
            input.parse::<Token![in]>()?;
            let c;
            parenthesized!(c in input);
            m.range = Some(c.parse()?);
        } else if peek_word(input, "initial") {
            keyword(input, "initial")?;
            let c;
            parenthesized!(c in input);
            m.initial = Some(c.parse()?);
        } else if peek_word(input, "field") {
            keyword(input, "field")?;
            let c;
            parenthesized!(c in input);
            m.field = Some(c.parse()?);
        } else if peek_word(input, "after") {
            keyword(input, "after")?;
            let c;
            bracketed!(c in input);
            let deps = c.parse_terminated(Ident::parse, Token![,])?;
            m.after = Some(deps.into_iter().collect());
        } else {
            break;
        }
    }
    if input.peek(Token![=>]) {
        input.parse::<Token![=>]>()?;
        let mut place = TokenStream::new();
        while !input.peek(Token![;]) {
            let tt: proc_macro2::TokenTree = input.parse()?;
            place.extend([tt]);
        }
        m.access = Access::Place(place);
    } else if peek_word(input, "via") {
        keyword(input, "via")?;
        keyword(input, "get")?;
        let get: Block = input.parse()?;
        keyword(input, "set")?;
        input.parse::<Token![|]>()?;
        let v: Ident = input.parse()?;
        input.parse::<Token![|]>()?;
        let set: Block = input.parse()?;
        m.access = Access::Via { get, v, set };
    }
    input.parse::<Token![;]>()?;
    Ok(m)
}
