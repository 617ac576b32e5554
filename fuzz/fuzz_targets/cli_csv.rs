//! Raw bytes as the CSV of `lv5150 ik --in`: the streamed reader and solver return a summary
//! or an error, never panic or hang, and lose no row: every data record of the input is one
//! row of the output, counted once as solved, unreachable or invalid.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use lv5150_kin::Arm;
use lv5150_viz::app::batch::{OUTPUT_COLUMNS, solve_csv};

fuzz_target!(|data: &[u8]| {
    let arm = Arm::lab_volt_5150();
    let mut output = Vec::new();
    let Ok(summary) = solve_csv(
        &arm,
        data,
        &mut output,
        &arm.home(),
        Path::new("fuzz.csv"),
        |_, _| {},
    ) else {
        return;
    };
    assert_eq!(
        summary.solved + summary.unreachable + summary.invalid,
        summary.rows
    );
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(output.as_slice());
    let header = reader.headers().expect("the output has a header").clone();
    assert!(header.iter().eq(OUTPUT_COLUMNS), "{header:?}");
    let records: Result<Vec<_>, _> = reader.records().collect();
    let rows = records.expect("the output is CSV").len();
    assert_eq!(rows, summary.rows);
});
