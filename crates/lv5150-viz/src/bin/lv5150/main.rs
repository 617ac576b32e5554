//! `lv5150`: the viewer and command line of the lv5150 toolkit.
//!
//! A native program: in a browser the viewer is the `web` module's entry point instead
//! (`scripts/build-web`), so on wasm32 this binary only says so.

use std::process::ExitCode;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    use clap::Parser as _;
    use lv5150_viz::app::cli::{Cli, run};

    let cli = Cli::parse();
    let mut stdout = std::io::stdout().lock();
    match run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("lv5150: {error}");
            let mut source = std::error::Error::source(&error);
            while let Some(cause) = source {
                eprintln!("  caused by: {cause}");
                source = cause.source();
            }
            ExitCode::FAILURE
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() -> ExitCode {
    // The browser viewer is built by scripts/build-web from the library's web entry point.
    ExitCode::FAILURE
}
