//! The packaged FMUs enforce exactly the min/max their model descriptions declare, at
//! fmi2SetReal. (Both come from one declaration per variable, whose range is a
//! `mixing_adaptive::limits` constant, so XML, binding and core share one range.)

use fmi2_description::model::{Causality, VarType};
use fmu_conformance::*;

fn settable_reals(fmu: &Fmu) -> Vec<&fmi2_description::model::ScalarVariable> {
    fmu.variables()
        .iter()
        .filter(|v| v.var_type() == Some(VarType::Real))
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .collect()
}

#[test]
fn each_fmu_accepts_exactly_its_declared_range_at_set_real() {
    for fmu in all() {
        let i = Instance::new(fmu);
        for v in settable_reals(fmu) {
            let r = v.real.as_ref().unwrap();
            let (min, max) = (r.min.unwrap(), r.max.unwrap());
            let vr = v.value_reference;
            for ok in [min, max] {
                i.expect(i.set_real(vr, ok), OK, &format!("{} = {ok:e}", v.name));
            }
            for bad in [min.next_down(), max.next_up()] {
                i.expect(i.set_real(vr, bad), ERROR, &format!("{} = {bad:e}", v.name));
                i.assert_logged(ERROR, &format!("{} = {bad:?}: must be in [", v.name));
            }
            assert_eq!(
                i.get_real(vr),
                max,
                "{}: a refused value was stored",
                v.name
            );
        }
    }
}
