//! `declare!` arrays and named sets expand to the FMI 2.0 scalar variables: names `base[n]`,
//! value references counting up (alternating inside an `arrays` block), `{n}` in the doc, `i`
//! in the accessor, per-element and per-array constants, and sets resolved to value references.

use fmi2::declare::{Bounds, Declared};
use fmi2::{FmuModel, Interface, ModelError};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Gains {
    k: [[f64; 2]; 3],
    w: [f64; 2],
    out: f64,
    previews: u32,
}

impl Gains {
    fn preview(&mut self) {
        self.previews += 1;
    }
}

struct Range {
    min: f64,
    max: f64,
}
const POSITIVE: Range = Range { min: 0.5, max: 9.0 };

mod iface {
    use super::{Gains, POSITIVE};

    fmi2::declare! {
        /// Gains.
        model Gains("Gains") as s, config s, experiment(0.0, 1.0, 0.1),
            guid("{00000000-0000-0000-0000-000000000001}"),
            exported(on_parameter_set = preview);

        /// every gain
        set ALL = [VR_KP, VR_KD];
        set EVERYTHING = [ALL, VR_W_2];

        /// the output
        VR_OUT = 1 "out": Real output discrete after[EVERYTHING] => s.out;
        arrays[3] = 10 {
            /// proportional gain {n}
            VR_KP "kp": Real parameter fixed in(POSITIVE) => s.k[i][0];
            /// derivative gain {n}
            VR_KD "kd": Real parameter tunable => s.k[i][1];
        }
        /// weight {n}
        VR_W[2] = 20 "w": Real input continuous after[] => s.w[i];
    }
}
use iface::*;

impl FmuModel for Gains {
    fn instantiate(_: Option<&std::path::Path>) -> Self {
        Gains::default()
    }
    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), ModelError> {
        Ok(())
    }
}

#[test]
fn arrays_expand_to_the_fmi2_scalars_in_order() {
    let d = Gains::declarations();
    let names: Vec<&str> = d.iter().map(|d| d.info.name).collect();
    assert_eq!(
        names,
        ["out", "kp[1]", "kd[1]", "kp[2]", "kd[2]", "kp[3]", "kd[3]", "w[1]", "w[2]"]
    );
    let vrs: Vec<u32> = d.iter().map(|d| d.info.vr).collect();
    assert_eq!(vrs, [1, 10, 11, 12, 13, 14, 15, 20, 21]);
    assert_eq!(d[3].description(), "proportional gain 2");
    assert_eq!(d[8].description(), "weight 2");
    assert_eq!(
        d[5].accessor.map(|a| a.replace(' ', "")),
        Some("s.k[2][0]".into())
    );
    assert_eq!(d[1].bounds, Bounds::Real { min: 0.5, max: 9.0 });
    assert_eq!((VR_KP_1, VR_KD_3, VR_W_2), (10, 15, 21));
    assert_eq!(VR_KP, [10, 12, 14]);
    assert_eq!(VR_W, [20, 21]);
}

#[test]
fn named_sets_are_value_references_and_nest() {
    assert_eq!(ALL, [10, 12, 14, 11, 13, 15]);
    assert_eq!(EVERYTHING, [10, 12, 14, 11, 13, 15, 21]);
    let d = Gains::declarations();
    assert_eq!(d[0].initial_dependencies, Some(EVERYTHING));
    assert_eq!(d[7].initial_dependencies, Some(&[][..]));
}

#[test]
fn the_accessors_reach_each_element_and_check_its_range() {
    let mut g = Gains::instantiate(None);
    g.set_real(VR_KP_2, 3.0).unwrap();
    g.set_real(VR_KD_3, -4.0).unwrap();
    assert_eq!(g.k, [[0.0, 0.0], [3.0, 0.0], [0.0, -4.0]]);
    assert_eq!(g.get_real(VR_KD_3), Ok(-4.0));
    let e = g.set_real(VR_KP_1, 10.0).unwrap_err();
    assert_eq!(e.0, "kp[1] = 10.0: must be in [0.5, 9.0]");
    assert_eq!(g.k[0][0], 0.0, "a refused value is not stored");
    assert_eq!(
        g.previews, 2,
        "each accepted parameter refreshes the preview"
    );
    g.set_real(VR_W_1, 1.5).unwrap();
    assert_eq!(
        (g.w, g.previews),
        ([1.5, 0.0], 2),
        "an input refreshes nothing"
    );
    assert!(
        g.set_real(VR_OUT, 1.0).is_err(),
        "an output is not settable"
    );
    assert_eq!(
        <Gains as Interface>::GUID,
        "{00000000-0000-0000-0000-000000000001}"
    );
}

#[test]
fn at_fmi3_the_arrays_are_the_fmi2_scalars_without_fmi3_arrays() {
    const { assert!(!FMI3_ARRAYS && FMI3_IS_FMI2) };
    let table = VARIABLES3.expect("the gains have a 3.0 interface");
    let scalars: Vec<(&str, u32, &[u32])> =
        table.iter().map(|v| (v.name, v.vr, v.elements)).collect();
    assert_eq!(
        scalars,
        [
            ("out", 1, &[1u32][..]),
            ("kp[1]", 10, &[10][..]),
            ("kd[1]", 11, &[11][..]),
            ("kp[2]", 12, &[12][..]),
            ("kd[2]", 13, &[13][..]),
            ("kp[3]", 14, &[14][..]),
            ("kd[3]", 15, &[15][..]),
            ("w[1]", 20, &[20][..]),
            ("w[2]", 21, &[21][..]),
        ]
    );
    assert!(table.iter().all(|v| v.dimension.is_none()));
    let kd2 = table.iter().find(|v| v.name == "kd[2]").unwrap();
    assert_eq!(kd2.doc, "derivative gain 2");
    // The dependencies are the 2.0 elements, not arrays.
    let out = table.iter().find(|v| v.name == "out").unwrap();
    assert_eq!(
        out.initial_dependencies,
        Some(&[10u32, 11, 12, 13, 14, 15, 21][..])
    );
    for (i, v) in table.iter().enumerate() {
        assert_eq!(variable3_index(v.vr), Some(i));
    }
}
