//! The messages between the adapter and the FMU host: fixed-size arrays of 64-bit words, one
//! message a datagram of a `SOCK_SEQPACKET` pair. Encoding and decoding work in buffers the
//! caller owns (no allocation); the adapter checks every reply it decodes, since the host runs
//! the FMU's code and may answer anything.

use mixing_adaptive::control::mixing::MAX_CANDIDATES;
use mixing_adaptive::{ControllerOutput, Measurements, References};

/// What the adapter asks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    /// One period: the measurements, the references and the descent's collective, if any.
    Step {
        measured: Measurements,
        given: References,
        collective: Option<f64>,
    },
    /// The most delay the design stands, looked for up to `scan` samples past its own.
    Margin { scan: usize },
    /// Instantiate anew for `delay_samples` of command delay (before the first arm).
    Redesign { delay_samples: usize },
}

/// Words of a request: kind, sequence, 12 measurements, 8 references, collective flag, value.
pub const REQUEST_WORDS: usize = 24;
/// Bytes of a request datagram.
pub const REQUEST_BYTES: usize = 8 * REQUEST_WORDS;

const KIND_STEP: u64 = 1;
const KIND_MARGIN: u64 = 2;
const KIND_REDESIGN: u64 = 3;

/// The words of a [`ControllerOutput`].
const OUTPUT_WORDS: usize = 13 + 2 * MAX_CANDIDATES;
/// Reply words: kind, sequence, three scalars, the controller's time, the output.
const REPLY_HEAD: usize = 6;
/// The longest message text a reply carries, bytes (a longer one is cut at a char boundary).
pub const TEXT_BYTES: usize = 1024;
/// Bytes of a reply datagram: the words, the text's length, the text.
pub const REPLY_BYTES: usize = 8 * (REPLY_HEAD + OUTPUT_WORDS + 1) + TEXT_BYTES;

/// What the host answers. Texts are borrowed from the buffer they were decoded from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reply<'a> {
    /// The FMU loaded, checked, timed and initialised (or instantiated anew).
    Loaded {
        step_p99_s: f64,
        candidates: usize,
        delay_samples: usize,
        time: f64,
        output: &'a ControllerOutput,
    },
    /// A period done.
    Stepped {
        time: f64,
        output: &'a ControllerOutput,
    },
    Margin {
        samples: usize,
    },
    /// The FMU failed a period: its message. The host is killed after it.
    Failed {
        message: &'a str,
    },
    /// The FMU was refused before arming: the field and the message.
    Refused {
        field: &'a str,
        message: &'a str,
    },
}

const KIND_LOADED: u64 = 11;
const KIND_STEPPED: u64 = 12;
const KIND_MARGIN_REPLY: u64 = 13;
const KIND_FAILED: u64 = 14;
const KIND_REFUSED: u64 = 15;

fn put(buf: &mut [u8], i: usize, w: u64) {
    buf[8 * i..8 * i + 8].copy_from_slice(&w.to_ne_bytes());
}

fn putf(buf: &mut [u8], i: usize, x: f64) {
    put(buf, i, x.to_bits());
}

fn get(buf: &[u8], i: usize) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&buf[8 * i..8 * i + 8]);
    u64::from_ne_bytes(w)
}

fn getf(buf: &[u8], i: usize) -> f64 {
    f64::from_bits(get(buf, i))
}

/// Writes `r` with sequence number `seq` into `buf`.
pub fn encode_request(r: &Request, seq: u64, buf: &mut [u8; REQUEST_BYTES]) {
    buf.fill(0);
    put(buf, 1, seq);
    match *r {
        Request::Step {
            measured,
            given,
            collective,
        } => {
            put(buf, 0, KIND_STEP);
            for (i, x) in measured.to_array().iter().enumerate() {
                putf(buf, 2 + i, *x);
            }
            let refs = [
                given.x, given.y, given.z, given.psi, given.vx, given.vy, given.ax, given.ay,
            ];
            for (i, x) in refs.iter().enumerate() {
                putf(buf, 14 + i, *x);
            }
            put(buf, 22, u64::from(collective.is_some()));
            putf(buf, 23, collective.unwrap_or(0.0));
        }
        Request::Margin { scan } => {
            put(buf, 0, KIND_MARGIN);
            put(buf, 2, scan as u64);
        }
        Request::Redesign { delay_samples } => {
            put(buf, 0, KIND_REDESIGN);
            put(buf, 2, delay_samples as u64);
        }
    }
}

/// A request and its sequence number; `None` for a datagram that is not one.
pub fn decode_request(buf: &[u8]) -> Option<(Request, u64)> {
    if buf.len() != REQUEST_BYTES {
        return None;
    }
    let seq = get(buf, 1);
    let r = match get(buf, 0) {
        KIND_STEP => {
            let mut m = [0.0; 12];
            for (i, x) in m.iter_mut().enumerate() {
                *x = getf(buf, 2 + i);
            }
            let f = |i: usize| getf(buf, 14 + i);
            Request::Step {
                measured: Measurements::from_array(&m),
                given: References {
                    x: f(0),
                    y: f(1),
                    z: f(2),
                    psi: f(3),
                    vx: f(4),
                    vy: f(5),
                    ax: f(6),
                    ay: f(7),
                },
                collective: (get(buf, 22) != 0).then(|| getf(buf, 23)),
            }
        }
        KIND_MARGIN => Request::Margin {
            scan: get(buf, 2) as usize,
        },
        KIND_REDESIGN => Request::Redesign {
            delay_samples: get(buf, 2) as usize,
        },
        _ => return None,
    };
    Some((r, seq))
}

fn put_output(buf: &mut [u8], o: &ControllerOutput) {
    let i0 = REPLY_HEAD;
    let scalars = [
        o.pwm[0],
        o.pwm[1],
        o.pwm[2],
        o.pwm[3],
        o.u_theta,
        o.u_phi,
        o.u_z,
        o.u_psi,
        o.theta_ref,
        o.phi_ref,
        o.alpha_hat_pitch,
        o.alpha_hat_roll,
    ];
    for (i, x) in scalars.iter().enumerate() {
        putf(buf, i0 + i, *x);
    }
    put(buf, i0 + 12, u64::from(o.saturated));
    for j in 0..MAX_CANDIDATES {
        putf(buf, i0 + 13 + j, o.beta_pitch[j]);
        putf(buf, i0 + 13 + MAX_CANDIDATES + j, o.beta_roll[j]);
    }
}

fn get_output(buf: &[u8], o: &mut ControllerOutput) {
    let i0 = REPLY_HEAD;
    let f = |i: usize| getf(buf, i0 + i);
    o.pwm = [f(0), f(1), f(2), f(3)];
    o.u_theta = f(4);
    o.u_phi = f(5);
    o.u_z = f(6);
    o.u_psi = f(7);
    o.theta_ref = f(8);
    o.phi_ref = f(9);
    o.alpha_hat_pitch = f(10);
    o.alpha_hat_roll = f(11);
    o.saturated = get(buf, i0 + 12) != 0;
    for j in 0..MAX_CANDIDATES {
        o.beta_pitch[j] = f(13 + j);
        o.beta_roll[j] = f(13 + MAX_CANDIDATES + j);
    }
}

const TEXT_LEN_WORD: usize = REPLY_HEAD + OUTPUT_WORDS;
const TEXT_AT: usize = 8 * (TEXT_LEN_WORD + 1);

/// The text, cut to [`TEXT_BYTES`] at a char boundary.
fn put_text(buf: &mut [u8], text: &str) {
    let mut n = text.len().min(TEXT_BYTES);
    while !text.is_char_boundary(n) {
        n -= 1;
    }
    put(buf, TEXT_LEN_WORD, n as u64);
    buf[TEXT_AT..TEXT_AT + n].copy_from_slice(&text.as_bytes()[..n]);
}

fn get_text(buf: &[u8]) -> Option<&str> {
    let n = get(buf, TEXT_LEN_WORD);
    if n > TEXT_BYTES as u64 {
        return None;
    }
    std::str::from_utf8(&buf[TEXT_AT..TEXT_AT + n as usize]).ok()
}

/// Writes `r` (the answer to request `seq`) into `buf`. A refusal's field and message are
/// one text, separated by a NUL.
pub fn encode_reply(r: &Reply, seq: u64, buf: &mut [u8; REPLY_BYTES], scratch: &mut String) {
    buf.fill(0);
    put(buf, 1, seq);
    match *r {
        Reply::Loaded {
            step_p99_s,
            candidates,
            delay_samples,
            time,
            output,
        } => {
            put(buf, 0, KIND_LOADED);
            putf(buf, 2, step_p99_s);
            put(buf, 3, candidates as u64);
            put(buf, 4, delay_samples as u64);
            putf(buf, 5, time);
            put_output(buf, output);
        }
        Reply::Stepped { time, output } => {
            put(buf, 0, KIND_STEPPED);
            putf(buf, 5, time);
            put_output(buf, output);
        }
        Reply::Margin { samples } => {
            put(buf, 0, KIND_MARGIN_REPLY);
            put(buf, 2, samples as u64);
        }
        Reply::Failed { message } => {
            put(buf, 0, KIND_FAILED);
            put_text(buf, message);
        }
        Reply::Refused { field, message } => {
            put(buf, 0, KIND_REFUSED);
            scratch.clear();
            scratch.push_str(field);
            scratch.push('\0');
            scratch.push_str(message);
            put_text(buf, scratch);
        }
    }
}

/// Why a datagram is not a reply to the request sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadReply {
    Length(usize),
    Kind(u64),
    Sequence { want: u64, got: u64 },
    Text,
    Count,
}

impl std::fmt::Display for BadReply {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            BadReply::Length(n) => write!(f, "a reply of {n} bytes, not {REPLY_BYTES}"),
            BadReply::Kind(k) => write!(f, "a reply of unknown kind {k}"),
            BadReply::Sequence { want, got } => {
                write!(f, "the reply to request {got}, not to {want}")
            }
            BadReply::Text => write!(f, "a message that is not UTF-8 text"),
            BadReply::Count => write!(f, "a count out of range"),
        }
    }
}

/// Decodes the reply to request `want` from `buf`; an output goes into `output` (which the
/// reply then borrows).
pub fn decode_reply<'a>(
    buf: &'a [u8],
    want: u64,
    output: &'a mut ControllerOutput,
) -> Result<Reply<'a>, BadReply> {
    if buf.len() != REPLY_BYTES {
        return Err(BadReply::Length(buf.len()));
    }
    let got = get(buf, 1);
    if got != want {
        return Err(BadReply::Sequence { want, got });
    }
    let count =
        |w: u64| -> Result<usize, BadReply> { usize::try_from(w).map_err(|_| BadReply::Count) };
    Ok(match get(buf, 0) {
        KIND_LOADED => {
            let candidates = count(get(buf, 3))?;
            if candidates > MAX_CANDIDATES {
                return Err(BadReply::Count);
            }
            let delay_samples = count(get(buf, 4))?;
            get_output(buf, output);
            Reply::Loaded {
                step_p99_s: getf(buf, 2),
                candidates,
                delay_samples,
                time: getf(buf, 5),
                output,
            }
        }
        KIND_STEPPED => {
            get_output(buf, output);
            Reply::Stepped {
                time: getf(buf, 5),
                output,
            }
        }
        KIND_MARGIN_REPLY => Reply::Margin {
            samples: count(get(buf, 2))?,
        },
        KIND_FAILED => Reply::Failed {
            message: get_text(buf).ok_or(BadReply::Text)?,
        },
        KIND_REFUSED => {
            let text = get_text(buf).ok_or(BadReply::Text)?;
            let (field, message) = text.split_once('\0').ok_or(BadReply::Text)?;
            Reply::Refused { field, message }
        }
        k => return Err(BadReply::Kind(k)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_request_round_trips() {
        let r = Request::Step {
            measured: Measurements::from_array(&[
                1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, -0.0,
            ]),
            given: References {
                x: 1.5,
                y: f64::NAN,
                ..References::default()
            },
            collective: Some(0.25),
        };
        let mut buf = [0u8; REQUEST_BYTES];
        encode_request(&r, 7, &mut buf);
        let (back, seq) = decode_request(&buf).unwrap();
        assert_eq!(seq, 7);
        let Request::Step {
            measured,
            given,
            collective,
        } = back
        else {
            panic!("{back:?}")
        };
        assert_eq!(
            measured.to_array().map(f64::to_bits),
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, -0.0f64].map(f64::to_bits)
        );
        assert_eq!(given.x, 1.5);
        assert!(given.y.is_nan());
        assert_eq!(collective, Some(0.25));
        assert!(decode_request(&buf[..REQUEST_BYTES - 1]).is_none());
    }

    #[test]
    fn replies_round_trip_and_bad_ones_are_named() {
        let mut o = ControllerOutput {
            pwm: [0.1, 0.2, 0.3, 0.4],
            saturated: true,
            ..Default::default()
        };
        o.beta_roll[MAX_CANDIDATES - 1] = 0.5;
        let mut buf = [0u8; REPLY_BYTES];
        let mut s = String::new();
        encode_reply(
            &Reply::Loaded {
                step_p99_s: 1e-5,
                candidates: 3,
                delay_samples: 2,
                time: 0.0,
                output: &o,
            },
            0,
            &mut buf,
            &mut s,
        );
        let mut back = ControllerOutput::default();
        match decode_reply(&buf, 0, &mut back).unwrap() {
            Reply::Loaded {
                candidates: 3,
                delay_samples: 2,
                output,
                ..
            } => assert_eq!(*output, o),
            r => panic!("{r:?}"),
        }
        assert_eq!(
            decode_reply(&buf, 1, &mut back),
            Err(BadReply::Sequence { want: 1, got: 0 })
        );
        let long = "é".repeat(TEXT_BYTES);
        encode_reply(
            &Reply::Refused {
                field: "controller.fmu",
                message: &long,
            },
            4,
            &mut buf,
            &mut s,
        );
        match decode_reply(&buf, 4, &mut back).unwrap() {
            Reply::Refused { field, message } => {
                assert_eq!(field, "controller.fmu");
                assert!(message.starts_with("éé") && message.len() < TEXT_BYTES);
            }
            r => panic!("{r:?}"),
        }
        put(&mut buf, 0, 99);
        assert_eq!(decode_reply(&buf, 4, &mut back), Err(BadReply::Kind(99)));
        assert_eq!(
            decode_reply(&buf[1..], 4, &mut back),
            Err(BadReply::Length(REPLY_BYTES - 1))
        );
    }
}
