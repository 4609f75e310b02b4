//! The FMI 2.0 tables of legal (causality, variability, initial) combinations
//! (FMI 2.0.x standard, section 2.2.7, the two tables under `ScalarVariable`).

use crate::model::{Causality, Initial, Variability};

use Causality as C;
use Variability as V;

/// Is this causality/variability pair allowed at all?
pub fn combination_allowed(c: Causality, v: Variability) -> bool {
    match v {
        V::Constant => matches!(c, C::Output | C::Local),
        V::Fixed | V::Tunable => matches!(c, C::Parameter | C::CalculatedParameter | C::Local),
        V::Discrete => matches!(c, C::Input | C::Output | C::Local),
        V::Continuous => matches!(c, C::Input | C::Output | C::Local | C::Independent),
    }
}

/// The `initial` values the standard allows for a legal pair; empty = attribute forbidden.
pub fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Initial::*;
    match (c, v) {
        (C::Output | C::Local, V::Constant) => &[Exact],
        (C::Parameter, V::Fixed | V::Tunable) => &[Exact],
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => &[Calculated, Approx],
        (C::Output | C::Local, V::Discrete | V::Continuous) => &[Calculated, Exact, Approx],
        _ => &[],
    }
}

/// The default of `initial` when the attribute is absent (first entry of the table).
pub fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    if !combination_allowed(c, v) {
        return None;
    }
    allowed_initials(c, v).first().copied()
}

/// `initial` in the canonical interface and in messages; `none` where there is none.
pub fn initial_str(i: Option<Initial>) -> &'static str {
    i.map_or("none", Initial::as_str)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_spot_checks() {
        assert!(combination_allowed(C::Parameter, V::Fixed));
        assert!(combination_allowed(C::Parameter, V::Tunable));
        assert!(!combination_allowed(C::Parameter, V::Continuous));
        assert!(!combination_allowed(C::Input, V::Fixed));
        assert!(!combination_allowed(C::Output, V::Tunable));
        assert!(combination_allowed(C::Output, V::Constant));
        assert!(!combination_allowed(C::Independent, V::Discrete));
        assert_eq!(
            default_initial(C::Output, V::Continuous),
            Some(Initial::Calculated)
        );
        assert_eq!(
            default_initial(C::Parameter, V::Fixed),
            Some(Initial::Exact)
        );
        assert_eq!(default_initial(C::Input, V::Continuous), None);
        assert_eq!(
            default_initial(C::CalculatedParameter, V::Fixed),
            Some(Initial::Calculated)
        );
    }
}
