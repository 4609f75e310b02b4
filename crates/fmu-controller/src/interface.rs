//! The interface of `MixingAdaptiveController`: every variable, declared once. The committed
//! `modelDescription/MixingAdaptiveController.xml` is written from these declarations
//! (`fmi2-description`, checked by the test `committed_model_description_is_current`).

use mixing_adaptive::config::{
    CandidateDesign, CommandDelay, EstimatorMethod, GainDesign, ReferenceSource,
};
use mixing_adaptive::limits::*;

use super::ControllerFmu;

fmi2::declare! {
    /// Mixing adaptive controller for the Quanser Qball-X4 quadrotor (Büyükkabasakal et al., ECC
    /// 2015): seven LQR candidate pitch/roll controllers blended by bump functions of a
    /// least-squares estimate of 1/J, fixed LQR altitude and yaw loops, an outer position loop, PWM
    /// outputs u1..u4 (eq. 5). Sample-and-hold on the grid startTime + k*sample_period: a
    /// communication step runs every sample inside it on the inputs held at its start. trajectory =
    /// 1 flies the paper's square.
    model ControllerFmu("MixingAdaptiveController") as s, config s.config,
        experiment(0.0, 93.0, 0.001),
        guid_from("../../../modelDescription/MixingAdaptiveController.xml"),
        exported(on_parameter_set = refresh_preview),
        fmi3_arrays(feature = "fmi3-arrays");

    /// what the initial PWM and altitude commands depend on: the hover thrust m g / K
    set HOVER = [VR_K, VR_M, VR_G];
    /// what the initial mixing weights depend on: the subsets, the initial estimate and the
    /// candidate selection
    set MIXING = [VR_OMEGA_MIN, VR_OMEGA_MAX, VR_ALPHA_HAT0, VR_ADAPTIVE, VR_FIXED_CANDIDATE];
    /// the timing of the built-in square, which every horizontal reference in force follows
    set SQUARE_LEGS = [VR_SQUARE_SIDE, VR_LEG_START, VR_LEG_DURATION];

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
        after[HOVER]
        => s.controller.output().pwm[0];
    /// PWM command of rotor 2 (eq. 5, saturated)
    VR_U2 = 22 "u2": Real output discrete
        after[HOVER]
        => s.controller.output().pwm[1];
    /// PWM command of rotor 3 (eq. 5, saturated)
    VR_U3 = 23 "u3": Real output discrete
        after[HOVER]
        => s.controller.output().pwm[2];
    /// PWM command of rotor 4 (eq. 5, saturated)
    VR_U4 = 24 "u4": Real output discrete
        after[HOVER]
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
        after[HOVER]
        => s.controller.output().u_z;
    /// virtual yaw input
    VR_U_PSI = 32 "u_psi": Real output discrete
        after[]
        => s.controller.output().u_psi;
    /// x reference in force
    VR_X_REF_ACTIVE = 33 "x_ref_active": Real output discrete ["m"]
        after[VR_X_REF, VR_TRAJECTORY, VR_SQUARE_X0, SQUARE_LEGS]
        => s.active().x;
    /// y reference in force
    VR_Y_REF_ACTIVE = 34 "y_ref_active": Real output discrete ["m"]
        after[VR_Y_REF, VR_TRAJECTORY, VR_SQUARE_Y0, SQUARE_LEGS]
        => s.active().y;
    /// altitude reference in force
    VR_Z_REF_ACTIVE = 35 "z_ref_active": Real output discrete ["m"]
        after[VR_Z_REF, VR_TRAJECTORY, VR_SQUARE_ALTITUDE]
        => s.active().z;
    /// yaw reference in force
    VR_PSI_REF_ACTIVE = 36 "psi_ref_active": Real output discrete ["rad"]
        after[VR_PSI_REF, VR_TRAJECTORY, VR_SQUARE_YAW]
        => s.active().psi;
    /// mixing weight of candidate {n}, pitch
    VR_BETA_PITCH[7] = 37 "beta_pitch": Real output discrete
        after[MIXING]
        => s.controller.output().beta_pitch[i];
    /// mixing weight of candidate {n}, roll
    VR_BETA_ROLL[7] = 44 "beta_roll": Real output discrete
        after[MIXING]
        => s.controller.output().beta_roll[i];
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
    arrays[7] = 62 {
        /// lower bound of subset {n} of 1/J
        VR_OMEGA_MIN "Omega_min": Real parameter fixed ["1/kg.m2"] in(ALPHA)
            => s.config.subsets[i][0];
        /// upper bound of subset {n} of 1/J
        VR_OMEGA_MAX "Omega_max": Real parameter fixed ["1/kg.m2"] in(ALPHA)
            => s.config.subsets[i][1];
    }
    /// 0: candidate gains from the k_* parameters (Table I); 1: LQR at each subset centre with
    /// candidate_q, candidate_r
    VR_CANDIDATE_DESIGN = 76 "candidate_design": Integer parameter fixed in(0..=1)
        field("candidate_design")
        via get { (s.config.candidate_design == CandidateDesign::Lqr) as i32 }
        set |v| {
            s.config.candidate_design =
                if v == 0 { CandidateDesign::Table } else { CandidateDesign::Lqr }
        };
    arrays[7] = 77 {
        /// candidate {n} gain on the integral state (Table I, state order)
        VR_K_INT "k_int": Real parameter fixed in(GAIN) => s.config.candidate_gains[i][0];
        /// candidate {n} gain on the error state (Table I, state order)
        VR_K_ERR "k_err": Real parameter fixed in(GAIN) => s.config.candidate_gains[i][1];
        /// candidate {n} gain on the rate state (Table I, state order)
        VR_K_RATE "k_rate": Real parameter fixed in(GAIN) => s.config.candidate_gains[i][2];
        /// candidate {n} gain on the actuator state state (Table I, state order)
        VR_K_V "k_v": Real parameter fixed in(GAIN) => s.config.candidate_gains[i][3];
    }
    /// LQR state weight {n} for synthesised candidates
    VR_CANDIDATE_Q[4] = 105 "candidate_q": Real parameter fixed in(LQR_Q)
        => s.config.candidate_q[i];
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
    /// altitude LQR state weight {n}
    VR_ALTITUDE_Q[4] = 116 "altitude_q": Real parameter fixed in(LQR_Q)
        => s.config.altitude.q[i];
    /// altitude LQR input weight
    VR_ALTITUDE_R = 120 "altitude_r": Real parameter fixed in(LQR_R)
        => s.config.altitude.r;
    /// yaw LQR state weight {n}
    VR_YAW_Q[4] = 121 "yaw_q": Real parameter fixed in(LQR_Q)
        => s.config.yaw.q[i];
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
    /// start time of leg {n}
    VR_LEG_START[4] = 139 "leg_start": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.square.leg_starts[i];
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
    /// the longest command delay, s (whole samples of sample_period), at which every loop of
    /// the design is stable, for every delay from none up to it: a host that measures its
    /// command delay fails safe beyond it
    VR_DELAY_MARGIN = 147 "delay_margin": Real calculatedParameter fixed ["s"]
        => s.delay_margin();
}
