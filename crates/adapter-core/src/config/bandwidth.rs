//! The start-up bandwidth check of a serial link: the periodic traffic each way (the state
//! message at the loop rate and a 1 Hz heartbeat in; the actuator message at the loop rate and
//! our heartbeat out), at the largest MAVLink 2 frame of each message and 10 bits per byte
//! (8N1), must fit within `vehicle.serial.max_load` of the baud rate. It refuses, with the
//! numbers, rather than warns: a line that cannot carry the stream delivers stale state.

use super::mavlink::SIGNATURE_LEN;
use super::{AdapterConfig, FieldError, MeasurementSource};

/// Bits on the line per byte: start, 8 data, stop.
pub const BITS_PER_BYTE: f64 = 10.0;
/// MAVLink 2 header (with STX) and CRC around the payload; a signature, when signing is on,
/// adds [`SIGNATURE_LEN`].
pub const FRAME_OVERHEAD: usize = 12;
/// The vehicle's heartbeat rate assumed for the inbound direction, Hz.
const VEHICLE_HEARTBEAT_HZ: f64 = 1.0;

/// The largest MAVLink 2 payloads of the periodic messages (common dialect, extensions
/// included), bytes. vehicle-mavlink checks them against the `mavlink` crate's message
/// definitions.
pub mod payload {
    pub const HEARTBEAT: usize = 9;
    pub const ODOMETRY: usize = 233;
    pub const HIL_STATE_QUATERNION: usize = 64;
    pub const HIL_ACTUATOR_CONTROLS: usize = 81;
}

/// The largest MAVLink 2 frame of a payload of `payload` bytes (not truncated), bytes.
pub const fn frame_bytes(payload: usize) -> usize {
    payload + FRAME_OVERHEAD
}

/// One periodic stream on the line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stream {
    pub name: &'static str,
    pub rate_hz: f64,
    pub frame_bytes: usize,
}

impl Stream {
    pub fn bits_per_s(&self) -> f64 {
        self.rate_hz * self.frame_bytes as f64 * BITS_PER_BYTE
    }
}

/// The periodic traffic of `cfg`: (vehicle → adapter, adapter → vehicle); the first stream of
/// each direction is the one at the loop rate.
pub fn streams(cfg: &AdapterConfig) -> ([Stream; 2], [Stream; 2]) {
    let rate = 1.0 / cfg.sample_period();
    let heartbeat = frame_bytes(payload::HEARTBEAT);
    let state = match cfg.vehicle.mavlink.source {
        MeasurementSource::Odometry => Stream {
            name: "ODOMETRY",
            rate_hz: rate,
            frame_bytes: frame_bytes(payload::ODOMETRY),
        },
        MeasurementSource::HilStateQuaternion => Stream {
            name: "HIL_STATE_QUATERNION",
            rate_hz: rate,
            frame_bytes: frame_bytes(payload::HIL_STATE_QUATERNION),
        },
    };
    let inbound = [
        state,
        Stream {
            name: "HEARTBEAT",
            rate_hz: VEHICLE_HEARTBEAT_HZ,
            frame_bytes: heartbeat,
        },
    ];
    let outbound = [
        Stream {
            name: "HIL_ACTUATOR_CONTROLS",
            rate_hz: rate,
            frame_bytes: frame_bytes(payload::HIL_ACTUATOR_CONTROLS),
        },
        Stream {
            name: "HEARTBEAT",
            rate_hz: 1.0 / cfg.vehicle.mavlink.heartbeat_period_s,
            frame_bytes: heartbeat,
        },
    ];
    // Signed, every frame is longer (counted both ways: the vehicle should sign too).
    let signature = if cfg.vehicle.mavlink.signing.is_some() {
        SIGNATURE_LEN
    } else {
        0
    };
    let signed = |s: Stream| Stream {
        frame_bytes: s.frame_bytes + signature,
        ..s
    };
    (inbound.map(signed), outbound.map(signed))
}

/// Refuses a serial configuration whose traffic does not fit, naming the direction, the
/// streams, the load and what would fit.
pub fn check(cfg: &AdapterConfig) -> Result<(), FieldError> {
    let baud = cfg.vehicle.serial.baud as f64;
    let max_load = cfg.vehicle.serial.max_load;
    let (inbound, outbound) = streams(cfg);
    for (direction, streams) in [
        ("vehicle → adapter", inbound),
        ("adapter → vehicle", outbound),
    ] {
        let bits: f64 = streams.iter().map(Stream::bits_per_s).sum();
        let load = bits / baud;
        if load > max_load {
            let [main, other] = streams;
            let room = max_load * baud - other.bits_per_s();
            let max_rate = (room / (main.frame_bytes as f64 * BITS_PER_BYTE)).floor();
            let min_baud = (bits / max_load).ceil();
            return Err(FieldError {
                field: "vehicle.serial.baud".into(),
                message: format!(
                    "{baud} baud cannot carry {direction}: {} {} B at {} Hz + {} {} B at {} Hz \
                     × {BITS_PER_BYTE} bit/B = {bits:.0} bit/s = {:.1} % of the line, above \
                     vehicle.serial.max_load = {:.0} %; it fits at ≤ {max_rate} Hz \
                     (controller.sample_period ≥ {:.6} s) or ≥ {min_baud} baud",
                    main.name,
                    main.frame_bytes,
                    main.rate_hz,
                    other.name,
                    other.frame_bytes,
                    other.rate_hz,
                    100.0 * load,
                    100.0 * max_load,
                    1.0 / max_rate,
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_frames_count_their_13_signature_bytes() {
        let mut cfg = AdapterConfig::default();
        let plain = streams(&cfg);
        cfg.vehicle.mavlink.signing = Some(super::super::SigningConfig {
            key_file: "k".into(),
            link_id: 0,
            accept_unsigned_telemetry: false,
            timestamp_file: None,
        });
        let signed = streams(&cfg);
        for (p, s) in plain
            .0
            .iter()
            .chain(&plain.1)
            .zip(signed.0.iter().chain(&signed.1))
        {
            assert_eq!(s.frame_bytes, p.frame_bytes + 13, "{}", p.name);
        }
    }
}
