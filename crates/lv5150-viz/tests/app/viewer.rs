//! The viewer under Xvfb: starts, renders frames, takes a screenshot, exits.

use std::io::{BufRead as _, BufReader};
use std::process::{Child, Command, Stdio};

use crate::common::{bin, scratch};

pub struct Xvfb(Child);

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM, so that the server removes its lock file and socket (SIGKILL leaves them
        // behind, and stale sockets used to make later runs think every display was taken).
        let terminated = Command::new("kill")
            .arg(self.0.id().to_string())
            .status()
            .is_ok_and(|s| s.success());
        if !terminated {
            let _ = self.0.kill();
        }
        let _ = self.0.wait();
    }
}

/// Starts Xvfb on a display it picks itself (`-displayfd`: the server skips displays in use,
/// reclaims stale ones and writes the number once it accepts connections).
pub fn start_xvfb() -> Option<(Xvfb, String)> {
    let mut child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let stdout = child.stdout.take()?;
    let guard = Xvfb(child);
    let mut line = String::new();
    // Blocks until the server is ready, or returns at its exit (end of file).
    BufReader::new(stdout).read_line(&mut line).ok()?;
    let n: u32 = line.trim().parse().ok()?;
    Some((guard, format!(":{n}")))
}

#[test]
fn viewer_starts_renders_screenshots_and_exits() {
    let Some((_xvfb, display)) = start_xvfb() else {
        if std::env::var("LV5150_SKIP_XVFB").is_ok_and(|v| v == "1") {
            eprintln!("skipping: no Xvfb and LV5150_SKIP_XVFB=1");
            return;
        }
        panic!("this test needs Xvfb: run scripts/install-system-deps, or set LV5150_SKIP_XVFB=1");
    };
    let shot = scratch("viewer").join("viewer.png");
    let _ = std::fs::remove_file(&shot);
    let out = Command::new(bin())
        .args(["view", "--exit-after-frames", "6", "--screenshot"])
        .arg(&shot)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed: {stderr}");
    assert!(stderr.contains("first frame after"), "{stderr}");
    let image = image::open(&shot).unwrap().to_rgba8();
    assert!(image.width() > 300 && image.height() > 300);
    // The arm's colours are in it (not a blank or black frame).
    let orange = image
        .pixels()
        .filter(|p| p.0[0] > 200 && p.0[1] > 110 && p.0[1] < 190 && p.0[2] < 80)
        .count();
    assert!(
        orange > 200,
        "only {orange} upper-arm pixels in the screenshot"
    );
}

#[test]
fn the_viewer_shows_a_real_robot_from_its_urdf_fitted_in_the_view() {
    let urdf = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/wx250/wx250.urdf");
    if !urdf.is_file() && std::env::var("LV5150_SKIP_ROBOTS").is_ok_and(|v| v == "1") {
        return;
    }
    let Some((_xvfb, display)) = start_xvfb() else {
        if std::env::var("LV5150_SKIP_XVFB").is_ok_and(|v| v == "1") {
            return;
        }
        panic!("this test needs Xvfb: run scripts/install-system-deps, or set LV5150_SKIP_XVFB=1");
    };
    let shot = scratch("viewer").join("viewer_wx250.png");
    let _ = std::fs::remove_file(&shot);
    let out = Command::new(bin())
        .args(["view", "--urdf"])
        .arg(&urdf)
        .args(["--exit-after-frames", "6", "--screenshot"])
        .arg(&shot)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed: {stderr}");
    let image = image::open(&shot).unwrap().to_rgba8();
    // The WidowX is near-black (its texture's colour), fitted: it fills a good part of the
    // view, and it is not cut at the borders (the outermost rows and columns are clear).
    let dark = |p: &image::Rgba<u8>| p.0[..3].iter().all(|&c| c < 90);
    let n = image.pixels().filter(|p| dark(p)).count();
    let area = (image.width() * image.height()) as usize;
    assert!(n * 50 > area, "only {n} of {area} pixels show the arm");
    let (w, h) = (image.width(), image.height());
    let border_dark = (0..w)
        .flat_map(|x| [(x, 0), (x, h - 1)])
        .chain((0..h).flat_map(|y| [(0, y), (w - 1, y)]))
        .filter(|&(x, y)| dark(image.get_pixel(x, y)))
        .count();
    assert!(border_dark < 10, "{border_dark} arm pixels on the border");
}

/// Pixels of the screenshot near the target marker's colour.
fn target_coloured(image: &image::RgbaImage) -> usize {
    let c = lv5150_viz::app::arm_scene::TARGET_COLOR.to_srgba8();
    image
        .pixels()
        .filter(|p| (0..3).all(|k| p.0[k].abs_diff(c[k]) <= 40))
        .count()
}

#[test]
fn the_viewer_starts_in_teleop_with_its_target_shown() {
    let Some((_xvfb, display)) = start_xvfb() else {
        if std::env::var("LV5150_SKIP_XVFB").is_ok_and(|v| v == "1") {
            return;
        }
        panic!("this test needs Xvfb: run scripts/install-system-deps, or set LV5150_SKIP_XVFB=1");
    };
    let shot = |name: &str, extra: &[&str]| {
        let path = scratch("viewer").join(name);
        let _ = std::fs::remove_file(&path);
        let out = Command::new(bin())
            .arg("view")
            .args(extra)
            .args(["--exit-after-frames", "4", "--screenshot"])
            .arg(&path)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "viewer failed: {stderr}");
        image::open(&path).unwrap().to_rgba8()
    };
    // The target marker starts at the tool, mostly inside the gripper, but its cyan (a hue
    // nothing else in the scene has) shows in Teleop only.
    let fk = target_coloured(&shot("viewer_fk.png", &[]));
    let teleop = target_coloured(&shot("viewer_teleop.png", &["--teleop"]));
    assert!(
        teleop >= 5 && fk == 0,
        "{teleop} target pixels in Teleop, {fk} in FK"
    );
}
