//! What the host process is given on its standard input before it loads the FMU: the
//! adapter's configuration (its serde form; the FMU section, which the file reader keeps
//! apart, beside it) and the design delay. JSON: exact for every finite `f64`.

use mac_adapter_core::config::{AdapterConfig, FmuSection, ParameterValue};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Parameter {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Fmu {
    path: PathBuf,
    parameters: Vec<(String, Parameter)>,
    step_budget: f64,
    delay_margin: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HostSetup {
    config: AdapterConfig,
    fmu: Option<Fmu>,
    pub delay_samples: usize,
}

impl HostSetup {
    pub fn new(cfg: &AdapterConfig, delay_samples: usize) -> Self {
        let fmu = cfg.fmu.as_ref().map(|s| Fmu {
            path: s.path.clone(),
            parameters: s
                .parameters
                .iter()
                .map(|(n, v)| {
                    let p = match *v {
                        ParameterValue::Real(x) => Parameter::Real(x),
                        ParameterValue::Integer(i) => Parameter::Integer(i),
                        ParameterValue::Boolean(b) => Parameter::Boolean(b),
                    };
                    (n.clone(), p)
                })
                .collect(),
            step_budget: s.step_budget,
            delay_margin: s.delay_margin,
        });
        HostSetup {
            config: cfg.clone(),
            fmu,
            delay_samples,
        }
    }

    /// The configuration as the adapter had it, its FMU section included.
    pub fn config(&self) -> AdapterConfig {
        let mut c = self.config.clone();
        c.fmu = self.fmu.as_ref().map(|f| FmuSection {
            path: f.path.clone(),
            parameters: f
                .parameters
                .iter()
                .map(|(n, p)| {
                    let v = match *p {
                        Parameter::Real(x) => ParameterValue::Real(x),
                        Parameter::Integer(i) => ParameterValue::Integer(i),
                        Parameter::Boolean(b) => ParameterValue::Boolean(b),
                    };
                    (n.clone(), v)
                })
                .collect(),
            step_budget: f.step_budget,
            delay_margin: f.delay_margin,
        });
        c
    }

    pub fn to_json(&self) -> Result<String, String> {
        serde_json::to_string(self).map_err(|e| e.to_string())
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_configuration_with_its_fmu_section_round_trips() {
        let text = "[controller]\nfmu = \"c.fmu\"\nsample_period = 0.0005\ncommand_delay = 0.001\n\
                    fmu_step_budget = 0.25\ndelay_margin = 0.004\n[controller.parameters]\nJx = 0.031\nadaptive = false\n\
                    fixed_candidate = 3\n[loop]\nmode = \"lockstep\"\nlockstep_timeout_s = 0.7\n\
                    [vehicle]\nkind = \"simulation\"\n";
        let (cfg, _) = AdapterConfig::from_toml(text).unwrap().into_fmu_parts();
        let setup = HostSetup::new(&cfg, 2);
        let back = HostSetup::from_json(&setup.to_json().unwrap()).unwrap();
        assert_eq!(back.delay_samples, 2);
        assert_eq!(back.config(), cfg);
        let default = AdapterConfig::default();
        let back = HostSetup::from_json(&HostSetup::new(&default, 0).to_json().unwrap()).unwrap();
        assert_eq!(back.config(), default);
    }
}
