//! The interface of `WindDisturbance`: every variable, declared once. The committed
//! `modelDescription/WindDisturbance.xml` is written from these declarations (`fmi2-description`,
//! checked by the test `committed_model_description_is_current`).

use mixing_adaptive::limits::*;

use super::WindFmu;

fmi2::declare! {
    /// Wind in the world frame (x, y, z up): steady wind, Dryden turbulence in the low-altitude
    /// forms of MIL-F-8785C / MIL-HDBK-1797 (scale lengths and intensities from the altitude
    /// input z and the wind speed at 6 m, W20; light/moderate/severe = W20 of 15/30/45 kn;
    /// seeded ChaCha8 white noise, exact sampled discretisation) and discrete 1-cos gusts per
    /// axis. Samples on a fixed grid of sample_period from the start time; the outputs after a
    /// step are the sample at its end. Gust start times count from the start time.
    model WindFmu("WindDisturbance") as s, config s.config, experiment(0.0, 10.0, 0.001),
        guid_from("../../../modelDescription/WindDisturbance.xml"),
        exported(on_parameter_set = preview);

    /// altitude of the vehicle (the plant output z): sets the Dryden scales, held in
    /// [10, 1000] ft
    VR_Z = 1 "z": Real input continuous ["m"] in(POSITION) => s.z;
    /// air velocity along x (world frame)
    VR_WIND_X = 2 "wind_x": Real output continuous ["m/s"]
        after[VR_Z, VR_STEADY_X, VR_TURBULENCE_LEVEL, VR_W20, VR_HEADING, VR_SEED,
            VR_SAMPLE_PERIOD, VR_GUST_X_AMPLITUDE, VR_GUST_X_DURATION, VR_GUST_X_START]
        => s.velocity()?[0];
    /// air velocity along y (world frame)
    VR_WIND_Y = 3 "wind_y": Real output continuous ["m/s"]
        after[VR_Z, VR_STEADY_Y, VR_TURBULENCE_LEVEL, VR_W20, VR_HEADING, VR_SEED,
            VR_SAMPLE_PERIOD, VR_GUST_Y_AMPLITUDE, VR_GUST_Y_DURATION, VR_GUST_Y_START]
        => s.velocity()?[1];
    /// air velocity along z (world frame)
    VR_WIND_Z = 4 "wind_z": Real output continuous ["m/s"]
        after[VR_Z, VR_STEADY_Z, VR_TURBULENCE_LEVEL, VR_W20, VR_HEADING, VR_SEED,
            VR_SAMPLE_PERIOD, VR_GUST_Z_AMPLITUDE, VR_GUST_Z_DURATION, VR_GUST_Z_START]
        => s.velocity()?[2];
    /// steady wind along x
    VR_STEADY_X = 5 "steady_x": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.steady[0];
    /// steady wind along y
    VR_STEADY_Y = 6 "steady_y": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.steady[1];
    /// steady wind along z
    VR_STEADY_Z = 7 "steady_z": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.steady[2];
    /// 0: W20 = w20; 1, 2, 3: light, moderate, severe (W20 = 15, 30, 45 kn)
    VR_TURBULENCE_LEVEL = 8 "turbulence_level": Integer parameter fixed in(0..=3)
        => s.config.turbulence_level;
    /// wind speed at 6 m for turbulence_level = 0 (0 = no turbulence)
    VR_W20 = 9 "w20": Real parameter fixed ["m/s"] in(W20) => s.config.w20;
    /// direction of the turbulence longitudinal axis in the x-y plane, from +x
    VR_HEADING = 10 "heading": Real parameter fixed ["rad"] in(ANGLE) => s.config.heading;
    /// seed of the turbulence white noise
    VR_SEED = 11 "seed": Integer parameter fixed => s.seed;
    /// sample period of the wind
    VR_SAMPLE_PERIOD = 12 "sample_period": Real parameter fixed ["s"] in(SAMPLE_PERIOD)
        => s.config.sample_period;
    /// peak of the 1-cos gust along x (0 = none)
    VR_GUST_X_AMPLITUDE = 13 "gust_x_amplitude": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.gusts[0].amplitude;
    /// duration of the 1-cos gust along x
    VR_GUST_X_DURATION = 14 "gust_x_duration": Real parameter fixed ["s"] in(GUST_DURATION)
        => s.config.gusts[0].duration;
    /// start of the 1-cos gust along x, from the start time
    VR_GUST_X_START = 15 "gust_x_start": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.gusts[0].start;
    /// peak of the 1-cos gust along y (0 = none)
    VR_GUST_Y_AMPLITUDE = 16 "gust_y_amplitude": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.gusts[1].amplitude;
    /// duration of the 1-cos gust along y
    VR_GUST_Y_DURATION = 17 "gust_y_duration": Real parameter fixed ["s"] in(GUST_DURATION)
        => s.config.gusts[1].duration;
    /// start of the 1-cos gust along y, from the start time
    VR_GUST_Y_START = 18 "gust_y_start": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.gusts[1].start;
    /// peak of the 1-cos gust along z (0 = none)
    VR_GUST_Z_AMPLITUDE = 19 "gust_z_amplitude": Real parameter fixed ["m/s"] in(WIND_SPEED)
        => s.config.gusts[2].amplitude;
    /// duration of the 1-cos gust along z
    VR_GUST_Z_DURATION = 20 "gust_z_duration": Real parameter fixed ["s"] in(GUST_DURATION)
        => s.config.gusts[2].duration;
    /// start of the 1-cos gust along z, from the start time
    VR_GUST_Z_START = 21 "gust_z_start": Real parameter fixed ["s"] in(TRAJECTORY_TIME)
        => s.config.gusts[2].start;
}
