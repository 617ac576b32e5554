//! A recording of Teleop mode's commands ([`TeleopRecording`]): one row a tick, the time,
//! the joint command and the tracker's status, written as CSV for the desktop's file and
//! the page's download alike.

use lv5150_kin::{Joints, TrackStatus, joints_to_deg};

/// The UTC date and time of `unix_s` (seconds since 1970) as `YYYYMMDD-HHMMSS`, for file
/// names that sort by time.
#[must_use]
pub fn utc_stamp(unix_s: u64) -> String {
    let days = i64::try_from(unix_s / 86_400).unwrap_or(0);
    let secs = unix_s % 86_400;
    // Days since 1970-01-01 as a civil date (the proleptic Gregorian calendar).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

/// `path` if no file is there, else the first of `stem-2.ext`, `stem-3.ext`, … that is free:
/// a screenshot or recording saved within the same second as an earlier one (names carry
/// the time to the second) does not overwrite it.
#[must_use]
pub fn unused_path(path: &std::path::Path) -> std::path::PathBuf {
    if !path.exists() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let extension = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    (2_u32..=100_000)
        .map(|n| path.with_file_name(format!("{stem}-{n}{extension}")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| path.to_path_buf())
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_are_utc_dates_and_a_taken_name_gets_a_counter() {
        assert_eq!(utc_stamp(0), "19700101-000000");
        // 2026-12-21 18:09:12 UTC; 2024-02-29 23:59:59 UTC (a leap day).
        assert_eq!(utc_stamp(1_797_876_552), "20261221-180912");
        assert_eq!(utc_stamp(1_709_251_199), "20240229-235959");
        let dir = std::env::temp_dir().join(format!("lv5150-names-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let first = dir.join("lv5150-20261221-180912.png");
        assert_eq!(unused_path(&first), first);
        std::fs::write(&first, b"1").unwrap();
        let second = unused_path(&first);
        assert_eq!(second, dir.join("lv5150-20261221-180912-2.png"));
        std::fs::write(&second, b"2").unwrap();
        assert_eq!(
            unused_path(&first),
            dir.join("lv5150-20261221-180912-3.png")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
