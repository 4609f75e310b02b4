//! The Rust constant name of a variable (`VR_*`): validation refuses two variables that would
//! share one.

/// `beta_pitch[1]` -> `BETA_PITCH_1`; `der(x)` -> `DER_X`; leading digit gets `_`.
pub fn const_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_uppercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let trimmed = out.trim_matches('_');
    let mut s = trimmed.to_string();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitises_names() {
        assert_eq!(const_name("beta_pitch[1]"), "BETA_PITCH_1");
        assert_eq!(const_name("der(x)"), "DER_X");
        assert_eq!(const_name("a.b.c"), "A_B_C");
        assert_eq!(const_name("Jx"), "JX");
        assert_eq!(const_name("1st"), "_1ST");
        assert_eq!(const_name("x__y"), "X_Y");
    }
}
