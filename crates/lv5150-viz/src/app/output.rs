//! Output files that appear whole or not at all, and `-` for standard output.
//!
//! [`AtomicFile`] writes into a hidden temporary file next to the target (same folder, so
//! the same file system), checks every write, flushes, `sync_all`s and only then renames it
//! over the target: a failed or refused command leaves an existing file byte for byte and no
//! half-written or empty file behind. An existing target that is not a regular file (a
//! device such as `/dev/null` or `/dev/full`, a FIFO) is written in place instead, since
//! renaming over it would replace the device; its write errors are still reported.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use super::AppError;

mod temporaries;

pub use temporaries::{INTERRUPTED_STATUS, remove_temporaries_on_interrupt};

/// Whether `path` is `-`, standard output (or input).
#[must_use]
pub fn is_stdio(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Whether `a` and `b` name the same existing file: the same canonical path, or on unix the
/// same device and inode (hard links, bind mounts).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(meta_a), Ok(meta_b)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        if meta_a.dev() == meta_b.dev() && meta_a.ino() == meta_b.ino() {
            return true;
        }
    }
    #[cfg(not(unix))]
    let _ = (meta_a, meta_b);
    matches!(
        (std::fs::canonicalize(a), std::fs::canonicalize(b)),
        (Ok(x), Ok(y)) if x == y
    )
}

/// A file written under a temporary name and renamed over its target by [`AtomicFile::commit`];
/// dropped without a commit, the temporary file is removed and the target is untouched.
#[derive(Debug)]
pub struct AtomicFile {
    /// The name as given, for messages.
    path: PathBuf,
    /// The file renamed over (the target with its symbolic links resolved).
    target: PathBuf,
    /// The temporary file, `None` when writing in place (a device or FIFO).
    temp: Option<PathBuf>,
    file: BufWriter<File>,
}

static TEMP_COUNTER: AtomicU32 = AtomicU32::new(0);

impl AtomicFile {
    /// Opens a temporary file next to `path` (or `path` itself for a device or FIFO).
    ///
    /// # Errors
    /// [`AppError::Io`] naming `path` when the folder cannot be written, or `path` is a folder.
    pub fn create(path: &Path) -> Result<Self, AppError> {
        let io_error = |action, source| AppError::Io {
            action,
            path: path.to_path_buf(),
            source,
        };
        let existing = std::fs::metadata(path).ok();
        if let Some(meta) = &existing {
            if meta.is_dir() {
                return Err(io_error(
                    "write",
                    std::io::Error::new(std::io::ErrorKind::IsADirectory, "it is a folder"),
                ));
            }
            if !meta.is_file() {
                let file = OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(|e| io_error("open", e))?;
                return Ok(Self {
                    path: path.to_path_buf(),
                    target: path.to_path_buf(),
                    temp: None,
                    file: BufWriter::new(file),
                });
            }
        }
        let target = if existing.is_some() {
            std::fs::canonicalize(path).map_err(|e| io_error("resolve", e))?
        } else {
            path.to_path_buf()
        };
        let name = target.file_name().map_or_else(
            || "output".to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let folder = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let (temp, file) = create_temp(&folder, &name).map_err(|e| io_error("create", e))?;
        let this = Self {
            path: path.to_path_buf(),
            target,
            temp: Some(temp),
            file: BufWriter::new(file),
        };
        if let Some(meta) = existing {
            // The replacement keeps the permissions of the file it replaces.
            this.file
                .get_ref()
                .set_permissions(meta.permissions())
                .map_err(|e| io_error("create", e))?;
        }
        Ok(this)
    }

    /// The name the file was created with.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the temporary file over the target.
    ///
    /// # Errors
    /// [`AppError::Io`] naming the target when any of these fails (a full disk, a quota);
    /// the target is then untouched.
    pub fn commit(mut self) -> Result<(), AppError> {
        let io_error = |action, source| AppError::Io {
            action,
            path: self.path.clone(),
            source,
        };
        self.file.flush().map_err(|e| io_error("write", e))?;
        let Some(temp) = &self.temp else {
            return Ok(());
        };
        self.file
            .get_ref()
            .sync_all()
            .map_err(|e| io_error("write", e))?;
        {
            let mut list = temporaries::lock();
            std::fs::rename(temp, &self.target).map_err(|e| io_error("replace", e))?;
            temporaries::forget(&mut list, temp);
        }
        self.temp = None;
        // Best effort: make the rename itself durable.
        if let Some(folder) = self.target.parent().filter(|p| !p.as_os_str().is_empty())
            && let Ok(dir) = File::open(folder)
        {
            let _ = dir.sync_all();
        }
        Ok(())
    }
}

/// A new hidden file `.NAME.PID.N.tmp` in `folder`, listed for the interrupt handler.
fn create_temp(folder: &Path, name: &str) -> std::io::Result<(PathBuf, File)> {
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = folder.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        let mut list = temporaries::lock();
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => {
                list.push(temp.clone());
                return Ok((temp, file));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1000 => {}
            Err(e) => return Err(e),
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.file.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let mut list = temporaries::lock();
            let _ = std::fs::remove_file(&temp);
            temporaries::forget(&mut list, &temp);
        }
    }
}

/// Where a command writes: standard output for `-`, else an [`AtomicFile`].
pub enum Output<'a> {
    /// `-`.
    Stdout(&'a mut dyn Write),
    /// A file.
    File(AtomicFile),
}

impl<'a> Output<'a> {
    /// Opens `path`, or takes `stdout` for `-`.
    ///
    /// # Errors
    /// See [`AtomicFile::create`].
    pub fn open(path: &Path, stdout: &'a mut dyn Write) -> Result<Self, AppError> {
        if is_stdio(path) {
            Ok(Self::Stdout(stdout))
        } else {
            AtomicFile::create(path).map(Self::File)
        }
    }

    /// The name for messages (`<stdout>` for `-`).
    #[must_use]
    pub fn name(&self) -> PathBuf {
        match self {
            Self::Stdout(_) => PathBuf::from("<stdout>"),
            Self::File(f) => f.path().to_path_buf(),
        }
    }

    /// Flushes standard output, or commits the file.
    ///
    /// # Errors
    /// [`AppError::Io`] when the last bytes cannot be written.
    pub fn finish(self) -> Result<(), AppError> {
        match self {
            Self::Stdout(out) => out.flush().map_err(|source| AppError::Io {
                action: "write",
                path: PathBuf::from("<stdout>"),
                source,
            }),
            Self::File(f) => f.commit(),
        }
    }
}

impl Write for Output<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Self::Stdout(out) => out.write(buf),
            Self::File(f) => f.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Self::Stdout(out) => out.write_all(buf),
            Self::File(f) => f.write_all(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Self::Stdout(out) => out.flush(),
            Self::File(f) => f.flush(),
        }
    }
}

/// Refuses an image name that is not PNG before any work: `-`, an existing device or FIFO,
/// or a name ending in `.png`.
///
/// # Errors
/// [`AppError::InvalidArgument`] for `--out` with another extension or none.
pub fn check_png_name(path: &Path) -> Result<(), AppError> {
    let is_png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir());
    if is_png || special || is_stdio(path) {
        Ok(())
    } else {
        Err(AppError::InvalidArgument {
            what: "--out",
            value: path.display().to_string(),
            reason: "only PNG images are written: give a name ending in .png, or - for \
                     standard output"
                .into(),
        })
    }
}

/// Encodes `image` as PNG into `path` (`-`: `stdout`), whole or not at all.
///
/// # Errors
/// [`AppError::InvalidArgument`] for a name that is not PNG (nothing is touched),
/// [`AppError::Image`] or [`AppError::Io`] naming `path` when writing fails.
pub fn write_png(
    image: &image::RgbaImage,
    path: &Path,
    stdout: &mut dyn Write,
) -> Result<(), AppError> {
    use image::ImageEncoder as _;
    check_png_name(path)?;
    let mut out = Output::open(path, stdout)?;
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|error| match error {
            image::ImageError::IoError(source) => AppError::Io {
                action: "write",
                path: path.to_path_buf(),
                source,
            },
            source => AppError::Image {
                path: path.to_path_buf(),
                source,
            },
        })?;
    out.finish()
}

/// The name a Teleop recording saved at `unix_s` (seconds since 1970, UTC) gets, in the
/// folder the screenshots go to: `lv5150-teleop-20261221-180912.csv`.
#[must_use]
pub fn recording_file_name(unix_s: u64) -> PathBuf {
    PathBuf::from(format!(
        "lv5150-teleop-{}.csv",
        super::state::utc_stamp(unix_s)
    ))
}

/// Writes `text` to `path` atomically (see [`AtomicFile`]).
///
/// # Errors
/// [`AppError::Io`] naming `path`.
pub fn write_text(path: &Path, text: &str) -> Result<(), AppError> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(text.as_bytes())
        .map_err(|source| AppError::Io {
            action: "write",
            path: path.to_path_buf(),
            source,
        })?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recording_names_carry_the_utc_date_and_time() {
        assert_eq!(
            recording_file_name(0),
            PathBuf::from("lv5150-teleop-19700101-000000.csv")
        );
        // 2026-12-21 18:09:12 UTC; 2024-02-29 23:59:59 UTC (a leap day).
        assert_eq!(
            recording_file_name(1_797_876_552),
            PathBuf::from("lv5150-teleop-20261221-180912.csv")
        );
        assert_eq!(
            recording_file_name(1_709_251_199),
            PathBuf::from("lv5150-teleop-20240229-235959.csv")
        );
    }

    #[test]
    fn a_dropped_file_leaves_the_target_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("lv5150-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.csv");
        std::fs::write(&target, "old").unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new").unwrap();
        drop(f);
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(names.len(), 1, "{names:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn open_temporaries_are_listed_for_the_interrupt_handler_until_renamed_or_removed() {
        let dir = std::env::temp_dir().join(format!("lv5150-listed-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let listed = |f: &AtomicFile| {
            let temp = f.temp.clone().unwrap();
            (temporaries::lock().contains(&temp), temp)
        };
        let committed = AtomicFile::create(&dir.join("a.csv")).unwrap();
        let (was, a) = listed(&committed);
        committed.commit().unwrap();
        let dropped = AtomicFile::create(&dir.join("b.csv")).unwrap();
        let (was_b, b) = listed(&dropped);
        drop(dropped);
        assert!(was && was_b);
        assert!(!temporaries::lock().contains(&a) && !temporaries::lock().contains(&b));
        // What the handler does, on a list of its own (the global one is shared by the tests).
        let kept = AtomicFile::create(&dir.join("c.csv")).unwrap();
        let (_, c) = listed(&kept);
        let mut own = vec![c.clone(), dir.join("never-created")];
        assert_eq!(temporaries::remove_all(&mut own), 1);
        assert!(own.is_empty() && !c.exists());
        drop(kept);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
