//! The command line under misuse and failure: outputs appear whole or not at all, inputs are
//! streamed with a bound, closed pipes and full disks are reported, values are checked.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{bin, renderer, scratch};

const HEADER: &str = "x_mm,y_mm,z_mm,pitch_deg,roll_deg\n";
const POSES: &str = "x_mm,y_mm,z_mm,pitch_deg,roll_deg\n250,0,100,-90,0\n200,60,120,-70,10\n";

fn lv5150(args: &[&str]) -> Command {
    let mut command = Command::new(bin());
    command
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    command
}

fn run(args: &[&str]) -> Output {
    lv5150(args).output().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The hidden temporary files left in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn ik_refuses_out_naming_its_input_and_keeps_it() {
    let dir = scratch("rel-same");
    let input = dir.join("poses.csv");
    std::fs::write(&input, POSES).unwrap();
    let link = dir.join("link.csv");
    let _ = std::fs::remove_file(&link);
    std::fs::hard_link(&input, &link).unwrap();
    let dotted = dir.join(".").join("poses.csv");
    for out in [&input, &dotted, &link] {
        let result = run(&["ik", "--in", s(&input), "--out", s(out)]);
        assert!(!result.status.success(), "{out:?}");
        assert!(stderr(&result).contains("same file"), "{}", stderr(&result));
        assert_eq!(std::fs::read_to_string(&input).unwrap(), POSES);
    }
}

#[test]
fn a_refused_input_leaves_the_output_as_it_was_or_absent() {
    let dir = scratch("rel-header");
    let existing = dir.join("joints.csv");
    std::fs::write(&existing, "precious\n").unwrap();
    let cases = [
        ("bad.csv", "a,b,c\n1,2,3\n", "no column `x_mm`"),
        ("empty.csv", "", "empty"),
        ("comments.csv", "# only a comment\n\n", "empty"),
    ];
    for (name, text, says) in cases {
        let input = dir.join(name);
        std::fs::write(&input, text).unwrap();
        let result = run(&["ik", "--in", s(&input), "--out", s(&existing)]);
        assert!(!result.status.success());
        assert!(
            stderr(&result).contains(says),
            "{name}: {}",
            stderr(&result)
        );
        assert_eq!(std::fs::read_to_string(&existing).unwrap(), "precious\n");
        let fresh = dir.join(format!("{name}.out.csv"));
        let result = run(&["ik", "--in", s(&input), "--out", s(&fresh)]);
        assert!(!result.status.success());
        assert!(!fresh.exists(), "{name}: an output was left behind");
    }
    assert_eq!(leftovers(&dir), Vec::<String>::new());
    // A good input replaces the file whole.
    let input = dir.join("good.csv");
    std::fs::write(&input, POSES).unwrap();
    let result = run(&["ik", "--in", s(&input), "--out", s(&existing)]);
    assert!(result.status.success(), "{}", stderr(&result));
    let text = std::fs::read_to_string(&existing).unwrap();
    assert!(
        text.starts_with("x_mm,y_mm,z_mm") && text.lines().count() == 3,
        "{text}"
    );
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

#[test]
fn out_dash_writes_the_joints_to_stdout() {
    let dir = scratch("rel-dash");
    let input = dir.join("poses.csv");
    std::fs::write(&input, POSES).unwrap();
    let _ = std::fs::remove_file(dir.join("-"));
    let result = lv5150(&["ik", "--in", s(&input), "--out", "-"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(result.status.success(), "{}", stderr(&result));
    let text = String::from_utf8_lossy(&result.stdout);
    assert!(
        text.starts_with("x_mm,y_mm,z_mm,pitch_deg,roll_deg,q1_deg"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 3);
    assert!(!dir.join("-").exists());
    assert!(stderr(&result).contains("2 rows: 2 solved"));
    // `--in -` reads standard input.
    let mut child = lv5150(&["ik", "--in", "-", "--out", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(POSES.as_bytes())
        .unwrap();
    let piped = child.wait_with_output().unwrap();
    assert!(piped.status.success());
    assert_eq!(piped.stdout, result.stdout);
}

fn reasons(input: &str) -> Vec<String> {
    let dir = scratch("rel-lines");
    let path = dir.join("lines.csv");
    std::fs::write(&path, input).unwrap();
    let result = run(&["ik", "--in", s(&path), "--out", "-"]);
    assert!(result.status.success(), "{}", stderr(&result));
    let mut reader = csv::Reader::from_reader(result.stdout.as_slice());
    reader
        .records()
        .map(|r| r.unwrap()[12].to_string())
        .collect()
}

#[test]
fn row_errors_name_the_physical_line() {
    let text =
        format!("# poses\n{HEADER}# a comment\n\n250,oops,100,-90,0\n250,0,100,-90,0\n1,2\n");
    let r = reasons(&text);
    assert!(r[0].starts_with("line 5:"), "{r:?}");
    assert!(r[2].starts_with("line 7:"), "{r:?}");
    let crlf = format!(
        "{}250,0,100,-90,0\r\n250,oops,100,-90,0\r\n",
        HEADER.replace('\n', "\r\n")
    );
    let r = reasons(&crlf);
    assert!(r[1].starts_with("line 3:"), "{r:?}");
    let no_final_newline = format!("{HEADER}250,0,100,-90,0\nnope,0,100,-90,0");
    let r = reasons(&no_final_newline);
    assert!(r[1].starts_with("line 3:"), "{r:?}");
}

/// Waits for a child at most `limit`, killing it after.
fn wait_at_most(mut child: std::process::Child, limit: Duration) -> Output {
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn an_endless_or_huge_record_stops_with_its_line() {
    let dir = scratch("rel-zero");
    let out = dir.join("zero.csv");
    let child = lv5150(&["ik", "--in", "/dev/zero", "--out", s(&out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let result = wait_at_most(child, Duration::from_mins(1));
    assert!(!result.status.success());
    let err = stderr(&result);
    assert!(err.contains("line 1") && err.contains("64 KiB"), "{err}");
    assert!(!out.exists());
    let long = dir.join("long.csv");
    std::fs::write(
        &long,
        format!("{HEADER}250,0,100,-90,0\n{}\n", "9".repeat(100_000)),
    )
    .unwrap();
    let result = run(&["ik", "--in", s(&long), "--out", s(&out)]);
    assert!(!result.status.success());
    assert!(stderr(&result).contains("line 3"), "{}", stderr(&result));
    assert!(!out.exists());
}

#[test]
fn batch_write_errors_name_the_output_file() {
    let dir = scratch("rel-full");
    let input = dir.join("poses.csv");
    std::fs::write(&input, POSES).unwrap();
    let result = run(&["ik", "--in", s(&input), "--out", "/dev/full"]);
    assert!(!result.status.success());
    let err = stderr(&result);
    assert!(
        err.contains("/dev/full") && err.contains("No space"),
        "{err}"
    );
}

#[test]
fn render_refuses_another_format_without_touching_the_file() {
    let dir = scratch("rel-jpg");
    let photo = dir.join("photo.jpg");
    let bytes: Vec<u8> = (0..=255).collect();
    std::fs::write(&photo, &bytes).unwrap();
    let fresh = dir.join("new.jpg");
    for out in [&photo, &fresh] {
        let result = run(&[
            "render",
            "--joints-deg",
            "0,90,-90,0,0",
            "--size",
            "32x24",
            "--out",
            s(out),
        ]);
        assert!(!result.status.success());
        assert!(stderr(&result).contains("PNG"), "{}", stderr(&result));
    }
    assert_eq!(std::fs::read(&photo).unwrap(), bytes);
    assert!(!fresh.exists());
}

#[test]
fn render_reports_a_full_disk_and_writes_png_to_stdout() {
    if renderer().is_none() {
        return;
    }
    let args = [
        "render",
        "--joints-deg",
        "0,90,-90,0,0",
        "--size",
        "64x48",
        "--out",
    ];
    let result = run(&[&args[..], &["/dev/full"]].concat());
    assert!(!result.status.success());
    assert!(!String::from_utf8_lossy(&result.stdout).contains("wrote"));
    assert!(stderr(&result).contains("/dev/full"), "{}", stderr(&result));
    let result = run(&[&args[..], &["-"]].concat());
    assert!(result.status.success(), "{}", stderr(&result));
    let image = image::load_from_memory(&result.stdout).unwrap();
    assert_eq!((image.width(), image.height()), (64, 48));
    // A file is replaced whole, with nothing left beside it.
    let dir = scratch("rel-png");
    let png = dir.join("arm.png");
    std::fs::write(&png, b"old").unwrap();
    let result = run(&[&args[..], &[s(&png)]].concat());
    assert!(result.status.success(), "{}", stderr(&result));
    assert_eq!(image::open(&png).unwrap().width(), 64);
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

#[test]
fn sizes_and_gripper_openings_are_checked_with_their_range() {
    let dir = scratch("rel-values");
    let out = dir.join("v.png");
    let _ = std::fs::remove_file(&out); // left by an earlier run that drew one
    let render = |extra: &[&str]| {
        let base = ["render", "--joints-deg", "0,90,-90,0,0", "--out", s(&out)];
        run(&[&base[..], extra].concat())
    };
    for size in ["8193x8193", "8193x10", "-5x10", "0x10"] {
        let result = render(&["--size", size]);
        assert!(!result.status.success(), "{size}");
        let err = stderr(&result);
        assert!(
            err.contains("--size") && err.contains("8192"),
            "{size}: {err}"
        );
        assert!(
            !err.contains("alidation") && !err.contains("unexpected argument"),
            "{err}"
        );
    }
    for gripper in ["nan", "inf", "-1", "80"] {
        let result = render(&["--size", "16x16", "--gripper-mm", gripper]);
        assert!(!result.status.success(), "{gripper}");
        let err = stderr(&result);
        assert!(
            err.contains("--gripper-mm") && err.contains("0 to 60"),
            "{err}"
        );
    }
    // A URDF arm's opening is a fraction: out of [0, 1] is refused, not clamped.
    for opening in ["nan", "-0.5", "1.5"] {
        let result = render(&["--size", "16x16", "--gripper-open", opening]);
        assert!(!result.status.success(), "{opening}");
        let err = stderr(&result);
        assert!(
            err.contains("--gripper-open") && err.contains("from 0 (closed) to 1 (open)"),
            "{err}"
        );
    }
    assert!(!out.exists());
}

#[test]
fn closed_pipes_end_without_a_panic() {
    let fk = ["fk", "--joints-deg", "0,90,-90,0,0"];
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let result = lv5150(&fk)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(!result.status.success());
    assert_ne!(result.status.code(), Some(101));
    assert_eq!(stderr(&result), "", "a broken pipe is quiet");
    let (out_reader, out_writer) = std::io::pipe().unwrap();
    let (err_reader, err_writer) = std::io::pipe().unwrap();
    drop((out_reader, err_reader));
    let status = lv5150(&fk)
        .stdout(out_writer)
        .stderr(err_writer)
        .status()
        .unwrap();
    assert!(!status.success());
    assert_ne!(status.code(), Some(101));
    // A closed stdout (not a pipe): an error, not a silent success.
    let result = Command::new("sh")
        .args([
            "-c",
            "exec \"$0\" fk --joints-deg 0,90,-90,0,0 >&-",
            s(&bin()),
        ])
        .output()
        .unwrap();
    assert!(!result.status.success());
    assert!(stderr(&result).contains("stdout"), "{}", stderr(&result));
}

#[test]
fn errors_say_each_thing_once() {
    let dir = scratch("rel-chain");
    let missing = dir.join("missing.csv");
    let result = run(&["ik", "--in", s(&missing), "--out", s(&dir.join("o.csv"))]);
    assert!(!result.status.success());
    let err = stderr(&result);
    assert_eq!(err.matches("missing.csv").count(), 1, "{err}");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
}

#[test]
fn a_fifo_is_read_as_a_stream() {
    let dir = scratch("rel-fifo");
    let fifo = dir.join("poses.fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipping: no mkfifo");
        return;
    }
    let child = lv5150(&["ik", "--in", s(&fifo), "--out", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::write(fifo, POSES).unwrap())
    };
    let result = wait_at_most(child, Duration::from_mins(1));
    writer.join().unwrap();
    assert!(result.status.success(), "{}", stderr(&result));
    assert_eq!(String::from_utf8_lossy(&result.stdout).lines().count(), 3);
}

#[test]
fn reach_out_on_a_full_disk_keeps_the_old_map_whole() {
    // Issue 25, item 7: the map was written in place, so a full disk left it truncated.
    let dir = scratch("reach_full_disk");
    for name in ["map.npz", "map.ply"] {
        let out = dir.join(name);
        let first = run(&[
            "reach",
            "--resolution-mm",
            "80",
            "--pitches",
            "4",
            "--out",
            s(&out),
        ]);
        assert!(first.status.success(), "{}", stderr(&first));
        let before = std::fs::read(&out).unwrap();
        // A file-size limit of 1 KiB (SIGXFSZ ignored: writes fail with EFBIG), as a full
        // disk would make them fail, on a finer map than the one on disk.
        let limited = Command::new("sh")
            .arg("-c")
            .arg("trap '' XFSZ; ulimit -f 2; exec \"$@\"")
            .arg("sh")
            .arg(bin())
            .args([
                "reach",
                "--resolution-mm",
                "40",
                "--pitches",
                "4",
                "--out",
                s(&out),
            ])
            .output()
            .unwrap();
        assert!(
            !limited.status.success(),
            "{name}: a write beyond the limit succeeded"
        );
        assert!(stderr(&limited).contains(name), "{}", stderr(&limited));
        assert_eq!(std::fs::read(&out).unwrap(), before, "{name} changed");
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    }
}
