//! Ctrl-C (and `SIGTERM`) while `lv5150 ik --in - --out FILE` writes: the hidden temporary
//! file is removed and the old output is left byte for byte (issue 25, item 9). Before the
//! handler the signal ended the process at once and the `.FILE.PID.N.tmp` stayed.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{bin, scratch};

/// The hidden temporary files in `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

/// Starts `ik --in -` into `dir/joints.csv` (which holds `old`), feeds it a header and a
/// row and keeps its input open, waits for its temporary file, sends `signal`; gives the
/// exit status.
fn interrupt_while_writing(dir: &Path, signal: &str) -> std::process::ExitStatus {
    let target = dir.join("joints.csv");
    let mut child = Command::new(bin())
        .args(["ik", "--in", "-", "--out", target.to_str().unwrap()])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    input
        .write_all(b"x_mm,y_mm,z_mm,pitch_deg,roll_deg\n250,0,100,-90,0\n")
        .unwrap();
    input.flush().unwrap();
    let begin = Instant::now();
    while temporaries(dir).is_empty() {
        assert!(
            begin.elapsed() < Duration::from_mins(1),
            "no temporary file appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before the signal"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    drop(input);
    status
}

#[test]
fn an_interrupted_ik_batch_leaves_no_temporary_and_the_old_output() {
    for (signal, name) in [("-INT", "int"), ("-TERM", "term")] {
        let dir = scratch(&format!("interrupt-{name}"));
        for left in temporaries(&dir) {
            std::fs::remove_file(dir.join(left)).unwrap();
        }
        std::fs::write(dir.join("joints.csv"), "precious\n").unwrap();
        let status = interrupt_while_writing(&dir, signal);
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        assert_eq!(temporaries(&dir), Vec::<String>::new(), "{signal}");
        assert_eq!(
            std::fs::read_to_string(dir.join("joints.csv")).unwrap(),
            "precious\n",
            "{signal}"
        );
    }
}
