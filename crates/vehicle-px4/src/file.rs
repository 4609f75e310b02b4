//! The mac-px4 file: mac-adapter's sections (controller, loop, safety, …) and a `[px4]` table
//! instead of `[vehicle]`.

use crate::config::Px4Config;
use mac_adapter::config::{parse_toml, AdapterConfig, AdapterConfigError};

fn err<T>(field: &str, message: &str) -> Result<T, AdapterConfigError> {
    Err(AdapterConfigError {
        field: field.into(),
        message: message.into(),
    })
}

/// Parses and validates both parts; `loop.mode` is required as in mac-adapter's files.
pub fn parse(text: &str) -> Result<(AdapterConfig, Px4Config), AdapterConfigError> {
    let mut table: toml::Table = parse_toml(text)?;
    if table.contains_key("vehicle") {
        return err(
            "vehicle",
            "is mac-adapter's; mac-px4 flies the PX4 vehicle described by [px4]",
        );
    }
    let px4: Px4Config = match table.remove("px4") {
        Some(v) => serde_path_to_error::deserialize(v).map_err(|e| {
            let path = e.path().to_string();
            AdapterConfigError {
                field: if path == "." {
                    "px4".into()
                } else {
                    format!("px4.{path}")
                },
                message: e.into_inner().to_string(),
            }
        })?,
        None => {
            return err(
                "px4",
                "is required (the vehicle's domain, namespace and ids)",
            )
        }
    };
    px4.validate()?;
    let has_mode = table.get("loop").and_then(|l| l.get("mode")).is_some();
    if !has_mode {
        return err(
            "loop.mode",
            "is required (the file must say how the loop is clocked)",
        );
    }
    let rest = toml::to_string(&table).map_err(|e| AdapterConfigError {
        field: "(file)".into(),
        message: e.to_string(),
    })?;
    let adapter: AdapterConfig = parse_toml(&rest)?;
    adapter.validate()?;
    Ok((adapter, px4))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PX4: &str = "[px4]\ndomain_id = 7\nnamespace = \"uav1\"\n";

    #[test]
    fn both_parts_are_read() {
        let (a, p) = parse(&format!(
            "[loop]\nmode = \"realtime\"\nmax_run_s = 3.0\n{PX4}"
        ))
        .unwrap();
        assert_eq!(a.clock.max_run_s, Some(3.0));
        assert_eq!((p.domain_id, p.namespace.as_str()), (7, "uav1"));
    }

    #[test]
    fn errors_name_the_field() {
        let field = |t: &str| parse(t).unwrap_err().field;
        assert_eq!(field("[loop]\nmode = \"realtime\"\n"), "px4");
        assert_eq!(field(PX4), "loop.mode");
        assert_eq!(
            field(&format!(
                "[loop]\nmode = \"realtime\"\n[vehicle]\nkind = \"mavlink\"\n{PX4}"
            )),
            "vehicle"
        );
        assert_eq!(
            field("[loop]\nmode = \"realtime\"\n[px4]\ndomain_id = 999\n"),
            "px4.domain_id"
        );
        assert_eq!(
            field("[loop]\nmode = \"realtime\"\n[px4]\nbogus = 1\n"),
            "px4.bogus"
        );
    }
}
