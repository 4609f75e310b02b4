//! The control core: LQR design, candidate mixing, estimation, and the controller step.

pub mod axis_estimator;
pub mod axis_model;
pub mod controller;
pub mod delay;
pub mod dlqr;
pub mod estimator;
pub mod instrumental;
pub mod lqr;
pub mod mixing;
pub mod outer_loop;
pub mod pwm;
pub mod reference_shadow;
pub mod sampled_design;
pub mod sampled_stability;
