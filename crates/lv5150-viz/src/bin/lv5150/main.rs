//! `lv5150`: the viewer and command line of the lv5150 toolkit.
//!
//! A native program: in a browser the viewer is the `web` module's entry point instead
//! (`scripts/build-web`), so on wasm32 this binary only says so.
//!
//! Nothing here panics on a closed or broken standard output or error: every write is
//! checked. A reader that went away (`lv5150 … | head`) ends the program quietly with status
//! 141 (what a shell reports for a process ended by `SIGPIPE`); a closed standard output is
//! an error (status 1), not a silent success.

use std::process::ExitCode;

/// The status after a broken pipe: 128 + `SIGPIPE`.
#[cfg(not(target_arch = "wasm32"))]
const BROKEN_PIPE_STATUS: u8 = 141;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    use std::io::Write as _;

    use clap::Parser as _;
    use lv5150_viz::app::cli::{Cli, run};

    if let Err(message) = lv5150_viz::app::output::remove_temporaries_on_interrupt() {
        eprintln!("lv5150: {message}");
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => return clap_exit(&error),
    };
    if matches!(cli.command, Some(lv5150_viz::app::cli::Command::Render(_))) {
        let current = std::env::var_os("XDG_RUNTIME_DIR");
        if let Some(dir) = lv5150_viz::app::cli::offscreen_runtime_dir(current.as_deref()) {
            // SAFETY: nothing else runs yet (no thread is started before this line), so no
            // one reads the environment while it changes.
            #[allow(unsafe_code)]
            unsafe {
                std::env::set_var("XDG_RUNTIME_DIR", dir);
            }
        }
    }
    let mut stdout = stdio::Stdout::default();
    let result = run(cli, &mut stdout).and_then(|()| {
        stdout
            .flush()
            .map_err(|source| lv5150_viz::app::AppError::Io {
                action: "write",
                path: "<stdout>".into(),
                source,
            })
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if stdio::is_broken_pipe(&error) => ExitCode::from(BROKEN_PIPE_STATUS),
        Err(error) => {
            stdio::print_error(&error);
            ExitCode::FAILURE
        }
    }
}

/// Prints clap's help, version or usage error (ignoring a closed stream) and gives its status.
#[cfg(not(target_arch = "wasm32"))]
fn clap_exit(error: &clap::Error) -> ExitCode {
    let code = u8::try_from(error.exit_code()).unwrap_or(2);
    if !error.use_stderr() && stdio::stdout_is_closed() {
        return ExitCode::FAILURE;
    }
    match error.print() {
        Ok(()) => ExitCode::from(code),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(BROKEN_PIPE_STATUS),
        Err(_) => ExitCode::FAILURE,
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod stdio {
    use std::fs::File;
    use std::io::{BufWriter, Write};
    use std::os::fd::AsFd as _;

    /// Standard output, opened at the first write as a duplicate of descriptor 1, so that a
    /// closed descriptor is an error (the standard library's handle drops the bytes
    /// silently) and a broken pipe an error instead of a panic.
    #[derive(Default)]
    pub struct Stdout {
        file: Option<BufWriter<File>>,
    }

    impl Stdout {
        fn file(&mut self) -> std::io::Result<&mut BufWriter<File>> {
            if self.file.is_none() {
                if stdout_is_closed() {
                    return Err(std::io::Error::other("standard output is closed"));
                }
                let fd = std::io::stdout().as_fd().try_clone_to_owned()?;
                self.file = Some(BufWriter::new(File::from(fd)));
            }
            self.file
                .as_mut()
                .ok_or_else(|| std::io::Error::other("standard output is not open"))
        }
    }

    impl Write for Stdout {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.file()?.write(buf)
        }

        fn flush(&mut self) -> std::io::Result<()> {
            match &mut self.file {
                Some(file) => file.flush(),
                None => Ok(()),
            }
        }
    }

    /// Whether descriptor 1 was closed when the program started. The standard library then
    /// opens `/dev/null` read-write in its place (a shell's `>/dev/null` is write-only), which
    /// Linux shows in `/proc/self/fdinfo/1`; elsewhere only a descriptor still closed counts.
    pub fn stdout_is_closed() -> bool {
        if std::io::stdout().as_fd().try_clone_to_owned().is_err() {
            return true;
        }
        let is_null = std::fs::read_link("/proc/self/fd/1")
            .is_ok_and(|target| target == std::path::Path::new("/dev/null"));
        is_null && opened_read_write("/proc/self/fdinfo/1")
    }

    /// Whether an fdinfo file says `O_RDWR` (flags in octal, access mode in the low 2 bits).
    fn opened_read_write(fdinfo: &str) -> bool {
        std::fs::read_to_string(fdinfo).is_ok_and(|text| {
            text.lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|flags| u32::from_str_radix(flags.trim(), 8).ok())
                .is_some_and(|flags| flags & 0o3 == 0o2)
        })
    }

    /// Whether the error comes from a reader that went away.
    pub fn is_broken_pipe(error: &(dyn std::error::Error + 'static)) -> bool {
        let mut cause = Some(error);
        while let Some(e) = cause {
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            {
                return true;
            }
            cause = e.source();
        }
        false
    }

    /// Prints `lv5150: error` and the causes not already said, ignoring a closed stderr.
    pub fn print_error(error: &(dyn std::error::Error + 'static)) {
        let mut stderr = std::io::stderr().lock();
        let mut said = error.to_string();
        let _ = writeln!(stderr, "lv5150: {said}");
        let mut cause = error.source();
        while let Some(e) = cause {
            let text = e.to_string();
            if !said.contains(&text) {
                let _ = writeln!(stderr, "  caused by: {text}");
                said.push('\n');
                said.push_str(&text);
            }
            cause = e.source();
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() -> ExitCode {
    // The browser viewer is built by scripts/build-web from the library's web entry point.
    ExitCode::FAILURE
}
