//! xacro, without ROS: `.xacro` and `.urdf.xacro` files expanded to URDF text, which the URDF
//! loader then reads.
//!
//! What ROS's xacro does, in the same order and with the same conversions: properties
//! (lazy, `lazy_eval`, `default`, `scope="parent"`/`"global"`, `remove`) and property
//! blocks, `${...}` expressions (numbers, strings, `+ - * / // % **`, comparisons, `and`,
//! `or`, `not`, `x if c else y`, `pi`, `e`, `radians`, `sin`, `cos`, ..., `math.` names,
//! `abs`, `min`, `max`, `round`, `int`, `float`, `str`, `bool`, `len`), macros with
//! default, forwarded (`^`) and block (`*origin`, `**content`) parameters,
//! `xacro:insert_block`, `xacro:if`/`unless`, `xacro:arg` with `$(arg name)`,
//! `xacro:include` (relative, or through `$(find pkg)`), `$(dirname)`, `xacro:element`,
//! `xacro:attribute` and `xacro:call`. Expressions are parsed and evaluated here: no code
//! runs. `$(env NAME)` is refused (the environment is never read), `$(optenv NAME default)`
//! gives its default. Refused with an error naming the file, the line and the construct:
//! YAML (`xacro.load_yaml`), lists and dictionaries, namespaced and wildcard includes,
//! `$(eval)`, `$(cwd)`. Comments are dropped.
//!
//! Bounded: [`MAX_INCLUDE_DEPTH`], [`MAX_MACRO_DEPTH`], 256 elements evaluated inside each
//! other (macro bodies included), [`MAX_STEPS`] elements processed,
//! the URDF's own [`MAX_BYTES`] for every file read and for the text made.
//!
//! ```
//! use lv5150_kin::urdf::{UrdfOptions, expand_xacro_str};
//!
//! let xacro = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
//!   <xacro:property name="l" value="0.25"/>
//!   <xacro:macro name="rod" params="n len:=${l}"><link name="${n}" len="${len * 2}"/></xacro:macro>
//!   <xacro:rod n="a"/><xacro:rod n="b" len="1"/>
//! </robot>"#;
//! let urdf = expand_xacro_str(xacro, &UrdfOptions::default())?;
//! assert!(urdf.contains(r#"<link name="a" len="0.5"/>"#));
//! assert!(urdf.contains(r#"<link name="b" len="2"/>"#));
//! # Ok::<(), lv5150_kin::ModelError>(())
//! ```
//!
//! [`MAX_BYTES`]: crate::urdf::MAX_BYTES

mod builtins;
mod eval;
mod expand;
mod expr;
mod include;
mod macros;
mod node;
mod scope;
mod text;
mod value;

use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::error::{ModelError, UrdfError};
use crate::urdf::memory::MemoryFiles;
use crate::urdf::{MAX_BYTES, UrdfOptions};
use expand::Expander;
use node::Loc;

/// The deepest nesting of `xacro:include`s.
pub const MAX_INCLUDE_DEPTH: usize = 16;
/// The deepest nesting of macro calls (a macro calling itself through `xacro:if`).
pub const MAX_MACRO_DEPTH: usize = 100;
/// The most elements one expansion processes (bodies of macros counted at each call).
pub const MAX_STEPS: u64 = 2_000_000;

/// What went wrong, before the file and line are attached.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fail {
    /// The construct: `xacro:include`, an expression, `XML`.
    pub construct: String,
    pub reason: String,
    pub loc: Option<Loc>,
}

impl Fail {
    pub(crate) fn new(construct: &str, reason: String) -> Self {
        Fail {
            construct: construct.to_owned(),
            reason,
            loc: None,
        }
    }

    pub(crate) fn at(construct: &str, reason: String, loc: Loc) -> Self {
        Fail {
            construct: construct.to_owned(),
            reason,
            loc: Some(loc),
        }
    }

    /// The failure located at `loc` unless it already is (the innermost element wins).
    #[must_use]
    pub(crate) fn within(mut self, loc: &Loc) -> Self {
        if self.loc.is_none() {
            self.loc = Some(loc.clone());
        }
        self
    }

    fn into_error(self) -> ModelError {
        let (file, line) = self.loc.map_or((UrdfError::TEXT.to_owned(), 0), |l| {
            (l.file.to_string(), l.line)
        });
        ModelError::from(UrdfError::Xacro {
            file,
            line,
            construct: self.construct,
            reason: self.reason,
        })
    }
}

/// Whether `path` names a xacro file: its name ends in `.xacro` (`robot.urdf.xacro`).
#[must_use]
pub fn is_xacro_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
}

/// Expands the xacro file at `path` to URDF text, with the arguments of
/// [`UrdfOptions::xacro_args`] and the package search folders of `options`.
///
/// # Errors
/// [`ModelError::Urdf`] with [`UrdfError::Xacro`] (the file, line and construct) for what
/// cannot be expanded, [`UrdfError::Io`] or [`UrdfError::TooLarge`] for a file that cannot be
/// read.
pub fn expand_xacro(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<String, ModelError> {
    let path = path.as_ref();
    let text = super::read_text(path).map_err(|e| e.in_file(&path.display().to_string()))?;
    let real = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let dir = real.parent().map(Path::to_path_buf);
    expand(&text, Some(real), dir, options, None)
        .map_err(|e| e.in_file(&path.display().to_string()))
}

/// Expands the xacro file at `path` in a set of files in memory (see
/// [`MemoryFiles`]): its includes and `$(find pkg)` are looked up in the set only, never on
/// the file system; the package search folders of `options` are not used.
///
/// # Errors
/// As [`expand_xacro`]; a file the set does not hold is [`UrdfError::Xacro`] naming it.
pub fn expand_xacro_in(
    files: &dyn MemoryFiles,
    path: &str,
    options: &UrdfOptions,
) -> Result<String, ModelError> {
    let fail = |reason: String| ModelError::from(UrdfError::Io { reason }).in_file(path);
    let key = crate::urdf::memory::key(&Path::new("/").join(path))
        .ok_or_else(|| fail("not a file path".into()))?;
    let bytes = files
        .file(&key)
        .ok_or_else(|| fail("not among the files given".into()))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(ModelError::from(UrdfError::TooLarge {
            what: "bytes",
            size: bytes.len() as u64,
            max: MAX_BYTES,
        })
        .in_file(path));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8: {e}")))?;
    let real = Path::new("/").join(&key);
    let dir = real.parent().map(Path::to_path_buf);
    expand(text, Some(real), dir, options, Some((files, key))).map_err(|e| e.in_file(path))
}

/// Expands xacro text to URDF text; relative includes and `package://` roots start at
/// [`UrdfOptions::base_dir`].
///
/// # Errors
/// As [`expand_xacro`].
pub fn expand_xacro_str(text: &str, options: &UrdfOptions) -> Result<String, ModelError> {
    expand(text, None, options.base_dir.clone(), options, None)
        .map_err(|e| e.in_file(UrdfError::TEXT))
}

/// The package search folders of `options` (and `ROS_PACKAGE_PATH` when allowed).
pub(crate) fn search_paths(options: &UrdfOptions) -> Vec<PathBuf> {
    let mut search = options.package_paths.clone();
    if options.use_ros_package_path
        && let Some(p) = std::env::var_os("ROS_PACKAGE_PATH")
    {
        search.extend(std::env::split_paths(&p).filter(|p| !p.as_os_str().is_empty()));
    }
    search
}

fn expand(
    text: &str,
    file: Option<PathBuf>,
    dir: Option<PathBuf>,
    options: &UrdfOptions,
    memory: Option<(&dyn MemoryFiles, String)>,
) -> Result<String, ModelError> {
    let label: Rc<str> = Rc::from(
        file.as_ref()
            .map_or(UrdfError::TEXT.to_owned(), |f| f.display().to_string()),
    );
    let root = node::parse(text, &label).map_err(Fail::into_error)?;
    let mut roots = if memory.is_some() {
        include::Roots::new(None, Vec::new())
    } else {
        include::Roots::new(dir, search_paths(options))
    };
    roots.memory = memory;
    let mut x = Expander {
        scopes: scope::Scopes::new(),
        args: options.xacro_args.clone(),
        files: file.into_iter().collect(),
        roots,
        steps: 0,
        macro_depth: 0,
        lazy_depth: 0,
        nesting: 0,
    };
    let loc = root.loc.clone();
    let root = x
        .eval_element(root)
        .map_err(|f| f.within(&loc).into_error())?;
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    let max = usize::try_from(MAX_BYTES).unwrap_or(usize::MAX);
    node::write(&mut out, &root, max).map_err(|size| {
        ModelError::from(UrdfError::TooLarge {
            what: "bytes (expanded from xacro)",
            size: size as u64,
            max: MAX_BYTES,
        })
    })?;
    out.push('\n');
    Ok(out)
}
