//! `lv5150 ik --in poses.csv --out joints.csv`: many targets, one answer per row.
//!
//! Input: a header naming the columns `x_mm, y_mm, z_mm, pitch_deg, roll_deg` (any order,
//! other columns kept), `#` comment lines allowed. Output: the input's five columns, then
//! `q1_deg … q5_deg`, `candidate`, `status` (`ok`, `unreachable`, `invalid`) and `reason`,
//! then the input's other columns in their order (named `input_NAME` where a name is one of
//! the output's), so that a row needs no joining back to its input.
//! Each row is solved from the previous row's solution (a path stays on its branch), the
//! first from `current`. A bad row gets a reason (with its physical line) and the file goes
//! on.
//!
//! The input is streamed row by row: memory stays bounded whatever its size. A record (with
//! the comment lines before it) longer than [`MAX_RECORD_BYTES`] stops the batch, so
//! `/dev/zero`, a FIFO or standard input (`-`) are read with the same bound. The header is
//! checked before the output is opened, and the output appears only once complete
//! ([`crate::app::output`]).

use std::io::{Read, Write};
use std::path::Path;

use lv5150_kin::{Arm, Joints, Xyzpr, joints_to_deg};

use crate::app::AppError;
use crate::app::output::{Output, is_stdio, same_file};

/// Input column names, in the order they are read.
pub const INPUT_COLUMNS: [&str; 5] = ["x_mm", "y_mm", "z_mm", "pitch_deg", "roll_deg"];

/// Output column names.
pub const OUTPUT_COLUMNS: [&str; 13] = [
    "x_mm",
    "y_mm",
    "z_mm",
    "pitch_deg",
    "roll_deg",
    "q1_deg",
    "q2_deg",
    "q3_deg",
    "q4_deg",
    "q5_deg",
    "candidate",
    "status",
    "reason",
];

/// The longest record read, in bytes (with the comment and blank lines before it).
pub const MAX_RECORD_BYTES: u64 = 64 * 1024;

/// The CSV reader's buffer: the most read ahead of the record being parsed.
pub(crate) const READ_BUFFER_BYTES: usize = 8 * 1024;

/// Input files from this size on (bytes) get a progress bar on a terminal.
const PROGRESS_BAR_BYTES: u64 = 64 * 1024;

/// The CSV reader of an input file: fields trimmed, rows of any length, `#` comments, over a
/// reader bounded per record.
pub(crate) fn csv_reader<R: Read>(input: R) -> csv::Reader<BoundedReader<R>> {
    csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .comment(Some(b'#'))
        .buffer_capacity(READ_BUFFER_BYTES)
        .from_reader(BoundedReader::new(input))
}

/// Counts of a batch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BatchSummary {
    /// Rows read.
    pub rows: usize,
    /// Rows solved.
    pub solved: usize,
    /// Rows with a reachable-but-no-solution or unreachable target.
    pub unreachable: usize,
    /// Rows that could not be parsed.
    pub invalid: usize,
}

pub(crate) mod bounded;

use bounded::{BoundedReader, RecordTooLong, too_long};

/// A CSV of targets whose header has been read and checked.
pub struct PosesCsv<'p, R: Read> {
    reader: csv::Reader<BoundedReader<R>>,
    index: [usize; 5],
    /// The input's other columns: their positions and their names in the output.
    extra: Vec<(usize, String)>,
    source: &'p Path,
}

impl<'p, R: Read> PosesCsv<'p, R> {
    /// Reads the header of `input` (named `source` in messages).
    ///
    /// # Errors
    /// [`AppError::Csv`] naming `source` for an empty file, a header without a column, a
    /// header beyond [`MAX_RECORD_BYTES`]; [`AppError::Io`] when reading fails.
    pub fn open(input: R, source: &'p Path) -> Result<Self, AppError> {
        let mut reader = csv_reader(input);
        let csv_error = |reason: String| AppError::Csv {
            path: source.to_path_buf(),
            reason,
        };
        let headers = match reader.headers() {
            Ok(h) => h.clone(),
            Err(e) if too_long(&e) => {
                return Err(csv_error(format!(
                    "line 1: {RecordTooLong} (is it a CSV file?)"
                )));
            }
            Err(e) => return Err(read_error(e, source)),
        };
        if headers.is_empty() {
            return Err(csv_error(format!(
                "the file is empty: expected a header naming {}",
                INPUT_COLUMNS.join(", ")
            )));
        }
        let mut index = [0_usize; 5];
        for (slot, name) in index.iter_mut().zip(INPUT_COLUMNS) {
            *slot = headers.iter().position(|h| h == name).ok_or_else(|| {
                csv_error(format!(
                    "no column `{name}` in the header (need {})",
                    INPUT_COLUMNS.join(", ")
                ))
            })?;
        }
        let extra = headers
            .iter()
            .enumerate()
            .filter(|(i, _)| !index.contains(i))
            .map(|(i, name)| {
                let name = if OUTPUT_COLUMNS.contains(&name) {
                    format!("input_{name}")
                } else {
                    name.to_owned()
                };
                (i, name)
            })
            .collect();
        Ok(Self {
            reader,
            index,
            extra,
            source,
        })
    }

    /// Bytes of the input read so far.
    #[must_use]
    pub fn bytes_read(&self) -> u64 {
        self.reader.position().byte()
    }

    /// The physical line (from 1) on which the record just read starts.
    fn record_line(&self, record: &csv::StringRecord) -> u64 {
        let end = self.reader.position();
        // The reader has counted the newline ending the record, if the record ended with
        // one (`\n`; with `\r\n` it stops at the `\r`, at the end of the file at the last
        // byte).
        let ended_by_newline = end
            .byte()
            .checked_sub(1)
            .and_then(|b| self.reader.get_ref().byte_at(b))
            == Some(b'\n');
        let inside: usize = record
            .iter()
            .map(|f| f.bytes().filter(|&b| b == b'\n').count())
            .sum();
        end.line()
            .saturating_sub(u64::from(ended_by_newline))
            .saturating_sub(inside as u64)
            .max(1)
    }

    /// Solves every row into `output` (named `output_name` in messages);
    /// `progress(bytes_read, rows)` is called after each row.
    ///
    /// # Errors
    /// [`AppError::Csv`] for a record beyond [`MAX_RECORD_BYTES`], [`AppError::Io`] naming
    /// the input when reading fails and `output_name` when writing fails. Bad rows are no
    /// error: they get a reason.
    pub fn solve(
        mut self,
        arm: &Arm,
        output: impl Write,
        output_name: &Path,
        current: &Joints,
        mut progress: impl FnMut(u64, usize),
    ) -> Result<BatchSummary, AppError> {
        let mut writer = csv::Writer::from_writer(output);
        let write_error = |e: csv::Error| match e.into_kind() {
            csv::ErrorKind::Io(source) => AppError::Io {
                action: "write",
                path: output_name.to_path_buf(),
                source,
            },
            other => AppError::Csv {
                path: output_name.to_path_buf(),
                reason: format!("cannot write the output: {other:?}"),
            },
        };
        let header = OUTPUT_COLUMNS
            .iter()
            .copied()
            .chain(self.extra.iter().map(|(_, name)| name.as_str()));
        writer.write_record(header).map_err(write_error)?;
        let mut summary = BatchSummary::default();
        let mut q = *current;
        let mut record = csv::StringRecord::new();
        loop {
            let start = self.reader.position().clone();
            self.reader.get_mut().record_start = start.byte();
            let parsed = match self.reader.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) if self.reader.position().byte() - start.byte() > MAX_RECORD_BYTES => {
                    return Err(self.too_long_error(start.line()));
                }
                Ok(true) => {
                    let line = self.record_line(&record);
                    parse_row(&record, &self.index, line)
                }
                Err(e) if too_long(&e) => return Err(self.too_long_error(start.line())),
                Err(e) if e.is_io_error() => return Err(read_error(e, self.source)),
                Err(e) => {
                    let line = self.record_line(&record);
                    let why = match e.kind() {
                        csv::ErrorKind::Utf8 { err, .. } => {
                            format!("field {} is not UTF-8 text", err.field() + 1)
                        }
                        _ => format!("not CSV: {e}"),
                    };
                    Err((Vec::new(), format!("line {line}: {why}")))
                }
            };
            summary.rows += 1;
            let mut out = solve_row(arm, parsed, &mut q, &mut summary);
            out.extend(
                self.extra
                    .iter()
                    .map(|&(i, _)| record.get(i).unwrap_or("").to_owned()),
            );
            writer.write_record(&out).map_err(write_error)?;
            progress(self.bytes_read(), summary.rows);
        }
        writer.flush().map_err(|source| AppError::Io {
            action: "write",
            path: output_name.to_path_buf(),
            source,
        })?;
        Ok(summary)
    }

    fn too_long_error(&self, line: u64) -> AppError {
        AppError::Csv {
            path: self.source.to_path_buf(),
            reason: format!("line {line}: {RecordTooLong} (is it a CSV file?)"),
        }
    }
}

fn read_error(error: csv::Error, source: &Path) -> AppError {
    let path = source.to_path_buf();
    match error.into_kind() {
        csv::ErrorKind::Io(source) => AppError::Io {
            action: "read",
            path,
            source,
        },
        other => AppError::Csv {
            path,
            reason: format!("cannot read the header: {other:?}"),
        },
    }
}

/// The output cells of a row: its five numbers, the joints or why there are none.
fn solve_row(
    arm: &Arm,
    parsed: Result<[f64; 5], (Vec<String>, String)>,
    q: &mut Joints,
    summary: &mut BatchSummary,
) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(OUTPUT_COLUMNS.len());
    match parsed {
        Err((raw, reason)) => {
            summary.invalid += 1;
            out.extend(raw);
            out.resize(10, String::new());
            out.extend([String::new(), "invalid".into(), reason]);
        }
        Ok(values) => {
            out.extend(values.iter().map(|v| format!("{v}")));
            let target =
                Xyzpr::from_mm_deg([values[0], values[1], values[2]], values[3], values[4]);
            match arm.ik_xyzpr(&target, q) {
                Ok(solution) => {
                    summary.solved += 1;
                    *q = solution.q;
                    out.extend(joints_to_deg(&solution.q).iter().map(|d| format!("{d:.6}")));
                    out.extend([solution.index.to_string(), "ok".into(), String::new()]);
                }
                Err(e) => {
                    summary.unreachable += 1;
                    out.resize(10, String::new());
                    out.extend([String::new(), "unreachable".into(), e.to_string()]);
                }
            }
        }
    }
    out
}

/// Solves every row of `input` and writes `output` (both in memory or streams);
/// `progress(bytes_read, rows)` is called after each row.
///
/// # Errors
/// See [`PosesCsv::open`] and [`PosesCsv::solve`].
pub fn solve_csv(
    arm: &Arm,
    input: impl Read,
    output: impl Write,
    current: &Joints,
    source: &Path,
    progress: impl FnMut(u64, usize),
) -> Result<BatchSummary, AppError> {
    PosesCsv::open(input, source)?.solve(arm, output, Path::new("<output>"), current, progress)
}

/// A rate as a person reads it: `62049 rows/s`.
#[must_use]
pub fn format_rate(rows: usize, seconds: f64) -> String {
    if seconds > 0.0 {
        #[allow(clippy::cast_precision_loss, reason = "a displayed rate")]
        let rate = (rows as f64 / seconds).round();
        format!("{rate:.0} rows/s")
    } else {
        "- rows/s".into()
    }
}

/// `lv5150 ik --in input --out output`: checks, streams, writes the joints whole or not at
/// all, and reports the counts to `out` (to standard error when the joints go to `-`).
///
/// # Errors
/// [`AppError::InvalidArgument`] for `--out` naming the input file; see
/// [`PosesCsv::open`], [`PosesCsv::solve`] and [`Output::finish`].
pub fn run(
    arm: &Arm,
    input: &Path,
    output: &Path,
    current: &Joints,
    out: &mut dyn Write,
) -> Result<(), AppError> {
    if !is_stdio(input) && !is_stdio(output) && same_file(input, output) {
        return Err(AppError::InvalidArgument {
            what: "--out",
            value: output.display().to_string(),
            reason: format!(
                "is the same file as --in `{}`: write the joints to another file",
                input.display()
            ),
        });
    }
    let (reader, size): (Box<dyn Read>, Option<u64>) = if is_stdio(input) {
        (Box::new(std::io::stdin().lock()), None)
    } else {
        let file = std::fs::File::open(input).map_err(|source| AppError::Io {
            action: "read",
            path: input.to_path_buf(),
            source,
        })?;
        let size = file
            .metadata()
            .ok()
            .filter(std::fs::Metadata::is_file)
            .map(|m| m.len());
        (Box::new(file), size)
    };
    let poses = PosesCsv::open(reader, input)?;
    let to_stdout = is_stdio(output);
    let mut sink = Output::open(output, out)?;
    let name = sink.name();
    let bar = size.filter(|&s| s >= PROGRESS_BAR_BYTES).map(progress_bar);
    let started = std::time::Instant::now();
    let summary = poses.solve(arm, &mut sink, &name, current, |bytes, rows| {
        if let Some(bar) = &bar {
            bar.set_position(bytes);
            if rows % 1024 == 0 {
                bar.set_message(format_rate(rows, started.elapsed().as_secs_f64()));
            }
        }
    })?;
    sink.finish()?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let text = format!(
        "{} rows: {} solved, {} unreachable, {} invalid; wrote {}",
        summary.rows,
        summary.solved,
        summary.unreachable,
        summary.invalid,
        name.display()
    );
    if to_stdout {
        // The joints went to standard output; the counts are only a note.
        let _ = writeln!(std::io::stderr(), "{text}");
        Ok(())
    } else {
        writeln!(out, "{text}").map_err(|source| AppError::Io {
            action: "write",
            path: std::path::PathBuf::from("<stdout>"),
            source,
        })
    }
}

fn progress_bar(total_bytes: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total_bytes);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {bytes}/{total_bytes}, {msg}, eta {eta}")
    {
        bar.set_style(style);
    }
    bar.set_message("- rows/s");
    bar
}

/// The five numbers of a row, or the raw cells and why they are no good.
fn parse_row(
    record: &csv::StringRecord,
    index: &[usize; 5],
    line: u64,
) -> Result<[f64; 5], (Vec<String>, String)> {
    let raw: Vec<String> = index
        .iter()
        .map(|&i| record.get(i).unwrap_or("").to_string())
        .collect();
    let mut values = [0.0; 5];
    for ((value, cell), name) in values.iter_mut().zip(&raw).zip(INPUT_COLUMNS) {
        match cell.parse::<f64>() {
            Ok(v) if v.is_finite() => *value = v,
            Ok(v) => {
                return Err((
                    raw.clone(),
                    format!("line {line}: {name} = {v} is not finite"),
                ));
            }
            Err(_) if cell.is_empty() => {
                return Err((raw.clone(), format!("line {line}: {name} is missing")));
            }
            Err(_) => {
                return Err((
                    raw.clone(),
                    format!("line {line}: {name} = `{cell}` is not a number"),
                ));
            }
        }
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn other_input_columns_follow_the_answer() {
        let arm = Arm::lab_volt_5150();
        let input = "id,x_mm,y_mm,z_mm,pitch_deg,roll_deg,status\n\
                     a7,250,0,100,-90,0,todo\n\
                     b8,abc,0,100,-90,0\n";
        let mut out = Vec::new();
        let summary = solve_csv(
            &arm,
            input.as_bytes(),
            &mut out,
            &arm.home(),
            Path::new("t.csv"),
            |_, _| {},
        );
        assert!(summary.is_ok(), "{summary:?}");
        let text = String::from_utf8_lossy(&out);
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].ends_with(",status,reason,id,input_status"),
            "{}",
            lines[0]
        );
        assert!(lines[1].ends_with(",ok,,a7,todo"), "{}", lines[1]);
        assert!(
            lines[2].contains(",invalid,") && lines[2].ends_with(",b8,"),
            "{}",
            lines[2]
        );
    }

    #[test]
    fn rates_are_whole_rows_per_second() {
        assert_eq!(format_rate(62_049, 1.0), "62049 rows/s");
        assert_eq!(format_rate(124_099, 2.0), "62050 rows/s");
        assert_eq!(format_rate(5, 0.0), "- rows/s");
    }

    #[test]
    fn a_bad_row_gets_a_reason_and_the_rest_is_solved() {
        let arm = Arm::lab_volt_5150();
        let input = "x_mm,y_mm,z_mm,pitch_deg,roll_deg\n\
                     250,0,100,-90,0\n\
                     abc,0,100,-90,0\n\
                     900,0,100,0,0\n\
                     200,50,120,-90,10\n";
        let mut out = Vec::new();
        let summary = solve_csv(
            &arm,
            input.as_bytes(),
            &mut out,
            &arm.home(),
            Path::new("test.csv"),
            |_, _| {},
        );
        let Ok(summary) = summary else {
            panic!("{summary:?}");
        };
        assert_eq!(
            summary,
            BatchSummary {
                rows: 4,
                solved: 2,
                unreachable: 1,
                invalid: 1
            }
        );
        let text = String::from_utf8_lossy(&out);
        assert_eq!(text.lines().count(), 5);
        assert!(!text.contains("input_"), "{text}");
        assert!(
            text.lines()
                .nth(2)
                .is_some_and(|l| l.contains("invalid") && l.contains("not a number"))
        );
    }
}
