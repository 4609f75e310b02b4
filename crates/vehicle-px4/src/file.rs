//! The mac-px4 file: mac-adapter's sections (controller, loop, safety, …) and a `[px4]` table
//! instead of `[vehicle]`.

use crate::config::Px4Config;
use mac_adapter_core::config::{err, parse_toml, AdapterConfig, FieldError, ValidConfig};

/// What `px4.layout` may be; there is no default, since a wrong guess flips the vehicle.
const LAYOUTS: &str = "the airframe's motor geometry, \"px4_quad_x\" or \"px4_quad_plus\" (PX4's motor numbering), or \"paper\" (motors 1..4 = the paper's u1..u4)";

/// Parses and validates both parts; `loop.mode` is required as in mac-adapter's files.
pub fn parse(text: &str) -> Result<(ValidConfig, Px4Config), FieldError> {
    let mut table: toml::Table = parse_toml(text)?;
    if table.contains_key("vehicle") {
        return err(
            "vehicle",
            "is mac-adapter's; mac-px4 flies the PX4 vehicle described by [px4]",
        );
    }
    let px4: Px4Config = match table.remove("px4") {
        Some(v) if v.get("motor_order").is_some() => {
            return err(
                "px4.motor_order",
                format!("was replaced by px4.layout ({LAYOUTS})"),
            )
        }
        Some(v) if v.is_table() && v.get("layout").is_none() => {
            return err("px4.layout", format!("is required: {LAYOUTS}"))
        }
        Some(v) => serde_path_to_error::deserialize(v).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." {
                "px4".into()
            } else {
                format!("px4.{path}")
            };
            FieldError::new(&field, e.into_inner().to_string())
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
    let rest = toml::to_string(&table).map_err(|e| FieldError::new("(file)", e.to_string()))?;
    let adapter: AdapterConfig = parse_toml(&rest)?;
    Ok((adapter.validate()?, px4))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PX4: &str = "[px4]\ndomain_id = 7\nnamespace = \"uav1\"\nlayout = \"px4_quad_x\"\n";

    #[test]
    fn both_parts_are_read() {
        let (a, p) = parse(&format!(
            "[loop]\nmode = \"realtime\"\nmax_run_s = 3.0\n{PX4}"
        ))
        .unwrap();
        assert_eq!(a.config().loop_timing.max_run_s, Some(3.0));
        assert_eq!((p.domain_id, p.namespace.as_str()), (7, "uav1"));
        assert_eq!(p.layout, mac_adapter_core::motors::MotorLayout::Px4QuadX);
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
        let with_layout = |rest: &str| {
            format!("[loop]\nmode = \"realtime\"\n[px4]\nlayout = \"px4_quad_plus\"\n{rest}")
        };
        assert_eq!(field(&with_layout("domain_id = 999\n")), "px4.domain_id");
        assert_eq!(field(&with_layout("bogus = 1\n")), "px4.bogus");
        assert_eq!(
            field(&with_layout("motor_order = [0, 1, 2, 3]\n")),
            "px4.motor_order"
        );
        assert_eq!(field("[loop]\nmode = \"realtime\"\n[px4]\n"), "px4.layout");
        assert_eq!(
            field(&with_layout("").replace("px4_quad_plus", "quad_h")),
            "px4.layout"
        );
    }
}
