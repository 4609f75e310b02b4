//! The interface of `MixingAdaptiveController`: every variable, declared once. The committed
//! `modelDescription/MixingAdaptiveController.xml` is written from these declarations
//! (`fmi2-description`, checked by the test `committed_model_description_is_current`).

use mixing_adaptive::config::{
    CandidateDesign, CommandDelay, EstimatorMethod, GainDesign, ReferenceSource,
};
use mixing_adaptive::limits::*;

use super::ControllerFmu;

/// Interface GUID, checked by fmi2Instantiate: the one the committed description carries.
pub const GUID: &str = fmi2::description_guid!(include_bytes!(
    "../../../modelDescription/MixingAdaptiveController.xml"
));

fmi2::declare! {
    /// Mixing adaptive controller for the Quanser Qball-X4 quadrotor (Büyükkabasakal et al., ECC
    /// 2015): seven LQR candidate pitch/roll controllers blended by bump functions of a
    /// least-squares estimate of 1/J, fixed LQR altitude and yaw loops, an outer position loop, PWM
    /// outputs u1..u4 (eq. 5). Sample-and-hold on the grid startTime + k*sample_period: a
    /// communication step runs every sample inside it on the inputs held at its start. trajectory =
    /// 1 flies the paper's square.
    model ControllerFmu("MixingAdaptiveController") as s, config s.config,
        experiment(0.0, 93.0, 0.001);

    /// measured x position (world, z up)
    VR_X = 1 "x": Real input continuous ["m"] in(POSITION)
        => s.measured.x;
    /// measured y position
    VR_Y = 2 "y": Real input continuous ["m"] in(POSITION)
        => s.measured.y;
    /// measured altitude
    VR_Z = 3 "z": Real input continuous ["m"] in(POSITION)
        => s.measured.z;
    /// measured x velocity
    VR_VX = 4 "vx": Real input continuous ["m/s"] in(VELOCITY)
        => s.measured.vx;
    /// measured y velocity
    VR_VY = 5 "vy": Real input continuous ["m/s"] in(VELOCITY)
        => s.measured.vy;
    /// measured z velocity
    VR_VZ = 6 "vz": Real input continuous ["m/s"] in(VELOCITY)
        => s.measured.vz;
    /// measured pitch angle
    VR_THETA = 7 "theta": Real input continuous ["rad"] in(ANGLE)
        => s.measured.theta;
    /// measured roll angle
    VR_PHI = 8 "phi": Real input continuous ["rad"] in(ANGLE)
        => s.measured.phi;
    /// measured yaw angle
    VR_PSI = 9 "psi": Real input continuous ["rad"] in(ANGLE)
        => s.measured.psi;
    /// measured pitch rate
    VR_THETA_DOT = 10 "theta_dot": Real input continuous ["rad/s"] in(RATE)
        => s.measured.theta_dot;
    /// measured roll rate
    VR_PHI_DOT = 11 "phi_dot": Real input continuous ["rad/s"] in(RATE)
        => s.measured.phi_dot;
    /// measured yaw rate
    VR_PSI_DOT = 12 "psi_dot": Real input continuous ["rad/s"] in(RATE)
        => s.measured.psi_dot;
    /// x position reference (used when trajectory = 0)
    VR_X_REF = 13 "x_ref": Real input continuous ["m"] in(POSITION)
        => s.given.x;
    /// y position reference (used when trajectory = 0)
    VR_Y_REF = 14 "y_ref": Real input continuous ["m"] in(POSITION)
        => s.given.y;
    /// altitude reference (used when trajectory = 0)
    VR_Z_REF = 15 "z_ref": Real input continuous ["m"] in(POSITION)
        => s.given.z;
    /// yaw reference (used when trajectory = 0)
    VR_PSI_REF = 16 "psi_ref": Real input continuous ["rad"] in(ANGLE)
        => s.given.psi;
    /// x velocity feed-forward (used when trajectory = 0)
    VR_VX_REF = 17 "vx_ref": Real input continuous ["m/s"] in(VELOCITY)
        => s.given.vx;
    /// y velocity feed-forward (used when trajectory = 0)
    VR_VY_REF = 18 "vy_ref": Real input continuous ["m/s"] in(VELOCITY)
        => s.given.vy;
    /// x acceleration feed-forward (used when trajectory = 0)
    VR_AX_REF = 19 "ax_ref": Real input continuous ["m/s2"] in(ACCELERATION)
        => s.given.ax;
    /// y acceleration feed-forward (used when trajectory = 0)
    VR_AY_REF = 20 "ay_ref": Real input continuous ["m/s2"] in(ACCELERATION)
        => s.given.ay;
    /// PWM command of rotor 1 (eq. 5, saturated)
    VR_U1 = 21 "u1": Real output discrete
        after[VR_K, VR_M, VR_G]
        => s.controller.output().pwm[0];
    /// PWM command of rotor 2 (eq. 5, saturated)
    VR_U2 = 22 "u2": Real output discrete
        after[VR_K, VR_M, VR_G]
        => s.controller.output().pwm[1];
    /// PWM command of rotor 3 (eq. 5, saturated)
    VR_U3 = 23 "u3": Real output discrete
        after[VR_K, VR_M, VR_G]
        => s.controller.output().pwm[2];
    /// PWM command of rotor 4 (eq. 5, saturated)
    VR_U4 = 24 "u4": Real output discrete
        after[VR_K, VR_M, VR_G]
        => s.controller.output().pwm[3];
    /// estimate of 1/Jx
    VR_ALPHA_HAT_PITCH = 25 "alpha_hat_pitch": Real output discrete ["1/kg.m2"]
        after[VR_ALPHA_HAT0]
        => s.controller.output().alpha_hat_pitch;
    /// estimate of 1/Jy
    VR_ALPHA_HAT_ROLL = 26 "alpha_hat_roll": Real output discrete ["1/kg.m2"]
        after[VR_ALPHA_HAT0]
        => s.controller.output().alpha_hat_roll;
    /// pitch reference from the outer loop
    VR_THETA_REF = 27 "theta_ref": Real output discrete ["rad"]
        after[]
        => s.controller.output().theta_ref;
    /// roll reference from the outer loop
    VR_PHI_REF = 28 "phi_ref": Real output discrete ["rad"]
        after[]
        => s.controller.output().phi_ref;
    /// virtual pitch input
    VR_U_THETA = 29 "u_theta": Real output discrete
        after[]
        => s.controller.output().u_theta;
    /// virtual roll input
    VR_U_PHI = 30 "u_phi": Real output discrete
        after[]
        => s.controller.output().u_phi;
    /// virtual altitude input
    VR_U_Z = 31 "u_z": Real output discrete
        after[VR_K, VR_M, VR_G]
        => s.controller.output().u_z;
    /// virtual yaw input
    VR_U_PSI = 32 "u_psi": Real output discrete
        after[]
        => s.controller.output().u_psi;
    /// x reference in force
    VR_X_REF_ACTIVE = 33 "x_ref_active": Real output discrete ["m"]
        after[VR_X_REF, VR_TRAJECTORY, VR_SQUARE_X0, VR_SQUARE_SIDE, VR_LEG_START_1,
            VR_LEG_START_2, VR_LEG_START_3, VR_LEG_START_4, VR_LEG_DURATION]
        => s.active().x;
    /// y reference in force
    VR_Y_REF_ACTIVE = 34 "y_ref_active": Real output discrete ["m"]
        after[VR_Y_REF, VR_TRAJECTORY, VR_SQUARE_Y0, VR_SQUARE_SIDE, VR_LEG_START_1,
            VR_LEG_START_2, VR_LEG_START_3, VR_LEG_START_4, VR_LEG_DURATION]
        => s.active().y;
    /// altitude reference in force
    VR_Z_REF_ACTIVE = 35 "z_ref_active": Real output discrete ["m"]
        after[VR_Z_REF, VR_TRAJECTORY, VR_SQUARE_ALTITUDE]
        => s.active().z;
    /// yaw reference in force
    VR_PSI_REF_ACTIVE = 36 "psi_ref_active": Real output discrete ["rad"]
        after[VR_PSI_REF, VR_TRAJECTORY, VR_SQUARE_YAW]
        => s.active().psi;
    /// mixing weight of candidate 1, pitch
    VR_BETA_PITCH_1 = 37 "beta_pitch[1]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[0];
    /// mixing weight of candidate 2, pitch
    VR_BETA_PITCH_2 = 38 "beta_pitch[2]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[1];
    /// mixing weight of candidate 3, pitch
    VR_BETA_PITCH_3 = 39 "beta_pitch[3]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[2];
    /// mixing weight of candidate 4, pitch
    VR_BETA_PITCH_4 = 40 "beta_pitch[4]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[3];
    /// mixing weight of candidate 5, pitch
    VR_BETA_PITCH_5 = 41 "beta_pitch[5]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[4];
    /// mixing weight of candidate 6, pitch
    VR_BETA_PITCH_6 = 42 "beta_pitch[6]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[5];
    /// mixing weight of candidate 7, pitch
    VR_BETA_PITCH_7 = 43 "beta_pitch[7]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_pitch[6];
    /// mixing weight of candidate 1, roll
    VR_BETA_ROLL_1 = 44 "beta_roll[1]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[0];
    /// mixing weight of candidate 2, roll
    VR_BETA_ROLL_2 = 45 "beta_roll[2]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[1];
    /// mixing weight of candidate 3, roll
    VR_BETA_ROLL_3 = 46 "beta_roll[3]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[2];
    /// mixing weight of candidate 4, roll
    VR_BETA_ROLL_4 = 47 "beta_roll[4]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[3];
    /// mixing weight of candidate 5, roll
    VR_BETA_ROLL_5 = 48 "beta_roll[5]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[4];
    /// mixing weight of candidate 6, roll
    VR_BETA_ROLL_6 = 49 "beta_roll[6]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[5];
    /// mixing weight of candidate 7, roll
    VR_BETA_ROLL_7 = 50 "beta_roll[7]": Real output discrete
        after[VR_OMEGA_MIN_1, VR_OMEGA_MAX_1, VR_OMEGA_MIN_2, VR_OMEGA_MAX_2, VR_OMEGA_MIN_3,
            VR_OMEGA_MAX_3, VR_OMEGA_MIN_4, VR_OMEGA_MAX_4, VR_OMEGA_MIN_5, VR_OMEGA_MAX_5,
            VR_OMEGA_MIN_6, VR_OMEGA_MAX_6, VR_OMEGA_MIN_7, VR_OMEGA_MAX_7, VR_ALPHA_HAT0,
            VR_ADAPTIVE, VR_FIXED_CANDIDATE]
        => s.controller.output().beta_roll[6];
    /// a PWM command hit its limit at the last sample
    VR_SATURATED = 51 "saturated": Boolean output discrete
        after[]
        => s.controller.output().saturated;
    /// controller sample period Ts (communication steps are split into samples on this grid)
    VR_SAMPLE_PERIOD = 52 "sample_period": Real parameter fixed ["s"] in(SAMPLE_PERIOD)
        => s.config.sample_period;
    /// nominal pitch inertia (controller design value)
    VR_JX = 53 "Jx": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jx;
    /// nominal roll inertia (controller design value)
    VR_JY = 54 "Jy": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jy;
    /// nominal yaw inertia (controller design value)
    VR_JZ = 55 "Jz": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jz;
    /// actuator gain (N per unit PWM) (controller design value)
    VR_K = 56 "K": Real parameter fixed ["N"] in(THRUST_GAIN)
        => s.config.vehicle.k_thrust;
    /// thrust-to-moment gain (controller design value)
    VR_K_PSI = 57 "K_psi": Real parameter fixed in(YAW_GAIN)
        => s.config.vehicle.k_yaw;
    /// actuator bandwidth (controller design value)
    VR_W = 58 "w": Real parameter fixed ["rad/s"] in(BANDWIDTH)
        => s.config.vehicle.w;
    /// arm length (controller design value)
    VR_L = 59 "l": Real parameter fixed ["m"] in(ARM_LENGTH)
        => s.config.vehicle.l;
    /// mass (controller design value)
    VR_M = 60 "m": Real parameter fixed ["kg"] in(MASS)
        => s.config.vehicle.m;
    /// gravity (controller design value)
    VR_G = 61 "g": Real parameter fixed ["m/s2"] in(GRAVITY)
        => s.config.vehicle.g;
    /// lower bound of subset 1 of 1/J
    VR_OMEGA_MIN_1 = 62 "Omega_min[1]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[0][0];
    /// upper bound of subset 1 of 1/J
    VR_OMEGA_MAX_1 = 63 "Omega_max[1]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[0][1];
    /// lower bound of subset 2 of 1/J
    VR_OMEGA_MIN_2 = 64 "Omega_min[2]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[1][0];
    /// upper bound of subset 2 of 1/J
    VR_OMEGA_MAX_2 = 65 "Omega_max[2]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[1][1];
    /// lower bound of subset 3 of 1/J
    VR_OMEGA_MIN_3 = 66 "Omega_min[3]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[2][0];
    /// upper bound of subset 3 of 1/J
    VR_OMEGA_MAX_3 = 67 "Omega_max[3]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[2][1];
    /// lower bound of subset 4 of 1/J
    VR_OMEGA_MIN_4 = 68 "Omega_min[4]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[3][0];
    /// upper bound of subset 4 of 1/J
    VR_OMEGA_MAX_4 = 69 "Omega_max[4]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[3][1];
    /// lower bound of subset 5 of 1/J
    VR_OMEGA_MIN_5 = 70 "Omega_min[5]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[4][0];
    /// upper bound of subset 5 of 1/J
    VR_OMEGA_MAX_5 = 71 "Omega_max[5]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[4][1];
    /// lower bound of subset 6 of 1/J
    VR_OMEGA_MIN_6 = 72 "Omega_min[6]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[5][0];
    /// upper bound of subset 6 of 1/J
    VR_OMEGA_MAX_6 = 73 "Omega_max[6]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[5][1];
    /// lower bound of subset 7 of 1/J
    VR_OMEGA_MIN_7 = 74 "Omega_min[7]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[6][0];
    /// upper bound of subset 7 of 1/J
    VR_OMEGA_MAX_7 = 75 "Omega_max[7]": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.subsets[6][1];
    /// 0: candidate gains from the k_* parameters (Table I); 1: LQR at each subset centre with
    /// candidate_q, candidate_r
    VR_CANDIDATE_DESIGN = 76 "candidate_design": Integer parameter fixed in(0..=1)
        field("candidate_design")
        via get { (s.config.candidate_design == CandidateDesign::Lqr) as i32 }
        set |v| {
            s.config.candidate_design =
                if v == 0 { CandidateDesign::Table } else { CandidateDesign::Lqr }
        };
    /// candidate 1 gain on the integral state (Table I, state order)
    VR_K_INT_1 = 77 "k_int[1]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[0][0];
    /// candidate 1 gain on the error state (Table I, state order)
    VR_K_ERR_1 = 78 "k_err[1]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[0][1];
    /// candidate 1 gain on the rate state (Table I, state order)
    VR_K_RATE_1 = 79 "k_rate[1]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[0][2];
    /// candidate 1 gain on the actuator state state (Table I, state order)
    VR_K_V_1 = 80 "k_v[1]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[0][3];
    /// candidate 2 gain on the integral state (Table I, state order)
    VR_K_INT_2 = 81 "k_int[2]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[1][0];
    /// candidate 2 gain on the error state (Table I, state order)
    VR_K_ERR_2 = 82 "k_err[2]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[1][1];
    /// candidate 2 gain on the rate state (Table I, state order)
    VR_K_RATE_2 = 83 "k_rate[2]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[1][2];
    /// candidate 2 gain on the actuator state state (Table I, state order)
    VR_K_V_2 = 84 "k_v[2]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[1][3];
    /// candidate 3 gain on the integral state (Table I, state order)
    VR_K_INT_3 = 85 "k_int[3]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[2][0];
    /// candidate 3 gain on the error state (Table I, state order)
    VR_K_ERR_3 = 86 "k_err[3]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[2][1];
    /// candidate 3 gain on the rate state (Table I, state order)
    VR_K_RATE_3 = 87 "k_rate[3]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[2][2];
    /// candidate 3 gain on the actuator state state (Table I, state order)
    VR_K_V_3 = 88 "k_v[3]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[2][3];
    /// candidate 4 gain on the integral state (Table I, state order)
    VR_K_INT_4 = 89 "k_int[4]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[3][0];
    /// candidate 4 gain on the error state (Table I, state order)
    VR_K_ERR_4 = 90 "k_err[4]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[3][1];
    /// candidate 4 gain on the rate state (Table I, state order)
    VR_K_RATE_4 = 91 "k_rate[4]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[3][2];
    /// candidate 4 gain on the actuator state state (Table I, state order)
    VR_K_V_4 = 92 "k_v[4]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[3][3];
    /// candidate 5 gain on the integral state (Table I, state order)
    VR_K_INT_5 = 93 "k_int[5]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[4][0];
    /// candidate 5 gain on the error state (Table I, state order)
    VR_K_ERR_5 = 94 "k_err[5]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[4][1];
    /// candidate 5 gain on the rate state (Table I, state order)
    VR_K_RATE_5 = 95 "k_rate[5]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[4][2];
    /// candidate 5 gain on the actuator state state (Table I, state order)
    VR_K_V_5 = 96 "k_v[5]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[4][3];
    /// candidate 6 gain on the integral state (Table I, state order)
    VR_K_INT_6 = 97 "k_int[6]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[5][0];
    /// candidate 6 gain on the error state (Table I, state order)
    VR_K_ERR_6 = 98 "k_err[6]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[5][1];
    /// candidate 6 gain on the rate state (Table I, state order)
    VR_K_RATE_6 = 99 "k_rate[6]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[5][2];
    /// candidate 6 gain on the actuator state state (Table I, state order)
    VR_K_V_6 = 100 "k_v[6]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[5][3];
    /// candidate 7 gain on the integral state (Table I, state order)
    VR_K_INT_7 = 101 "k_int[7]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[6][0];
    /// candidate 7 gain on the error state (Table I, state order)
    VR_K_ERR_7 = 102 "k_err[7]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[6][1];
    /// candidate 7 gain on the rate state (Table I, state order)
    VR_K_RATE_7 = 103 "k_rate[7]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[6][2];
    /// candidate 7 gain on the actuator state state (Table I, state order)
    VR_K_V_7 = 104 "k_v[7]": Real parameter fixed in(GAIN)
        => s.config.candidate_gains[6][3];
    /// LQR state weight 1 for synthesised candidates
    VR_CANDIDATE_Q_1 = 105 "candidate_q[1]": Real parameter fixed in(LQR_Q)
        => s.config.candidate_q[0];
    /// LQR state weight 2 for synthesised candidates
    VR_CANDIDATE_Q_2 = 106 "candidate_q[2]": Real parameter fixed in(LQR_Q)
        => s.config.candidate_q[1];
    /// LQR state weight 3 for synthesised candidates
    VR_CANDIDATE_Q_3 = 107 "candidate_q[3]": Real parameter fixed in(LQR_Q)
        => s.config.candidate_q[2];
    /// LQR state weight 4 for synthesised candidates
    VR_CANDIDATE_Q_4 = 108 "candidate_q[4]": Real parameter fixed in(LQR_Q)
        => s.config.candidate_q[3];
    /// LQR input weight for synthesised candidates
    VR_CANDIDATE_R = 109 "candidate_r": Real parameter fixed in(LQR_R)
        => s.config.candidate_r;
    /// pole of the estimator filter 1/(s+lambda)
    VR_LAMBDA = 110 "lambda": Real parameter fixed ["1/s"] in(LAMBDA)
        => s.config.estimator.lambda;
    /// initial least-squares covariance
    VR_P0 = 111 "p0": Real parameter fixed in(COVARIANCE)
        => s.config.estimator.p0;
    /// initial estimate of 1/J
    VR_ALPHA_HAT0 = 112 "alpha_hat0": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.estimator.alpha_hat0;
    /// forgetting factor beta of eq. 23
    VR_FORGETTING = 113 "forgetting": Real parameter fixed ["1/s"] in(FORGETTING)
        => s.config.estimator.forgetting;
    /// lower projection bound of 1/J
    VR_ALPHA_MIN = 114 "alpha_min": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.estimator.alpha_min;
    /// upper projection bound of 1/J
    VR_ALPHA_MAX = 115 "alpha_max": Real parameter fixed ["1/kg.m2"] in(ALPHA)
        => s.config.estimator.alpha_max;
    /// altitude LQR state weight 1
    VR_ALTITUDE_Q_1 = 116 "altitude_q[1]": Real parameter fixed in(LQR_Q)
        => s.config.altitude.q[0];
    /// altitude LQR state weight 2
    VR_ALTITUDE_Q_2 = 117 "altitude_q[2]": Real parameter fixed in(LQR_Q)
        => s.config.altitude.q[1];
    /// altitude LQR state weight 3
    VR_ALTITUDE_Q_3 = 118 "altitude_q[3]": Real parameter fixed in(LQR_Q)
        => s.config.altitude.q[2];
    /// altitude LQR state weight 4
    VR_ALTITUDE_Q_4 = 119 "altitude_q[4]": Real parameter fixed in(LQR_Q)
        => s.config.altitude.q[3];
    /// altitude LQR input weight
    VR_ALTITUDE_R = 120 "altitude_r": Real parameter fixed in(LQR_R)
        => s.config.altitude.r;
    /// yaw LQR state weight 1
    VR_YAW_Q_1 = 121 "yaw_q[1]": Real parameter fixed in(LQR_Q)
        => s.config.yaw.q[0];
    /// yaw LQR state weight 2
    VR_YAW_Q_2 = 122 "yaw_q[2]": Real parameter fixed in(LQR_Q)
        => s.config.yaw.q[1];
    /// yaw LQR state weight 3
    VR_YAW_Q_3 = 123 "yaw_q[3]": Real parameter fixed in(LQR_Q)
        => s.config.yaw.q[2];
    /// yaw LQR state weight 4
    VR_YAW_Q_4 = 124 "yaw_q[4]": Real parameter fixed in(LQR_Q)
        => s.config.yaw.q[3];
    /// yaw LQR input weight
    VR_YAW_R = 125 "yaw_r": Real parameter fixed in(LQR_R)
        => s.config.yaw.r;
    /// outer loop position gain
    VR_KP = 126 "kp": Real parameter fixed in(OUTER_GAIN)
        => s.config.outer.kp;
    /// outer loop velocity gain
    VR_KD = 127 "kd": Real parameter fixed ["1/s"] in(OUTER_GAIN)
        => s.config.outer.kd;
    /// limit on the pitch and roll references
    VR_ANGLE_LIMIT = 128 "angle_limit": Real parameter fixed ["rad"] in(ANGLE_LIMIT)
        => s.config.outer.angle_limit;
    /// lower PWM limit
    VR_PWM_MIN = 129 "pwm_min": Real parameter fixed in(PWM)
        => s.config.pwm_min;
    /// upper PWM limit
    VR_PWM_MAX = 130 "pwm_max": Real parameter fixed in(PWM)
        => s.config.pwm_max;
    /// true: mixing adaptive; false: fixed candidate fixed_candidate
    VR_ADAPTIVE = 131 "adaptive": Boolean parameter fixed
        => s.config.adaptive;
    /// candidate used when adaptive = false (1-based)
    VR_FIXED_CANDIDATE = 132 "fixed_candidate": Integer parameter fixed in(1..=7)
        field("fixed_candidate")
        via get { s.config.fixed_candidate.min(i32::MAX as usize) as i32 }
        set |v| { s.config.fixed_candidate = v as usize };
    /// 0: follow the reference inputs; 1: built-in paper square
    VR_TRAJECTORY = 133 "trajectory": Integer parameter fixed in(0..=1)
        field("reference")
        via get { (s.config.reference == ReferenceSource::PaperSquare) as i32 }
        set |v| {
            s.config.reference =
                if v == 0 { ReferenceSource::Inputs } else { ReferenceSource::PaperSquare }
        };
    /// first corner x of the square
    VR_SQUARE_X0 = 134 "square_x0": Real parameter fixed ["m"] in(POSITION)
        => s.config.square.start[0];
    /// first corner y of the square
    VR_SQUARE_Y0 = 135 "square_y0": Real parameter fixed ["m"] in(POSITION)
        => s.config.square.start[1];
    /// side of the square
    VR_SQUARE_SIDE = 136 "square_side": Real parameter fixed ["m"] in(POSITION)
        => s.config.square.side;
    /// altitude reference of the square
    VR_SQUARE_ALTITUDE = 137 "square_altitude": Real parameter fixed ["m"] in(POSITION)
        => s.config.square.altitude;
    /// yaw reference of the square
    VR_SQUARE_YAW = 138 "square_yaw": Real parameter fixed ["rad"] in(ANGLE)
        => s.config.square.yaw;
    /// start time of leg 1
    VR_LEG_START_1 = 139 "leg_start[1]": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.square.leg_starts[0];
    /// start time of leg 2
    VR_LEG_START_2 = 140 "leg_start[2]": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.square.leg_starts[1];
    /// start time of leg 3
    VR_LEG_START_3 = 141 "leg_start[3]": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.square.leg_starts[2];
    /// start time of leg 4
    VR_LEG_START_4 = 142 "leg_start[4]": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.square.leg_starts[3];
    /// duration of each minimum-jerk leg
    VR_LEG_DURATION = 143 "leg_duration": Real parameter fixed ["s"] in(LEG_DURATION)
        => s.config.square.leg_duration;
    /// 0 (paper): the paper's continuous-time gains run sampled at sample_period, refused
    /// where a sampled loop is unstable or barely stable (Ts > ~1 ms); 1 (discrete): every
    /// fixed loop and candidate by discrete LQR on its axis sampled at sample_period
    VR_DESIGN = 144 "design": Integer parameter fixed in(0..=1)
        field("design")
        via get { (s.config.design == GainDesign::Discrete) as i32 }
        set |v| {
            s.config.design = if v == 0 { GainDesign::Paper } else { GainDesign::Discrete }
        };
    /// time from the measurement a command answers to the command acting on the plant (link,
    /// flight stack, ESCs); every loop is designed for it in whole samples, rounded up (0: none)
    VR_COMMAND_DELAY = 145 "command_delay": Real parameter fixed ["s"] in(COMMAND_DELAY)
        field("command_delay")
        via get {
            match s.config.command_delay {
                CommandDelay::Seconds(v) => v,
                CommandDelay::Auto => 0.0,
            }
        }
        set |v| { s.config.command_delay = CommandDelay::Seconds(v) };
    /// 0: the paper's least squares (eqs. 21-23); 1: instrumental variables, unbiased under
    /// sensor noise (instruments from a noise-free model loop on the reference, which must not
    /// depend on the measurements)
    VR_ESTIMATOR = 146 "estimator": Integer parameter fixed in(0..=1)
        field("estimator.method")
        via get { (s.config.estimator.method == EstimatorMethod::InstrumentalVariable) as i32 }
        set |v| {
            s.config.estimator.method = if v == 0 {
                EstimatorMethod::LeastSquares
            } else {
                EstimatorMethod::InstrumentalVariable
            }
        };
}
