//! `lv5150 ik --in poses.csv --out joints.csv`: many targets, one answer per row.
//!
//! Input: a header naming the columns `x_mm, y_mm, z_mm, pitch_deg, roll_deg` (any order,
//! other columns ignored). Output: the input's five columns, then `q1_deg … q5_deg`,
//! `candidate`, `status` (`ok`, `unreachable`, `invalid`) and `reason`. Each row is solved
//! from the previous row's solution (a path stays on its branch), the first from `current`.
//! A bad row gets a reason and the file goes on.

use std::io::{Read, Write};
use std::path::Path;

use lv5150_kin::{Arm, Joints, Xyzpr, joints_to_deg};

use super::AppError;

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

/// Solves every row of `input` and writes `output`; `progress(done, total)` is called as rows
/// are solved.
///
/// # Errors
/// [`AppError::Csv`] when the header lacks a column or the file is not CSV at all;
/// [`AppError::Io`] when writing fails. Bad rows are no error: they get a reason.
pub fn solve_csv(
    arm: &Arm,
    input: impl Read,
    output: impl Write,
    current: &Joints,
    source: &Path,
    mut progress: impl FnMut(usize, usize),
) -> Result<BatchSummary, AppError> {
    let csv_error = |reason: String| AppError::Csv {
        path: source.to_path_buf(),
        reason,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(input);
    let headers = reader
        .headers()
        .map_err(|e| csv_error(format!("cannot read the header: {e}")))?
        .clone();
    let mut index = [0_usize; 5];
    for (slot, name) in index.iter_mut().zip(INPUT_COLUMNS) {
        *slot = headers.iter().position(|h| h == name).ok_or_else(|| {
            csv_error(format!(
                "no column `{name}` in the header (need {})",
                INPUT_COLUMNS.join(", ")
            ))
        })?;
    }
    let records: Vec<Result<csv::StringRecord, csv::Error>> = reader.records().collect();
    let total = records.len();
    let mut writer = csv::Writer::from_writer(output);
    let write_error = |e: csv::Error| AppError::Csv {
        path: source.to_path_buf(),
        reason: format!("cannot write the output: {e}"),
    };
    writer.write_record(OUTPUT_COLUMNS).map_err(write_error)?;
    let mut summary = BatchSummary::default();
    let mut q = *current;
    for (row, record) in records.into_iter().enumerate() {
        summary.rows += 1;
        let line = row + 2; // the header is line 1
        let parsed = record
            .map_err(|e| (Vec::new(), format!("line {line}: not CSV: {e}")))
            .and_then(|r| parse_row(&r, &index, line));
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
                match arm.ik_xyzpr(&target, &q) {
                    Ok(solution) => {
                        summary.solved += 1;
                        q = solution.q;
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
        writer.write_record(&out).map_err(write_error)?;
        progress(row + 1, total);
    }
    writer.flush().map_err(|e| AppError::Csv {
        path: source.to_path_buf(),
        reason: format!("cannot write the output: {e}"),
    })?;
    Ok(summary)
}

/// The five numbers of a row, or the raw cells and why they are no good.
fn parse_row(
    record: &csv::StringRecord,
    index: &[usize; 5],
    line: usize,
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
        assert!(
            text.lines()
                .nth(2)
                .is_some_and(|l| l.contains("invalid") && l.contains("not a number"))
        );
    }
}
