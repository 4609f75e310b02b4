//! The `--set component.variable=value` grammar every master takes.

/// One parameter override, `component.variable=value`, as every master's `--set` takes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    pub component: String,
    pub variable: String,
    pub value: String,
}

impl std::str::FromStr for Override {
    type Err = String;

    /// The grammar and the messages are the Python master's too (packaging/cosim/overrides.py);
    /// tests/data/override_cases.json holds the cases both must answer alike.
    fn from_str(text: &str) -> Result<Self, String> {
        let malformed = || format!("override '{text}' is not of the form component.variable=value");
        let (key, value) = text.split_once('=').ok_or_else(malformed)?;
        let (component, variable) = key.split_once('.').ok_or_else(malformed)?;
        if component.is_empty() || variable.is_empty() {
            return Err(malformed());
        }
        Ok(Override {
            component: component.into(),
            variable: variable.into(),
            value: value.into(),
        })
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}={}", self.component, self.variable, self.value)
    }
}

#[cfg(test)]
mod override_grammar {
    use super::Override;

    /// The grammar cases of the table both masters' tests share (tests/python/test_cli.py runs
    /// every case, grammar and system alike, through both command lines).
    #[test]
    fn parse_cases_of_the_shared_table() {
        let text = include_str!("../../../tests/data/override_cases.json");
        let table: serde_json::Value = serde_json::from_str(text).unwrap();
        let mut checked = 0;
        for case in table["cases"].as_array().unwrap() {
            let set = case["set"].as_str().unwrap();
            let parsed = set.parse::<Override>();
            if case["stage"] == "parse" {
                assert_eq!(parsed.unwrap_err(), case["error"].as_str().unwrap());
                checked += 1;
            } else {
                let o = parsed.unwrap();
                assert_eq!(o.to_string(), set, "round trip");
            }
        }
        assert_eq!(checked, 4);
    }
}
