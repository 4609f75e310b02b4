//! The interface GUID: a name-based UUID (v5) of what an importer binds to.
//!
//! Anything that changes how an importer addresses the FMU changes the GUID;
//! documentation (descriptions) and start values do not: they change no interface an importer binds to.

use std::fmt::Write;

use uuid::Uuid;

use crate::model::ModelDescription;
use crate::rules::initial_str;

/// Namespace of our interface GUIDs (itself a v5 UUID of a fixed name).
fn namespace() -> Uuid {
    Uuid::new_v5(
        &Uuid::NAMESPACE_URL,
        b"urn:mixing-adaptive:fmi2-description:interface",
    )
}

/// The canonical text the GUID is computed from (exposed for debugging).
pub fn canonical_interface(md: &ModelDescription) -> String {
    let id = md
        .co_simulation
        .as_ref()
        .map(|c| c.model_identifier.as_str())
        .unwrap_or("");
    let mut s = format!("fmiVersion={}\nmodelIdentifier={}\n", md.fmi_version, id);
    for v in &md.model_variables.variables {
        let ty = v.var_type().map(|t| t.as_str()).unwrap_or("?");
        // Writing to a String cannot fail.
        let _ = writeln!(
            s,
            "{}|{}|{}|{}|{}|{}",
            v.name,
            v.value_reference,
            ty,
            v.causality.as_str(),
            v.variability.as_str(),
            initial_str(v.effective_initial())
        );
    }
    s
}

/// `{xxxxxxxx-xxxx-5xxx-xxxx-xxxxxxxxxxxx}`, deterministic in the interface.
pub fn interface_guid(md: &ModelDescription) -> String {
    Uuid::new_v5(&namespace(), canonical_interface(md).as_bytes())
        .braced()
        .to_string()
}

/// Replace the value of the root element's `guid` attribute, keeping everything else
/// byte for byte (the file stays hand-editable and diffs stay small).
pub fn set_guid_in_xml(xml: &str, guid: &str) -> Result<String, String> {
    let root = xml
        .find("<fmiModelDescription")
        .ok_or("no <fmiModelDescription> element")?;
    let tag_end = root + xml[root..].find('>').ok_or("unterminated root tag")?;
    let tag = &xml[root..tag_end];
    let bytes = tag.as_bytes();
    let mut from = 0;
    while let Some(pos) = tag[from..].find("guid") {
        let at = from + pos;
        from = at + 4;
        if !bytes[at - 1].is_ascii_whitespace() {
            continue;
        }
        let rest = tag[from..].trim_start();
        let Some(rest) = rest.strip_prefix('=') else {
            continue;
        };
        let rest = rest.trim_start();
        let quote = match rest.chars().next() {
            Some(q @ ('"' | '\'')) => q,
            _ => continue,
        };
        // `rest` is a suffix of `tag`: its offset in `xml`, past the quote.
        let value_start = root + (tag.len() - rest.len()) + 1;
        let len = rest[1..].find(quote).ok_or("unterminated guid attribute")?;
        let mut out = String::with_capacity(xml.len());
        out.push_str(&xml[..value_start]);
        out.push_str(guid);
        out.push_str(&xml[value_start + len..]);
        return Ok(out);
    }
    Err("no guid attribute on <fmiModelDescription>".into())
}
