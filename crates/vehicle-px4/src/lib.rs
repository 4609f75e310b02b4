//! PX4 backend of the hardware adapter: direct motor control in offboard mode over PX4's
//! uXRCE-DDS bridge, speaking its topics as a ROS 2 node would (rustdds underneath).
//!
//! - [`msgs`]: px4_msgs layouts (pinned version); [`topics`]: names and QoS of the bridge
//! - [`convert`]: odometry → core measurements, PWM → ActuatorMotors
//! - [`bridge`]: the DDS thread (lock-free hand-over to the loop, the proof of life)
//! - [`trust`]: the one writer taken on each topic read; any other is refused
//! - [`timesync`]: which of PX4's timesync statuses are round trips to take
//! - [`vehicle`]: [`Px4Vehicle`], the `mac_adapter_core::vehicle::Vehicle`; [`config`]: `[px4]`
//! - [`file`](mod@file): the mac-px4 binary's configuration file (the adapter's sections plus `[px4]`)

#![deny(rustdoc::broken_intra_doc_links)]

pub mod bridge;
pub mod config;
pub mod convert;
pub mod file;
pub mod msgs;
pub mod timesync;
pub mod topics;
pub mod trust;
pub mod vehicle;

pub use config::Px4Config;
pub use vehicle::Px4Vehicle;
