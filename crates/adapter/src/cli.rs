//! The command line both binaries share: `BINARY CONFIG.toml [--OPTION VALUE]`.

use std::path::PathBuf;
use std::process::ExitCode;

/// The configuration file and the value of the one optional flag.
pub struct Args {
    pub config: PathBuf,
    pub option: Option<String>,
}

/// Parses the process arguments; `Err` is the exit code to return (usage printed, on stdout for
/// `--help` with success, on stderr with status 2 otherwise).
pub fn parse(usage: &str, option_flag: &str) -> Result<Args, ExitCode> {
    let wrong = || {
        eprintln!("{usage}");
        ExitCode::from(2)
    };
    let mut args = std::env::args().skip(1);
    let mut config = None;
    let mut option = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{usage}");
                return Err(ExitCode::SUCCESS);
            }
            flag if flag == option_flag => option = Some(args.next().ok_or_else(wrong)?),
            _ if config.is_none() => config = Some(PathBuf::from(a)),
            _ => return Err(wrong()),
        }
    }
    let config = config.ok_or_else(wrong)?;
    Ok(Args { config, option })
}
