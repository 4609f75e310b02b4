//! One period's log record, and the one table of its CSV columns: the header, each row, the
//! check of a header read back ([`check_header`]) and the column a reader looks up
//! ([`Layout::index`]) all come from `COLUMNS`. Rows are formatted into any
//! [`std::io::Write`]; the file and its writer thread are mac-adapter's.

use crate::safety::{Event, Mode};
use mixing_adaptive::{ControllerOutput, Measurements, References};
use std::fmt;
use std::io::{self, Write};

/// One period, everything the loop knew.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRecord {
    pub k: u64,
    /// Loop time k·Ts, s.
    pub t: f64,
    /// Controller clock (flight time), s.
    pub t_ctrl: f64,
    pub mode: Mode,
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
    /// The writer also tells it (unless [`Event::None`]).
    pub event: Event,
    /// Some(true): an arm request went out this period; Some(false): a disarm request.
    pub arm_request: Option<bool>,
    /// The link's last measured round trip, ms (0 before the first reply).
    pub round_trip_ms: f32,
}

impl Default for LogRecord {
    fn default() -> Self {
        LogRecord {
            k: 0,
            t: 0.0,
            t_ctrl: 0.0,
            mode: Mode::Waiting,
            fresh: false,
            stale_periods: 0,
            sample_time_usec: 0,
            lateness_us: 0.0,
            compute_us: 0.0,
            measured: Measurements::default(),
            reference: References::default(),
            output: ControllerOutput::default(),
            pwm_sent: [0.0; 4],
            event: Event::None,
            arm_request: None,
            round_trip_ms: 0.0,
        }
    }
}

/// A value as the CSV writes it. Signals are written at f32 precision (ample for a log, and
/// half the file); times and counters in full.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Count(u64),
    Signed(i64),
    Time(f64),
    Signal(f32),
}

fn signal(v: f64) -> Cell {
    Cell::Signal(v as f32)
}

/// How many columns a run of columns has, and how they are named.
enum Names {
    One(&'static str),
    /// `prefix` + each name.
    Each(&'static str, &'static [&'static str]),
    /// `prefix` + 1..=n, n the number of candidates.
    Candidates(&'static str),
    /// `prefix` + 1..=4.
    Motors(&'static str),
}

/// A run of columns and the value of its i-th column in a record.
struct Columns {
    names: Names,
    cell: fn(&LogRecord, usize) -> Cell,
}

const REFERENCES: [&str; 8] = ["x", "y", "z", "psi", "vx", "vy", "ax", "ay"];

/// Every column of the flight log, in order.
const COLUMNS: &[Columns] = &[
    col(Names::One("k"), |r, _| Cell::Count(r.k)),
    col(Names::One("t"), |r, _| Cell::Time(r.t)),
    col(Names::One("t_ctrl"), |r, _| Cell::Time(r.t_ctrl)),
    col(Names::One("mode"), |r, _| Cell::Count(r.mode.code().into())),
    col(Names::One("fresh"), |r, _| Cell::Count(r.fresh.into())),
    col(Names::One("stale_periods"), |r, _| {
        Cell::Count(r.stale_periods.into())
    }),
    col(Names::One("sample_time_usec"), |r, _| {
        Cell::Count(r.sample_time_usec)
    }),
    col(Names::One("lateness_us"), |r, _| {
        Cell::Signal(r.lateness_us)
    }),
    col(Names::One("compute_us"), |r, _| Cell::Signal(r.compute_us)),
    col(Names::Each("m_", &Measurements::NAMES), |r, i| {
        signal(r.measured.to_array()[i])
    }),
    col(Names::Each("ref_", &REFERENCES), |r, i| {
        let f = &r.reference;
        signal([f.x, f.y, f.z, f.psi, f.vx, f.vy, f.ax, f.ay][i])
    }),
    col(Names::One("theta_ref"), |r, _| signal(r.output.theta_ref)),
    col(Names::One("phi_ref"), |r, _| signal(r.output.phi_ref)),
    col(Names::One("alpha_hat_pitch"), |r, _| {
        signal(r.output.alpha_hat_pitch)
    }),
    col(Names::One("alpha_hat_roll"), |r, _| {
        signal(r.output.alpha_hat_roll)
    }),
    col(Names::Candidates("beta_pitch_"), |r, i| {
        signal(r.output.beta_pitch[i])
    }),
    col(Names::Candidates("beta_roll_"), |r, i| {
        signal(r.output.beta_roll[i])
    }),
    col(Names::One("u_theta"), |r, _| signal(r.output.u_theta)),
    col(Names::One("u_phi"), |r, _| signal(r.output.u_phi)),
    col(Names::One("u_z"), |r, _| signal(r.output.u_z)),
    col(Names::One("u_psi"), |r, _| signal(r.output.u_psi)),
    col(Names::One("saturated"), |r, _| {
        Cell::Count(r.output.saturated.into())
    }),
    col(Names::Motors("pwm_ctrl_"), |r, i| signal(r.output.pwm[i])),
    col(Names::Motors("pwm_sent_"), |r, i| signal(r.pwm_sent[i])),
    col(Names::One("event"), |r, _| {
        Cell::Count(r.event.code().into())
    }),
    col(Names::One("arm_request"), |r, _| {
        Cell::Signed(r.arm_request.map_or(0, |a| if a { 1 } else { -1 }))
    }),
    col(Names::One("round_trip_ms"), |r, _| {
        Cell::Signal(r.round_trip_ms)
    }),
];

const fn col(names: Names, cell: fn(&LogRecord, usize) -> Cell) -> Columns {
    Columns { names, cell }
}

impl Columns {
    fn width(&self, candidates: usize) -> usize {
        match self.names {
            Names::One(_) => 1,
            Names::Each(_, names) => names.len(),
            Names::Candidates(_) => candidates,
            Names::Motors(_) => 4,
        }
    }

    fn name(&self, i: usize) -> String {
        match self.names {
            Names::One(n) => n.to_string(),
            Names::Each(prefix, names) => format!("{prefix}{}", names[i]),
            Names::Candidates(prefix) | Names::Motors(prefix) => format!("{prefix}{}", i + 1),
        }
    }
}

/// The column names of a log with `candidates` candidates, in order.
pub fn column_names(candidates: usize) -> impl Iterator<Item = String> {
    COLUMNS
        .iter()
        .flat_map(move |c| (0..c.width(candidates)).map(move |i| c.name(i)))
}

/// The CSV header line (without its newline) for `candidates` candidates.
pub fn header(candidates: usize) -> String {
    column_names(candidates).collect::<Vec<_>>().join(",")
}

/// The layout of a log whose header matches the column table: the number of candidates it
/// was written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub candidates: usize,
}

impl Layout {
    /// The column names, in order.
    pub fn names(&self) -> impl Iterator<Item = String> {
        column_names(self.candidates)
    }

    /// The index of column `name`, `None` if the table has no such column.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names().position(|c| c == name)
    }
}

/// Where a header read back differs from the column table: the first column that does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HeaderMismatch {
    /// 1-based column number.
    pub column: usize,
    /// The header's name there (`None`: the header ends before it).
    pub found: Option<String>,
    /// The table's name there (`None`: the table ends before it).
    pub expected: Option<String>,
}

impl fmt::Display for HeaderMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let show = |n: &Option<String>| {
            n.as_ref()
                .map_or("nothing".to_string(), |n| format!("{n:?}"))
        };
        write!(
            f,
            "header column {}: the file has {}, the flight log's column table has {}",
            self.column,
            show(&self.found),
            show(&self.expected)
        )
    }
}

impl std::error::Error for HeaderMismatch {}

/// Checks a header read back against the column table, for the number of candidates its
/// width implies (two columns per candidate beyond the fixed ones); names the first column
/// that differs.
pub fn check_header<S: AsRef<str>>(header: &[S]) -> Result<Layout, HeaderMismatch> {
    let fixed = column_names(0).count();
    let candidates = header.len().saturating_sub(fixed) / 2;
    let layout = Layout { candidates };
    let mut expected = layout.names();
    for (i, found) in header.iter().enumerate() {
        match expected.next() {
            Some(e) if e == found.as_ref() => {}
            e => {
                return Err(HeaderMismatch {
                    column: i + 1,
                    found: Some(found.as_ref().to_string()),
                    expected: e,
                })
            }
        }
    }
    match expected.next() {
        None => Ok(layout),
        e => Err(HeaderMismatch {
            column: header.len() + 1,
            found: None,
            expected: e,
        }),
    }
}

/// Writes `r` as one CSV line.
pub fn write_row(w: &mut impl Write, r: &LogRecord, candidates: usize) -> io::Result<()> {
    let mut first = true;
    for c in COLUMNS {
        for i in 0..c.width(candidates) {
            if !first {
                w.write_all(b",")?;
            }
            first = false;
            match (c.cell)(r, i) {
                Cell::Count(v) => write!(w, "{v}")?,
                Cell::Signed(v) => write!(w, "{v}")?,
                Cell::Time(v) => write!(w, "{v}")?,
                Cell::Signal(v) => write!(w, "{v}")?,
            }
        }
    }
    writeln!(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::safety::Descent;

    /// The columns users' scripts read, spelled out: the table must keep them byte for byte.
    const HEADER_2: &str = "k,t,t_ctrl,mode,fresh,stale_periods,sample_time_usec,lateness_us,\
        compute_us,m_x,m_y,m_z,m_vx,m_vy,m_vz,m_theta,m_phi,m_psi,m_theta_dot,m_phi_dot,\
        m_psi_dot,ref_x,ref_y,ref_z,ref_psi,ref_vx,ref_vy,ref_ax,ref_ay,theta_ref,phi_ref,\
        alpha_hat_pitch,alpha_hat_roll,beta_pitch_1,beta_pitch_2,beta_roll_1,beta_roll_2,\
        u_theta,u_phi,u_z,u_psi,saturated,pwm_ctrl_1,pwm_ctrl_2,pwm_ctrl_3,pwm_ctrl_4,\
        pwm_sent_1,pwm_sent_2,pwm_sent_3,pwm_sent_4,event,arm_request,round_trip_ms";

    #[test]
    fn the_header_keeps_every_column_name() {
        assert_eq!(header(2), HEADER_2);
    }

    #[test]
    fn a_header_is_checked_against_the_table() {
        for n in [1, 2, 7] {
            let h: Vec<String> = column_names(n).collect();
            let layout = check_header(&h).unwrap();
            assert_eq!(layout.candidates, n);
            assert_eq!(layout.index("k"), Some(0));
            assert_eq!(
                layout.index("round_trip_ms"),
                Some(h.len() - 1),
                "{n} candidates"
            );
            assert_eq!(layout.index("nope"), None);
        }
        let mut h: Vec<String> = column_names(2).collect();
        h[9] = "m_X".into();
        let e = check_header(&h).unwrap_err();
        assert_eq!(
            (e.column, e.found.as_deref(), e.expected.as_deref()),
            (10, Some("m_X"), Some("m_x"))
        );
        assert!(e.to_string().contains("\"m_X\""), "{e}");
        // One column short: its width implies one candidate, and the second is extra.
        let short: Vec<String> = column_names(2).take(column_names(2).count() - 1).collect();
        let e = check_header(&short).unwrap_err();
        assert_eq!(
            (e.found.as_deref(), e.expected.as_deref()),
            (Some("beta_pitch_2"), Some("beta_roll_1")),
            "{e}"
        );
        let e = check_header(&["a", "b", "c"]).unwrap_err();
        assert_eq!((e.column, e.expected.as_deref()), (1, Some("k")));
    }

    #[test]
    fn a_row_writes_codes_and_f32_signals_under_the_header() {
        let mut r = LogRecord {
            k: 7,
            t: 0.0035,
            mode: Mode::Failsafe(Descent::start(
                crate::safety::descent::Cause::Stream,
                &crate::safety::State::default(),
                false,
            )),
            fresh: true,
            event: Event::FailsafeStale,
            arm_request: Some(false),
            round_trip_ms: 1.5,
            ..LogRecord::default()
        };
        r.measured.z = 0.1;
        r.output.beta_roll[1] = 2.0;
        let mut out = Vec::new();
        write_row(&mut out, &r, 2).unwrap();
        let line = String::from_utf8(out).unwrap();
        let cells: Vec<&str> = line.trim_end().split(',').collect();
        let names: Vec<String> = column_names(2).collect();
        assert_eq!(cells.len(), names.len());
        let at = |n: &str| cells[names.iter().position(|c| c == n).unwrap()];
        assert_eq!(
            (at("k"), at("t"), at("mode"), at("fresh")),
            ("7", "0.0035", "3", "1")
        );
        assert_eq!((at("m_z"), at("beta_roll_2")), ("0.1", "2"));
        assert_eq!((at("event"), at("arm_request")), ("4", "-1"));
        assert_eq!(at("round_trip_ms"), "1.5");
        assert!(line.ends_with('\n'));
    }
}
