//! The controller FMU in a process of its own, supervised by the adapter: the safety
//! machine, the link and the descent run in the adapter's process whatever the FMU does.
//!
//! `mac-adapter-fmu` starts itself again as the FMU host ([`host::HOST_ARG`]); the host loads
//! the FMU through [`crate::FmuController`] and answers one fixed-size datagram per request on
//! a `SOCK_SEQPACKET` pair ([`wire`], [`channel`]). The adapter's side is
//! [`proxy::IsolatedFmu`], a [`mac_adapter_core::controller::FlightController`].

pub mod channel;
pub mod host;
pub mod process;
pub mod proxy;
pub mod setup;
pub mod wire;

pub use proxy::{HostOptions, IsolatedFmu};
