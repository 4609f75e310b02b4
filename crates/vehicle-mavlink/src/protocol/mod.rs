//! MAVLink 2 (common dialect), the protocol between the adapter and a MAVLink vehicle: the
//! vehicle backend, the frame conversion, message signing, who may command the adapter, which
//! TIMESYNC answers are round trips of ours, and whether a serial line carries the traffic.

pub mod authority;
pub mod bandwidth;
pub mod frames;
pub mod mavlink_vehicle;
pub mod signing;
pub mod timesync;
