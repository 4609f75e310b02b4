//! The interface of `QuadrotorPlant`: every variable, declared once. The committed
//! `modelDescription/QuadrotorPlant.xml` is written from these declarations (`fmi2-description`,
//! checked by the test `committed_model_description_is_current`).

use mixing_adaptive::limits::*;

use super::PlantFmu;

fmi2::declare! {
    /// Nonlinear Qball-X4 quadrotor (eq. 2; eq. 1's coupling and drag terms as options) with
    /// first-order actuators (eq. 3), integrated by RK4 sub-steps of at most max_substep. Inputs
    /// u1..u4 (PWM) are held over each communication step. Optional seeded measurement noise.
    model PlantFmu("QuadrotorPlant") as s, config s.config, experiment(0.0, 93.0, 0.001),
        guid_from("../../../modelDescription/QuadrotorPlant.xml"),
        exported(on_parameter_set = rebuild_preview);

    /// what every measured output also depends on: the measurement noise
    set NOISE = [VR_NOISE_SEED, VR_NOISE_POSITION_STD, VR_NOISE_VELOCITY_STD, VR_NOISE_ANGLE_STD,
        VR_NOISE_RATE_STD];
    /// what the initial thrusts depend on when they start at the hover thrust m g / 4
    set HOVER = [VR_START_IN_HOVER, VR_M, VR_G];

    /// PWM command of rotor 1
    VR_U1 = 1 "u1": Real input continuous in(PWM)
        => s.u[0];
    /// PWM command of rotor 2
    VR_U2 = 2 "u2": Real input continuous in(PWM)
        => s.u[1];
    /// PWM command of rotor 3
    VR_U3 = 3 "u3": Real input continuous in(PWM)
        => s.u[2];
    /// PWM command of rotor 4
    VR_U4 = 4 "u4": Real input continuous in(PWM)
        => s.u[3];
    /// x position (world, z up)
    VR_X = 5 "x": Real output continuous ["m"]
        after[VR_X0, NOISE]
        => s.measured()?.x;
    /// y position
    VR_Y = 6 "y": Real output continuous ["m"]
        after[VR_Y0, NOISE]
        => s.measured()?.y;
    /// altitude
    VR_Z = 7 "z": Real output continuous ["m"]
        after[VR_Z0, NOISE]
        => s.measured()?.z;
    /// x velocity
    VR_VX = 8 "vx": Real output continuous ["m/s"]
        after[VR_VX0, NOISE]
        => s.measured()?.vx;
    /// y velocity
    VR_VY = 9 "vy": Real output continuous ["m/s"]
        after[VR_VY0, NOISE]
        => s.measured()?.vy;
    /// z velocity
    VR_VZ = 10 "vz": Real output continuous ["m/s"]
        after[VR_VZ0, NOISE]
        => s.measured()?.vz;
    /// pitch angle
    VR_THETA = 11 "theta": Real output continuous ["rad"]
        after[VR_THETA0, NOISE]
        => s.measured()?.theta;
    /// roll angle
    VR_PHI = 12 "phi": Real output continuous ["rad"]
        after[VR_PHI0, NOISE]
        => s.measured()?.phi;
    /// yaw angle
    VR_PSI = 13 "psi": Real output continuous ["rad"]
        after[VR_PSI0, NOISE]
        => s.measured()?.psi;
    /// pitch rate
    VR_THETA_DOT = 14 "theta_dot": Real output continuous ["rad/s"]
        after[VR_THETA_DOT0, NOISE]
        => s.measured()?.theta_dot;
    /// roll rate
    VR_PHI_DOT = 15 "phi_dot": Real output continuous ["rad/s"]
        after[VR_PHI_DOT0, NOISE]
        => s.measured()?.phi_dot;
    /// yaw rate
    VR_PSI_DOT = 16 "psi_dot": Real output continuous ["rad/s"]
        after[VR_PSI_DOT0, NOISE]
        => s.measured()?.psi_dot;
    /// thrust of rotor 1
    VR_T1 = 17 "T1": Real output continuous ["N"]
        after[HOVER, VR_T1_0]
        => s.thrusts()?[0];
    /// thrust of rotor 2
    VR_T2 = 18 "T2": Real output continuous ["N"]
        after[HOVER, VR_T2_0]
        => s.thrusts()?[1];
    /// thrust of rotor 3
    VR_T3 = 19 "T3": Real output continuous ["N"]
        after[HOVER, VR_T3_0]
        => s.thrusts()?[2];
    /// thrust of rotor 4
    VR_T4 = 20 "T4": Real output continuous ["N"]
        after[HOVER, VR_T4_0]
        => s.thrusts()?[3];
    /// true pitch inertia
    VR_JX = 21 "Jx": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jx;
    /// true roll inertia
    VR_JY = 22 "Jy": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jy;
    /// true yaw inertia
    VR_JZ = 23 "Jz": Real parameter fixed ["kg.m2"] in(INERTIA)
        => s.config.vehicle.jz;
    /// actuator gain (N per unit PWM)
    VR_K = 24 "K": Real parameter fixed ["N"] in(THRUST_GAIN)
        => s.config.vehicle.k_thrust;
    /// thrust-to-moment gain
    VR_K_PSI = 25 "K_psi": Real parameter fixed in(YAW_GAIN)
        => s.config.vehicle.k_yaw;
    /// actuator bandwidth
    VR_W = 26 "w": Real parameter fixed ["rad/s"] in(BANDWIDTH)
        => s.config.vehicle.w;
    /// arm length
    VR_L = 27 "l": Real parameter fixed ["m"] in(ARM_LENGTH)
        => s.config.vehicle.l;
    /// mass
    VR_M = 28 "m": Real parameter fixed ["kg"] in(MASS)
        => s.config.vehicle.m;
    /// gravity
    VR_G = 29 "g": Real parameter fixed ["m/s2"] in(GRAVITY)
        => s.config.vehicle.g;
    /// include eq. 1's gyroscopic/inertial coupling terms
    VR_INERTIAL_COUPLING = 30 "inertial_coupling": Boolean parameter fixed
        => s.config.options.inertial_coupling;
    /// drag coefficient on the theta rate (eq. 1; 0 = off)
    VR_D_THETA = 31 "d_theta": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[0];
    /// drag coefficient on the phi rate (eq. 1; 0 = off)
    VR_D_PHI = 32 "d_phi": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[1];
    /// drag coefficient on the psi rate (eq. 1; 0 = off)
    VR_D_PSI = 33 "d_psi": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[2];
    /// drag coefficient on the x rate (eq. 1; 0 = off)
    VR_D_X = 34 "d_x": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[3];
    /// drag coefficient on the y rate (eq. 1; 0 = off)
    VR_D_Y = 35 "d_y": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[4];
    /// drag coefficient on the z rate (eq. 1; 0 = off)
    VR_D_Z = 36 "d_z": Real parameter fixed ["1/s"] in(DRAG)
        => s.config.options.drag[5];
    /// initial x position (world, z up)
    VR_X0 = 37 "x0": Real parameter fixed ["m"] in(POSITION)
        => s.config.initial.position[0];
    /// initial y position
    VR_Y0 = 38 "y0": Real parameter fixed ["m"] in(POSITION)
        => s.config.initial.position[1];
    /// initial altitude
    VR_Z0 = 39 "z0": Real parameter fixed ["m"] in(POSITION)
        => s.config.initial.position[2];
    /// initial x velocity
    VR_VX0 = 40 "vx0": Real parameter fixed ["m/s"] in(VELOCITY)
        => s.config.initial.velocity[0];
    /// initial y velocity
    VR_VY0 = 41 "vy0": Real parameter fixed ["m/s"] in(VELOCITY)
        => s.config.initial.velocity[1];
    /// initial z velocity
    VR_VZ0 = 42 "vz0": Real parameter fixed ["m/s"] in(VELOCITY)
        => s.config.initial.velocity[2];
    /// initial pitch angle
    VR_THETA0 = 43 "theta0": Real parameter fixed ["rad"] in(ANGLE)
        => s.config.initial.attitude[0];
    /// initial roll angle
    VR_PHI0 = 44 "phi0": Real parameter fixed ["rad"] in(ANGLE)
        => s.config.initial.attitude[1];
    /// initial yaw angle
    VR_PSI0 = 45 "psi0": Real parameter fixed ["rad"] in(ANGLE)
        => s.config.initial.attitude[2];
    /// initial pitch rate
    VR_THETA_DOT0 = 46 "theta_dot0": Real parameter fixed ["rad/s"] in(RATE)
        => s.config.initial.rates[0];
    /// initial roll rate
    VR_PHI_DOT0 = 47 "phi_dot0": Real parameter fixed ["rad/s"] in(RATE)
        => s.config.initial.rates[1];
    /// initial yaw rate
    VR_PSI_DOT0 = 48 "psi_dot0": Real parameter fixed ["rad/s"] in(RATE)
        => s.config.initial.rates[2];
    /// true: initial thrusts m g / 4; false: T1_0..T4_0
    VR_START_IN_HOVER = 49 "start_in_hover": Boolean parameter fixed
        => s.start_in_hover;
    /// initial thrust of rotor 1 (when start_in_hover = false)
    VR_T1_0 = 50 "T1_0": Real parameter fixed ["N"] in(THRUST)
        field("initial.thrust[0]")
        => s.initial_thrust[0];
    /// initial thrust of rotor 2 (when start_in_hover = false)
    VR_T2_0 = 51 "T2_0": Real parameter fixed ["N"] in(THRUST)
        field("initial.thrust[1]")
        => s.initial_thrust[1];
    /// initial thrust of rotor 3 (when start_in_hover = false)
    VR_T3_0 = 52 "T3_0": Real parameter fixed ["N"] in(THRUST)
        field("initial.thrust[2]")
        => s.initial_thrust[2];
    /// initial thrust of rotor 4 (when start_in_hover = false)
    VR_T4_0 = 53 "T4_0": Real parameter fixed ["N"] in(THRUST)
        field("initial.thrust[3]")
        => s.initial_thrust[3];
    /// longest RK4 sub-step
    VR_MAX_SUBSTEP = 54 "max_substep": Real parameter fixed ["s"] in(MAX_SUBSTEP)
        => s.config.max_substep;
    /// seed of the measurement noise
    VR_NOISE_SEED = 55 "noise_seed": Integer parameter fixed
        => s.noise_seed;
    /// standard deviation of the position measurement noise
    VR_NOISE_POSITION_STD = 56 "noise_position_std": Real parameter fixed ["m"]
        in(NOISE_POSITION_STD)
        => s.config.noise.position_std;
    /// standard deviation of the velocity measurement noise
    VR_NOISE_VELOCITY_STD = 57 "noise_velocity_std": Real parameter fixed ["m/s"]
        in(NOISE_VELOCITY_STD)
        => s.config.noise.velocity_std;
    /// standard deviation of the angle measurement noise
    VR_NOISE_ANGLE_STD = 58 "noise_angle_std": Real parameter fixed ["rad"] in(NOISE_ANGLE_STD)
        => s.config.noise.angle_std;
    /// standard deviation of the rate measurement noise
    VR_NOISE_RATE_STD = 59 "noise_rate_std": Real parameter fixed ["rad/s"] in(NOISE_RATE_STD)
        => s.config.noise.rate_std;
    /// air velocity along x (world frame); the translational drag acts on the airspeed (v - wind)
    VR_WIND_X = 60 "wind_x": Real input continuous ["m/s"] in(VELOCITY)
        => s.wind[0];
    /// air velocity along y (world frame); the translational drag acts on the airspeed (v - wind)
    VR_WIND_Y = 61 "wind_y": Real input continuous ["m/s"] in(VELOCITY)
        => s.wind[1];
    /// air velocity along z (world frame); the translational drag acts on the airspeed (v - wind)
    VR_WIND_Z = 62 "wind_z": Real input continuous ["m/s"] in(VELOCITY)
        => s.wind[2];
    /// each PWM command acts this long after it is given (link, flight stack, ESCs), from the
    /// first communication step that starts then; hover until the first arrives (0: at once)
    VR_COMMAND_DELAY = 63 "command_delay": Real parameter fixed ["s"] in(COMMAND_DELAY)
        => s.config.command_delay;
}
