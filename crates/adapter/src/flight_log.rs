//! Flight log: the control thread pushes one fixed-size record per period into a bounded
//! lock-free SPSC queue (rtrb); a writer thread formats CSV and flushes it regularly. The control
//! thread does no file I/O and no allocation; a full queue either drops (counted) or, in
//! lockstep, waits. Dropping the producer tells the writer to drain, flush and stop.

use crate::config::OnFull;
use crate::safety::Event;
use mixing_adaptive::{ControllerOutput, Measurements, References};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// One period, everything the loop knew.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LogRecord {
    pub k: u64,
    /// Loop time k·Ts, s.
    pub t: f64,
    /// Controller clock (flight time), s.
    pub t_ctrl: f64,
    pub mode: u8,
    pub fresh: bool,
    pub stale_periods: u32,
    pub sample_time_usec: u64,
    pub lateness_us: f32,
    pub compute_us: f32,
    pub measured: Measurements,
    pub reference: References,
    pub output: ControllerOutput,
    /// What the vehicle was sent (zeros = motors off).
    pub pwm_sent: [f64; 4],
    /// A [`crate::safety::Event`] code (0 = none); the writer also prints it.
    pub event: u8,
    /// 1 = arm request sent this period, −1 = disarm request, 0 = none.
    pub arm_request: i8,
    /// The link's last measured round trip, ms (0 before the first reply).
    pub round_trip_ms: f32,
}

/// CSV column names for `n` candidates.
pub fn header(n: usize) -> String {
    let mut h =
        String::from("k,t,t_ctrl,mode,fresh,stale_periods,sample_time_usec,lateness_us,compute_us");
    for name in Measurements::NAMES {
        h.push_str(",m_");
        h.push_str(name);
    }
    for name in ["x", "y", "z", "psi", "vx", "vy", "ax", "ay"] {
        h.push_str(",ref_");
        h.push_str(name);
    }
    h.push_str(",theta_ref,phi_ref,alpha_hat_pitch,alpha_hat_roll");
    for axis in ["pitch", "roll"] {
        for j in 1..=n {
            h.push_str(&format!(",beta_{axis}_{j}"));
        }
    }
    h.push_str(",u_theta,u_phi,u_z,u_psi,saturated");
    for j in 1..=4 {
        h.push_str(&format!(",pwm_ctrl_{j}"));
    }
    for j in 1..=4 {
        h.push_str(&format!(",pwm_sent_{j}"));
    }
    h.push_str(",event,arm_request,round_trip_ms");
    h
}

fn write_row(w: &mut impl Write, r: &LogRecord, n: usize) -> io::Result<()> {
    // f32 precision is ample for a log and halves the file; times keep f64.
    let f = |w: &mut dyn Write, v: f64| write!(w, ",{}", v as f32);
    write!(
        w,
        "{},{},{},{},{},{},{},{},{}",
        r.k,
        r.t,
        r.t_ctrl,
        r.mode,
        r.fresh as u8,
        r.stale_periods,
        r.sample_time_usec,
        r.lateness_us,
        r.compute_us
    )?;
    for v in r.measured.to_array() {
        f(w, v)?;
    }
    let rf = &r.reference;
    for v in [rf.x, rf.y, rf.z, rf.psi, rf.vx, rf.vy, rf.ax, rf.ay] {
        f(w, v)?;
    }
    let o = &r.output;
    for v in [o.theta_ref, o.phi_ref, o.alpha_hat_pitch, o.alpha_hat_roll] {
        f(w, v)?;
    }
    for v in o.beta_pitch[..n].iter().chain(&o.beta_roll[..n]) {
        f(w, *v)?;
    }
    for v in [o.u_theta, o.u_phi, o.u_z, o.u_psi] {
        f(w, v)?;
    }
    write!(w, ",{}", o.saturated as u8)?;
    for v in o.pwm.iter().chain(&r.pwm_sent) {
        f(w, *v)?;
    }
    writeln!(w, ",{},{},{}", r.event, r.arm_request, r.round_trip_ms)
}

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
                        if r.event != 0 {
                            // Told here, off the control thread.
                            eprintln!("{program}: t = {:.4} s: {}", r.t, Event::text(r.event));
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
        if self.path.is_none() && r.event == 0 {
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

/// A flight log read back (for tests and tools).
#[derive(Debug, Clone, PartialEq)]
pub struct CsvLog {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// The last line, if it was cut short (a log whose writer was stopped mid-line):
    /// its line number and text. Every full row before it is in `rows`.
    pub torn: Option<(usize, String)>,
}

/// Reads a flight log: every full row; a torn last line is reported, not an error. A bad line
/// anywhere else is an error naming it.
pub fn read_log(path: &Path) -> io::Result<CsvLog> {
    let text = std::fs::read_to_string(path)?;
    let ends_whole = text.ends_with('\n');
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<String> = lines
        .first()
        .copied()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    let mut torn = None;
    let body = lines.len().saturating_sub(1);
    for (i, line) in lines.iter().skip(1).enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
        let problem = match row {
            Ok(r) if r.len() == header.len() => {
                rows.push(r);
                continue;
            }
            Ok(r) => format!("{} fields, header has {}", r.len(), header.len()),
            Err(e) => e.to_string(),
        };
        if i + 1 == body && !ends_whole {
            torn = Some((i + 2, line.to_string()));
        } else {
            return Err(io::Error::other(format!("line {}: {problem}", i + 2)));
        }
    }
    Ok(CsvLog { header, rows, torn })
}

/// Column names and full rows of a flight log (a torn last line is left out; see [`read_log`]).
pub fn read_csv(path: &Path) -> io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let l = read_log(path)?;
    Ok((l.header, l.rows))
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
    fn a_torn_last_line_is_reported_and_the_full_rows_kept() {
        let dir = std::env::temp_dir().join(format!("mac-log-torn-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        std::fs::write(&path, "a,b,c\n1,2,3\n4,5,6\n7,8").unwrap();
        let l = read_log(&path).unwrap();
        assert_eq!(l.rows, vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
        assert_eq!(l.torn, Some((4, "7,8".to_string())));
        assert_eq!(read_csv(&path).unwrap().1.len(), 2);
        // A short line in the middle is damage, not a torn end.
        std::fs::write(&path, "a,b,c\n1,2\n4,5,6\n").unwrap();
        let e = read_log(&path).unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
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
