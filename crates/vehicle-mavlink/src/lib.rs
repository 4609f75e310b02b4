//! The MAVLink vehicle of mac-adapter: MAVLink 2 (common dialect) to and from the adapter's
//! vehicle interface ([`mac_adapter_core::vehicle::Vehicle`]), over UDP or a serial line.
//!
//! - [`protocol`]: the MAVLink vehicle ([`protocol::mavlink_vehicle`]), its frames, signing,
//!   operator authority, and the frame sizes of the serial line's bandwidth check
//! - [`transport`]: MAVLink frames over UDP ([`transport::udp`]) or a serial line
//!   ([`transport::serial`], [`transport::stream_framer`])
//!
//! It does not decide anything about the flight (safety, control: mac-adapter-core) and does
//! not run the loop (mac-adapter). Its configuration tables are mac-adapter-core's
//! ([`mac_adapter_core::config::MavlinkConfig`], [`mac_adapter_core::config::SerialConfig`]).

#![deny(rustdoc::broken_intra_doc_links)]

pub mod protocol;
pub mod transport;
