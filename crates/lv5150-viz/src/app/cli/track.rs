//! `lv5150 track --in targets.csv --out commands.csv`: a recorded or live stream of targets
//! through the core's [`Tracker`], one joint command a row, as a teleoperation loop would
//! send them to the arm.
//!
//! Input: a header naming `x_mm, y_mm, z_mm` and an orientation, either `qw, qx, qy, qz` (a
//! unit quaternion, a full 6-D pose as phones and VR controllers give it) or `pitch_deg,
//! roll_deg` (the arm's task space); with neither, the orientation is free (position only).
//! A `t_s` column gives each row's time (s); without it `--rate-hz` sets the tick. Output:
//! every input column as it was, then `q1_deg … q5_deg`, `state` (`exact`, `projected`,
//! `clamped`, `at_limit`, `held`), `clamped_mm`, `projected_deg`, `rate_limited`,
//! `branch_changed` and `reason`. Streamed row by row (bounded memory, standard input and
//! output as `-`); the output appears whole or not at all.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use lv5150_kin::{
    Arm, HoldReason, Joints, TrackStep, Tracker, TrackerOptions, Xyzpr, joints_to_deg,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::ik_csv::bounded::RecordTooLong;
use super::ik_csv::csv_reader;
use crate::app::AppError;
use crate::app::args::RobotArgs;
use crate::app::output::{Output, is_stdio, same_file};

/// The columns added after the input's.
pub const TRACK_COLUMNS: [&str; 11] = [
    "q1_deg",
    "q2_deg",
    "q3_deg",
    "q4_deg",
    "q5_deg",
    "state",
    "clamped_mm",
    "projected_deg",
    "rate_limited",
    "branch_changed",
    "reason",
];

/// `lv5150 track`.
#[derive(Debug, Args)]
pub struct TrackArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The targets, one a tick (`-`: standard input).
    #[arg(long = "in", value_name = "TARGETS.csv")]
    pub input: PathBuf,
    /// Where to write the commands (`-`: standard output).
    #[arg(long = "out", value_name = "COMMANDS.csv")]
    pub output: PathBuf,
    /// The tick rate when the input has no `t_s` column (Hz).
    #[arg(long, value_name = "HZ")]
    pub rate_hz: Option<f64>,
    /// The start configuration (deg); home by default.
    #[arg(long, value_name = "DEG,...", allow_hyphen_values = true)]
    pub start_deg: Option<String>,
    /// Joint speed limit for every joint (deg/s), instead of the arm's own.
    #[arg(long, value_name = "DEG_PER_S")]
    pub max_speed_deg: Option<f64>,
}

/// How a row gives its orientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Orientation {
    Quaternion([usize; 4]),
    PitchRoll([usize; 2]),
    Free,
}

/// The header's columns that a row is read from.
#[derive(Debug, Clone, Copy)]
struct Columns {
    time: Option<usize>,
    xyz: [usize; 3],
    orientation: Orientation,
}

impl Columns {
    fn of(headers: &csv::StringRecord, source: &Path) -> Result<Columns, AppError> {
        let find = |name: &str| headers.iter().position(|h| h == name);
        let all = |names: &[&str]| names.iter().map(|n| find(n)).collect::<Option<Vec<_>>>();
        let Some(xyz) = all(&["x_mm", "y_mm", "z_mm"]) else {
            return Err(AppError::Csv {
                path: source.to_path_buf(),
                reason: "the header needs x_mm, y_mm, z_mm (and qw, qx, qy, qz or pitch_deg, \
                         roll_deg for an orientation, t_s for the time)"
                    .into(),
            });
        };
        let orientation = if let Some(q) = all(&["qw", "qx", "qy", "qz"]) {
            Orientation::Quaternion([q[0], q[1], q[2], q[3]])
        } else if let Some(pr) = all(&["pitch_deg", "roll_deg"]) {
            Orientation::PitchRoll([pr[0], pr[1]])
        } else {
            Orientation::Free
        };
        Ok(Columns {
            time: find("t_s"),
            xyz: [xyz[0], xyz[1], xyz[2]],
            orientation,
        })
    }
}

/// One row's target: a pose or a position, and its time.
enum RowTarget {
    Pose(Isometry3<f64>),
    Position(Vector3<f64>),
}

fn number(record: &csv::StringRecord, i: usize, row: usize, name: &str) -> Result<f64, String> {
    let cell = record.get(i).unwrap_or("");
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ if cell.is_empty() => Err(format!("row {row}: {name} is missing")),
        _ => Err(format!(
            "row {row}: {name} = `{cell}` is not a finite number"
        )),
    }
}

impl Columns {
    /// The row's time (if any) and target, in SI units.
    fn read(
        &self,
        arm: &Arm,
        record: &csv::StringRecord,
        row: usize,
        q: &Joints,
    ) -> Result<(Option<f64>, RowTarget), String> {
        let time = self
            .time
            .map(|i| number(record, i, row, "t_s"))
            .transpose()?;
        let mut p = [0.0; 3];
        for (k, name) in ["x_mm", "y_mm", "z_mm"].iter().enumerate() {
            p[k] = number(record, self.xyz[k], row, name)? * 1e-3;
        }
        let position = Vector3::from(p);
        let target = match self.orientation {
            Orientation::Free => RowTarget::Position(position),
            Orientation::Quaternion(i) => {
                let v: Vec<f64> = ["qw", "qx", "qy", "qz"]
                    .iter()
                    .zip(i)
                    .map(|(name, i)| number(record, i, row, name))
                    .collect::<Result<_, _>>()?;
                let raw = Quaternion::new(v[0], v[1], v[2], v[3]);
                if (raw.norm() - 1.0).abs() > 1e-3 {
                    return Err(format!(
                        "row {row}: the quaternion's norm is {}, not 1",
                        raw.norm()
                    ));
                }
                let rotation = UnitQuaternion::from_quaternion(raw);
                RowTarget::Pose(Isometry3::from_parts(
                    Translation3::from(position),
                    rotation,
                ))
            }
            Orientation::PitchRoll([ip, ir]) => {
                let pitch = number(record, ip, row, "pitch_deg")?.to_radians();
                let roll = number(record, ir, row, "roll_deg")?.to_radians();
                let xyzpr = Xyzpr {
                    position,
                    pitch,
                    roll,
                };
                let pose = arm
                    .pose_from_xyzpr(&xyzpr, q)
                    .map_err(|e| format!("row {row}: {e}"))?;
                RowTarget::Pose(pose)
            }
        };
        Ok((time, target))
    }
}

/// Counts of a tracked stream.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TrackSummary {
    /// Rows read (one command each).
    pub rows: usize,
    /// Rows whose command reached the target exactly.
    pub exact: usize,
    /// Rows whose target was projected, clamped or held at a limit.
    pub adjusted: usize,
    /// Rows that held the last command (a bad row or target).
    pub held: usize,
    /// Rows whose step the speed limit shortened.
    pub rate_limited: usize,
}

/// The tick of the stream: from the `t_s` column, else the rate.
struct Clock {
    period: f64,
    last: Option<f64>,
}

impl Clock {
    fn dt(&mut self, time: Option<f64>) -> f64 {
        match (time, self.last) {
            (Some(t), Some(last)) => {
                self.last = Some(t);
                t - last
            }
            (Some(t), None) => {
                self.last = Some(t);
                self.period
            }
            (None, _) => self.period,
        }
    }
}

/// The output cells after the input's for one step.
fn step_cells(step: &TrackStep) -> Vec<String> {
    let mut out: Vec<String> = joints_to_deg(&step.q)
        .iter()
        .map(|d| format!("{d:.6}"))
        .collect();
    let s = &step.status;
    out.push(s.state.name().to_string());
    out.push(format!("{:.3}", s.clamped * 1e3));
    out.push(format!("{:.3}", s.projected.to_degrees()));
    out.push(u8::from(s.rate_limited).to_string());
    out.push(u8::from(s.branch_changed).to_string());
    out.push(s.held.as_ref().map(ToString::to_string).unwrap_or_default());
    out
}

/// Tracks every row of `input` into `output`; both may be streams.
///
/// # Errors
/// [`AppError::Csv`] for a header without the columns, a record beyond the bound;
/// [`AppError::Io`] when reading or writing fails. A bad row is no error: it holds the last
/// command, with its reason.
pub fn track_csv(
    arm: &Arm,
    tracker: &mut Tracker,
    input: impl Read,
    output: impl Write,
    source: &Path,
    period: f64,
) -> Result<TrackSummary, AppError> {
    let mut reader = csv_reader(input);
    let csv_error = |reason: String| AppError::Csv {
        path: source.to_path_buf(),
        reason,
    };
    let headers = reader
        .headers()
        .map_err(|e| csv_error(format!("cannot read the header: {e}")))?
        .clone();
    let columns = Columns::of(&headers, source)?;
    let mut writer = csv::Writer::from_writer(output);
    let write_error = |e: csv::Error| csv_error(format!("cannot write the output: {e}"));
    let header: Vec<&str> = headers.iter().chain(TRACK_COLUMNS).collect();
    writer.write_record(&header).map_err(write_error)?;
    let mut clock = Clock { period, last: None };
    let mut summary = TrackSummary::default();
    let mut record = csv::StringRecord::new();
    loop {
        reader.get_mut().record_start = reader.position().byte();
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) if e.is_io_error() => {
                return Err(csv_error(format!("row {}: {e}", summary.rows + 1)));
            }
            Err(_) => {
                return Err(csv_error(format!(
                    "row {}: {RecordTooLong}",
                    summary.rows + 1
                )));
            }
        }
        summary.rows += 1;
        let parsed = columns.read(arm, &record, summary.rows, &tracker.command());
        let step = match parsed {
            Ok((time, target)) => {
                let dt = clock.dt(time);
                match target {
                    RowTarget::Pose(pose) => tracker.step(arm, &pose, dt),
                    RowTarget::Position(p) => tracker.step_position(arm, &p, dt),
                }
            }
            Err(reason) => tracker.hold(arm, HoldReason::InvalidTarget { reason }),
        };
        count(&mut summary, &step);
        let cells: Vec<String> = record
            .iter()
            .map(str::to_string)
            .chain(step_cells(&step))
            .collect();
        writer.write_record(&cells).map_err(write_error)?;
    }
    writer
        .flush()
        .map_err(|e| csv_error(format!("cannot write the output: {e}")))?;
    Ok(summary)
}

fn count(summary: &mut TrackSummary, step: &TrackStep) {
    use lv5150_kin::TrackState;
    match step.status.state {
        TrackState::Exact => summary.exact += 1,
        TrackState::Held => summary.held += 1,
        _ => summary.adjusted += 1,
    }
    summary.rate_limited += usize::from(step.status.rate_limited);
}

/// `lv5150 track`: the arm, the tracker, the streams; the counts to `out` (to standard error
/// when the commands go to standard output).
///
/// # Errors
/// Any [`AppError`] of the arguments, the arm, the files.
pub fn run_track(args: &TrackArgs, out: &mut dyn Write) -> Result<(), AppError> {
    args.robot.warn_unused_collision("track");
    let arm = args.robot.arm()?;
    let period = match args.rate_hz {
        Some(hz) if hz.is_finite() && hz > 0.0 => 1.0 / hz,
        Some(hz) => {
            return Err(AppError::InvalidArgument {
                what: "--rate-hz",
                value: lv5150_kin::format::Sig(hz).to_string(),
                reason: "must be a finite number of ticks per second above 0".into(),
            });
        }
        None => 1.0 / 60.0,
    };
    let start = match &args.start_deg {
        Some(t) => {
            lv5150_kin::joints_from_deg(crate::app::args::parse_list::<5>("--start-deg", t)?)
        }
        None => arm.home(),
    };
    let mut options = TrackerOptions::for_arm(&arm);
    if let Some(speed) = args.max_speed_deg {
        options.max_velocity = [speed.to_radians(); 5];
    }
    let mut tracker =
        Tracker::new(&arm, &start, options).map_err(|e| AppError::InvalidArgument {
            what: "--max-speed-deg / --start-deg",
            value: String::new(),
            reason: e.to_string(),
        })?;
    if !is_stdio(&args.input) && !is_stdio(&args.output) && same_file(&args.input, &args.output) {
        return Err(AppError::InvalidArgument {
            what: "--out",
            value: args.output.display().to_string(),
            reason: "is the same file as --in: write the commands to another file".into(),
        });
    }
    let reader: Box<dyn Read> = if is_stdio(&args.input) {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(
            std::fs::File::open(&args.input).map_err(|source| AppError::Io {
                action: "read",
                path: args.input.clone(),
                source,
            })?,
        )
    };
    let to_stdout = is_stdio(&args.output);
    let mut sink = Output::open(&args.output, out)?;
    let name = sink.name();
    let summary = track_csv(&arm, &mut tracker, reader, &mut sink, &args.input, period)?;
    sink.finish()?;
    let text = format!(
        "{} rows: {} exact, {} adjusted (projected, clamped or at a limit), {} held, {} rate \
         limited; wrote {}",
        summary.rows,
        summary.exact,
        summary.adjusted,
        summary.held,
        summary.rate_limited,
        name.display()
    );
    if to_stdout {
        let _ = writeln!(std::io::stderr(), "{text}");
        return Ok(());
    }
    writeln!(out, "{text}").map_err(|source| AppError::Io {
        action: "write",
        path: PathBuf::from("<stdout>"),
        source,
    })
}
