//! The `lv5150` command line: the commands and their arguments, `render`, `fk` and `ik` here,
//! the others in their parts.
//!
//! - [`ik_csv`]: `ik --in --out`, a CSV of targets solved row by row.
//! - [`reach`]: `lv5150 reach`, a reachability map written to a file.
//! - [`torque`]: `lv5150 torque`, the torques that hold a pose.
//! - [`track`]: `lv5150 track`, a stream of targets through the tracker.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};
use lv5150_kin::{Arm, Joints, Xyzpr, joints_from_deg};

use crate::app::AppError;
pub use crate::app::args::RobotArgs;
use crate::app::args::{parse_list, parse_size, parse_view};
use crate::app::report::{FkReport, IkReport};
use crate::app::state::{AppState, Mode, TargetInput};
pub use crate::app::window::ViewArgs;
use crate::context::RenderContext;
use crate::renderer::Renderer;

pub mod ik_csv;
pub mod reach;
pub mod torque;
pub mod track;

/// Kinematics of the Lab-Volt 5150: a 3D viewer, offscreen renders, FK and IK.
#[derive(Debug, Parser)]
#[command(
    name = "lv5150",
    version,
    about = "lv5150: forward and inverse kinematics of 5-DOF arms (the Lab-Volt 5150 built \
             in, or any URDF), a 3D viewer, offscreen renders and joint torques",
    long_about = "lv5150: forward and inverse kinematics of 5-DOF arms, after the Lab-Volt 5150 \
                  paper; the built-in arm, or any 5-DOF arm from its URDF (--urdf).\n\n\
                  Without a command the 3D viewer opens (FK sliders, the eight IK candidates, \
                  moves, torques). `lv5150 render` draws a pose into a PNG without a window; \
                  `fk`, `ik`, `torque` and `reach` print reports (text or --json); \
                  `ik --in poses.csv --out joints.csv` solves a file of targets."
)]
pub struct Cli {
    /// What to do; without one, the viewer opens.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Opens the 3D viewer (the default).
    View(ViewArgs),
    /// Renders the arm offscreen into a PNG, without a window.
    Render(RenderArgs),
    /// Forward kinematics: the tool pose of joint values.
    Fk(FkArgs),
    /// Inverse kinematics: the eight candidates and the choice, or a CSV file of targets.
    Ik(IkArgs),
    /// The joint torques that hold a pose against gravity, against the effort limits.
    Torque(torque::TorqueArgs),
    /// Reachability map: where the gripper gets to, and at how many approach angles.
    Reach(reach::ReachArgs),
    /// Teleoperation: a stream of targets (CSV, one a tick) through the tracker, one joint
    /// command a row within the joint speeds, never jumping.
    Track(track::TrackArgs),
}

/// `lv5150 render`.
#[derive(Debug, Args)]
#[command(group(
    clap::ArgGroup::new("pose")
        .required(true)
        .args(["joints_deg", "target"])
))]
pub struct RenderArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values in degrees, `q1,q2,q3,q4,q5` (or give --target).
    #[arg(long, value_name = "DEG,...", allow_hyphen_values = true)]
    pub joints_deg: Option<String>,
    /// A target `x,y,z,pitch,roll` (mm and deg), instead of --joints-deg: the chosen
    /// solution is drawn solid, the other candidates as ghosts; an unreachable target is an
    /// error.
    #[arg(long, value_name = "X,Y,Z,P,R", allow_hyphen_values = true)]
    pub target: Option<String>,
    /// Image size.
    #[arg(long, default_value = "1280x720", allow_hyphen_values = true)]
    pub size: String,
    /// Camera: front, side, top or iso.
    #[arg(long, default_value = "iso")]
    pub view: String,
    /// Gripper opening (mm) of the built-in arm's primitive fingers (default 20; a warning
    /// with --urdf or --mjcf, whose gripper opens with --gripper-open).
    #[arg(long, value_name = "MM", allow_hyphen_values = true)]
    pub gripper_mm: Option<f64>,
    /// Opening of a URDF arm's gripper joints, 0 (closed) to 1 (open) (default 0.5; a
    /// warning for the built-in arm, whose fingers open with --gripper-mm).
    #[arg(long, value_name = "0..1", allow_hyphen_values = true)]
    pub gripper_open: Option<f64>,
    /// Draws the reachable-workspace outline for the tool's pitch.
    #[arg(long)]
    pub workspace: bool,
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
}

/// `lv5150 fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values in degrees, `q1,q2,q3,q4,q5`.
    #[arg(long, value_name = "DEG,...", allow_hyphen_values = true)]
    pub joints_deg: String,
    /// Prints JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `lv5150 ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Target tool point `x,y,z` (mm).
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        required_unless_present = "input",
        conflicts_with = "input"
    )]
    pub xyz_mm: Option<String>,
    /// Target approach pitch above the horizontal (deg).
    #[arg(long, allow_hyphen_values = true, default_value = "-90")]
    pub pitch_deg: String,
    /// Target roll about the approach (deg).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    pub roll_deg: String,
    /// The current configuration (deg) the choice stays closest to; home by default.
    #[arg(long, value_name = "DEG,...", allow_hyphen_values = true)]
    pub current_deg: Option<String>,
    /// Prints JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// A CSV of targets (`x_mm,y_mm,z_mm,pitch_deg,roll_deg`).
    #[arg(long = "in", value_name = "POSES.csv", requires = "output")]
    pub input: Option<PathBuf>,
    /// Where to write the joints CSV.
    #[arg(long = "out", value_name = "JOINTS.csv")]
    pub output: Option<PathBuf>,
}

/// Runs a command, writing its report to `out`.
///
/// # Errors
/// Any [`AppError`]; the caller prints it and exits non-zero.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), AppError> {
    match cli.command {
        None => crate::app::window::run_viewer(&ViewArgs::default(), &mut std::io::stderr()),
        Some(Command::View(args)) => crate::app::window::run_viewer(&args, &mut std::io::stderr()),
        Some(Command::Render(args)) => {
            crate::app::output::check_png_name(&args.out)?;
            let state = render_state(&args)?;
            for warning in render_warnings(&args, &state) {
                eprintln!("warning: {warning}");
            }
            let image = render_image_of(&args, &state)?;
            crate::app::output::write_png(&image, &args.out, out)?;
            if crate::app::output::is_stdio(&args.out) {
                return Ok(());
            }
            writeln_out(
                out,
                &format!(
                    "wrote {} ({}x{})",
                    args.out.display(),
                    image.width(),
                    image.height()
                ),
            )
        }
        Some(Command::Fk(args)) => {
            let q = joints_from_deg(parse_list::<5>("--joints-deg", &args.joints_deg)?);
            args.robot.warn_unused_collision("fk");
            let arm = args.robot.arm()?;
            let report = FkReport::new(&arm, &q);
            for warning in limit_warnings(&arm, &q) {
                eprintln!("warning: {warning}");
            }
            if args.json {
                writeln_out(out, &serde_json::to_string_pretty(&report)?)
            } else {
                writeln_out(out, report.to_text().trim_end())
            }
        }
        Some(Command::Ik(args)) => run_ik(&args, out),
        Some(Command::Torque(args)) => torque::run(&args, out),
        Some(Command::Reach(args)) => reach::run_reach(&args, out),
        Some(Command::Track(args)) => track::run_track(&args, out),
    }
}

/// A sentence for each joint of `q` outside `arm`'s limits, joints named `q1`…`q5`.
#[must_use]
pub fn limit_warnings(arm: &Arm, q: &Joints) -> Vec<String> {
    use crate::app::wording::{fixed, joint_label};
    arm.joints()
        .iter()
        .enumerate()
        .filter(|(k, j)| !(j.lower..=j.upper).contains(&q[*k]))
        .map(|(k, j)| {
            format!(
                "{} = {}° is outside its limits [{}°, {}°] ({}); the pose is computed anyway",
                joint_label(k),
                fixed(q[k].to_degrees(), 3),
                fixed(j.lower.to_degrees(), 2),
                fixed(j.upper.to_degrees(), 2),
                j.name
            )
        })
        .collect()
}

fn writeln_out(out: &mut dyn Write, text: &str) -> Result<(), AppError> {
    writeln!(out, "{text}").map_err(|source| AppError::Io {
        action: "write",
        path: PathBuf::from("<stdout>"),
        source,
    })
}

fn parse_number(what: &'static str, text: &str) -> Result<f64, AppError> {
    Ok(parse_list::<1>(what, text)?[0])
}

fn current_joints(arm: &Arm, text: Option<&String>) -> Result<Joints, AppError> {
    match text {
        Some(t) => Ok(joints_from_deg(parse_list::<5>("--current-deg", t)?)),
        None => Ok(arm.home()),
    }
}

fn run_ik(args: &IkArgs, out: &mut dyn Write) -> Result<(), AppError> {
    args.robot.warn_unused_collision("ik");
    let arm = args.robot.arm()?;
    let current = current_joints(&arm, args.current_deg.as_ref())?;
    if let (Some(input), Some(output)) = (&args.input, &args.output) {
        return ik_csv::run(&arm, input, output, &current, out);
    }
    let Some(xyz_text) = &args.xyz_mm else {
        return Err(AppError::InvalidArgument {
            what: "--xyz-mm",
            value: String::new(),
            reason: "give --xyz-mm x,y,z (or --in FILE --out FILE)".into(),
        });
    };
    let xyz = parse_list::<3>("--xyz-mm", xyz_text)?;
    let pitch = parse_number("--pitch-deg", &args.pitch_deg)?;
    let roll = parse_number("--roll-deg", &args.roll_deg)?;
    let target = Xyzpr::from_mm_deg(xyz, pitch, roll);
    let pose = arm.pose_from_xyzpr(&target, &current)?;
    let all = arm.ik_candidates(&pose, &current)?;
    let report = IkReport::new(xyz, pitch, roll, &current, &all);
    if args.json {
        writeln_out(out, &serde_json::to_string_pretty(&report)?)
    } else {
        writeln_out(out, report.to_text().trim_end())
    }
}

/// The state the render command draws.
///
/// # Errors
/// [`AppError::InvalidArgument`] for values that cannot be parsed, and for a `--target`
/// without a solution (the message says why).
pub fn render_state(args: &RenderArgs) -> Result<AppState, AppError> {
    let view = parse_view(&args.view)?;
    let (width, height) = parse_size(&args.size)?;
    let mut state = args.robot.state()?;
    state.gripper_mm =
        crate::app::args::parse_gripper_mm(args.gripper_mm.unwrap_or(DEFAULT_GRIPPER_MM))?;
    state.gripper_fraction =
        crate::app::args::parse_gripper_open(args.gripper_open.unwrap_or(DEFAULT_GRIPPER_OPEN))?;
    state.options.workspace = args.workspace;
    state.camera.set_view(view);
    if let Some(target) = &args.target {
        let t = parse_list::<5>("--target", target)?;
        state.mode = Mode::Ik;
        state.set_target(TargetInput {
            xyz_mm: [t[0], t[1], t[2]],
            pitch_deg: t[3],
            roll_deg: t[4],
        });
        // The image shows the solution itself, not the move from home.
        let Some(q) = state.selected_q() else {
            let why = state.ik.as_ref().and_then(|ik| ik.failure.clone());
            return Err(AppError::InvalidArgument {
                what: "--target",
                value: target.clone(),
                reason: format!(
                    "no solution to draw: {}",
                    why.unwrap_or_else(|| "the target cannot be solved".into())
                ),
            });
        };
        state.joints_deg = lv5150_kin::joints_to_deg(&q);
        state.solve();
        state.options.candidates = crate::app::arm_scene::ShownCandidates::All;
    } else if let Some(joints) = &args.joints_deg {
        state.joints_deg = parse_list::<5>("--joints-deg", joints)?;
    }
    if args.robot.urdf.is_some() || args.robot.mjcf.is_some() {
        // A file's arm has no hand-tuned framing: fit it as posed, from the asked direction.
        state.fit_camera(f64::from(width) / f64::from(height));
    }
    Ok(state)
}

/// A private runtime folder for an offscreen render when `XDG_RUNTIME_DIR` is not set or not
/// absolute (Mesa's window-system layer prints `error: XDG_RUNTIME_DIR is invalid or not set`
/// on every adapter it opens, though a render needs no window): `<temp>/lv5150-runtime-<uid>`,
/// made with mode 0700, or `None` when the variable is fine or no folder can be made. The
/// caller sets the variable to it before any thread starts.
#[must_use]
pub fn offscreen_runtime_dir(current: Option<&std::ffi::OsStr>) -> Option<PathBuf> {
    use std::os::unix::fs::{DirBuilderExt as _, MetadataExt as _, PermissionsExt as _};
    if current.is_some_and(|dir| Path::new(dir).is_absolute()) {
        return None;
    }
    let uid = std::fs::metadata("/proc/self").ok()?.uid();
    let dir = std::env::temp_dir().join(format!("lv5150-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    // Only a folder of ours that no one else may enter.
    let meta = std::fs::symlink_metadata(&dir).ok()?;
    (meta.is_dir() && meta.uid() == uid && meta.permissions().mode().trailing_zeros() >= 6)
        .then_some(dir)
}

/// The built-in arm's finger opening when `render` is given none (mm).
pub const DEFAULT_GRIPPER_MM: f64 = 20.0;

/// A URDF arm's gripper opening when `render` is given none (0 closed, 1 open).
pub const DEFAULT_GRIPPER_OPEN: f64 = 0.5;

/// What `render` warns about: joints given outside their limits (drawn anyway, as `fk`
/// computes them), a gripper option for the other kind of arm (it does nothing).
#[must_use]
pub fn render_warnings(args: &RenderArgs, state: &AppState) -> Vec<String> {
    let mut warnings = Vec::new();
    if args.target.is_none() {
        let q = joints_from_deg(state.joints_deg);
        warnings.extend(
            limit_warnings(&state.arm, &q)
                .into_iter()
                .map(|w| w.replace("the pose is computed anyway", "the pose is drawn anyway")),
        );
    }
    let from_file = args.robot.urdf.is_some() || args.robot.mjcf.is_some();
    if from_file && args.gripper_mm.is_some() {
        warnings.push(
            "--gripper-mm opens the built-in arm's fingers and does nothing here: a file's \
             gripper opens with --gripper-open 0..1"
                .into(),
        );
    }
    if !from_file && args.gripper_open.is_some() {
        warnings.push(
            "--gripper-open opens a URDF arm's gripper joints and does nothing here: the \
             built-in arm's fingers open with --gripper-mm"
                .into(),
        );
    }
    warnings
}

/// Renders the image of `lv5150 render` (needs a GPU or lavapipe, no window).
///
/// # Errors
/// Parsing errors, [`AppError::Viz`] without an adapter or for a bad size.
pub fn render_image(args: &RenderArgs) -> Result<image::RgbaImage, AppError> {
    render_image_of(args, &render_state(args)?)
}

/// Renders `state` as `lv5150 render` does, at `args`' size.
fn render_image_of(args: &RenderArgs, state: &AppState) -> Result<image::RgbaImage, AppError> {
    let (width, height) = parse_size(&args.size)?;
    let context = RenderContext::headless()?;
    let mut renderer = Renderer::new(&context);
    Ok(renderer.render_to_image(&state.scene(), &state.camera, width, height)?)
}

/// Writes a PNG whole or not at all (`-`: standard output).
///
/// # Errors
/// See [`crate::app::output::write_png`].
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), AppError> {
    crate::app::output::write_png(image, path, &mut std::io::stdout())
}
