//! Who may command the motors over MAVLink: arm, re-arm after a disarm, disarm, kill. Anyone on
//! the link can send a COMMAND_LONG with any system/component id; only the configured operators
//! (by default a ground station at 255/190 and the vehicle's own autopilot) are obeyed, and with
//! signing on only when the command was signed with the key. A kill from anyone else is refused
//! too: a node that can cut the motors in flight can drop the vehicle out of the sky.
//!
//! A refused command changes nothing, is counted, and is answered COMMAND_ACK DENIED: the
//! operator sees why nothing happened, and the answer tells a stranger nothing that our
//! heartbeat does not.

use crate::protocol::signing::Auth;
use mac_adapter_core::config::{AuthorityConfig, OperatorId};

/// Why a command was not obeyed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// The sender is not an operator.
    Foreign,
    /// An operator's ids, but signing is on and the command was not signed.
    Unsigned,
}

/// The operators of one link. Judging a command neither allocates nor locks.
#[derive(Debug, Clone)]
pub struct Authority {
    operators: Vec<OperatorId>,
    signed_only: bool,
}

impl Authority {
    /// `autopilot`: the vehicle's (system, component); `signed_only`: signing is on.
    pub fn new(cfg: &AuthorityConfig, autopilot: (u8, u8), signed_only: bool) -> Self {
        let mut operators = cfg.operators.clone();
        if cfg.autopilot {
            operators.push(OperatorId {
                system: autopilot.0,
                component: autopilot.1,
            });
        }
        Authority {
            operators,
            signed_only,
        }
    }

    /// Whether a command from (`system`, `component`), signed or not, is to be obeyed.
    pub fn judge(&self, system: u32, component: u8, auth: Auth) -> Result<(), Refusal> {
        let known = self
            .operators
            .iter()
            .any(|o| u32::from(o.system) == system && o.component == component);
        if !known {
            Err(Refusal::Foreign)
        } else if self.signed_only && auth != Auth::Signed {
            Err(Refusal::Unsigned)
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_default_the_ground_station_and_the_autopilot_are_operators() {
        let a = Authority::new(&AuthorityConfig::default(), (1, 1), false);
        assert_eq!(a.judge(255, 190, Auth::Unsigned), Ok(()));
        assert_eq!(a.judge(1, 1, Auth::Unsigned), Ok(()));
        assert_eq!(a.judge(42, 100, Auth::Unsigned), Err(Refusal::Foreign));
        // Same system as the ground station, another component; and the autopilot's system.
        assert_eq!(a.judge(255, 1, Auth::Unsigned), Err(Refusal::Foreign));
        assert_eq!(a.judge(1, 100, Auth::Unsigned), Err(Refusal::Foreign));
        // A 32-bit system id cannot alias an 8-bit one.
        assert_eq!(
            a.judge(255 + 256, 190, Auth::Unsigned),
            Err(Refusal::Foreign)
        );
    }

    #[test]
    fn with_signing_an_operator_must_sign_and_a_stranger_stays_a_stranger() {
        let a = Authority::new(&AuthorityConfig::default(), (1, 1), true);
        assert_eq!(a.judge(255, 190, Auth::Unsigned), Err(Refusal::Unsigned));
        assert_eq!(a.judge(255, 190, Auth::Signed), Ok(()));
        assert_eq!(a.judge(42, 100, Auth::Signed), Err(Refusal::Foreign));
    }

    #[test]
    fn the_list_is_the_configured_one() {
        let cfg = AuthorityConfig {
            operators: vec![OperatorId {
                system: 250,
                component: 1,
            }],
            autopilot: false,
        };
        let a = Authority::new(&cfg, (1, 1), false);
        assert_eq!(a.judge(250, 1, Auth::Unsigned), Ok(()));
        assert_eq!(a.judge(255, 190, Auth::Unsigned), Err(Refusal::Foreign));
        assert_eq!(a.judge(1, 1, Auth::Unsigned), Err(Refusal::Foreign));
        let bad = AuthorityConfig {
            operators: vec![OperatorId {
                system: 0,
                component: 190,
            }],
            autopilot: true,
        };
        assert_eq!(
            bad.validate("vehicle.mavlink.authority").unwrap_err().field,
            "vehicle.mavlink.authority.operators[0]"
        );
    }
}
