//! `fmi2-guid <modelDescription.xml> [--write]`: print the interface GUID, and with
//! `--write` put it into the file's `guid` attribute.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let write = args.iter().any(|a| a == "--write");
    let files: Vec<&String> = args.iter().filter(|a| *a != "--write").collect();
    let [path] = files.as_slice() else {
        eprintln!("usage: fmi2-guid <modelDescription.xml> [--write]");
        return ExitCode::from(2);
    };
    match run(path, write) {
        Ok(guid) => {
            println!("{guid}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmi2-guid: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(path: &str, write: bool) -> Result<String, String> {
    let xml = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let md = fmi2_description::parse(&xml).map_err(|e| format!("{path}: {e}"))?;
    let guid = fmi2_description::interface_guid(&md);
    if write && md.guid != guid {
        let new = fmi2_description::set_guid_in_xml(&xml, &guid)?;
        std::fs::write(path, new).map_err(|e| format!("{path}: {e}"))?;
    }
    Ok(guid)
}
