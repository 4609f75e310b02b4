//! Flight log: the control thread pushes one fixed-size record per period into a bounded
//! lock-free SPSC queue (rtrb); a writer thread formats CSV and flushes it regularly. The control
//! thread does no file I/O and no allocation; a full queue either drops (counted) or, in
//! lockstep, waits. Dropping the producer tells the writer to drain, flush and stop.

mod read;

pub use read::{read_csv, read_log, CsvLog};

use mac_adapter_core::config::OnFull;
use mac_adapter_core::log_record::{header, write_row, LogRecord};
use mac_adapter_core::safety::Event;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LogReport {
    pub written: u64,
    pub dropped: u64,
    /// Times the control thread waited for queue space (lockstep only).
    pub waits: u64,
}

pub struct FlightLog {
    producer: Option<rtrb::Producer<LogRecord>>,
    writer: Option<JoinHandle<io::Result<u64>>>,
    on_full: OnFull,
    pub path: Option<PathBuf>,
    pub dropped: u64,
    pub waits: u64,
}

impl FlightLog {
    /// No file: the loop's records only tell their safety events (on stderr, as a log does),
    /// so an operator who did not ask for a log still hears of a failsafe or a refused arm.
    pub fn events_only(capacity: usize, on_full: OnFull) -> io::Result<Self> {
        Self::start(None, capacity, Duration::from_secs(1), 0, on_full)
    }

    /// Creates the file, writes the header and starts the writer thread.
    pub fn create(
        path: &Path,
        capacity: usize,
        flush_interval: Duration,
        candidates: usize,
        on_full: OnFull,
    ) -> io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 16, File::create(path)?);
        writeln!(out, "{}", header(candidates))?;
        out.flush()?;
        let mut log = Self::start(Some(out), capacity, flush_interval, candidates, on_full)?;
        log.path = Some(path.to_path_buf());
        Ok(log)
    }

    /// The writer thread: tells each record's event, writes its row when there is a file.
    fn start(
        mut out: Option<BufWriter<File>>,
        capacity: usize,
        flush_interval: Duration,
        candidates: usize,
        on_full: OnFull,
    ) -> io::Result<Self> {
        let (producer, mut consumer) = rtrb::RingBuffer::<LogRecord>::new(capacity);
        let writer = std::thread::Builder::new()
            .name("flight-log".into())
            .spawn(move || -> io::Result<u64> {
                let program = program_name();
                let mut written = 0u64;
                let mut last_flush = Instant::now();
                loop {
                    let mut got = false;
                    while let Ok(r) = consumer.pop() {
                        if r.event != Event::None {
                            // Told here, off the control thread.
                            eprintln!("{program}: t = {:.4} s: {}", r.t, r.event.text());
                        }
                        if let Some(out) = out.as_mut() {
                            write_row(out, &r, candidates)?;
                            written += 1;
                        }
                        got = true;
                    }
                    if last_flush.elapsed() >= flush_interval {
                        if let Some(out) = out.as_mut() {
                            out.flush()?;
                        }
                        last_flush = Instant::now();
                    }
                    if !got {
                        if consumer.is_abandoned() && consumer.is_empty() {
                            break;
                        }
                        std::thread::sleep(Duration::from_millis(1));
                    }
                }
                if let Some(out) = out.as_mut() {
                    out.flush()?;
                    out.get_ref().sync_data()?;
                }
                Ok(written)
            })?;
        Ok(FlightLog {
            producer: Some(producer),
            writer: Some(writer),
            on_full,
            path: None,
            dropped: 0,
            waits: 0,
        })
    }

    /// Queues a record (no I/O, no allocation).
    #[inline]
    pub fn push(&mut self, r: &LogRecord) {
        let Some(p) = self.producer.as_mut() else {
            return;
        };
        if self.path.is_none() && r.event == Event::None {
            return; // no file: only events are told
        }
        let mut rec = *r;
        loop {
            match p.push(rec) {
                Ok(()) => return,
                Err(rtrb::PushError::Full(back)) => match self.on_full {
                    OnFull::Drop => {
                        self.dropped += 1;
                        return;
                    }
                    OnFull::Wait => {
                        self.waits += 1;
                        rec = back;
                        std::thread::sleep(Duration::from_micros(200));
                    }
                },
            }
        }
    }

    /// Closes the queue and waits until every queued record is on disk.
    pub fn finish(mut self) -> io::Result<LogReport> {
        self.producer = None;
        let written = match self.writer.take() {
            Some(h) => h
                .join()
                .map_err(|_| io::Error::other("flight-log writer panicked"))??,
            None => 0,
        };
        Ok(LogReport {
            written,
            dropped: self.dropped,
            waits: self.waits,
        })
    }
}

/// The running binary's name (mac-adapter, mac-px4, ...), for the events it tells.
fn program_name() -> String {
    std::env::current_exe()
        .ok()
        .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "adapter".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_record_reaches_the_file_in_order() {
        let dir = std::env::temp_dir().join(format!("mac-log-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        let mut log =
            FlightLog::create(&path, 64, Duration::from_millis(10), 7, OnFull::Wait).unwrap();
        for k in 0..5000u64 {
            log.push(&LogRecord {
                k,
                t: k as f64 * 5e-4,
                ..Default::default()
            });
        }
        let rep = log.finish().unwrap();
        assert_eq!(rep.written, 5000);
        assert_eq!(rep.dropped, 0);
        let (h, rows) = read_csv(&path).unwrap();
        assert_eq!(h.len(), header(7).split(',').count());
        assert_eq!(rows.len(), 5000);
        assert!(rows.iter().enumerate().all(|(i, r)| r[0] == i as f64));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_full_queue_drops_and_counts() {
        let dir = std::env::temp_dir().join(format!("mac-log-drop-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        let mut log =
            FlightLog::create(&path, 4, Duration::from_millis(10), 7, OnFull::Drop).unwrap();
        for k in 0..10_000u64 {
            log.push(&LogRecord {
                k,
                ..Default::default()
            });
        }
        let rep = log.finish().unwrap();
        assert_eq!(rep.written + rep.dropped, 10_000);
        let (_, rows) = read_csv(&path).unwrap();
        assert_eq!(rows.len() as u64, rep.written);
        std::fs::remove_dir_all(&dir).ok();
    }
}
