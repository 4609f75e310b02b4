//! [`CommandDelay`], the command delay a design compensates, and its serde forms: seconds or
//! `"auto"` in configuration files, a plain enum in saved states.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Time from the state a command answers to the command acting on the plant: the link, the
/// flight stack's output path and the ESCs. The design compensates it in whole samples,
/// rounded up (`control::delay`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CommandDelay {
    /// A known delay, s (`command_delay = 0.012`).
    Seconds(f64),
    /// `command_delay = "auto"`: the adapter measures the link before arming and designs for
    /// what it finds. The core alone cannot measure, so it refuses this.
    Auto,
}

impl Default for CommandDelay {
    fn default() -> Self {
        CommandDelay::Seconds(0.0)
    }
}

/// The form of [`CommandDelay`] in formats that are not self-describing (an FMU's saved state):
/// a plain enum.
#[derive(Serialize, Deserialize)]
enum CompactDelay {
    Seconds(f64),
    Auto,
}

impl Serialize for CommandDelay {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match (s.is_human_readable(), self) {
            (true, CommandDelay::Seconds(v)) => s.serialize_f64(*v),
            (true, CommandDelay::Auto) => s.serialize_str("auto"),
            (false, CommandDelay::Seconds(v)) => CompactDelay::Seconds(*v).serialize(s),
            (false, CommandDelay::Auto) => CompactDelay::Auto.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for CommandDelay {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = CommandDelay;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a delay in seconds or \"auto\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CommandDelay, E> {
                if v == "auto" {
                    Ok(CommandDelay::Auto)
                } else {
                    Err(E::custom(format!(
                        "'{v}' is not a delay: give seconds or \"auto\""
                    )))
                }
            }
        }
        if !d.is_human_readable() {
            return Ok(match CompactDelay::deserialize(d)? {
                CompactDelay::Seconds(v) => CommandDelay::Seconds(v),
                CompactDelay::Auto => CommandDelay::Auto,
            });
        }
        d.deserialize_any(Visitor)
    }
}
