//! `[controller] fmu = "..."` and `[controller.parameters]`: a controller FMU flown in place of
//! the linked core (by mac-adapter-fmu). Parsed here from the `[controller]` table before the
//! rest of it, which stays the core's `ControllerConfig`.
//!
//! Each setting has one place. The FMU flies its parameters, so the design is
//! `[controller.parameters]` only: the core's design keys in `[controller]` are refused with
//! an FMU ([`FMU_DESIGN_KEYS`]), and the linked core's design is not checked against the
//! period (the FMU checks what it flies when it is initialised, before arming). `[controller]`
//! keeps what the adapter itself uses ([`check_adapter_settings`]): the period, the command
//! delay, the references, and the vehicle and PWM limits of its own descent.

use super::error::{err, prefixed, FieldError};
use mixing_adaptive::{limits, ControllerConfig};
use std::path::PathBuf;

/// A value of `[controller.parameters]`, typed as the TOML gave it (the FMU's declared type
/// decides how it is set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// Parameters the adapter sets itself: a file may not give them in `[controller.parameters]`.
pub const ADAPTER_OWNED_PARAMETERS: [(&str, &str); 3] = [
    (
        "sample_period",
        "controller.sample_period (the loop's period)",
    ),
    (
        "command_delay",
        "controller.command_delay (\"auto\": measured before arming)",
    ),
    (
        "trajectory",
        "controller.reference (the adapter gives the references)",
    ),
];

/// Keys of the core's `[controller]` that design the linked core's loops: with an FMU they
/// are the FMU's (its `[controller.parameters]`), and a file that sets them in
/// `[controller]` is refused.
pub const FMU_DESIGN_KEYS: [&str; 12] = [
    "design",
    "subsets",
    "candidate_design",
    "candidate_gains",
    "candidate_q",
    "candidate_r",
    "estimator",
    "altitude",
    "yaw",
    "outer",
    "adaptive",
    "fixed_candidate",
];

/// The controller FMU and how it is flown.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuSection {
    /// The `.fmu` archive, as the file gave it (relative to the file's directory: the reader
    /// resolves it, [`FmuSection::resolve`]).
    pub path: PathBuf,
    /// `[controller.parameters]`, in name order (FMI 2.0 leaves the order of parameters set
    /// before initialisation free), set before initialisation.
    pub parameters: Vec<(String, ParameterValue)>,
    /// The share of the period one FMU step (inputs, doStep, outputs) may take: a longer step
    /// in flight is a failsafe; a p99 longer than it before arming refuses the FMU. In (0, 1]
    /// in real time; in lockstep, where the vehicle waits for the command, up to
    /// [`MAX_LOCKSTEP_STEP_BUDGET`] (a machine shared with other work may need more than the
    /// period).
    pub step_budget: f64,
    /// `[controller] delay_margin`: the longest command delay a foreign FMU's design stands,
    /// s, for an FMU that does not report its own (a `delay_margin` variable). `None`: the
    /// delay it is designed for, and no more: the adapter cannot see what a foreign design
    /// stands, and a margin assumed too long flies an unstable loop on a slow link.
    pub delay_margin: Option<f64>,
}

/// The largest `controller.fmu_step_budget` in lockstep, periods.
pub const MAX_LOCKSTEP_STEP_BUDGET: f64 = 100.0;

/// The FMU keys of `[controller]`.
const KEYS: [&str; 4] = ["fmu", "parameters", "fmu_step_budget", "delay_margin"];

impl FmuSection {
    /// The budget's range for the loop's clocking.
    pub(super) fn validate(&self, lockstep: bool) -> Result<(), FieldError> {
        let hi = if lockstep {
            MAX_LOCKSTEP_STEP_BUDGET
        } else {
            1.0
        };
        let b = self.step_budget;
        if !(b > 0.0 && b <= hi) {
            let why = if lockstep {
                format!("{b} must be in (0, {hi}] periods in lockstep")
            } else {
                format!("{b} must be a share of the period in (0, 1] in real time")
            };
            return err("controller.fmu_step_budget", why);
        }
        if let Some(m) = self.delay_margin {
            if !(m.is_finite() && m >= 0.0) {
                return err(
                    "controller.delay_margin",
                    format!("{m} must be a delay in seconds, ≥ 0"),
                );
            }
        }
        Ok(())
    }

    /// `path` relative to `dir` (the configuration file's directory) unless absolute.
    pub fn resolve(&mut self, dir: &std::path::Path) {
        if self.path.is_relative() {
            self.path = dir.join(&self.path);
        }
    }
}

/// Takes the FMU keys out of `[controller]` of `text`: the text without them (for the core's
/// parser, unchanged when there are none) and the section they give.
pub(super) fn split(text: &str) -> Result<(String, Option<FmuSection>), FieldError> {
    let Ok(mut table) = text.parse::<toml::Table>() else {
        return Ok((text.to_string(), None)); // the parser names the error
    };
    let Some(toml::Value::Table(ctrl)) = table.get_mut("controller") else {
        return Ok((text.to_string(), None));
    };
    if !KEYS.iter().any(|k| ctrl.contains_key(*k)) {
        return Ok((text.to_string(), None));
    }
    if let Some(key) = FMU_DESIGN_KEYS.iter().find(|k| ctrl.contains_key(**k)) {
        return err(
            &format!("controller.{key}"),
            "designs the linked core's loops: the FMU flies its own parameters, so set its \
             design in [controller.parameters] (one place per setting)",
        );
    }
    let fmu = ctrl.remove("fmu");
    let parameters = ctrl.remove("parameters");
    let budget = ctrl.remove("fmu_step_budget");
    let delay_margin = match ctrl.remove("delay_margin") {
        None => None,
        Some(toml::Value::Float(f)) => Some(f),
        Some(toml::Value::Integer(i)) => Some(i as f64),
        Some(v) => {
            return err(
                "controller.delay_margin",
                format!("{v} must be a delay in seconds"),
            )
        }
    };
    let rest = toml::to_string(&table).map_err(|e| FieldError::new("(file)", e.to_string()))?;
    let path = match fmu {
        Some(toml::Value::String(p)) if !p.is_empty() => PathBuf::from(p),
        Some(_) => return err("controller.fmu", "must be the path of a .fmu file"),
        None => {
            return err(
                "controller.fmu",
                "is required with controller.parameters, controller.fmu_step_budget or \
                 controller.delay_margin",
            )
        }
    };
    let step_budget = match budget {
        None => 0.5,
        Some(toml::Value::Float(f)) => f,
        Some(toml::Value::Integer(i)) => i as f64,
        Some(v) => {
            return err(
                "controller.fmu_step_budget",
                format!("{v} must be a share of the period"),
            )
        }
    };
    let mut list = Vec::new();
    match parameters {
        None => {}
        Some(toml::Value::Table(t)) => {
            for (name, v) in t {
                let field = format!("controller.parameters.{name}");
                if let Some((_, owner)) = ADAPTER_OWNED_PARAMETERS.iter().find(|(n, _)| *n == name)
                {
                    return err(&field, format!("is set by the adapter from {owner}"));
                }
                let value = match v {
                    toml::Value::Float(f) => ParameterValue::Real(f),
                    toml::Value::Integer(i) => ParameterValue::Integer(i),
                    toml::Value::Boolean(b) => ParameterValue::Boolean(b),
                    other => return err(&field, format!("{other} must be a number or a boolean")),
                };
                list.push((name, value));
            }
        }
        Some(_) => return err("controller.parameters", "must be a table (name = value)"),
    }
    Ok((
        rest,
        Some(FmuSection {
            path,
            parameters: list,
            step_budget,
            delay_margin,
        }),
    ))
}

/// The checks of the `[controller]` settings the adapter itself uses when it flies an FMU
/// (the period, the command delay's range, the references, and the vehicle and PWM limits
/// of its descent); the FMU's design is the FMU's to check.
pub(super) fn check_adapter_settings(c: &ControllerConfig) -> Result<(), FieldError> {
    let checked = || {
        limits::SAMPLE_PERIOD.check("sample_period", c.sample_period)?;
        c.vehicle.validate("vehicle")?;
        limits::PWM.check("pwm_min", c.pwm_min)?;
        limits::PWM.check("pwm_max", c.pwm_max)?;
        let refused = |message: String| {
            Err(mixing_adaptive::ConfigError {
                field: "pwm_max".into(),
                message,
            })
        };
        if c.pwm_max <= c.pwm_min {
            let pwm_min = c.pwm_min;
            return refused(format!("{:?} must exceed pwm_min = {pwm_min:?}", c.pwm_max));
        }
        // The descent starts from the hover PWM of [controller.vehicle].
        let hover = c.vehicle.hover_pwm();
        if !(c.pwm_min..=c.pwm_max).contains(&hover) {
            return refused(format!(
                "hover needs PWM {hover:.4}, outside [{:?}, {:?}]",
                c.pwm_min, c.pwm_max
            ));
        }
        c.square.validate("square")
    };
    checked().map_err(|e| prefixed("controller", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmu_keys_are_taken_out_and_checked() {
        let (rest, s) = split(
            "[controller]\nfmu = \"c.fmu\"\nsample_period = 0.002\n[controller.parameters]\nJx = 0.03\nadaptive = false\nfixed_candidate = 3\n",
        )
        .unwrap();
        let s = s.unwrap();
        assert_eq!(s.path, PathBuf::from("c.fmu"));
        assert_eq!(s.step_budget, 0.5);
        assert_eq!(
            s.parameters,
            vec![
                ("Jx".into(), ParameterValue::Real(0.03)),
                ("adaptive".into(), ParameterValue::Boolean(false)),
                ("fixed_candidate".into(), ParameterValue::Integer(3)),
            ]
        );
        assert!(rest.contains("sample_period") && !rest.contains("fmu"));
        let e =
            split("[controller]\nfmu = \"c.fmu\"\n[controller.parameters]\ncommand_delay = 0.1\n")
                .unwrap_err();
        assert_eq!(e.field, "controller.parameters.command_delay");
        let e = split("[controller]\nfmu = \"c.fmu\"\n[controller.parameters]\nJx = \"a\"\n")
            .unwrap_err();
        assert_eq!(e.field, "controller.parameters.Jx");
        let e = split("[controller.parameters]\nJx = 1.0\n").unwrap_err();
        assert_eq!(e.field, "controller.fmu");
        let e = split("[controller]\nfmu = \"c.fmu\"\nfmu_step_budget = \"a\"\n").unwrap_err();
        assert_eq!(e.field, "controller.fmu_step_budget");
        let (_, s) = split("[controller]\nfmu = \"c.fmu\"\nfmu_step_budget = 2.0\n").unwrap();
        let s = s.unwrap();
        assert!(s.validate(true).is_ok());
        assert_eq!(
            s.validate(false).unwrap_err().field,
            "controller.fmu_step_budget"
        );
        assert!(split("[loop]\nmode = \"lockstep\"\n").unwrap().1.is_none());
        let (_, s) = split("[controller]\nfmu = \"c.fmu\"\ndelay_margin = 0.002\n").unwrap();
        assert_eq!(s.unwrap().delay_margin, Some(0.002));
        let e = split("[controller]\nfmu = \"c.fmu\"\ndelay_margin = \"a\"\n").unwrap_err();
        assert_eq!(e.field, "controller.delay_margin");
        let e = split("[controller]\ndelay_margin = 0.002\n").unwrap_err();
        assert_eq!(e.field, "controller.fmu");
        let e = split("[controller]\nfmu = \"c.fmu\"\n[controller.outer]\nkp = 1.0\n").unwrap_err();
        assert_eq!(e.field, "controller.outer");
    }
}
