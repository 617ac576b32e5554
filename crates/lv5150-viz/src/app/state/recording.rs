//! A recording of Teleop mode's commands ([`TeleopRecording`]): one row a tick, the time,
//! the joint command and the tracker's status, written as CSV for the desktop's file and
//! the page's download alike.

use lv5150_kin::{Joints, TrackStatus, joints_to_deg};

/// The CSV's header: time (s, from the start of the recording), the five joint commands
/// (deg), the tracker's state and its adjustments (mm, deg), the joints held at a limit
/// (`q2 q3`, space-separated) and two flags (0 or 1).
pub const RECORDING_CSV_HEADER: &str = "t_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,state,clamped_mm,\
projected_deg,at_limit,rate_limited,branch_changed";

/// The most rows a recording keeps (100 minutes at 60 frames a second); past it the
/// recording stops by itself.
pub const MAX_RECORDED_ROWS: usize = 360_000;

/// One tick of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedRow {
    /// Time since the recording started (s).
    pub t_s: f64,
    /// The joint command (rad).
    pub q: Joints,
    /// What the tick did.
    pub status: TrackStatus,
}

/// The commands of Teleop mode while recording is on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TeleopRecording {
    on: bool,
    started_s: f64,
    rows: Vec<RecordedRow>,
}

impl TeleopRecording {
    /// Whether ticks are being recorded.
    #[must_use]
    pub fn is_on(&self) -> bool {
        self.on
    }

    /// The rows recorded so far.
    #[must_use]
    pub fn rows(&self) -> &[RecordedRow] {
        &self.rows
    }

    /// Starts a new recording at Teleop time `now_s` (the rows of an earlier one are dropped).
    pub fn start(&mut self, now_s: f64) {
        self.rows.clear();
        self.started_s = now_s;
        self.on = true;
    }

    /// Stops recording; the rows stay until the next start.
    pub fn stop(&mut self) {
        self.on = false;
    }

    /// Adds a tick at Teleop time `now_s` when recording; returns `false` when the recording
    /// just filled up and stopped.
    pub fn push(&mut self, now_s: f64, q: &Joints, status: &TrackStatus) -> bool {
        if !self.on {
            return true;
        }
        if self.rows.len() >= MAX_RECORDED_ROWS {
            self.on = false;
            return false;
        }
        self.rows.push(RecordedRow {
            t_s: now_s - self.started_s,
            q: *q,
            status: status.clone(),
        });
        true
    }

    /// The recording as CSV: [`RECORDING_CSV_HEADER`], then one line a row.
    #[must_use]
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(96 * (self.rows.len() + 1));
        out.push_str(RECORDING_CSV_HEADER);
        out.push('\n');
        for row in &self.rows {
            push_row(&mut out, row);
        }
        out
    }
}

fn push_row(out: &mut String, row: &RecordedRow) {
    use std::fmt::Write as _;
    let s = &row.status;
    let q = joints_to_deg(&row.q);
    let at_limit: Vec<String> = s.at_limits.iter().map(|i| format!("q{}", i + 1)).collect();
    // Writing into a String cannot fail.
    let _ = writeln!(
        out,
        "{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{},{:.3},{:.3},{},{},{}",
        row.t_s,
        q[0],
        q[1],
        q[2],
        q[3],
        q[4],
        s.state,
        s.clamped * 1e3,
        s.projected.to_degrees(),
        at_limit.join(" "),
        u8::from(s.rate_limited),
        u8::from(s.branch_changed),
    );
}
