//! The FMU host: the process the adapter starts to run the FMU in. It reads its
//! [`HostSetup`] from standard input, loads the FMU through [`FmuController::load`] (the
//! contract, the parameters, the 2000 timed steps), answers `Loaded` or `Refused`, then
//! answers one request at a time on its channel until the adapter closes it (or kills it).
//! Whatever the FMU does to this process (hang, spin, crash, exit, corrupt memory) reaches the
//! adapter only as a late, missing or malformed reply.

use super::channel::Channel;
use super::setup::HostSetup;
use super::wire::{self, Reply, Request, REPLY_BYTES, REQUEST_BYTES};
use crate::FmuController;
use mac_adapter_core::controller::FlightController;
use std::io::Read;
use std::process::ExitCode;

/// The hidden first argument that makes `mac-adapter-fmu` the FMU host.
pub const HOST_ARG: &str = "--fmu-host";

/// The descriptor the host's end of the channel is given as.
pub const CHANNEL_FD: i32 = 3;

/// Exit statuses of the host.
const REFUSED: u8 = 2;
const BROKEN: u8 = 3;

struct Server {
    channel: Channel,
    out: Box<[u8; REPLY_BYTES]>,
    scratch: String,
}

impl Server {
    fn answer(&mut self, r: &Reply, seq: u64) -> bool {
        wire::encode_reply(r, seq, &mut self.out, &mut self.scratch);
        self.channel.send(&self.out[..]).is_ok()
    }

    fn loaded(&mut self, c: &FmuController, seq: u64) -> bool {
        self.answer(
            &Reply::Loaded {
                step_p99_s: c.step_p99_s,
                candidates: c.candidates(),
                delay_samples: c.delay_samples(),
                time: c.time(),
                output: c.output(),
            },
            seq,
        )
    }
}

/// Runs the host (the process's whole life): the exit status says how it ended, for the
/// adapter's report (0: the adapter closed the channel; 2: the FMU was refused; 3: the
/// channel or the setup was unusable).
pub fn serve() -> ExitCode {
    let mut text = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut text) {
        eprintln!("mac-adapter-fmu (FMU host): cannot read the setup: {e}");
        return ExitCode::from(BROKEN);
    }
    let setup = match HostSetup::from_json(&text) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("mac-adapter-fmu (FMU host): the setup is not valid: {e}");
            return ExitCode::from(BROKEN);
        }
    };
    let cfg = setup.config();
    // SAFETY: the adapter gives the host its end of the pair as CHANNEL_FD, and nothing else
    // in this process owns it.
    let channel = unsafe { Channel::inherited(CHANNEL_FD) };
    let mut server = Server {
        channel,
        out: Box::new([0; REPLY_BYTES]),
        scratch: String::new(),
    };
    let mut ctrl = match FmuController::load(&cfg, setup.delay_samples) {
        Ok(c) => c,
        Err(e) => {
            server.answer(
                &Reply::Refused {
                    field: &e.field,
                    message: &e.message,
                },
                0,
            );
            return ExitCode::from(REFUSED);
        }
    };
    if !server.loaded(&ctrl, 0) {
        return ExitCode::from(BROKEN);
    }
    let mut input = [0u8; REQUEST_BYTES + 8];
    loop {
        let n = match server.channel.recv(&mut input) {
            Ok(0) => return ExitCode::SUCCESS,
            Ok(n) => n,
            Err(_) => return ExitCode::from(BROKEN),
        };
        let Some((request, seq)) = input.get(..n).and_then(wire::decode_request) else {
            return ExitCode::from(BROKEN);
        };
        let sent = match request {
            Request::Step {
                measured,
                given,
                collective,
            } => match ctrl.step(&measured, &given, collective) {
                Ok(_) => {
                    wire::encode_reply(
                        &Reply::Stepped {
                            time: ctrl.time(),
                            output: ctrl.output(),
                        },
                        seq,
                        &mut server.out,
                        &mut server.scratch,
                    );
                    server.channel.send(&server.out[..]).is_ok()
                }
                Err(message) => {
                    wire::encode_reply(
                        &Reply::Failed { message },
                        seq,
                        &mut server.out,
                        &mut server.scratch,
                    );
                    server.channel.send(&server.out[..]).is_ok()
                }
            },
            Request::Margin { scan } => {
                let samples = ctrl.delay_margin_samples(scan);
                server.answer(&Reply::Margin { samples }, seq)
            }
            Request::Redesign { delay_samples } => match ctrl.redesign(&cfg, delay_samples) {
                Ok(()) => server.loaded(&ctrl, seq),
                Err(message) => server.answer(
                    &Reply::Refused {
                        field: "controller.fmu",
                        message: &message,
                    },
                    seq,
                ),
            },
        };
        if !sent {
            return ExitCode::from(BROKEN);
        }
    }
}
