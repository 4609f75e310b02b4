//! The one reader of zip archives (SSPs and FMUs) in Rust; packaging/cosim/archive.py is the
//! Python one, with the same rules and the same messages.
//!
//! An archive is refused as a whole when any entry's name leaves the directory it is extracted
//! to (absolute, a drive letter, a backslash, or a `..` part), is a link or another special
//! file, is encrypted, appears twice, or declares more than [`ENTRY_LIMIT`] bytes, or when all
//! entries declare more than [`TOTAL_LIMIT`]. Entries are streamed to disk and counted as they
//! inflate, so neither memory nor disk grows beyond the limits whatever the headers claim.

use crate::Error;
use std::collections::HashSet;
use std::fs::File;
use std::io::{Read, Write};
use std::path::Path;

/// One inflated entry, bytes.
pub const ENTRY_LIMIT: u64 = 256 * 1024 * 1024;
/// All entries of one archive, bytes.
pub const TOTAL_LIMIT: u64 = 1024 * 1024 * 1024;
/// An XML description read into memory, bytes.
pub const TEXT_LIMIT: u64 = 16 * 1024 * 1024;

/// Why an entry may not be extracted, from its raw name and Unix mode.
pub fn entry_problem(name: &str, mode: Option<u32>, encrypted: bool) -> Option<&'static str> {
    let drive = name.as_bytes().get(1) == Some(&b':');
    if name.is_empty()
        || name.starts_with('/')
        || name.contains('\\')
        || name.contains('\0')
        || drive
        || name.split('/').any(|p| p == "..")
    {
        return Some("leaves the archive (an absolute path, a drive, a backslash or '..')");
    }
    const KIND: u32 = 0o170000;
    match mode.map(|m| m & KIND) {
        Some(0o120000) => return Some("is a link (links are refused)"),
        None | Some(0) | Some(0o100000) | Some(0o040000) => {}
        Some(_) => return Some("is not a regular file or directory"),
    }
    if encrypted {
        return Some("is encrypted");
    }
    None
}

/// A checked zip archive; `label` names it in every message.
pub struct Archive {
    zip: zip::ZipArchive<File>,
    label: String,
}

impl Archive {
    pub fn open(path: &Path, label: &str) -> Result<Archive, String> {
        let err = |e: &dyn std::fmt::Display| format!("{label}: {e}");
        let file = File::open(path).map_err(|e| err(&e))?;
        let zip = zip::ZipArchive::new(file).map_err(|e| err(&e))?;
        let mut a = Archive {
            zip,
            label: label.to_string(),
        };
        a.check(path)?;
        Ok(a)
    }

    /// The zip crate keeps one entry per name: a second one is only seen in the central
    /// directory itself, read here header by header (signature, then the name at 46, its
    /// length at 28 and the extra field's and comment's lengths at 30 and 32).
    fn duplicate_name(&self, path: &Path) -> Result<Option<String>, String> {
        use std::io::{Seek, SeekFrom};
        let err = |e: std::io::Error| format!("{}: {e}", self.label);
        let start = self.zip.central_directory_start();
        let mut file = std::io::BufReader::new(File::open(path).map_err(err)?);
        file.seek(SeekFrom::Start(start)).map_err(err)?;
        let mut seen = HashSet::new();
        let mut head = [0u8; 46];
        while file.read_exact(&mut head).is_ok() && head[..4] == *b"PK\x01\x02" {
            let len = |at: usize| u16::from_le_bytes([head[at], head[at + 1]]) as usize;
            let mut name = vec![0u8; len(28)];
            file.read_exact(&mut name).map_err(err)?;
            file.seek_relative((len(30) + len(32)) as i64)
                .map_err(err)?;
            if !seen.insert(name.clone()) {
                return Ok(Some(String::from_utf8_lossy(&name).into_owned()));
            }
        }
        Ok(None)
    }

    fn check(&mut self, path: &Path) -> Result<(), String> {
        if let Some(name) = self.duplicate_name(path)? {
            return Err(format!("{}: entry '{name}' appears twice", self.label));
        }
        let mut seen = HashSet::new();
        let mut total: u64 = 0;
        for i in 0..self.zip.len() {
            // Raw: the central directory only, nothing is inflated.
            let f = self
                .zip
                .by_index_raw(i)
                .map_err(|e| format!("{}: {e}", self.label))?;
            let name = f
                .name()
                .map_err(|e| format!("{}: {e}", self.label))?
                .into_owned();
            // The zip crate reads the mode from the external attributes of Unix archives; a
            // link made elsewhere still has the Unix kind bits there.
            if let Some(problem) = entry_problem(&name, f.unix_mode(), f.encrypted()) {
                return Err(format!("{}: entry '{name}' {problem}", self.label));
            }
            if f.is_symlink() {
                return Err(format!(
                    "{}: entry '{name}' is a link (links are refused)",
                    self.label
                ));
            }
            if !seen.insert(name.clone()) {
                return Err(format!("{}: entry '{name}' appears twice", self.label));
            }
            let size = f.size();
            drop(f);
            self.check_size(&name, size, ENTRY_LIMIT)?;
            total = total.saturating_add(size);
            if total > TOTAL_LIMIT {
                return Err(format!(
                    "{}: the entries inflate to more than the limit of {TOTAL_LIMIT} bytes for one archive",
                    self.label
                ));
            }
        }
        Ok(())
    }

    fn check_size(&self, name: &str, size: u64, limit: u64) -> Result<(), String> {
        if size > limit {
            return Err(format!(
                "{}: entry '{name}' inflates to more than the limit of {limit} bytes",
                self.label
            ));
        }
        Ok(())
    }

    pub fn has(&self, name: &str) -> bool {
        self.zip.index_for_name(name).is_some()
    }

    /// Streams entry `index` into `out`, counting what it inflates to; `interrupted` is asked
    /// between chunks (Ctrl-C stops a long extraction).
    fn stream(
        &mut self,
        index: usize,
        out: &mut dyn Write,
        limit: u64,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<(), Error> {
        let label = self.label.clone();
        let mut f = self
            .zip
            .by_index(index)
            .map_err(|e| format!("{label}: {e}"))?;
        let name = f.name().map(|n| n.into_owned()).unwrap_or_default();
        let unreadable =
            |e: &dyn std::fmt::Display| format!("{label}: entry '{name}' cannot be read ({e})");
        let mut buf = vec![0u8; 1 << 16];
        let mut written: u64 = 0;
        loop {
            if interrupted() {
                return Err(Error::Interrupted);
            }
            let n = f.read(&mut buf).map_err(|e| unreadable(&e))?;
            if n == 0 {
                return Ok(());
            }
            written += n as u64;
            if written > limit {
                return Err(format!(
                    "{label}: entry '{name}' inflates to more than the limit of {limit} bytes"
                )
                .into());
            }
            out.write_all(&buf[..n])
                .map_err(|e| format!("{label}: entry '{name}': {e}"))?;
        }
    }

    fn index(&self, name: &str) -> Result<usize, String> {
        self.zip
            .index_for_name(name)
            .ok_or_else(|| format!("{}: no entry '{name}'", self.label))
    }

    /// An entry's text, in memory: for descriptions, with their smaller limit.
    pub fn read_text(&mut self, name: &str) -> Result<String, String> {
        let i = self.index(name)?;
        let mut bytes = Vec::new();
        // Never interrupted (the check answers false), so its error is a message.
        self.stream(i, &mut bytes, TEXT_LIMIT, &|| false)
            .map_err(|e| e.to_string())?;
        String::from_utf8(bytes).map_err(|_| format!("{}: {name} is not UTF-8", self.label))
    }

    /// Writes the entry `name` to the new file `target`.
    pub fn extract(
        &mut self,
        name: &str,
        target: &Path,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<(), Error> {
        let i = self.index(name)?;
        let mut out = create_new(target)?;
        self.stream(i, &mut out, ENTRY_LIMIT, interrupted)
    }

    /// Every entry under `dir` (an FMU, for the importer that loads its binary).
    pub fn extract_all(&mut self, dir: &Path, interrupted: &dyn Fn() -> bool) -> Result<(), Error> {
        for i in 0..self.zip.len() {
            let (name, is_dir) = {
                let f = self
                    .zip
                    .by_index_raw(i)
                    .map_err(|e| format!("{}: {e}", self.label))?;
                let name = f.name().map_err(|e| format!("{}: {e}", self.label))?;
                (name.into_owned(), f.is_dir())
            };
            let mut target = dir.to_path_buf();
            // Checked when opened; the parts are joined one by one, never as one path.
            for part in name.split('/').filter(|p| !p.is_empty() && *p != ".") {
                target.push(part);
            }
            let io = |e: std::io::Error| format!("{}: entry '{name}': {e}", self.label);
            if is_dir {
                std::fs::create_dir_all(&target).map_err(io)?;
                continue;
            }
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(io)?;
            }
            let mut out = create_new(&target)?;
            self.stream(i, &mut out, ENTRY_LIMIT, interrupted)?;
        }
        Ok(())
    }
}

fn create_new(target: &Path) -> Result<File, String> {
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(target)
        .map_err(|e| format!("{}: {e}", target.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_leave_the_directory_links_and_special_files_are_refused() {
        let leaves = Some("leaves the archive (an absolute path, a drive, a backslash or '..')");
        for name in [
            "../x",
            "a/../../x",
            "/etc/passwd",
            "C:/x",
            "a\\..\\x",
            "..",
            "",
        ] {
            assert_eq!(entry_problem(name, None, false), leaves, "{name}");
        }
        for name in [
            "modelDescription.xml",
            "binaries/linux64/x.so",
            "a/..b/c",
            "d/",
        ] {
            assert_eq!(entry_problem(name, Some(0o100644), false), None, "{name}");
        }
        assert_eq!(
            entry_problem("l", Some(0o120777), false),
            Some("is a link (links are refused)")
        );
        assert_eq!(
            entry_problem("fifo", Some(0o010644), false),
            Some("is not a regular file or directory")
        );
        assert_eq!(entry_problem("e", None, true), Some("is encrypted"));
    }

    /// An archive of one file `a.txt`, written in `dir`.
    fn one_file_archive(dir: &Path) -> Archive {
        use std::io::Write;
        let path = dir.join("one.zip");
        let mut zip = zip::ZipWriter::new(File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .unix_permissions(0o644);
        zip.start_file("a.txt", options).unwrap();
        zip.write_all(b"contents").unwrap();
        zip.finish().unwrap();
        Archive::open(&path, "one.zip").unwrap()
    }

    #[test]
    fn an_interrupted_extraction_is_the_interrupted_error() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut zip = one_file_archive(dir.path());
        assert_eq!(zip.extract_all(&out, &|| true), Err(Error::Interrupted));
        assert_eq!(Error::Interrupted.to_string(), crate::INTERRUPTED_MESSAGE);
        let out = dir.path().join("again");
        assert_eq!(zip.extract_all(&out, &|| false), Ok(()));
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"contents");
    }
}
