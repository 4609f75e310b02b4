//! The paper's tabulated design: Table I's candidate gains and the subsets Ω_j they are
//! designed for.

use crate::control::axis_model::Gain;

/// Table I of the paper, reordered into the state order [∫e, e, ė, v] (the printed columns are
/// [e, ė, v, ∫e]: see the book, "The paper's equations as implemented").
pub const TABLE_I: [Gain; 7] = [
    [0.0183, 0.0644, 0.0221, 0.7547],
    [0.0183, 0.0636, 0.0194, 0.8188],
    [0.0183, 0.0626, 0.0162, 0.9235],
    [0.0183, 0.0620, 0.0141, 1.0200],
    [0.0183, 0.0616, 0.0127, 1.1000],
    [0.0183, 0.0613, 0.0117, 1.1700],
    [0.0183, 0.0611, 0.0110, 1.2400],
];

/// Table I exactly as printed, columns [k1, k2, k3, k4]; kept to document the ordering trap.
pub const TABLE_I_AS_PRINTED: [Gain; 7] = [
    [0.0644, 0.0221, 0.7547, 0.0183],
    [0.0636, 0.0194, 0.8188, 0.0183],
    [0.0626, 0.0162, 0.9235, 0.0183],
    [0.0620, 0.0141, 1.0200, 0.0183],
    [0.0616, 0.0127, 1.1000, 0.0183],
    [0.0613, 0.0117, 1.1700, 0.0183],
    [0.0611, 0.0110, 1.2400, 0.0183],
];

/// Subsets Ω_j of α = 1/J (section IV).
pub const PAPER_SUBSETS: [[f64; 2]; 7] = [
    [0.0, 10.0],
    [7.0, 17.0],
    [14.0, 24.0],
    [21.0, 31.0],
    [28.0, 38.0],
    [35.0, 45.0],
    [42.0, 50.0],
];
